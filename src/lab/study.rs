//! The numerical studies behind the docs: step convergence, history policy, turn test.

use crate::campaign::table2::{TestRecord, records};
use crate::core::material::Material;
use crate::core::model::{HistoryPolicy, Model, Options, Sample};
use crate::core::units::DEFAULT_FABRIC_WIDTH_IN;
use crate::lab::table2;
use crate::sim::droptest::{self, RunConfig, TurnChoice};
use rayon::prelude::*;

/// The studies; [`Which::describe`] says what each does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    Convergence,
    History,
    Turn,
    Transcription,
    DiagnoseNull,
    DiagnoseDetection,
    DiagnoseStep,
    BuildHeldout,
}

impl Which {
    pub const ALL: [Which; 8] = [
        Which::Convergence,
        Which::History,
        Which::Turn,
        Which::Transcription,
        Which::DiagnoseNull,
        Which::DiagnoseDetection,
        Which::DiagnoseStep,
        Which::BuildHeldout,
    ];

    /// Its name on the command line.
    pub fn id(self) -> &'static str {
        match self {
            Which::Convergence => "convergence",
            Which::History => "history",
            Which::Turn => "turn",
            Which::Transcription => "transcription",
            Which::DiagnoseNull => "diagnose-null",
            Which::DiagnoseDetection => "diagnose-detection",
            Which::DiagnoseStep => "diagnose-step",
            Which::BuildHeldout => "build-heldout",
        }
    }

    /// What it does, and how long it takes when that is long.
    pub fn describe(self) -> &'static str {
        match self {
            Which::Convergence => "Peak loads and strains of every cycle against the RK4 step",
            Which::History => "History committed per step against mutated on every evaluation (the FORTRAN)",
            Which::Turn => "The listing's acceleration test against the strain-rate form",
            Which::Transcription => {
                "Table 2 under the rejected readings of the garbled listings (second line of evidence)"
            }
            Which::DiagnoseNull => {
                "`diagnose` on 40 null synthetic campaigns (nothing planted, correlated noise): how often it names a cause. About 2 minutes on 2 cores"
            }
            Which::DiagnoseDetection => {
                "`diagnose` on campaigns with reload stiffening, residual-strain and stiffness scales (drops) and tertiary creep (with creep tests) planted at several sizes: how often it names the planted cause. About 5 minutes on 2 cores"
            }
            Which::DiagnoseStep => {
                "`diagnose` on null, one-cause and pair campaigns at several integration steps, each against the finest: what step the verdicts need. About 7 minutes on 2 cores"
            }
            Which::BuildHeldout => {
                "`build-material`'s four round trips (cord, warp, fill, a made-up material) over 4 seeds each: how far the held-out figures spread from seed to seed. Long: about 12 minutes on 2 cores"
            }
        }
    }
}

const NULL_SEEDS: u64 = 40;
const DETECTION_SEEDS: u64 = 4;
/// (candidate, material, with slow tests, sizes): reload stiffening in drops; tertiary creep,
/// which only the creep tests of `synth --slow-tests` can reveal; the report's KRL and a scale
/// of the load law (the two causes of issue 12's examples) in drops.
const DETECTION: [(crate::diagnose::catalog::Candidate, &str, bool, [f64; 5]); 4] = [
    (
        crate::diagnose::catalog::Candidate::ReloadStiffening,
        "cord",
        false,
        [1.003, 1.006, 1.01, 1.02, 1.03],
    ),
    (
        crate::diagnose::catalog::Candidate::TertiaryCreep,
        "fill",
        true,
        [6.0, 8.0, 10.0, 12.0, 14.0],
    ),
    (
        crate::diagnose::catalog::Candidate::ResidualStrainScale,
        "fill",
        false,
        [1.02, 1.05, 1.1, 1.2, 1.4],
    ),
    (
        crate::diagnose::catalog::Candidate::StiffnessScale,
        "cord",
        false,
        [0.995, 0.99, 0.98, 0.96, 0.93],
    ),
];

const STEPS: [f64; 5] = [1e-4, 5e-5, 2e-5, 1e-5, 5e-6];
const REFERENCE_STEP: f64 = 2.5e-6;
const DURATION: f64 = 3.0;

