//! Mutated material files: the three built-in files with numbers replaced by extremes, fields
//! dropped, duplicated and reordered, and the text truncated or spliced. Each gives an error
//! that names where (a field path, or a line and column of the JSON), or a material that
//! passes the physics checks and then runs a drop test to finite loads; never a panic or a
//! hang. The same harness serves the fuzz target `fuzz/fuzz_targets/material_files.rs`
//! (which includes this file) and the property test below.
#![allow(dead_code)]

use arbitrary::{Arbitrary, Unstructured};
use madlot::Material;
use madlot::core::material::MaterialError;
use madlot::core::model::{Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, RunConfig};
use serde_json::Value;

/// A number put in place of another.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Number {
    Scaled(i8),
    Zero,
    Negative,
    Huge,
    Tiny,
    MaxInteger,
    Bits(u64),
}

/// One change of the file, addressed by the position of a value in a walk of the document.
#[derive(Debug, Clone, Arbitrary)]
pub enum Mutation {
    ReplaceNumber {
        at: u16,
        with: Number,
    },
    /// A number replaced by a string, `null`, an array or an object.
    ReplaceWithOther {
        at: u16,
        kind: u8,
    },
    DropField {
        at: u16,
    },
    /// A field of an object written twice (the second with another value).
    DuplicateField {
        at: u16,
    },
    ReverseFields {
        at: u16,
    },
    DropArrayElement {
        at: u16,
    },
    RepeatArrayElement {
        at: u16,
        times: u8,
    },
    Truncate {
        at: u16,
    },
    Bytes {
        at: u16,
        bytes: Vec<u8>,
    },
}

/// Every value of the document in a depth-first walk, as a JSON pointer.
fn pointers(v: &Value, here: String, out: &mut Vec<String>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| pointers(x, format!("{here}/{k}"), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| pointers(x, format!("{here}/{i}"), out)),
        _ => {}
    }
}

fn pick(v: &Value, at: u16, want: impl Fn(&Value) -> bool) -> Option<String> {
    let mut all = Vec::new();
    pointers(v, String::new(), &mut all);
    let ok: Vec<String> = all.into_iter().filter(|p| v.pointer(p).is_some_and(&want)).collect();
    (!ok.is_empty()).then(|| ok[at as usize % ok.len()].clone())
}

fn number(n: Number, old: f64) -> Value {
    let x = match n {
        Number::Scaled(k) => old * k as f64 / 16.0,
        Number::Zero => 0.0,
        Number::Negative => -old.abs().max(1.0),
        Number::Huge => 1e308,
        Number::Tiny => 5e-324,
        Number::MaxInteger => 1.8e19,
        Number::Bits(b) => f64::from_bits(b),
    };
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

/// The three built-in files, parsed once (the repository's, from the root or from `fuzz/`).
fn originals() -> &'static [Value; 3] {
    static FILES: std::sync::OnceLock<[Value; 3]> = std::sync::OnceLock::new();
    FILES.get_or_init(|| {
        ["cord", "warp", "fill"].map(|name| {
            let root = env!("CARGO_MANIFEST_DIR");
            let text = std::fs::read_to_string(format!("{root}/src/materials/{name}.json"))
                .or_else(|_| std::fs::read_to_string(format!("{root}/../src/materials/{name}.json")))
                .expect("built-in material file");
            serde_json::from_str(&text).expect("built-in JSON")
        })
    })
}

/// The text of a built-in file after `mutations`.
pub fn mutate(which: u8, mutations: &[Mutation]) -> String {
    let mut doc = originals()[which as usize % 3].clone();
    let mut raw: Option<String> = None;
    for m in mutations {
        if let Some(t) = raw.as_mut() {
            // once the text is no longer a document, only text edits apply
            if let Mutation::Bytes { at, bytes } = m {
                let k = floor(t, *at as usize % (t.len() + 1));
                t.insert_str(k, &String::from_utf8_lossy(bytes));
            }
            continue;
        }
        match m {
            Mutation::ReplaceNumber { at, with } => {
                if let Some(p) = pick(&doc, *at, |v| v.is_number()) {
                    let old = doc.pointer(&p).and_then(Value::as_f64).unwrap_or(1.0);
                    *doc.pointer_mut(&p).unwrap() = number(*with, old);
                }
            }
            Mutation::ReplaceWithOther { at, kind } => {
                if let Some(p) = pick(&doc, *at, |v| !v.is_object()) {
                    let other = match kind % 4 {
                        0 => Value::String("1.0".into()),
                        1 => Value::Null,
                        2 => Value::Array(vec![]),
                        _ => Value::Object(Default::default()),
                    };
                    *doc.pointer_mut(&p).unwrap() = other;
                }
            }
            Mutation::DropField { at } => {
                if let Some(p) = pick(&doc, *at, |v| v.as_object().is_some_and(|m| !m.is_empty())) {
                    let m = doc.pointer_mut(&p).unwrap().as_object_mut().unwrap();
                    let k = m.keys().nth(*at as usize % m.len()).unwrap().clone();
                    m.remove(&k);
                }
            }
            Mutation::DuplicateField { at } | Mutation::ReverseFields { at } => {
                // text level: serde_json's map cannot hold a key twice, nor keep a reversed order
                let dup = matches!(m, Mutation::DuplicateField { .. });
                if let Some(p) = pick(&doc, *at, |v| v.as_object().is_some_and(|m| !m.is_empty())) {
                    let obj = doc.pointer(&p).unwrap().as_object().unwrap().clone();
                    let mut fields: Vec<String> = obj
                        .iter()
                        .map(|(k, v)| format!("{}:{}", Value::String(k.clone()), v))
                        .collect();
                    if dup {
                        let k = obj.keys().nth(*at as usize % obj.len()).unwrap();
                        fields.push(format!("{}:{}", Value::String(k.clone()), Value::from(0.5)));
                    } else {
                        fields.reverse();
                    }
                    let placeholder = "\u{1}PLACEHOLDER\u{1}";
                    *doc.pointer_mut(&p).unwrap() = Value::String(placeholder.into());
                    let t = doc
                        .to_string()
                        .replace(&format!("\"{placeholder}\""), &format!("{{{}}}", fields.join(",")));
                    raw = Some(t);
                }
            }
            Mutation::DropArrayElement { at } => {
                if let Some(p) = pick(&doc, *at, |v| v.as_array().is_some_and(|a| !a.is_empty())) {
                    let a = doc.pointer_mut(&p).unwrap().as_array_mut().unwrap();
                    let k = *at as usize % a.len();
                    a.remove(k);
                }
            }
            Mutation::RepeatArrayElement { at, times } => {
                if let Some(p) = pick(&doc, *at, |v| v.as_array().is_some_and(|a| !a.is_empty())) {
                    let a = doc.pointer_mut(&p).unwrap().as_array_mut().unwrap();
                    let x = a[*at as usize % a.len()].clone();
                    a.extend(std::iter::repeat_n(x, *times as usize % 64));
                }
            }
            Mutation::Truncate { at } => {
                let t = doc.to_string();
                let k = floor(&t, *at as usize % (t.len() + 1));
                raw = Some(t[..k].to_string());
            }
            Mutation::Bytes { at, bytes } => {
                let mut t = doc.to_string();
                let k = floor(&t, *at as usize % (t.len() + 1));
                t.insert_str(k, &String::from_utf8_lossy(bytes));
                raw = Some(t);
            }
        }
    }
    raw.unwrap_or_else(|| doc.to_string())
}

