//! `madlot diagnose`: what the simulation gets wrong on a campaign, which named cause explains
//! it, and how much an extension gains on tests it did not see.
//!
//! Method (docs/diagnosis.md): every test is simulated with the baseline model and recorded
//! through the same chain as the data; both give the same feature vector. Per-test load and
//! displacement gains are nuisances, fitted per test under a prior from Table 3's spread and
//! profiled out (src/heldout.rs). Each candidate's signature (feature change per unit of its
//! parameter) comes from one extra simulation per test; its parameter is shared by all tests.
//! Candidates are judged by their gain on held-out conditions (leave one condition out), with a
//! bootstrap over tests; never by an information criterion on time samples. The judgement runs
//! in stages: the measurement-chain audit (a calibration error systematic across the campaign),
//! one cause (and a second on what it leaves), and, when no single cause passes, pairs fitted
//! jointly.

use crate::audit::{self, AUDITED, Audit, AuditSummary, audit_readings};
use crate::campaign::{Campaign, TestData};
use crate::catalog::{self, Candidate, Domain, Perturbation};
use crate::droptest::G;
use crate::features::{self, FeatureKind, Features};
use crate::heldout::{self, Form, gain, percentile, profiled, signature};
use crate::material::Material;
use crate::measurement::{DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING, LOAD_CHANNEL_HZ};
use crate::recorded::{Recording, Setup, Traces, record};
use crate::slowtest::{self, CreepSetup, StaticSetup};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

pub use crate::heldout::NUISANCE_PRIOR;
/// A candidate must cut the held-out error by at least this fraction (besides its interval
/// excluding zero and its parameter's interval excluding the neutral value).
pub const MIN_GAIN: f64 = 0.02;
/// The best must cut the held-out error at least this many times as much as the runner-up,
/// with the paired bootstrap interval of the difference above zero, else `ambiguous`.
pub const MARGIN: f64 = 1.3;
/// A second cause must cut what the first leaves by at least this fraction; so must each
/// member of a pair cut what the other alone leaves.
pub const SECOND_MIN_GAIN: f64 = 0.25;
/// Condition-mean misfit against replicate scatter above this ratio is systematic.
pub const MISFIT_RATIO: f64 = 3.0;
/// Candidates whose pairs are fitted jointly when no single cause passes (3 pairs of 3).
pub const PAIR_POOL: usize = 3;
/// Intervals of the grid searched when a one-parameter fit ends at an edge of its range.
pub const GRID: usize = 8;
#[derive(Debug, Clone)]
pub struct DiagnoseConfig {
    pub dt: f64,
    pub candidates: Vec<Candidate>,
    pub bootstrap: usize,
    pub seed: u64,
}

impl Default for DiagnoseConfig {
    fn default() -> Self {
        DiagnoseConfig {
            dt: 2e-5,
            candidates: catalog::ALL.to_vec(),
            bootstrap: 2000,
            seed: 1978,
        }
    }
}

/// Integration step of the slow tests (static pulls, creep), s: `slowtest` shows features
/// converged to 0.002 of their scales at 1 ms.
pub const SLOW_DT: f64 = 1e-3;

/// A slow test's setup.
#[derive(Debug, Clone, Copy)]
enum Slow {
    Static(StaticSetup),
    Creep(CreepSetup),
}

/// One test, ready to simulate.
struct Case {
    id: String,
    condition: String,
    /// The drop (for a slow test, only its sample fields are meaningful and `slow` says what runs).
    setup: Setup,
    recording: Recording,
    slow: Option<Slow>,
    data: Features,
    /// The drop's measured traces (drops only: the audit and rupture read them).
    data_traces: Option<Traces>,
}

#[derive(Debug, Clone, Serialize)]
pub struct CandidateResult {
    pub id: &'static str,
    pub domain: Domain,
    pub parameter: &'static str,
    pub neutral: f64,
    pub estimate: f64,
    pub interval: (f64, f64),
    /// Held-out error reduction, % of the baseline held-out error.
    pub heldout_gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
    pub identifiable: bool,
    pub decision: String,
    pub reason: String,
}

/// The held-out error of one feature slot before and after the extension.
#[derive(Debug, Clone, Serialize)]
pub struct FeatureGain {
    pub kind: FeatureKind,
    pub feature: &'static str,
    /// Tests that have the feature in data and model.
    pub tests: usize,
    /// Sum over those tests of the squared scaled residual (calibration nuisances removed),
    /// baseline and extended with each condition's parameters fitted without it.
    pub before: f64,
    pub after: f64,
    pub gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
}

