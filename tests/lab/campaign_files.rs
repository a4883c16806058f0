//! Mutated campaign folders: a small campaign of every kind (drops with traces, a static pull,
//! a creep test) with its `campaign.json` and trace files changed at the text level (numbers
//! replaced by extremes or by other JSON, lines dropped or repeated, cells replaced, files
//! truncated, spliced or deleted). Each gives an error that names the file it is about, or a
//! campaign whose every number is finite and physical and whose drops can be stepped; never a
//! panic. (Issue 13's data files: the material files have their own harness,
//! tests/model/material_files.rs.)

use arbitrary::{Arbitrary, Unstructured};
use madlot::campaign::{Campaign, TestData};
use std::path::{Path, PathBuf};

/// What a number is replaced by (text, as it would stand in the file).
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Replacement {
    Zero,
    Negative,
    Huge,
    Tiny,
    Overflowing,
    NotANumber,
    Text,
    Null,
    Empty,
}

impl Replacement {
    fn text(self) -> &'static str {
        match self {
            Replacement::Zero => "0",
            Replacement::Negative => "-1.5",
            Replacement::Huge => "1e308",
            Replacement::Tiny => "5e-324",
            Replacement::Overflowing => "1e999",
            Replacement::NotANumber => "NaN",
            Replacement::Text => "\"x\"",
            Replacement::Null => "null",
            Replacement::Empty => "",
        }
    }
}

/// One change of one file of the folder (`file` picks among its files, the index wraps).
#[derive(Debug, Clone, Arbitrary)]
pub enum Mutation {
    /// The `at`-th number of the file replaced.
    Number {
        file: u8,
        at: u16,
        with: Replacement,
    },
    DropLine {
        file: u8,
        at: u16,
    },
    RepeatLine {
        file: u8,
        at: u16,
        times: u8,
    },
    Truncate {
        file: u8,
        at: u32,
    },
    Bytes {
        file: u8,
        at: u32,
        bytes: Vec<u8>,
    },
    Delete {
        file: u8,
    },
}

/// The folder's files, name and text: a synthetic campaign cut to two drops, a static pull and
/// a creep test, written once.
fn originals() -> &'static [(String, String)] {
    static FILES: std::sync::OnceLock<Vec<(String, String)>> = std::sync::OnceLock::new();
    FILES.get_or_init(|| {
        let mut cfg = madlot::diagnose::synth::SynthConfig::new("cord", vec![], 5);
        cfg.slow_tests = true;
        // small and quick to make (the fuzz target makes it under AddressSanitizer): two drops of
        // half a second, coarsely stepped; the files are what matters, not the physics
        (cfg.conditions, cfg.replicates) = (2, 1);
        cfg.recording = madlot::diagnose::recorded::Recording {
            duration_s: 0.5,
            dt: 1e-4,
            sample_dt: 1e-3,
        };
        let (mut c, _) = madlot::diagnose::synth::synthesize(&cfg).expect("built-in material");
        let mut kept = Vec::new();
        for kind in ["drop", "drop", "static", "creep"] {
            let i = c
                .tests
                .iter()
                .position(|t| {
                    matches!(
                        (&t.data, kind),
                        (TestData::Drop { .. }, "drop")
                            | (TestData::Static { .. }, "static")
                            | (TestData::Creep { .. }, "creep")
                    )
                })
                .expect("synth writes every kind");
            kept.push(c.tests.remove(i));
        }
        c.tests = kept;
        let dir = std::env::temp_dir().join(format!("madlot-campaign-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        c.write(&dir).expect("writes");
        let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| {
                let p = e.unwrap().path();
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                (name, std::fs::read_to_string(&p).unwrap())
            })
            .collect();
        std::fs::remove_dir_all(&dir).unwrap();
        // campaign.json first, the traces in name order: the same input means the same folder
        files.sort_by_key(|(n, _)| (n != "campaign.json", n.clone()));
        files
    })
}