fn tests() -> Vec<TestRecord> {
    records().into_iter().filter(|r| r.is_dynamic()).collect()
}

/// How many runs a study makes (for a progress bar).
pub fn count(which: Which) -> usize {
    let n = tests().len();
    match which {
        Which::Convergence => n * (STEPS.len() + 1),
        Which::History | Which::Turn => n * 3,
        Which::Transcription => variants().len(),
        Which::DiagnoseNull => NULL_SEEDS as usize,
        Which::DiagnoseDetection => DETECTION.len() * 5 * DETECTION_SEEDS as usize,
        Which::DiagnoseStep => crate::lab::diagnose_step::count(),
        Which::BuildHeldout => crate::lab::build_heldout::count(),
    }
}

/// Peak load (lbf) and peak strain of each of the first `k` cycles.
fn cycle_peaks(rec: &TestRecord, cfg: &RunConfig) -> Vec<(f64, f64)> {
    let m = Material::builtin(&rec.material).expect("built-in");
    let width = if m.is_fabric() { DEFAULT_FABRIC_WIDTH_IN } else { 1.0 };
    let model = Model::new(
        m,
        Sample {
            length: rec.sample_length_ft,
            width,
        },
        Options::default(),
    );
    let run = droptest::run(
        &model,
        &rec.drop_test().expect("dynamic"),
        &RunConfig {
            every: usize::MAX,
            ..*cfg
        },
    );
    run.cycles
        .iter()
        .take(3)
        .map(|c| (c.peak_load_lbf, c.peak_strain))
        .collect()
}

/// Largest relative difference (%) between two runs' cycle peaks: (cycle 1, cycles 2-3).
fn max_diff(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    let mut first = 0.0f64;
    let mut later = 0.0f64;
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let d = (100.0 * (x.0 - y.0) / y.0).abs().max((100.0 * (x.1 - y.1) / y.1).abs());
        if i == 0 {
            first = first.max(d)
        } else {
            later = later.max(d)
        }
    }
    (first, later)
}

pub fn run(which: Which, tick: &(dyn Fn() + Sync)) -> String {
    match which {
        Which::Convergence => convergence(tick),
        Which::Transcription => transcription(tick),
        Which::DiagnoseNull => diagnose_null(tick),
        Which::DiagnoseDetection => diagnose_detection(tick),
        Which::DiagnoseStep => crate::lab::diagnose_step::run(tick),
        Which::BuildHeldout => crate::lab::build_heldout::run(tick),
        Which::History => compare_configs(
            "history policy",
            "per step (strain-rate turn test)",
            base(),
            "faithful (acceleration turn test, as the FORTRAN)",
            fortran(),
            "faithful (strain-rate turn test)",
            RunConfig {
                policy: HistoryPolicy::Faithful,
                turn: TurnChoice::StrainRate,
                ..base()
            },
            tick,
        ),
        Which::Turn => compare_configs(
            "turn test",
            "faithful, acceleration (`M*32.155-FTR`)",
            RunConfig {
                policy: HistoryPolicy::Faithful,
                turn: TurnChoice::Acceleration,
                ..base()
            },
            "faithful, strain-rate history",
            RunConfig {
                policy: HistoryPolicy::Faithful,
                turn: TurnChoice::StrainRate,
                ..base()
            },
            "per step, acceleration",
            RunConfig {
                policy: HistoryPolicy::PerStep,
                turn: TurnChoice::Acceleration,
                ..base()
            },
            tick,
        ),
    }
}

/// The mode the listing runs in: every evaluation's history kept, the acceleration turn test.
fn fortran() -> RunConfig {
    RunConfig {
        policy: HistoryPolicy::Faithful,
        turn: TurnChoice::Acceleration,
        ..base()
    }
}

/// Per dynamic Table 2 test, the largest relative difference (%) of the cycle peaks between the
/// listing's mode (the bit-for-bit check's) and the per-step history with the strain-rate turn
/// test (what Table 2, diagnose and the FMU use): (test id, cycle 1, cycles 2-3, cycles both
/// runs have, up to 3). The `history` study's first columns.
pub fn fortran_against_per_step() -> Vec<(String, f64, f64, usize)> {
    tests()
        .par_iter()
        .map(|r| {
            let (a, b) = (cycle_peaks(r, &fortran()), cycle_peaks(r, &base()));
            let (first, later) = max_diff(&a, &b);
            (r.id.clone(), first, later, a.len().min(b.len()))
        })
        .collect()
}