/// Two candidates fitted together.
#[derive(Debug, Clone, Serialize)]
pub struct PairResult {
    pub ids: [&'static str; 2],
    pub estimates: [f64; 2],
    pub intervals: [(f64, f64); 2],
    pub heldout_gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
    /// What each member cuts from the held-out error the other leaves alone, %.
    pub member_gain_pct: [f64; 2],
    pub member_gain_interval_pct: [(f64, f64); 2],
    pub decision: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    pub status: &'static str,
    pub causes: Vec<&'static str>,
    pub reason: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separating_experiment: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
pub struct FeatureRow {
    pub id: String,
    /// Which slots: drop (`feature_names`), static or creep (`static_feature_names`, `creep_feature_names`).
    pub kind: FeatureKind,
    pub condition: String,
    /// Data, baseline model, extended model; None where a feature is absent.
    pub data: Vec<Option<f64>>,
    pub baseline: Vec<Option<f64>>,
    pub extended: Vec<Option<f64>>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    pub material: String,
    pub tests: usize,
    pub conditions: usize,
    pub feature_names: Vec<&'static str>,
    pub static_feature_names: Vec<&'static str>,
    pub creep_feature_names: Vec<&'static str>,
    pub audit: Vec<Audit>,
    pub features: Vec<FeatureRow>,
    /// Condition-mean misfit over replicate scatter of the baseline (about 1 when the model is right).
    pub misfit_ratio: Option<f64>,
    /// The audit's campaign means: which calibration errors are systematic.
    pub audit_summary: Vec<AuditSummary>,
    pub candidates: Vec<CandidateResult>,
    /// Pairs fitted jointly (only when no single cause passes and the misfit is systematic).
    pub pairs: Vec<PairResult>,
    pub verdict: Verdict,
    /// Held-out error of the baseline and of the extended model (scaled squared residuals, sum).
    pub heldout_error_before: f64,
    pub heldout_error_after: f64,
    pub heldout_gain_pct: f64,
    pub heldout_gain_interval_pct: (f64, f64),
    /// The same per feature.
    pub feature_gains: Vec<FeatureGain>,
    #[serde(skip)]
    pub extended_material: Option<Material>,
}

/// Feature vector of a peaks test: only the first peak load and strain are known.
fn peaks_features(peak_load_lbf: f64, peak_strain: f64) -> Features {
    let mut values = [None; 16];
    values[0] = Some(peak_load_lbf.ln());
    values[3] = Some(peak_strain.ln());
    Features {
        kind: FeatureKind::Drop,
        values,
        cycles: Vec::new(),
    }
}

fn cases(c: &Campaign, dt: f64) -> Vec<Case> {
    let m = &c.material_model;
    let width = if m.is_fabric() { None } else { Some(1.0) };
    c.tests
        .iter()
        .filter_map(|t| {
            let w = width.or(t.width_in).unwrap_or(crate::table2::DEFAULT_FABRIC_WIDTH_IN);
            let sample_setup = |drop| Setup {
                sample_length_ft: t.sample_length_ft,
                width_in: w,
                temperature_degf: t.temperature_degf,
                drop,
            };
            let slow_case = |slow: Slow, time_s: &[f64], data: Features| {
                let n = time_s.len();
                let sample_dt = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
                Case {
                    id: t.id.clone(),
                    condition: t.condition.clone(),
                    setup: sample_setup(crate::droptest::DropTest::free_drop(0.0, 0.0)),
                    recording: Recording {
                        // (the slow simulations take their durations from their setups)
                        duration_s: time_s[n - 1],
                        dt: SLOW_DT,
                        sample_dt: (sample_dt / SLOW_DT).round().max(1.0) * SLOW_DT,
                    },
                    slow: Some(slow),
                    data,
                    data_traces: None,
                }
            };
            match &t.data {
                TestData::Static { strain_rate, trace } => {
                    let n = trace.time_s.len();
                    let s = StaticSetup {
                        sample_length_ft: t.sample_length_ft,
                        width_in: w,
                        temperature_degf: t.temperature_degf,
                        strain_rate: *strain_rate,
                        duration_s: trace.time_s[n - 1],
                    };
                    let values = slowtest::static_features(
                        &trace.time_s,
                        &trace.load_lbf,
                        &trace.displacement_ft,
                        t.sample_length_ft,
                        *strain_rate,
                    );
                    return Some(slow_case(
                        Slow::Static(s),
                        &trace.time_s,
                        slow_features(FeatureKind::Static, values),
                    ));
                }
                TestData::Creep { load_lbf, trace } => {
                    let n = trace.time_s.len();
                    // A sample that broke is simulated to the end of the creep table (beyond it
                    // the model's creep stops), so that the model's own time to rupture shows;
                    // an intact one over the record.
                    let table_end = m.creep.times.last().copied().unwrap_or(0.0);
                    let end = trace.time_s[n - 1];
                    let s = CreepSetup {
                        sample_length_ft: t.sample_length_ft,
                        width_in: w,
                        temperature_degf: t.temperature_degf,
                        load_lbf: *load_lbf,
                        duration_s: if t.ruptured { end.max(table_end) } else { end },
                    };
                    let values = slowtest::creep_features(&trace.time_s, &trace.strain);
                    return Some(slow_case(
                        Slow::Creep(s),
                        &trace.time_s,
                        slow_features(FeatureKind::Creep, values),
                    ));
                }
                _ => {}
            }
            let drop = t.drop_test()?;
            let setup = sample_setup(drop);
            match &t.data {
                TestData::Drop { trace, .. } => {
                    let n = trace.time_s.len();
                    let sample_dt = (trace.time_s[n - 1] - trace.time_s[0]) / (n - 1) as f64;
                    let tr = Traces {
                        time_s: trace.time_s.clone(),
                        load_lbf: trace.load_lbf.clone(),
                        displacement_ft: trace.displacement_ft.clone(),
                    };
                    let sample_dt = (sample_dt / dt).round().max(1.0) * dt;
                    Some(Case {
                        id: t.id.clone(),
                        condition: t.condition.clone(),
                        setup,
                        recording: Recording {
                            duration_s: trace.time_s[n - 1],
                            dt,
                            sample_dt,
                        },
                        slow: None,
                        data: features::extract(&tr, t.sample_length_ft),
                        data_traces: Some(tr),
                    })
                }
                TestData::Peaks { peaks, launch } if !launch.bungee && !t.ruptured => Some(Case {
                    id: t.id.clone(),
                    condition: t.condition.clone(),
                    setup,
                    recording: Recording {
                        duration_s: 1.0,
                        dt,
                        sample_dt: dt * 10.0,
                    },
                    slow: None,
                    data: peaks_features(
                        t.peak_load_total_lbf().unwrap_or(peaks.peak_load * w),
                        peaks.peak_strain,
                    ),
                    data_traces: None,
                }),
                _ => None,
            }
        })
        .collect()
}

fn slow_features(kind: FeatureKind, values: [Option<f64>; 16]) -> Features {
    Features {
        kind,
        values,
        cycles: Vec::new(),
    }
}

fn model_features(base: &Material, case: &Case, pert: &Perturbation) -> Features {
    let rec = &case.recording;
    match case.slow {
        Some(Slow::Static(s)) => {
            let tr = slowtest::simulate_static(base, &s, pert, rec.dt, rec.sample_dt);
            let v = slowtest::static_features(
                &tr.time_s,
                &tr.load_lbf,
                &tr.displacement_ft,
                s.sample_length_ft,
                s.strain_rate,
            );
            return slow_features(FeatureKind::Static, v);
        }
        Some(Slow::Creep(s)) => {
            let (t, e) = slowtest::simulate_creep(base, &s, pert, rec.dt, rec.sample_dt);
            return slow_features(FeatureKind::Creep, slowtest::creep_features(&t, &e));
        }
        None => {}
    }
    let tr = record(base, &case.setup, pert, &case.recording);
    let mut f = features::extract(&tr, case.setup.sample_length_ft);
    if case.data_traces.is_none() {
        // peaks: the model's first peak load and strain, from the record
        let pl = tr.load_lbf.iter().cloned().fold(0.0, f64::max);
        let ps = tr.displacement_ft.iter().cloned().fold(0.0, f64::max) / case.setup.sample_length_ft;
        f = peaks_features(pl, ps);
    }
    f
}

/// One candidate's fit and held-out judgement, at the current stage.
struct CandidateEval {
    k: Candidate,
    /// Per-test forms in its parameter, at the stage's model (linear signatures).
    forms: Vec<Form>,
    heldout: Vec<f64>,
    estimate: f64,
    interval: (f64, f64),
    gain: f64,
    gain_ci: (f64, f64),
    identifiable: bool,
    /// The parameter fitted without each condition, per condition (what its held-out tests saw).
    loco: Vec<f64>,
    /// Accepted from the audit (a systematic calibration error) rather than the features alone.
    from_audit: bool,
}

/// Whether a recorded drop broke: over the last 40 % of the record the line carries less than
/// half the sled's weight (an intact line ends up holding it).
fn ruptured(tr: &Traces, mass: f64) -> bool {
    let n = tr.load_lbf.len();
    if n < 20 {
        return false;
    }
    let tail = &tr.load_lbf[(6 * n) / 10..];
    tail.iter().sum::<f64>() / (tail.len() as f64) < 0.5 * mass * G
}

/// Rupture is not a smooth term: it is judged from the tests that broke. The strain at
/// rupture lies between the largest strain of the unbroken tests and the smallest peak strain
/// of the broken ones; held out, a condition is predicted with the strain from the others.
fn rupture_eval(
    cs: &[Case],
    cond: &[usize],
    base_cost: &[f64],
    boots: &[Vec<usize>],
    base: &Material,
) -> CandidateEval {
    let broke: Vec<bool> = cs
        .iter()
        .map(|c| c.data_traces.as_ref().is_some_and(|t| ruptured(t, c.setup.drop.mass)))
        .collect();
    // Strain when the load peaked, where a broken sample let go: the displacement channel is
    // read later by the difference of the galvanometer lags (2 zeta / w_n of each channel).
    let lag = 2.0 * GALVANOMETER_DAMPING / (2.0 * std::f64::consts::PI)
        * (1.0 / DISPLACEMENT_CHANNEL_HZ - 1.0 / LOAD_CHANNEL_HZ);
    let at_break = |c: &Case, offset: f64| {
        c.data_traces.as_ref().map_or(f64::NAN, |tr| {
            let ip = tr
                .load_lbf
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map_or(0, |x| x.0);
            let t = tr.time_s[ip] + offset;
            let dt = tr.time_s[1] - tr.time_s[0];
            let k = ((t - tr.time_s[0]) / dt)
                .floor()
                .clamp(0.0, (tr.time_s.len() - 2) as f64) as usize;
            let a = ((t - tr.time_s[k]) / dt).clamp(0.0, 1.0);
            ((1.0 - a) * tr.displacement_ft[k] + a * tr.displacement_ft[k + 1]) / c.setup.sample_length_ft
        })
    };
    let sample = |c: &Case| c.data_traces.as_ref().map_or(0.0, |tr| tr.time_s[1] - tr.time_s[0]);
    let peak_strain = |c: &Case| at_break(c, lag);
    let max_strain = |c: &Case| c.data.cycles.iter().map(|x| x.peak_strain).fold(0.0, f64::max);
    // The median over broken tests: each reading carries its own displacement gain error.
    let estimate_without = |skip: Option<usize>| -> Option<f64> {
        let mut v: Vec<f64> = cs
            .iter()
            .enumerate()
            .filter(|(i, _)| broke[*i] && skip.is_none_or(|c| cond[*i] != c))
            .map(|(_, c)| peak_strain(c))
            .collect();
        if v.is_empty() {
            return None;
        }
        Some(percentile(&mut v, 0.5))
    };
    let info = Candidate::Rupture.info();
    let n_cond = cond.iter().max().map_or(0, |m| m + 1);
    let Some(estimate) = estimate_without(None) else {
        return CandidateEval {
            k: Candidate::Rupture,
            forms: Vec::new(),
            heldout: base_cost.to_vec(),
            estimate: info.neutral,
            interval: (info.neutral, info.neutral),
            gain: 0.0,
            gain_ci: (0.0, 0.0),
            identifiable: true,
            loco: vec![info.neutral; n_cond],
            from_audit: false,
        };
    };
    let lower = cs
        .iter()
        .enumerate()
        .filter(|(i, _)| !broke[*i])
        .map(|(_, c)| max_strain(c))
        .fold(0.0, f64::max);
    // the break lies within a sample either side of the load peak
    let (lo_b, hi_b) =
        cs.iter()
            .enumerate()
            .filter(|(i, _)| broke[*i])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |m, (_, c)| {
                (
                    m.0.min(at_break(c, lag - sample(c))),
                    m.1.max(at_break(c, lag + 2.0 * sample(c))),
                )
            });
    let heldout: Vec<f64> = cs
        .par_iter()
        .enumerate()
        .map(|(i, case)| match estimate_without(Some(cond[i])) {
            None => base_cost[i],
            Some(e) => {
                let mut p = Perturbation::default();
                p.add(Candidate::Rupture, e);
                profiled(&case.data, &model_features(base, case, &p), &[]).c
            }
        })
        .collect();
    let (g, gci) = gain(base_cost, &heldout, boots);
    CandidateEval {
        k: Candidate::Rupture,
        forms: Vec::new(),
        heldout,
        estimate,
        interval: (lo_b.max(lower).min(estimate), hi_b.max(estimate)),
        gain: g,
        gain_ci: gci,
        identifiable: true,
        loco: (0..n_cond)
            .map(|c| estimate_without(Some(c)).unwrap_or(info.neutral))
            .collect(),
        from_audit: false,
    }
}
/// A fit of one or two candidates together (Gauss-Newton), with its held-out judgement.
#[derive(Debug, Clone)]
struct Fit {
    ks: Vec<Candidate>,
    estimate: Vec<f64>,
    /// The bootstrap interval, widened to the linearized standard error.
    interval: Vec<(f64, f64)>,
    /// The bootstrap interval alone.
    boot_interval: Vec<(f64, f64)>,
    /// Per condition, the parameters fitted without it.
    loco_values: Vec<Vec<f64>>,
    heldout: Vec<f64>,
    gain: f64,
    gain_ci: (f64, f64),
}

/// The campaign prepared for judgement: its cases, their conditions and the bootstrap draws.
struct Judge<'a> {
    base: &'a Material,
    cs: Vec<Case>,
    cond: Vec<usize>,
    n_cond: usize,
    boots: Vec<Vec<usize>>,
    tick: &'a (dyn Fn() + Sync),
}