/// Byte offsets of the numbers in `t` (a digit run with sign, point and exponent).
fn numbers(t: &str) -> Vec<(usize, usize)> {
    let b = t.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        // a digit inside a name (`8-2`, `2.8`) is a number of the text too: that is the point
        if starts {
            let j = (i + 1..b.len())
                .find(|&j| !(b[j].is_ascii_digit() || matches!(b[j], b'.' | b'e' | b'E' | b'+' | b'-')))
                .unwrap_or(b.len());
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn floor(t: &str, mut k: usize) -> usize {
    k = k.min(t.len());
    while !t.is_char_boundary(k) {
        k -= 1;
    }
    k
}

/// The folder after `mutations`: each file's text, or None where it was deleted.
pub fn mutate(mutations: &[Mutation]) -> Vec<(String, Option<String>)> {
    let mut files: Vec<(String, Option<String>)> =
        originals().iter().map(|(n, t)| (n.clone(), Some(t.clone()))).collect();
    let n = files.len();
    for m in mutations {
        let k = match m {
            Mutation::Number { file, .. }
            | Mutation::DropLine { file, .. }
            | Mutation::RepeatLine { file, .. }
            | Mutation::Truncate { file, .. }
            | Mutation::Bytes { file, .. }
            | Mutation::Delete { file } => *file as usize % n,
        };
        let Some(t) = files[k].1.as_mut() else { continue };
        match m {
            Mutation::Number { at, with, .. } => {
                let ns = numbers(t);
                if !ns.is_empty() {
                    let (a, b) = ns[*at as usize % ns.len()];
                    t.replace_range(a..b, with.text());
                }
            }
            Mutation::DropLine { at, .. } | Mutation::RepeatLine { at, .. } => {
                let mut lines: Vec<&str> = t.split_inclusive('\n').collect();
                if !lines.is_empty() {
                    let i = *at as usize % lines.len();
                    if let Mutation::RepeatLine { times, .. } = m {
                        let l = lines[i];
                        for _ in 0..*times % 16 {
                            lines.insert(i, l);
                        }
                    } else {
                        lines.remove(i);
                    }
                }
                *t = lines.concat();
            }
            Mutation::Truncate { at, .. } => {
                let k = floor(t, *at as usize % (t.len() + 1));
                t.truncate(k);
            }
            Mutation::Bytes { at, bytes, .. } => {
                let k = floor(t, *at as usize % (t.len() + 1));
                t.insert_str(k, &String::from_utf8_lossy(bytes));
            }
            Mutation::Delete { .. } => files[k].1 = None,
        }
    }
    files
}

/// Writes the folder into `dir`, loads it: `Ok(true)` if it was accepted, `Err` names the
/// broken invariant.
pub fn check(dir: &Path, files: &[(String, Option<String>)]) -> Result<bool, String> {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    for (name, text) in files {
        if let Some(t) = text {
            std::fs::write(dir.join(name), t).map_err(|e| e.to_string())?;
        }
    }
    let loaded = Campaign::load(dir);
    let _ = std::fs::remove_dir_all(dir);
    match loaded {
        Err(e) => {
            // it names the file (campaign.json, a trace, or the trace that the file names)
            let msg = e.to_string();
            if !msg.contains(&dir.display().to_string()) {
                return Err(format!("an error that names no file of the folder: {msg}"));
            }
            Ok(false)
        }
        Ok(c) => {
            for t in &c.tests {
                let physical = t.sample_length_ft.is_finite() && t.sample_length_ft > 0.0;
                let finite = match &t.data {
                    TestData::Drop { trace, .. } | TestData::Static { trace, .. } => trace
                        .time_s
                        .iter()
                        .chain(&trace.load_lbf)
                        .chain(&trace.displacement_ft)
                        .all(|x| x.is_finite()),
                    TestData::Creep { load_lbf, trace } => {
                        load_lbf.is_finite() && trace.time_s.iter().chain(&trace.strain).all(|x| x.is_finite())
                    }
                    _ => true,
                };
                if !(physical && finite) {
                    return Err(format!("test {} was accepted with a number that is not", t.id));
                }
            }
            // an accepted campaign's drops can be stepped: a positive, finite largest step
            if let Some(limit) = c.max_drop_step() {
                if !(limit.is_finite() && limit > 0.0) {
                    return Err(format!("accepted drops whose largest step is {limit}"));
                }
            }
            Ok(true)
        }
    }
}

/// The fuzz input: one to four mutations.
pub fn run_bytes(dir: &Path, data: &[u8]) -> Result<bool, String> {
    let mut u = Unstructured::new(data);
    let Ok(n) = u8::arbitrary(&mut u) else {
        return Ok(false);
    };
    let mut ms = Vec::new();
    while ms.len() < 1 + n as usize % 4 && !u.is_empty() {
        match Mutation::arbitrary(&mut u) {
            Ok(m) => ms.push(m),
            Err(_) => break,
        }
    }
    check(dir, &mutate(&ms))
}

/// A folder of its own per process and thread.
pub fn scratch() -> PathBuf {
    std::env::temp_dir().join(format!(
        "madlot-campaign-mutant-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ))
}

#[cfg(test)]
#[path = "../support/regressions.rs"]
mod regressions;

/// Every input that once broke an invariant (`fuzz/regressions/campaign_folders/`, named after
/// the bug), replayed: the fuzz target starts from them too.
#[cfg(test)]
#[test]
fn inputs_that_found_bugs_keep_the_invariants() {
    let n = regressions::replay("campaign_folders", |data| run_bytes(&scratch(), data));
    assert!(n > 0, "no regression inputs in fuzz/regressions/campaign_folders");
}

#[cfg(test)]
mod property {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    use std::cell::Cell;

    /// The unmutated folder loads (else every case below would be a refusal).
    #[test]
    fn the_folder_loads_as_written() {
        assert_eq!(super::check(&super::scratch(), &super::mutate(&[])), Ok(true));
    }

    /// A few hundred mutated folders per commit; some must be accepted, some refused.
    #[test]
    fn mutated_campaign_folders_are_refused_naming_the_file_or_load_physical() {
        let (accepted, refused) = (Cell::new(0), Cell::new(0));
        let dir = super::scratch();
        let mut runner = TestRunner::new(Config {
            cases: 256,
            ..Config::default()
        });
        runner
            .run(&proptest::collection::vec(any::<u8>(), 0..256), |data| {
                let ok = super::run_bytes(&dir, &data).map_err(TestCaseError::fail)?;
                let c = if ok { &accepted } else { &refused };
                c.set(c.get() + 1);
                Ok(())
            })
            .unwrap();
        eprintln!(
            "mutated campaign folders: {} accepted, {} refused",
            accepted.get(),
            refused.get()
        );
        assert!(accepted.get() > 5 && refused.get() > 20);
    }
}