/// The per-step mode with the strain-rate turn test, dt = 1e-5 s, 3 s.
fn base() -> RunConfig {
    RunConfig {
        duration: DURATION,
        dt: 1e-5,
        policy: HistoryPolicy::PerStep,
        turn: TurnChoice::StrainRate,
        every: usize::MAX,
    }
}

fn convergence(tick: &(dyn Fn() + Sync)) -> String {
    let recs = tests();
    // per test: peaks at the reference step, then at each step of STEPS
    let results: Vec<(String, Vec<(f64, f64)>)> = recs
        .par_iter()
        .map(|r| {
            let reference = cycle_peaks(
                r,
                &RunConfig {
                    dt: REFERENCE_STEP,
                    ..base()
                },
            );
            tick();
            let diffs = STEPS
                .iter()
                .map(|&dt| {
                    let p = cycle_peaks(r, &RunConfig { dt, ..base() });
                    tick();
                    max_diff(&p, &reference)
                })
                .collect();
            (r.id.clone(), diffs)
        })
        .collect();
    let mut s = String::from(
        "Largest relative difference (%) of the peak load and peak strain against a run at dt = 2.5e-6 s, \
over all dynamic Table 2 tests (3 s, per-step history), for the first cycle and for cycles 2 and 3:\n\n",
    );
    s.push_str("| dt (s) | cycle 1, worst test | cycles 2-3, worst test |\n|---:|---:|---:|\n");
    for (k, dt) in STEPS.iter().enumerate() {
        let f = results.iter().map(|r| r.1[k].0).fold(0.0, f64::max);
        let l = results.iter().map(|r| r.1[k].1).fold(0.0, f64::max);
        s.push_str(&format!("| {dt:e} | {f:.2e} | {l:.2e} |\n"));
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn compare_configs(
    what: &str,
    na: &str,
    a: RunConfig,
    nb: &str,
    b: RunConfig,
    nc: &str,
    c: RunConfig,
    tick: &(dyn Fn() + Sync),
) -> String {
    let recs = tests();
    type Row = (String, (f64, f64), (f64, f64));
    let rows: Vec<Row> = recs
        .par_iter()
        .map(|r| {
            let pa = cycle_peaks(r, &a);
            tick();
            let pb = cycle_peaks(r, &b);
            tick();
            let pc = cycle_peaks(r, &c);
            tick();
            (r.id.clone(), max_diff(&pb, &pa), max_diff(&pc, &pa))
        })
        .collect();
    let mut s = format!(
        "Effect of the {what}: largest relative difference (%) of cycle peak loads and strains against **{na}**, \
dt = 1e-5 s, 3 s, every dynamic Table 2 test.\n\n| test | {nb}: cycle 1 | cycles 2-3 | {nc}: cycle 1 | cycles 2-3 |\n|---|---:|---:|---:|---:|\n"
    );
    let mut worst = [0.0f64; 4];
    for (id, x, y) in &rows {
        s.push_str(&format!(
            "| {id} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |\n",
            x.0, x.1, y.0, y.1
        ));
        for (w, v) in worst.iter_mut().zip([x.0, x.1, y.0, y.1]) {
            *w = w.max(v);
        }
    }
    s.push_str(&format!(
        "| **worst** | {:.2e} | {:.2e} | {:.2e} | {:.2e} |\n",
        worst[0], worst[1], worst[2], worst[3]
    ));
    s
}

/// A reading of the listing other than the adopted one: (material, description, change).
type Variant = (&'static str, &'static str, fn(&mut Material));

fn variants() -> Vec<Variant> {
    vec![
        ("cord", "adopted", |_| {}),
        ("cord", "P(3) without the factor 1.8", |m| m.creep.rate_factor = 1.0),
        ("cord", "ELRL, ELRR without + .0018", |m| m.residual_strain.offset = 0.0),
        ("cord", "continuous-loading ratio without **0.5", |m| {
            m.unloading_rate_exponent = 1.0
        }),
        ("cord", "EXA(4) = .179888 as printed", |m| m.loading.knots[3] = 0.179888),
        ("cord", "DPC(5,1) = -71.035 as printed", |m| {
            m.unloading.coefficients[4][0] = -71.035
        }),
        ("cord", "EXC(5,3) = -1489210 (other digit for `*`)", |m| {
            m.loading.coefficients[4][2] = -1489210.0
        }),
        ("warp", "adopted", |_| {}),
        ("warp", "continuous-loading ratio without **0.5", |m| {
            m.unloading_rate_exponent = 1.0
        }),
        ("warp", "DPC(1,1) = 98.799 as printed", |m| {
            m.unloading.coefficients[0][0] = 98.799
        }),
        ("fill", "adopted", |_| {}),
        ("fill", "continuous-loading ratio with **0.5", |m| {
            m.unloading_rate_exponent = 0.5
        }),
        ("fill", "DPO(4) = 9.9254 as printed", |m| m.unloading.values[3] = 9.9254),
        ("fill", "DPC(3,2) = -19.591 as printed", |m| {
            m.unloading.coefficients[2][1] = -19.591
        }),
        ("fill", "FSO without - EXO(1) (EXO(I)-EXO(I) read literally)", |m| {
            // EXO(I)-EXO(I) cancels the ordinate: the spline loses its knot values entirely.
            m.loading.values = vec![0.0; m.loading.values.len()];
        }),
    ]
}

fn transcription(tick: &(dyn Fn() + Sync)) -> String {
    let recs: Vec<TestRecord> = tests().into_iter().filter(|r| r.in_acceptance_band()).collect();
    let cfg = RunConfig {
        duration: table2::PEAK_WINDOW_S,
        ..base()
    };
    let rows: Vec<(String, String, f64, f64, f64)> = variants()
        .par_iter()
        .map(|(name, what, change)| {
            let mut m = Material::builtin(name).expect("built-in");
            change(&mut m);
            let errs: Vec<(f64, f64)> = recs
                .iter()
                .filter(|r| r.material == *name)
                .map(|r| {
                    let c = table2::compare(r, &m, DEFAULT_FABRIC_WIDTH_IN, &cfg).expect("dynamic");
                    (c.load_error_pct, c.strain_error_pct)
                })
                .collect();
            let n = errs.len() as f64;
            let rms_l = (errs.iter().map(|e| e.0 * e.0).sum::<f64>() / n).sqrt();
            let rms_s = (errs.iter().map(|e| e.1 * e.1).sum::<f64>() / n).sqrt();
            let worst = errs.iter().map(|e| e.0.abs().max(e.1.abs())).fold(0.0, f64::max);
            tick();
            (name.to_string(), what.to_string(), rms_l, rms_s, worst)
        })
        .collect();
    let mut s = String::from(
        "Table 2 peaks (tests in the band, per material) under each reading: RMS error of peak load and of peak strain, and the worst single error, in %.\n\n\
| material | reading | RMS load error | RMS strain error | worst |\n|---|---|---:|---:|---:|\n",
    );
    for (m, w, l, st, x) in rows {
        s.push_str(&format!("| {m} | {w} | {l:.2} | {st:.2} | {x:.1} |\n"));
    }
    s
}

/// Synthesize (material, effects, seed), diagnose; the verdict status and named causes.
fn diagnose_once(
    material: &str,
    effects: Vec<crate::diagnose::catalog::Effect>,
    seed: u64,
    slow: bool,
) -> (crate::diagnose::Status, Vec<String>) {
    let d = diagnosis_of(material, effects, seed, slow);
    (
        d.verdict.status,
        d.verdict.causes.iter().map(|s| s.to_string()).collect(),
    )
}

fn diagnosis_of(
    material: &str,
    effects: Vec<crate::diagnose::catalog::Effect>,
    seed: u64,
    slow: bool,
) -> crate::diagnose::Diagnosis {
    let mut cfg = crate::diagnose::synth::SynthConfig::new(material, effects, seed);
    cfg.slow_tests = slow;
    let (c, _) = crate::diagnose::synth::synthesize(&cfg).expect("built-in material");
    crate::diagnose::diagnose(&c, &crate::diagnose::DiagnoseConfig::default(), &|| {})
}

fn diagnose_null(tick: &(dyn Fn() + Sync)) -> String {
    // seeds run one after another: each diagnosis already uses both cores
    type Row<'a> = (
        u64,
        &'a str,
        crate::diagnose::Status,
        Vec<String>,
        Option<f64>,
        Option<f64>,
    );
    let rows: Vec<Row> = (1..=NULL_SEEDS)
        .map(|seed| {
            let m = ["cord", "warp", "fill"][(seed % 3) as usize];
            let d = diagnosis_of(m, vec![], 1000 + seed, false);
            tick();
            let causes = d.verdict.causes.iter().map(|s| s.to_string()).collect();
            (
                seed,
                m,
                d.verdict.status,
                causes,
                d.misfit_ratio,
                d.residual_misfit_ratio,
            )
        })
        .collect();
    let mut ratios: Vec<f64> = rows.iter().filter_map(|r| r.4).collect();
    ratios.sort_by(f64::total_cmp);
    let false_found = rows
        .iter()
        .filter(|r| matches!(r.2, crate::diagnose::Status::Found | crate::diagnose::Status::Ambiguous))
        .count();
    let mut s = format!(
        "{} null campaigns (18 drop tests each: 6 conditions x 3 replicates, per-test calibration errors, AR(1) reading noise with lag-one correlation 0.9 at 1 kHz; materials in turn cord, warp, fill; seeds 1001-{}). \
A false discovery is a verdict `found` or `ambiguous`.\n\n**False discoveries: {} of {} ({:.1} %).** \
The baseline's misfit ratio (condition means over replicate scatter) under the true model: median {:.2}, largest {:.2}, above 3 in {} of {}.\n\n\
| seed | material | verdict | causes | baseline misfit ratio | left held out |\n|---|---|---|---|---:|---:|\n",
        NULL_SEEDS,
        1000 + NULL_SEEDS,
        false_found,
        NULL_SEEDS,
        100.0 * false_found as f64 / NULL_SEEDS as f64,
        ratios.get(ratios.len() / 2).copied().unwrap_or(f64::NAN),
        ratios.last().copied().unwrap_or(f64::NAN),
        ratios.iter().filter(|r| **r > crate::diagnose::MISFIT_RATIO).count(),
        ratios.len()
    );
    let f = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{r:.2}"));
    for (seed, m, st, c, misfit, left) in &rows {
        s.push_str(&format!(
            "| {} | {m} | {st} | {} | {} | {} |\n",
            1000 + seed,
            c.join(", "),
            f(*misfit),
            f(*left)
        ));
    }
    s
}

fn diagnose_detection(tick: &(dyn Fn() + Sync)) -> String {
    let mut s = format!(
        "Detection rate against effect size: the planted cause named first with verdict `found`, over seeds 2001-{}; 18 drop tests (6 conditions x 3 replicates), plus with slow tests 6 creep tests (10, 20 and 30 % of the breaking strength, 20 s, 2 replicates) and 2 static pulls.\n\n| candidate | material | tests | size | detected | verdicts |\n|---|---|---|---:|---:|---|\n",
        2000 + DETECTION_SEEDS
    );
    for (cand, material, slow, sizes) in DETECTION {
        for v in sizes {
            let mut verdicts = Vec::new();
            let mut hits = 0;
            for seed in 1..=DETECTION_SEEDS {
                let effect = crate::diagnose::catalog::Effect {
                    candidate: cand,
                    value: v,
                };
                let (st, causes) = diagnose_once(material, vec![effect], 2000 + seed, slow);
                if st == crate::diagnose::Status::Found && causes.first().map(String::as_str) == Some(cand.id()) {
                    hits += 1;
                }
                verdicts.push(format!("{st} {}", causes.join("+")));
                tick();
            }
            s.push_str(&format!(
                "| {} | {material} | {} | {v} | {hits}/{DETECTION_SEEDS} | {} |\n",
                cand.id(),
                if slow { "drops + slow" } else { "drops" },
                verdicts.join("; ")
            ));
        }
    }
    s
}