impl Judge<'_> {
    fn n(&self) -> usize {
        self.cs.len()
    }

    fn models(&self, pert: &Perturbation) -> Vec<Features> {
        self.cs
            .par_iter()
            .map(|case| {
                let f = model_features(self.base, case, pert);
                (self.tick)();
                f
            })
            .collect()
    }

    fn costs(&self, models: &[Features]) -> Vec<f64> {
        self.cs
            .iter()
            .zip(models)
            .map(|(case, m)| profiled(&case.data, m, &[]).c)
            .collect()
    }

    /// Condition-mean misfit over replicate scatter (None without replicates).
    fn misfit(&self, models: &[Features]) -> Option<f64> {
        let own = self.costs(models);
        let of_means: Vec<f64> = (0..self.n_cond)
            .map(|ci| {
                let members: Vec<usize> = (0..self.n()).filter(|&i| self.cond[i] == ci).collect();
                // the condition mean of data and of model, over the features all replicates have
                let avg = |pick: &dyn Fn(usize) -> [Option<f64>; 16]| {
                    let mut v = [None; 16];
                    for (k, slot) in v.iter_mut().enumerate() {
                        let xs: Vec<f64> = members.iter().filter_map(|&i| pick(i)[k]).collect();
                        if xs.len() == members.len() && !xs.is_empty() {
                            *slot = Some(xs.iter().sum::<f64>() / xs.len() as f64);
                        }
                    }
                    Features {
                        kind: self.cs[members[0]].data.kind,
                        values: v,
                        cycles: Vec::new(),
                    }
                };
                let d = avg(&|i| self.cs[i].data.values);
                let m = avg(&|i| models[i].values);
                profiled(&d, &m, &[]).c * members.len() as f64
            })
            .collect();
        heldout::misfit_ratio(&own, &of_means, self.n_cond)
    }

    /// One candidate, linear about the stage's models `at` with the signature from the baseline
    /// pair of simulations `(m0, m1)`: fit, held-out gain, interval.
    fn linear(&self, k: Candidate, at: &[Features], sims: &[(Features, Features)]) -> CandidateEval {
        let info = k.info();
        let forms: Vec<Form> = self
            .cs
            .iter()
            .zip(sims)
            .zip(at)
            .map(|((case, (m0, m1)), m)| profiled(&case.data, m, &[signature(m0, m1, info.step)]))
            .collect();
        let (lo, hi) = ([info.range.0 - info.neutral], [info.range.1 - info.neutral]);
        let steps = heldout::loco_steps(&forms, &self.cond, self.n_cond, &lo, &hi);
        let heldout: Vec<f64> = forms.iter().zip(&self.cond).map(|(f, &c)| f.at(&steps[c])).collect();
        let before: Vec<f64> = forms.iter().map(|f| f.c).collect();
        let (g, gci) = gain(&before, &heldout, &self.boots);
        let fit =
            |ix: &mut dyn Iterator<Item = usize>| info.neutral + heldout::fit(&heldout::total(&forms, ix), &lo, &hi)[0];
        let estimate = fit(&mut (0..self.n()));
        let mut bs: Vec<f64> = self.boots.iter().map(|ix| fit(&mut ix.iter().copied())).collect();
        let interval = (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975));
        // Identifiable: across its plausible range the signature can move the features by more
        // than their scatter, summed over the campaign.
        let width = (info.range.1 - info.range.0).max(info.step);
        let reach: f64 = forms.iter().map(|f| f.a[0]).sum::<f64>() * width * width / 4.0;
        CandidateEval {
            k,
            forms,
            heldout,
            estimate,
            interval,
            gain: g,
            gain_ci: gci,
            identifiable: reach > self.n() as f64,
            loco: steps.iter().map(|d| info.neutral + d[0]).collect(),
            from_audit: false,
        }
    }

    /// Gauss-Newton fit of `ks` together on top of `prior`, from `start`: signatures are
    /// recomputed at the estimate until the step is small; held-out costs come from
    /// leave-one-condition-out fits linearized at the final estimate. The interval is the
    /// bootstrap over tests, widened where needed to the least-squares standard error with the
    /// residual variance estimated from the fit.
    fn refine(&self, ks: &[Candidate], start: &[f64], prior: &Perturbation, before: &[f64]) -> Fit {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let p = ks.len();
        let (mut theta, mut forms) = self.gauss_newton(ks, start, prior);
        // One parameter ending at an edge of its range may be a step that overshot on a strongly
        // nonlinear term (tertiary creep runs away): search a grid of the range for the lowest
        // cost, and start again from there if it lies inside.
        if p == 1 && at_edge(ks[0], theta[0]) {
            let here: f64 = forms.iter().map(|f| f.c).sum();
            let range = infos[0].range;
            // a coarse grid over the range, then a fine one around its best point (a term like
            // tertiary creep has a cliff in its cost where a break enters the records)
            let grid = |lo: f64, hi: f64| -> Vec<(f64, f64)> {
                (0..=GRID)
                    .map(|g| lo + (hi - lo) * g as f64 / GRID as f64)
                    .map(|v| (v, self.total_cost(ks, &[v], prior)))
                    .collect()
            };
            let best = |g: &[(f64, f64)]| (0..g.len()).min_by(|&x, &y| g[x].1.total_cmp(&g[y].1)).unwrap_or(0);
            let coarse = grid(range.0, range.1);
            let h = (range.1 - range.0) / GRID as f64;
            let c = coarse[best(&coarse)].0;
            let fine = grid((c - h).max(range.0), (c + h).min(range.1));
            let b = best(&fine);
            if b > 0 && b < GRID && fine[b].1 < here {
                // the vertex of the parabola through the best point and its neighbours, and the
                // forms linearized there with a step of a quarter of the fine grid's spacing
                let hf = fine[1].0 - fine[0].0;
                let (c0, c1, c2) = (fine[b - 1].1, fine[b].1, fine[b + 1].1);
                let curv = c0 - 2.0 * c1 + c2;
                let shift = if curv > 0.0 { 0.5 * hf * (c0 - c2) / curv } else { 0.0 };
                theta[0] = fine[b].0 + shift.clamp(-hf, hf);
                forms = self.linearize_with(ks, &theta, prior, &[(hf / 4.0).min(infos[0].step)]);
            }
        }
        let (lo, hi) = self.bounds(&infos, &theta);
        let steps = heldout::loco_steps(&forms, &self.cond, self.n_cond, &lo, &hi);
        let heldout: Vec<f64> = forms.iter().zip(&self.cond).map(|(f, &c)| f.at(&steps[c])).collect();
        let loco_values: Vec<Vec<f64>> = steps
            .iter()
            .map(|d| theta.iter().zip(d).map(|(t, x)| t + x).collect())
            .collect();
        let (g, gci) = gain(before, &heldout, &self.boots);
        let all = heldout::total(&forms, &mut (0..self.n()));
        let dof = forms
            .iter()
            .map(|f| f.used as f64 - 2.0)
            .sum::<f64>()
            .max(p as f64 + 1.0)
            - p as f64;
        let var = all.c / dof;
        let se = standard_errors(&all.a, p, var);
        let boot_fits: Vec<Vec<f64>> = self
            .boots
            .iter()
            .map(|ix| heldout::fit(&heldout::total(&forms, &mut ix.iter().copied()), &lo, &hi))
            .collect();
        let boot_interval: Vec<(f64, f64)> = (0..p)
            .map(|i| {
                let mut bs: Vec<f64> = boot_fits.iter().map(|d| theta[i] + d[i]).collect();
                (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975))
            })
            .collect();
        let interval = (0..p)
            .map(|i| {
                (
                    boot_interval[i].0.min(theta[i] - 1.96 * se[i]).max(infos[i].range.0),
                    boot_interval[i].1.max(theta[i] + 1.96 * se[i]).min(infos[i].range.1),
                )
            })
            .collect();
        Fit {
            ks: ks.to_vec(),
            estimate: theta,
            interval,
            boot_interval,
            loco_values,
            heldout,
            gain: g,
            gain_ci: gci,
        }
    }

    /// The perturbation `prior` with `ks` set to `theta`.
    fn with(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> Perturbation {
        let mut q = prior.clone();
        for (k, v) in ks.iter().zip(theta) {
            q.add(*k, *v);
        }
        q
    }

    /// The campaign's total profiled cost with `ks` at `theta` on top of `prior`.
    fn total_cost(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> f64 {
        let models = self.models(&self.with(ks, theta, prior));
        self.costs(&models).iter().sum()
    }

    /// Per-test forms at `theta`, with signatures from one finite-difference step per parameter
    /// (the catalog's).
    fn linearize(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> Vec<Form> {
        let steps: Vec<f64> = ks.iter().map(|k| k.info().step).collect();
        self.linearize_with(ks, theta, prior, &steps)
    }

    /// The same with given finite-difference steps (taken backwards where a step would leave
    /// the range).
    fn linearize_with(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation, step: &[f64]) -> Vec<Form> {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let p0 = self.with(ks, theta, prior);
        let steps: Vec<f64> = (0..ks.len())
            .map(|i| {
                if theta[i] + step[i] <= infos[i].range.1 {
                    step[i]
                } else {
                    -step[i]
                }
            })
            .collect();
        let moved: Vec<Perturbation> = (0..ks.len())
            .map(|i| {
                let mut t = theta.to_vec();
                t[i] += steps[i];
                self.with(ks, &t, prior)
            })
            .collect();
        self.cs
            .par_iter()
            .map(|case| {
                let m0 = model_features(self.base, case, &p0);
                let sigs: Vec<[f64; 16]> = moved
                    .iter()
                    .zip(&steps)
                    .map(|(q, h)| signature(&m0, &model_features(self.base, case, q), *h))
                    .collect();
                (self.tick)();
                profiled(&case.data, &m0, &sigs)
            })
            .collect()
    }

    /// Gauss-Newton from `start`, within the plausible ranges: the estimate and the forms
    /// linearized there.
    fn gauss_newton(&self, ks: &[Candidate], start: &[f64], prior: &Perturbation) -> (Vec<f64>, Vec<Form>) {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let mut theta = start.to_vec();
        let mut forms = self.linearize(ks, &theta, prior);
        for _ in 0..8 {
            let (lo, hi) = self.bounds(&infos, &theta);
            let d = heldout::fit(&heldout::total(&forms, &mut (0..self.n())), &lo, &hi);
            if (0..ks.len()).all(|i| d[i].abs() < infos[i].step / 20.0) {
                break;
            }
            for i in 0..ks.len() {
                theta[i] = (theta[i] + d[i]).clamp(infos[i].range.0, infos[i].range.1);
            }
            forms = self.linearize(ks, &theta, prior);
        }
        (theta, forms)
    }

    /// Steps that keep each parameter within its plausible range, from `theta`.
    fn bounds(&self, infos: &[catalog::Info], theta: &[f64]) -> (Vec<f64>, Vec<f64>) {
        (
            infos.iter().zip(theta).map(|(i, t)| i.range.0 - t).collect(),
            infos.iter().zip(theta).map(|(i, t)| i.range.1 - t).collect(),
        )
    }

    /// The profile-likelihood interval of one accepted cause: the parameter values whose total
    /// cost stays within the 95 % chi-square bound (one degree of freedom, 3.84) of the
    /// minimum, in units of the residual variance. Unlike the linearized interval it follows a
    /// term that saturates (a longer relaxation time that looks the same in these tests).
    fn profile(&self, k: Candidate, estimate: f64, prior: &Perturbation) -> (f64, f64) {
        let info = k.info();
        let cost_at = |v: f64| -> (f64, usize) {
            let mut q = prior.clone();
            q.add(k, v);
            let models = self.models(&q);
            let forms: Vec<Form> = self
                .cs
                .iter()
                .zip(&models)
                .map(|(case, m)| profiled(&case.data, m, &[]))
                .collect();
            (forms.iter().map(|f| f.c).sum(), forms.iter().map(|f| f.used).sum())
        };
        let (c0, used) = cost_at(estimate);
        let dof = (used as f64 - 2.0 * self.n() as f64 - 1.0).max(1.0);
        let limit = c0 + 3.84 * c0 / dof;
        // walk out in doubling steps until the cost passes the limit, then bisect
        let side = |dir: f64| -> f64 {
            let edge = if dir > 0.0 { info.range.1 } else { info.range.0 };
            let mut inside = estimate;
            let mut h = info.step / 4.0;
            loop {
                let v = (inside + dir * h).clamp(info.range.0, info.range.1);
                if cost_at(v).0 > limit {
                    let mut out = v;
                    for _ in 0..4 {
                        let mid = 0.5 * (inside + out);
                        if cost_at(mid).0 > limit {
                            out = mid;
                        } else {
                            inside = mid;
                        }
                    }
                    return inside;
                }
                inside = v;
                if v == edge {
                    return edge;
                }
                h *= 2.0;
            }
        };
        (side(-1.0), side(1.0))
    }

    /// The audit-led judgement of a rig candidate: its value is the audit's campaign mean, and
    /// held out, a condition is corrected with the mean of the other conditions' readings.
    fn audit_led(&self, e: &CandidateEval, readings: &[Option<f64>], summary: &AuditSummary) -> CandidateEval {
        let to_param = |v: f64| {
            if e.k == Candidate::ChannelLag { v } else { v.exp() - 1.0 }
        };
        let neutral = e.k.info().neutral;
        let per_cond: Vec<f64> = (0..self.n_cond)
            .map(|c| {
                let others: Vec<f64> = (0..self.n())
                    .filter(|&j| self.cond[j] != c)
                    .filter_map(|j| readings[j])
                    .collect();
                if others.is_empty() {
                    neutral
                } else {
                    to_param(others.iter().sum::<f64>() / others.len() as f64)
                }
            })
            .collect();
        let held: Vec<f64> = (0..self.n())
            .map(|i| e.forms[i].at(&[per_cond[self.cond[i]] - neutral]))
            .collect();
        let before: Vec<f64> = e.forms.iter().map(|f| f.c).collect();
        let (g, gci) = gain(&before, &held, &self.boots);
        CandidateEval {
            k: e.k,
            forms: e.forms.clone(),
            heldout: held,
            estimate: summary.mean,
            interval: summary.interval,
            gain: g,
            gain_ci: gci,
            identifiable: true,
            loco: per_cond,
            from_audit: true,
        }
    }
}

/// Standard errors from the summed form's matrix (`A^-1` times the residual variance).
fn standard_errors(a: &[f64], p: usize, var: f64) -> Vec<f64> {
    match p {
        1 if a[0] > 0.0 => vec![(var / a[0]).sqrt()],
        2 => {
            let det = a[0] * a[3] - a[1] * a[2];
            if det > 0.0 {
                vec![(var * a[3] / det).sqrt(), (var * a[0] / det).sqrt()]
            } else {
                vec![f64::INFINITY; 2]
            }
        }
        _ => vec![f64::INFINITY; p],
    }
}

/// Whether an estimate sits at the edge of its candidate's plausible range.
fn at_edge(k: Candidate, v: f64) -> bool {
    let info = k.info();
    let span = info.range.1 - info.range.0;
    k != Candidate::Rupture && ((v - info.range.0).abs() < 1e-6 * span || (v - info.range.1).abs() < 1e-6 * span)
}

fn excludes_neutral(k: Candidate, interval: (f64, f64)) -> bool {
    let n = k.info().neutral;
    !n.is_finite() || n < interval.0 || n > interval.1
}

/// A single candidate passes: identifiable, held-out gain of at least MIN_GAIN with its interval
/// above zero (for an audit-led calibration error, the audit is the independent evidence and
/// the gain need only be positive), parameter interval excluding neutral, not pinned at the edge.
fn passes(e: &CandidateEval) -> bool {
    let enough = if e.from_audit { e.gain > 0.0 } else { e.gain >= MIN_GAIN };
    e.identifiable && enough && e.gain_ci.0 > 0.0 && excludes_neutral(e.k, e.interval) && !at_edge(e.k, e.estimate)
}

/// A held-out gain and its bootstrap interval.
type Gain = (f64, (f64, f64));

/// An accepted cause: its estimate, interval, held-out gain and how it was accepted
/// (`audit`, `single`, `second` or `pair`).
struct Cause {
    k: Candidate,
    estimate: f64,
    interval: (f64, f64),
    gain: Gain,
    how: &'static str,
    /// Per condition, the value fitted without it.
    loco: Vec<f64>,
}

/// The accepted causes so far, in order, with what they leave.
struct Accepted {
    causes: Vec<Cause>,
    pert: Perturbation,
    after: Vec<f64>,
    reasons: Vec<String>,
}

impl Accepted {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        k: Candidate,
        estimate: f64,
        interval: (f64, f64),
        gain: f64,
        gain_ci: (f64, f64),
        how: &'static str,
        loco: Vec<f64>,
    ) {
        self.pert.add(k, estimate);
        self.causes.push(Cause {
            k,
            estimate,
            interval,
            gain: (gain, gain_ci),
            how,
            loco,
        });
    }

    fn has(&self, k: Candidate) -> bool {
        self.causes.iter().any(|c| c.k == k)
    }
}

fn describe(k: Candidate, estimate: f64, interval: (f64, f64), g: f64, gci: (f64, f64)) -> String {
    format!(
        "{} = {:.4} (95 % interval {:.4} to {:.4}), held-out gain {:.0} % (interval {:.0} to {:.0} %)",
        k.id(),
        estimate,
        interval.0,
        interval.1,
        100.0 * g,
        100.0 * gci.0,
        100.0 * gci.1
    )
}

/// Run the diagnosis. `tick` is called as simulations finish (for a progress bar).
pub fn diagnose(c: &Campaign, cfg: &DiagnoseConfig, tick: &(dyn Fn() + Sync)) -> Diagnosis {
    let base = &c.material_model;
    let cs = cases(c, cfg.dt);
    let n = cs.len();
    let mut conds: Vec<String> = cs.iter().map(|x| x.condition.clone()).collect();
    conds.sort();
    conds.dedup();
    let cond: Vec<usize> = cs.iter().map(|x| conds.binary_search(&x.condition).unwrap()).collect();
    // The bootstrap over tests keeps the campaign's design: tests are drawn within their kind
    // (drop, static, creep), as many of each as the campaign has. (One kind: a plain bootstrap.)
    let mut strata: Vec<Vec<usize>> = Vec::new();
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        let members: Vec<usize> = (0..n).filter(|&i| cs[i].data.kind == kind).collect();
        if !members.is_empty() {
            strata.push(members);
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(cfg.seed);
    let boots: Vec<Vec<usize>> = (0..cfg.bootstrap)
        .map(|_| {
            strata
                .iter()
                .flat_map(|m| (0..m.len()).map(|_| m[rng.gen_range(0..m.len())]).collect::<Vec<_>>())
                .collect()
        })
        .collect();
    let judge = Judge {
        base,
        cs,
        cond,
        n_cond: conds.len(),
        boots,
        tick,
    };
    let cs = &judge.cs;
    let cands: Vec<Candidate> = cfg
        .candidates
        .iter()
        .copied()
        .filter(|c| *c != Candidate::Rupture)
        .collect();

    // Baseline, and one signature simulation per candidate, per test.
    let sims: Vec<(Features, Vec<Features>, Option<Traces>)> = cs
        .par_iter()
        .map(|case| {
            let m0 = model_features(base, case, &Perturbation::default());
            tick();
            let sig: Vec<Features> = cands
                .iter()
                .map(|&k| {
                    let info = k.info();
                    let mut p = Perturbation::default();
                    p.add(k, info.neutral + info.step);
                    let f = model_features(base, case, &p);
                    tick();
                    f
                })
                .collect();
            let base_tr = case
                .data_traces
                .as_ref()
                .map(|_| record(base, &case.setup, &Perturbation::default(), &case.recording));
            // (data_traces is Some for drops only)
            (m0, sig, base_tr)
        })
        .collect();
    let pairs_of =
        |ki: usize| -> Vec<(Features, Features)> { sims.iter().map(|s| (s.0.clone(), s.1[ki].clone())).collect() };
    let base_models: Vec<Features> = sims.iter().map(|s| s.0.clone()).collect();
    let base_cost = judge.costs(&base_models);
    let misfit = judge.misfit(&base_models);
    let audit: Vec<Audit> = cs
        .iter()
        .zip(&sims)
        .map(|(case, s)| audit::audit_test(&case.id, &case.setup, case.data_traces.as_ref(), s.2.as_ref()))
        .collect();
    let summaries: Vec<AuditSummary> = AUDITED
        .iter()
        .filter(|k| cands.contains(k))
        .map(|&k| audit::summary(&audit, k, &judge.boots))
        .collect();

    // Every candidate, linear about the baseline.
    let mut evals: Vec<CandidateEval> = cands
        .iter()
        .enumerate()
        .map(|(ki, &k)| judge.linear(k, &base_models, &pairs_of(ki)))
        .collect();
    if cfg.candidates.contains(&Candidate::Rupture) {
        evals.push(rupture_eval(cs, &judge.cond, &base_cost, &judge.boots, base));
    }
    let mut acc = Accepted {
        causes: Vec::new(),
        pert: Perturbation::default(),
        after: base_cost.clone(),
        reasons: Vec::new(),
    };
    let mut status = "none";
    let mut causes_named: Vec<Candidate> = Vec::new();
    let mut separating = None;
    let mut reason = String::new();

    // Stage 1, the audit: a calibration error systematic across the campaign, corrected first
    // (as OKDATA did), in order of its departure.
    let mut audited: Vec<(usize, &AuditSummary)> = summaries
        .iter()
        .filter(|s| s.systematic)
        .filter_map(|s| evals.iter().position(|e| e.k.id() == s.candidate).map(|i| (i, s)))
        .collect();
    audited.sort_by(|a, b| b.1.mean.abs().total_cmp(&a.1.mean.abs()));
    for (i, s) in audited {
        let k = evals[i].k;
        let led = judge.audit_led(&evals[i], &audit_readings(&audit, k), s);
        if passes(&led) {
            acc.reasons.push(format!(
                "the audit finds {} systematic in {} tests; {}",
                k.id(),
                s.tests,
                describe(k, led.estimate, led.interval, led.gain, led.gain_ci)
            ));
            acc.push(
                k,
                led.estimate,
                led.interval,
                led.gain,
                led.gain_ci,
                "audit",
                led.loco.clone(),
            );
            // what is left, with this correction held
            let after: Vec<f64> = led.heldout.clone();
            evals[i] = led;
            acc.after = after;
        }
    }
    // the stage's models and costs: the baseline with the audit's corrections
    let (stage_models, stage_cost) = if acc.causes.is_empty() {
        (base_models.clone(), base_cost.clone())
    } else {
        let m = judge.models(&acc.pert);
        let c = judge.costs(&m);
        for (ki, &k) in cands.iter().enumerate() {
            if !acc.has(k) {
                let e = judge.linear(k, &m, &pairs_of(ki));
                if let Some(slot) = evals.iter_mut().find(|x| x.k == k) {
                    *slot = e;
                }
            }
        }
        (m, c)
    };
    let stage_misfit = if acc.causes.is_empty() {
        misfit
    } else {
        judge.misfit(&stage_models)
    };

    // Stage 2, one cause. The linear signatures rank the candidates; the leading three
    // identifiable ones (passing or not: with two effects present a linear signature can
    // undersell the true one) are refined and ranked again on their refined gains.
    let mut lead: Vec<usize> = (0..evals.len())
        .filter(|&i| {
            let k = evals[i].k;
            k != Candidate::Rupture && !acc.has(k) && evals[i].identifiable && evals[i].gain > 0.0
        })
        .collect();
    lead.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    lead.truncate(3);
    let refined_lead: Vec<(usize, Fit)> = lead
        .iter()
        .map(|&i| {
            (
                i,
                judge.refine(&[evals[i].k], &[evals[i].estimate], &acc.pert, &stage_cost),
            )
        })
        .collect();
    for (i, r) in refined_lead {
        // Where the decision hinges on the interval (the gain passes but the linearized interval
        // takes in the neutral value), the profile likelihood decides: the linearization fails
        // for a term that saturates, such as a relaxation time longer than the slack intervals.
        let mut interval = r.interval[0];
        if r.gain >= MIN_GAIN && r.gain_ci.0 > 0.0 && !excludes_neutral(r.ks[0], interval) {
            let pr = judge.profile(r.ks[0], r.estimate[0], &acc.pert);
            interval = (r.boot_interval[0].0.min(pr.0), r.boot_interval[0].1.max(pr.1));
        }
        let e = &mut evals[i];
        e.estimate = r.estimate[0];
        e.interval = interval;
        e.gain = r.gain;
        e.gain_ci = r.gain_ci;
        e.heldout = r.heldout;
        e.loco = r.loco_values.iter().map(|v| v[0]).collect();
    }
    let mut order: Vec<usize> = (0..evals.len())
        .filter(|&i| !acc.has(evals[i].k) && passes(&evals[i]))
        .collect();
    order.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    let mut pairs: Vec<PairResult> = Vec::new();
    if let Some(&best) = order.first() {
        let runner = order.get(1).copied();
        let clear = runner.is_none_or(|r| {
            let (_, dci) = gain(&evals[r].heldout, &evals[best].heldout, &judge.boots);
            evals[best].gain >= MARGIN * evals[r].gain && dci.0 > 0.0
        });
        if clear {
            let k = evals[best].k;
            // the profile interval, hull with the linearized one
            let mut interval = evals[best].interval;
            if k != Candidate::Rupture {
                let pr = judge.profile(k, evals[best].estimate, &acc.pert);
                interval = (interval.0.min(pr.0), interval.1.max(pr.1));
                evals[best].interval = interval;
            }
            let e = &evals[best];
            acc.reasons.push(format!(
                "{}, clear of the runner-up",
                describe(k, e.estimate, interval, e.gain, e.gain_ci)
            ));
            acc.push(k, e.estimate, interval, e.gain, e.gain_ci, "single", e.loco.clone());
            acc.after = e.heldout.clone();
            second_cause(&judge, &cands, &pairs_of, &mut evals, &mut acc);
        } else {
            let r = runner.unwrap();
            status = "ambiguous";
            causes_named = vec![evals[best].k, evals[r].k];
            reason = format!(
                "{} and {} explain the data about equally (held-out gains {:.0} % and {:.0} %)",
                evals[best].k.id(),
                evals[r].k.id(),
                100.0 * evals[best].gain,
                100.0 * evals[r].gain
            );
            separating = Some(format!(
                "{}; or {}",
                evals[best].k.info().reveals,
                evals[r].k.info().reveals
            ));
        }
    } else if stage_misfit.is_some_and(|m| m > MISFIT_RATIO) {
        // Stage 3, pairs: the misfit is systematic and no single cause explains it.
        let (found, tried) = pair_stage(&judge, &evals, &stage_cost, &acc);
        pairs = tried;
        match found {
            PairOutcome::Found(fit, member_gains) => {
                for i in 0..2 {
                    let k = fit.ks[i];
                    let (mg, mci) = member_gains[i];
                    if let Some(e) = evals.iter_mut().find(|e| e.k == k) {
                        e.estimate = fit.estimate[i];
                        e.interval = fit.interval[i];
                        e.gain = fit.gain;
                        e.gain_ci = fit.gain_ci;
                    }
                    let loco = fit.loco_values.iter().map(|v| v[i]).collect();
                    acc.push(k, fit.estimate[i], fit.interval[i], mg, mci, "pair", loco);
                }
                acc.reasons.push(format!(
                    "no single cause passes, but {} = {:.4} (interval {:.4} to {:.4}) and {} = {:.4} (interval {:.4} to {:.4}) fitted together cut the held-out error by {:.0} % (interval {:.0} to {:.0} %), each cutting what the other alone leaves by {:.0} % and {:.0} %",
                    fit.ks[0].id(),
                    fit.estimate[0],
                    fit.interval[0].0,
                    fit.interval[0].1,
                    fit.ks[1].id(),
                    fit.estimate[1],
                    fit.interval[1].0,
                    fit.interval[1].1,
                    100.0 * fit.gain,
                    100.0 * fit.gain_ci.0,
                    100.0 * fit.gain_ci.1,
                    100.0 * member_gains[0].0,
                    100.0 * member_gains[1].0
                ));
                acc.after = fit.heldout.clone();
            }
            PairOutcome::Ambiguous(a, b) => {
                status = "ambiguous";
                causes_named = vec![a, b];
                reason = format!(
                    "no single cause passes; pairs with {} and with {} explain the data about equally",
                    a.id(),
                    b.id()
                );
                separating = Some(format!("{}; or {}", a.info().reveals, b.info().reveals));
            }
            PairOutcome::None => {}
        }
    }
    if !acc.causes.is_empty() {
        status = "found";
        causes_named = acc.causes.iter().map(|c| c.k).collect();
        reason = acc.reasons.join("; then ");
    } else if status == "none" {
        reason = unexplained(stage_misfit, &evals, &mut status, &mut causes_named, &mut separating);
    }
    // The accepted causes carry their final numbers into the candidate table.
    for c in &acc.causes {
        if let Some(e) = evals.iter_mut().find(|e| e.k == c.k) {
            e.estimate = c.estimate;
            e.interval = c.interval;
            if c.how == "audit" {
                e.from_audit = true;
            }
        }
    }
    let (g_all, g_all_ci) = gain(&base_cost, &acc.after, &judge.boots);

    // Extended material and the feature table.
    let mut extended = base.clone();
    for (k, v) in &acc.pert.material {
        k.apply_to_material(&mut extended, *v);
        if let Some(c) = acc.causes.iter().find(|c| c.k == *k) {
            k.annotate(
                &mut extended,
                crate::extensions::Fitted {
                    intervals: vec![c.interval],
                    gain_pct: 100.0 * c.gain.0,
                    gain_interval_pct: (100.0 * c.gain.1.0, 100.0 * c.gain.1.1),
                },
            );
        }
    }
    let ext_models = judge.models(&acc.pert);
    let features = cs
        .iter()
        .zip(&sims)
        .zip(&ext_models)
        .map(|((case, s), e)| FeatureRow {
            id: case.id.clone(),
            kind: case.data.kind,
            condition: case.condition.clone(),
            data: case.data.values.to_vec(),
            baseline: s.0.values.to_vec(),
            extended: e.values.to_vec(),
        })
        .collect();
    let feature_gains = feature_gains(&judge, &base_models, &acc);
    evals.sort_by(|a, b| b.gain.total_cmp(&a.gain));
    let candidates = evals
        .iter()
        .map(|e| candidate_result(e, &acc, status, &causes_named))
        .collect();
    Diagnosis {
        material: c.material.clone(),
        tests: n,
        conditions: judge.n_cond,
        feature_names: features::NAMES.to_vec(),
        static_feature_names: slowtest::STATIC_NAMES.to_vec(),
        creep_feature_names: slowtest::CREEP_NAMES.to_vec(),
        audit,
        features,
        misfit_ratio: misfit,
        audit_summary: summaries,
        candidates,
        pairs,
        verdict: Verdict {
            status,
            causes: causes_named.iter().map(|c| c.id()).collect(),
            reason,
            separating_experiment: separating,
        },
        heldout_error_before: base_cost.iter().sum(),
        heldout_error_after: acc.after.iter().sum(),
        heldout_gain_pct: 100.0 * g_all,
        heldout_gain_interval_pct: (100.0 * g_all_ci.0, 100.0 * g_all_ci.1),
        feature_gains,
        extended_material: (!acc.pert.material.is_empty()).then_some(extended),
    }
}

/// The held-out gain per feature: every test simulated with the accepted causes at the values
/// fitted without its condition, against the baseline, feature by feature.
fn feature_gains(judge: &Judge, base_models: &[Features], acc: &Accepted) -> Vec<FeatureGain> {
    let held: Vec<Features> = if acc.causes.is_empty() {
        base_models.to_vec()
    } else {
        judge
            .cs
            .par_iter()
            .enumerate()
            .map(|(i, case)| {
                let mut p = Perturbation::default();
                for c in &acc.causes {
                    let v = c.loco[judge.cond[i]];
                    if v.is_finite() {
                        p.add(c.k, v);
                    }
                }
                model_features(judge.base, case, &p)
            })
            .collect()
    };
    let res = |models: &[Features]| -> Vec<[Option<f64>; 16]> {
        judge
            .cs
            .iter()
            .zip(models)
            .map(|(case, m)| heldout::residuals(&case.data, m))
            .collect()
    };
    let (rb, ra) = (res(base_models), res(&held));
    let mut out = Vec::new();
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        for (k, name) in kind.names().iter().enumerate() {
            let pick = |r: &[[Option<f64>; 16]], i: usize| {
                if judge.cs[i].data.kind != kind {
                    return None;
                }
                r[i][k]
            };
            let both: Vec<usize> = (0..judge.n())
                .filter(|&i| pick(&rb, i).is_some() && pick(&ra, i).is_some())
                .collect();
            if both.is_empty() {
                continue;
            }
            let sq = |r: &[[Option<f64>; 16]]| -> Vec<f64> {
                (0..judge.n())
                    .map(|i| {
                        if both.contains(&i) {
                            pick(r, i).map_or(0.0, |e| e * e)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            };
            let (before, after) = (sq(&rb), sq(&ra));
            let (g, ci) = gain(&before, &after, &judge.boots);
            out.push(FeatureGain {
                kind,
                feature: name,
                tests: both.len(),
                before: before.iter().sum(),
                after: after.iter().sum(),
                gain_pct: 100.0 * g,
                gain_interval_pct: (100.0 * ci.0, 100.0 * ci.1),
            });
        }
    }
    out
}

/// A second cause on what the first leaves: the others, linear about the extended model, the
/// best passing one refined; it must cut what is left by SECOND_MIN_GAIN.
fn second_cause(
    judge: &Judge,
    cands: &[Candidate],
    pairs_of: &dyn Fn(usize) -> Vec<(Features, Features)>,
    evals: &mut [CandidateEval],
    acc: &mut Accepted,
) {
    let updated = judge.models(&acc.pert);
    let second: Vec<CandidateEval> = cands
        .iter()
        .enumerate()
        .filter(|(_, c)| !acc.has(**c))
        .map(|(ki, &c)| judge.linear(c, &updated, &pairs_of(ki)))
        .collect();
    let Some(s2) = second
        .iter()
        .filter(|e| passes(e))
        .max_by(|a, b| a.gain.total_cmp(&b.gain))
    else {
        return;
    };
    let r2 = judge.refine(&[s2.k], &[s2.estimate], &acc.pert, &acc.after);
    if r2.gain >= SECOND_MIN_GAIN && r2.gain_ci.0 > 0.0 && excludes_neutral(s2.k, r2.interval[0]) {
        let pr = judge.profile(s2.k, r2.estimate[0], &acc.pert);
        let interval = (r2.interval[0].0.min(pr.0), r2.interval[0].1.max(pr.1));
        acc.reasons.push(format!(
            "{}, on what the first leaves",
            describe(s2.k, r2.estimate[0], interval, r2.gain, r2.gain_ci)
        ));
        let loco = r2.loco_values.iter().map(|v| v[0]).collect();
        acc.push(s2.k, r2.estimate[0], interval, r2.gain, r2.gain_ci, "second", loco);
        acc.after = r2.heldout.clone();
        if let Some(e) = evals.iter_mut().find(|e| e.k == s2.k) {
            e.gain = r2.gain;
            e.gain_ci = r2.gain_ci;
        }
    }
}

enum PairOutcome {
    /// The pair, and what each member cuts from the other alone (gain, interval).
    Found(Box<Fit>, [Gain; 2]),
    Ambiguous(Candidate, Candidate),
    None,
}

/// Pairs fitted jointly by Gauss-Newton, among the PAIR_POOL leading single candidates. A pair passes if its joint gain passes like a single cause's, each
/// parameter's interval excludes neutral and neither is pinned at its edge, and each member
/// cuts what the other alone leaves by SECOND_MIN_GAIN with its interval above zero.
fn pair_stage(
    judge: &Judge,
    evals: &[CandidateEval],
    before: &[f64],
    acc: &Accepted,
) -> (PairOutcome, Vec<PairResult>) {
    // The pool: the identifiable candidates with a positive gain alone whose estimates are not
    // pinned at an edge (a pinned one is a stand-in), best first. Their pairs are fitted from
    // the single estimates: a linear screen of pairs about the baseline misjudges them, since
    // two effects together move the model far from where its signatures were taken.
    let mut pool: Vec<usize> = (0..evals.len())
        .filter(|&i| {
            let e = &evals[i];
            e.k != Candidate::Rupture && !acc.has(e.k) && e.identifiable && e.gain > 0.0 && !at_edge(e.k, e.estimate)
        })
        .collect();
    pool.sort_by(|&x, &y| evals[y].gain.total_cmp(&evals[x].gain));
    pool.truncate(PAIR_POOL);
    let mut screened: Vec<(Candidate, Candidate)> = Vec::new();
    for a in 0..pool.len() {
        for b in a + 1..pool.len() {
            screened.push((evals[pool[a]].k, evals[pool[b]].k));
        }
    }
    let single = |k: Candidate| evals.iter().find(|e| e.k == k);
    let mut fits: Vec<(Fit, [Gain; 2], bool)> = Vec::new();
    for &(ka, kb) in &screened {
        let start = [
            single(ka).map_or(ka.info().neutral, |e| e.estimate),
            single(kb).map_or(kb.info().neutral, |e| e.estimate),
        ];
        let fit = judge.refine(&[ka, kb], &start, &acc.pert, before);
        // what each member adds to the other alone (the other's held-out costs, refined or linear)
        let member = |other: Candidate| -> Gain {
            let alone = single(other).map_or(before.to_vec(), |e| e.heldout.clone());
            gain(&alone, &fit.heldout, &judge.boots)
        };
        let mg = [member(kb), member(ka)];
        let ok = fit.gain >= MIN_GAIN
            && fit.gain_ci.0 > 0.0
            && (0..2).all(|i| {
                excludes_neutral(fit.ks[i], fit.interval[i])
                    && !at_edge(fit.ks[i], fit.estimate[i])
                    && mg[i].0 >= SECOND_MIN_GAIN
                    && mg[i].1.0 > 0.0
            });
        fits.push((fit, mg, ok));
    }
    let mut passing: Vec<usize> = (0..fits.len()).filter(|&i| fits[i].2).collect();
    passing.sort_by(|&x, &y| fits[y].0.gain.total_cmp(&fits[x].0.gain));
    let outcome = match passing.as_slice() {
        [] => PairOutcome::None,
        [only] => PairOutcome::Found(Box::new(fits[*only].0.clone()), fits[*only].1),
        [best, runner, ..] => {
            // clear if the best cuts what the runner-up pair leaves by SECOND_MIN_GAIN
            let (g, ci) = gain(&fits[*runner].0.heldout, &fits[*best].0.heldout, &judge.boots);
            if g >= SECOND_MIN_GAIN && ci.0 > 0.0 {
                PairOutcome::Found(Box::new(fits[*best].0.clone()), fits[*best].1)
            } else {
                let (b, r) = (&fits[*best].0.ks, &fits[*runner].0.ks);
                // name the members in which the two pairs differ
                let diff_b = b.iter().find(|k| !r.contains(k)).copied().unwrap_or(b[0]);
                let diff_r = r.iter().find(|k| !b.contains(k)).copied().unwrap_or(r[0]);
                PairOutcome::Ambiguous(diff_b, diff_r)
            }
        }
    };
    let chosen: Option<Vec<Candidate>> = match &outcome {
        PairOutcome::Found(f, _) => Some(f.ks.clone()),
        _ => None,
    };
    let tried = fits
        .iter()
        .map(|(f, mg, ok)| PairResult {
            ids: [f.ks[0].id(), f.ks[1].id()],
            estimates: [f.estimate[0], f.estimate[1]],
            intervals: [f.interval[0], f.interval[1]],
            heldout_gain_pct: 100.0 * f.gain,
            gain_interval_pct: (100.0 * f.gain_ci.0, 100.0 * f.gain_ci.1),
            member_gain_pct: [100.0 * mg[0].0, 100.0 * mg[1].0],
            member_gain_interval_pct: [
                (100.0 * mg[0].1.0, 100.0 * mg[0].1.1),
                (100.0 * mg[1].1.0, 100.0 * mg[1].1.1),
            ],
            decision: if chosen.as_ref() == Some(&f.ks) {
                "accepted".into()
            } else if *ok {
                "passes, not clear of the other passing pair".into()
            } else {
                "rejected".into()
            },
        })
        .collect();
    (outcome, tried)
}

/// The verdict when nothing passes: `not_identifiable` if the misfit is systematic and some
/// candidates cannot be seen in these tests, else `none`.
fn unexplained(
    misfit: Option<f64>,
    evals: &[CandidateEval],
    status: &mut &'static str,
    causes: &mut Vec<Candidate>,
    separating: &mut Option<String>,
) -> String {
    if let Some(m) = misfit.filter(|m| *m > MISFIT_RATIO) {
        let hidden: Vec<&CandidateEval> = evals.iter().filter(|e| !e.identifiable).collect();
        if hidden.is_empty() {
            return format!(
                "the baseline misses systematically (misfit ratio {m:.1}) but no candidate of the catalog explains it"
            );
        }
        *status = "not_identifiable";
        *causes = hidden.iter().map(|e| e.k).collect();
        *separating = Some(
            hidden
                .iter()
                .map(|e| format!("{}: {}", e.k.id(), e.k.info().reveals))
                .collect::<Vec<_>>()
                .join("; "),
        );
        return format!(
            "the baseline misses systematically (misfit ratio {m:.1}), no identifiable candidate or pair explains it; these tests cannot reveal {}",
            causes.iter().map(|c| c.id()).collect::<Vec<_>>().join(", ")
        );
    }
    format!(
        "no candidate cuts the held-out error by {:.0} % with an interval above zero, and {}",
        100.0 * MIN_GAIN,
        misfit.map_or(
            "the campaign has no replicates to judge a systematic misfit".into(),
            |m| format!("the baseline's misfit is within replicate scatter (ratio {m:.2})")
        )
    )
}

fn candidate_result(e: &CandidateEval, acc: &Accepted, status: &str, named: &[Candidate]) -> CandidateResult {
    let info = e.k.info();
    let accepted = acc.causes.iter().find(|c| c.k == e.k);
    let (decision, why) = if let Some(c) = accepted {
        let how = match c.how {
            "audit" => "a calibration error systematic in the audit, with a held-out gain above zero".to_string(),
            "single" => format!(
                "held-out gain above {:.0} % with its interval above zero, clear of the runner-up",
                100.0 * MIN_GAIN
            ),
            "second" => "judged on what the first cause leaves".to_string(),
            _ => "fitted jointly with the other member of its pair; each cuts what the other leaves".to_string(),
        };
        ("accepted", how)
    } else if named.contains(&e.k) && status == "ambiguous" {
        (
            "ambiguous",
            "passes, but not clearly better than the other named candidate".to_string(),
        )
    } else if !e.identifiable {
        (
            "not_identifiable",
            format!(
                "its signature is below the feature scatter over its whole range in these tests; {}",
                info.reveals
            ),
        )
    } else if at_edge(e.k, e.estimate) {
        ("rejected", "estimate at the edge of its plausible range".to_string())
    } else if e.gain_ci.0 <= 0.0 {
        ("rejected", "held-out gain interval includes zero".to_string())
    } else if e.gain < MIN_GAIN {
        ("rejected", format!("held-out gain below {:.0} %", 100.0 * MIN_GAIN))
    } else {
        (
            "rejected",
            "passes alone but explains less than the accepted cause".to_string(),
        )
    };
    CandidateResult {
        id: info.id,
        domain: info.domain,
        parameter: info.parameter,
        neutral: info.neutral,
        estimate: e.estimate,
        interval: e.interval,
        heldout_gain_pct: 100.0 * e.gain,
        gain_interval_pct: (100.0 * e.gain_ci.0, 100.0 * e.gain_ci.1),
        identifiable: e.identifiable,
        decision: decision.to_string(),
        reason: why,
    }
}

/// How many simulations `diagnose` runs at least (for a progress bar; refinement adds more).
pub fn work(c: &Campaign, cfg: &DiagnoseConfig) -> usize {
    let n = c
        .tests
        .iter()
        .filter(|t| t.drop_test().is_some() || matches!(t.data, TestData::Static { .. } | TestData::Creep { .. }))
        .count();
    n * (1 + cfg.candidates.len())
}