fn floor(t: &str, mut k: usize) -> usize {
    while !t.is_char_boundary(k) {
        k -= 1;
    }
    k
}

/// Loads `text` as a material file; `Ok(true)` if it was accepted (and ran), `Err` names the
/// broken invariant.
pub fn check(text: &str) -> Result<bool, String> {
    match Material::from_json(text, "fuzzed.json") {
        Err(e) => {
            let msg = e.to_string();
            let located = match &e {
                MaterialError::Json { source, .. } => source.line() > 0 || msg.contains("EOF"),
                MaterialError::Invalid { field, .. } => !field.is_empty(),
                _ => true,
            };
            if !msg.contains("fuzzed.json") || !located {
                return Err(format!("an error that does not say where: {msg}"));
            }
            Ok(false)
        }
        Ok(m) => {
            // a material that passed its checks must run: a short drop test to finite loads
            let width = if m.is_fabric() { 2.17 } else { 1.0 };
            let model = Model::new(m, Sample { length: 3.0, width }, Options::default());
            let run = droptest::run(
                &model,
                &DropTest::free_drop(0.2, 1.0),
                &RunConfig {
                    duration: 0.15,
                    dt: 1e-4,
                    every: 10,
                    ..Default::default()
                },
            );
            match run
                .series
                .iter()
                .find(|p| !(p.load_lbf.is_finite() && p.strain.is_finite()))
            {
                Some(p) => Err(format!("a material that passed its checks gave {p:?}")),
                None => Ok(true),
            }
        }
    }
}

/// The fuzz input: which file and how many mutations, then the mutations.
pub fn run_bytes(data: &[u8]) -> Result<bool, String> {
    let mut u = Unstructured::new(data);
    let Ok(which) = u8::arbitrary(&mut u) else {
        return Ok(false);
    };
    // one to three mutations: more, and nearly every file is refused before it could run
    let n = 1 + (which / 3) as usize % 3;
    let mut ms = Vec::new();
    while ms.len() < n && !u.is_empty() {
        match Mutation::arbitrary(&mut u) {
            Ok(m) => ms.push(m),
            Err(_) => break,
        }
    }
    check(&mutate(which, &ms))
}

#[cfg(test)]
#[path = "../support/regressions.rs"]
mod regressions;

/// The inputs that found a bug (`fuzz/regressions/material_files/`) keep the invariants.
#[cfg(test)]
#[test]
fn inputs_that_found_bugs_keep_the_invariants() {
    let n = regressions::replay("material_files", run_bytes);
    assert!(n >= 1, "no regression inputs in fuzz/regressions/material_files");
}

#[cfg(test)]
mod property {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    use std::cell::Cell;

    /// A few hundred mutated files per commit (the fuzz target runs the same harness for
    /// millions); some of them must be accepted, or the run half is never reached.
    #[test]
    fn mutated_material_files_are_refused_where_or_run() {
        let (accepted, refused) = (Cell::new(0), Cell::new(0));
        let mut runner = TestRunner::new(Config {
            cases: 256,
            ..Config::default()
        });
        runner
            .run(&proptest::collection::vec(any::<u8>(), 0..512), |data| {
                let ok = super::run_bytes(&data).map_err(TestCaseError::fail)?;
                let c = if ok { &accepted } else { &refused };
                c.set(c.get() + 1);
                Ok(())
            })
            .unwrap();
        eprintln!(
            "mutated material files: {} accepted and run, {} refused",
            accepted.get(),
            refused.get()
        );
        assert!(accepted.get() > 5 && refused.get() > 20);
    }
}
