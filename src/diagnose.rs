//! `madlot diagnose`: what the simulation gets wrong on a campaign, which named cause explains
//! it, and how much an extension gains on tests it did not see.
//!
//! Method (docs/diagnosis.md): every test is simulated with the baseline model and recorded
//! through the same chain as the data; both give the same feature vector. Per-test load and
//! displacement gains are nuisances, fitted per test under a prior from Table 3's spread and
//! profiled out. Each candidate's signature (feature change per unit of its parameter) comes
//! from one extra simulation per test; its parameter is shared by all tests. Candidates are
//! judged by their gain on held-out conditions (leave one condition out), with a bootstrap over
//! tests; never by an information criterion on time samples.

use crate::campaign::{Campaign, TestData};
use crate::catalog::{self, Candidate, Domain, Perturbation};
use crate::droptest::G;
use crate::features::{self, Features};
use crate::material::Material;
use crate::measurement::{DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING, LOAD_CHANNEL_HZ};
use crate::recorded::{Recording, Setup, Traces, record};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

/// Prior standard deviation of the per-test calibration gains (log), from Table 3's spread.
pub const NUISANCE_PRIOR: f64 = 0.04;
/// A candidate must cut the held-out error by at least this fraction (besides its interval
/// excluding zero and its parameter's interval excluding the neutral value).
pub const MIN_GAIN: f64 = 0.02;
/// The best must cut the held-out error at least this many times as much as the runner-up,
/// with the paired bootstrap interval of the difference above zero, else `ambiguous`.
pub const MARGIN: f64 = 1.3;
/// A second cause must cut what the first leaves by at least this fraction.
pub const SECOND_MIN_GAIN: f64 = 0.25;
/// Condition-mean misfit against replicate scatter above this ratio is systematic.
pub const MISFIT_RATIO: f64 = 3.0;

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

/// One test, ready to simulate.
struct Case {
    id: String,
    condition: String,
    setup: Setup,
    recording: Recording,
    data: Features,
    data_traces: Option<Traces>,
}

/// The measurement-chain audit of one test (OKDATA's checks), data against its baseline record.
#[derive(Debug, Clone, Serialize)]
pub struct Audit {
    pub id: String,
    /// Load gain from impulse and momentum (data estimate / same estimate on the baseline).
    pub load_gain_impulse: Option<f64>,
    /// Displacement gain: measured maximum displacement over the load integrated twice.
    pub displacement_gain: Option<f64>,
    /// Lag of displacement behind the twice-integrated load, s.
    pub lag_s: Option<f64>,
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
    pub audit: Vec<Audit>,
    pub features: Vec<FeatureRow>,
    /// Condition-mean misfit over replicate scatter of the baseline (about 1 when the model is right).
    pub misfit_ratio: Option<f64>,
    pub candidates: Vec<CandidateResult>,
    pub verdict: Verdict,
    /// Held-out error of the baseline and of the extended model (scaled squared residuals, sum).
    pub heldout_error_before: f64,
    pub heldout_error_after: f64,
    pub heldout_gain_pct: f64,
    pub heldout_gain_interval_pct: (f64, f64),
    #[serde(skip)]
    pub extended_material: Option<Material>,
}

/// Feature vector of a peaks test: only the first peak load and strain are known.
fn peaks_features(peak_load_lbf: f64, peak_strain: f64) -> Features {
    let mut values = [None; 16];
    values[0] = Some(peak_load_lbf.ln());
    values[3] = Some(peak_strain.ln());
    Features {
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
            let drop = t.drop_test()?;
            let w = width.or(t.width_in).unwrap_or(crate::table2::DEFAULT_FABRIC_WIDTH_IN);
            let setup = Setup {
                sample_length_ft: t.sample_length_ft,
                width_in: w,
                temperature_degf: t.temperature_degf,
                drop,
            };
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

fn model_features(base: &Material, case: &Case, pert: &Perturbation) -> Features {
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

/// One candidate's fit and held-out judgement.
struct CandidateEval {
    k: Candidate,
    quads: Vec<Quad>,
    heldout: Vec<f64>,
    estimate: f64,
    interval: (f64, f64),
    gain: f64,
    gain_ci: (f64, f64),
    identifiable: bool,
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
    let Some(estimate) = estimate_without(None) else {
        return CandidateEval {
            k: Candidate::Rupture,
            quads: Vec::new(),
            heldout: base_cost.to_vec(),
            estimate: info.neutral,
            interval: (info.neutral, info.neutral),
            gain: 0.0,
            gain_ci: (0.0, 0.0),
            identifiable: true,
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
                quad(&case.data, &model_features(base, case, &p), None).0.c
            }
        })
        .collect();
    let (g, gci) = gain(base_cost, &heldout, boots);
    CandidateEval {
        k: Candidate::Rupture,
        quads: Vec::new(),
        heldout,
        estimate,
        interval: (lo_b.max(lower).min(estimate), hi_b.max(estimate)),
        gain: g,
        gain_ci: gci,
        identifiable: true,
    }
}

/// The quadratic form of one test for one candidate, nuisances profiled out:
/// cost(d) = c - 2 d b + d^2 a.
#[derive(Debug, Clone, Copy, Default)]
struct Quad {
    a: f64,
    b: f64,
    c: f64,
}

impl Quad {
    fn at(&self, d: f64) -> f64 {
        self.c - 2.0 * d * self.b + d * d * self.a
    }
}

/// Residual r = data - model and signature j on the features both have; returns the profiled
/// quadratic `(r - j d)' M (r - j d)`, M = W - W A (A'WA + P)^-1 A'W.
fn quad(data: &Features, model: &Features, sig: Option<&[f64; 16]>) -> (Quad, usize) {
    let design = features::nuisance_design(data);
    let mut idx = Vec::new();
    for k in 0..16 {
        if let (Some(_), Some(_)) = (data.values[k], model.values[k]) {
            idx.push(k);
        }
    }
    let r: Vec<f64> = idx
        .iter()
        .map(|&k| (data.values[k].unwrap() - model.values[k].unwrap()) / features::SCALES[k])
        .collect();
    let j: Vec<f64> = idx
        .iter()
        .map(|&k| sig.map_or(0.0, |s| s[k]) / features::SCALES[k])
        .collect();
    let a_m: Vec<[f64; 2]> = idx
        .iter()
        .map(|&k| [design[k][0] / features::SCALES[k], design[k][1] / features::SCALES[k]])
        .collect();
    // N = A'A + P (2x2), then M x = x - A N^-1 A' x
    let p = 1.0 / (NUISANCE_PRIOR * NUISANCE_PRIOR);
    let mut n = [[p, 0.0], [0.0, p]];
    for row in &a_m {
        for u in 0..2 {
            for v in 0..2 {
                n[u][v] += row[u] * row[v];
            }
        }
    }
    let det = n[0][0] * n[1][1] - n[0][1] * n[1][0];
    let inv = [[n[1][1] / det, -n[0][1] / det], [-n[1][0] / det, n[0][0] / det]];
    let project = |x: &[f64]| -> Vec<f64> {
        let at = [
            a_m.iter().zip(x).map(|(r, v)| r[0] * v).sum::<f64>(),
            a_m.iter().zip(x).map(|(r, v)| r[1] * v).sum::<f64>(),
        ];
        let z = [
            inv[0][0] * at[0] + inv[0][1] * at[1],
            inv[1][0] * at[0] + inv[1][1] * at[1],
        ];
        x.iter().zip(&a_m).map(|(v, r)| v - r[0] * z[0] - r[1] * z[1]).collect()
    };
    let mr = project(&r);
    let mj = project(&j);
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    (
        Quad {
            a: dot(&j, &mj),
            b: dot(&j, &mr),
            c: dot(&r, &mr),
        },
        idx.len(),
    )
}

fn signature(m0: &Features, m1: &Features, step: f64) -> [f64; 16] {
    let mut s = [0.0; 16];
    for k in 0..16 {
        if let (Some(a), Some(b)) = (m0.values[k], m1.values[k]) {
            s[k] = (b - a) / step;
        }
    }
    s
}

/// Leave-one-condition-out: the held-out cost of each test with the parameter fitted on the others.
fn loco(quads: &[Quad], cond: &[usize], n_cond: usize, range: (f64, f64), neutral: f64) -> Vec<f64> {
    let (sa, sb): (f64, f64) = quads.iter().fold((0.0, 0.0), |s, q| (s.0 + q.a, s.1 + q.b));
    let mut per_a = vec![0.0; n_cond];
    let mut per_b = vec![0.0; n_cond];
    for (q, &c) in quads.iter().zip(cond) {
        per_a[c] += q.a;
        per_b[c] += q.b;
    }
    quads
        .iter()
        .zip(cond)
        .map(|(q, &c)| {
            let (a, b) = (sa - per_a[c], sb - per_b[c]);
            let d = if a > 0.0 {
                (b / a).clamp(range.0 - neutral, range.1 - neutral)
            } else {
                0.0
            };
            q.at(d)
        })
        .collect()
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[((p * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)]
}

/// Held-out gain of `after` against `before` (per-test costs), with a bootstrap over tests.
fn gain(before: &[f64], after: &[f64], boots: &[Vec<usize>]) -> (f64, (f64, f64)) {
    let g = |idx: &mut dyn Iterator<Item = usize>| {
        let (b, a) = idx.fold((0.0, 0.0), |s, i| (s.0 + before[i], s.1 + after[i]));
        if b > 0.0 { 1.0 - a / b } else { 0.0 }
    };
    let point = g(&mut (0..before.len()));
    let mut bs: Vec<f64> = boots.iter().map(|ix| g(&mut ix.iter().copied())).collect();
    (point, (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975)))
}

/// Condition-mean misfit over within-condition scatter, on the profiled scaled residuals.
fn misfit_ratio(costs_total: &[f64], quads_mean: &[f64], cond: &[usize], n_cond: usize) -> Option<f64> {
    // costs_total[i]: the test's own profiled cost; quads_mean: cost of the condition-mean residual
    let n = cond.len();
    if n <= n_cond {
        return None;
    }
    let within: f64 = costs_total.iter().sum::<f64>() - quads_mean.iter().sum::<f64>();
    let between: f64 = quads_mean.iter().sum::<f64>();
    let _ = cond;
    Some((between / n_cond as f64) / (within / (n - n_cond) as f64).max(1e-12))
}

/// The audit of one record: impulse-momentum load gain, displacement gain, channel lag.
fn audit_one(tr: &Traces, setup: &Setup) -> (Option<f64>, Option<f64>, Option<f64>) {
    let n = tr.time_s.len();
    if n < 20 {
        return (None, None, None);
    }
    let dt = (tr.time_s[n - 1] - tr.time_s[0]) / (n - 1) as f64;
    let peak = tr.load_lbf.iter().cloned().fold(0.0, f64::max);
    let low = 0.05 * peak;
    let m = setup.drop.mass;
    let v0 = setup.drop.initial_velocity;
    // first pulse: from t=0 to the first sample below `low` after the peak
    let ip = tr
        .load_lbf
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|x| x.0)
        .unwrap_or(0);
    let end = (ip..n).find(|&i| tr.load_lbf[i] < low);
    let gain = end.and_then(|e| {
        let back = (e..n).find(|&i| tr.load_lbf[i] > 2.0 * low)?;
        let tp = tr.time_s[e];
        let tf = tr.time_s[back] - tr.time_s[e];
        let impulse: f64 = tr.load_lbf[..e].iter().sum::<f64>() * dt;
        Some(impulse / (m * (v0 + G * tf / 2.0) + m * G * tp))
    });
    // twice-integrated load over the first cycle, against the measured displacement
    let stop = end.unwrap_or(n - 1);
    let mut v = v0;
    let mut x = 0.0;
    let mut xi = Vec::with_capacity(stop + 1);
    for i in 0..=stop {
        xi.push(x);
        let a = G - tr.load_lbf[i] / m;
        x += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
    }
    let xmax_int = xi.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let xmax_meas = tr.displacement_ft[..=stop]
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let dgain = (xmax_int > 0.0).then(|| xmax_meas / xmax_int);
    let best_lag = {
        let max_shift = ((0.01 / dt) as isize).max(1);
        let mut best = (f64::INFINITY, 0isize);
        for s in -max_shift..=max_shift {
            let mut e = 0.0;
            let mut cnt = 0;
            for i in 0..=stop {
                let j = i as isize + s;
                if j >= 0 && (j as usize) < n {
                    let d = tr.displacement_ft[j as usize] / dgain.unwrap_or(1.0) - xi[i];
                    e += d * d;
                    cnt += 1;
                }
            }
            if cnt > 0 && e / (cnt as f64) < best.0 {
                best = (e / cnt as f64, s);
            }
        }
        Some(best.1 as f64 * dt)
    };
    (gain, dgain, best_lag)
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
    let n_cond = conds.len();
    let cands: Vec<Candidate> = cfg
        .candidates
        .iter()
        .copied()
        .filter(|c| *c != Candidate::Rupture)
        .collect();

    // Baseline and one signature simulation per candidate, per test.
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
            (m0, sig, base_tr)
        })
        .collect();

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(cfg.seed);
    let boots: Vec<Vec<usize>> = (0..cfg.bootstrap)
        .map(|_| (0..n).map(|_| rng.gen_range(0..n)).collect())
        .collect();

    // Baseline costs, and the condition-mean misfit.
    let base_q: Vec<Quad> = cs
        .iter()
        .zip(&sims)
        .map(|(case, s)| quad(&case.data, &s.0, None).0)
        .collect();
    let base_cost: Vec<f64> = base_q.iter().map(|q| q.c).collect();
    let mean_costs: Vec<f64> = (0..n_cond)
        .map(|ci| {
            let members: Vec<usize> = (0..n).filter(|&i| cond[i] == ci).collect();
            // residual of the condition mean: average data and model features over replicates
            let avg = |pick: &dyn Fn(usize) -> [Option<f64>; 16]| {
                let mut v = [None; 16];
                for k in 0..16 {
                    let xs: Vec<f64> = members.iter().filter_map(|&i| pick(i)[k]).collect();
                    if xs.len() == members.len() && !xs.is_empty() {
                        v[k] = Some(xs.iter().sum::<f64>() / xs.len() as f64);
                    }
                }
                Features {
                    values: v,
                    cycles: Vec::new(),
                }
            };
            let d = avg(&|i| cs[i].data.values);
            let m = avg(&|i| sims[i].0.values);
            quad(&d, &m, None).0.c * members.len() as f64
        })
        .collect();
    let misfit = misfit_ratio(&base_cost, &mean_costs, &cond, n_cond);

    // Every candidate: fit, held-out gain, interval.
    type Eval = CandidateEval;
    let evaluate = |k: Candidate, ki: usize, resid_base: &[Features]| -> Eval {
        let info = k.info();
        let quads: Vec<Quad> = cs
            .iter()
            .zip(&sims)
            .zip(resid_base)
            .map(|((case, s), mref)| {
                let sig = signature(&s.0, &s.1[ki], info.step);
                quad(&case.data, mref, Some(&sig)).0
            })
            .collect();
        let heldout = loco(&quads, &cond, n_cond, info.range, info.neutral);
        let before: Vec<f64> = quads.iter().map(|q| q.c).collect();
        let (g, gci) = gain(&before, &heldout, &boots);
        let fit = |ix: &mut dyn Iterator<Item = usize>| {
            let (a, b) = ix.fold((0.0, 0.0), |s, i| (s.0 + quads[i].a, s.1 + quads[i].b));
            info.neutral
                + if a > 0.0 {
                    (b / a).clamp(info.range.0 - info.neutral, info.range.1 - info.neutral)
                } else {
                    0.0
                }
        };
        let estimate = fit(&mut (0..n));
        let mut bs: Vec<f64> = boots.iter().map(|ix| fit(&mut ix.iter().copied())).collect();
        let interval = (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975));
        // Identifiable: across its plausible range the signature can move the features by more
        // than their scatter, summed over the campaign.
        let width = (info.range.1 - info.range.0).max(info.step);
        let reach: f64 = quads.iter().map(|q| q.a).sum::<f64>() * width * width / 4.0;
        Eval {
            k,
            quads,
            heldout,
            estimate,
            interval,
            gain: g,
            gain_ci: gci,
            identifiable: reach > n as f64,
        }
    };
    let base_models: Vec<Features> = sims.iter().map(|s| s.0.clone()).collect();
    let mut evals: Vec<Eval> = cands
        .iter()
        .enumerate()
        .map(|(ki, &k)| evaluate(k, ki, &base_models))
        .collect();
    if cfg.candidates.contains(&Candidate::Rupture) {
        evals.push(rupture_eval(&cs, &cond, &base_cost, &boots, base));
    }
    let passes = |e: &Eval| {
        let info = e.k.info();
        let excludes_neutral = info.neutral < e.interval.0 || info.neutral > e.interval.1 || !info.neutral.is_finite();
        // an estimate pinned at the edge of the plausible range explains the data only by
        // going as far as it may: a stand-in for something else, not a finding
        let span = info.range.1 - info.range.0;
        let at_bound = e.k != Candidate::Rupture
            && ((e.estimate - info.range.0).abs() < 1e-6 * span || (e.estimate - info.range.1).abs() < 1e-6 * span);
        e.identifiable && e.gain >= MIN_GAIN && e.gain_ci.0 > 0.0 && excludes_neutral && !at_bound
    };

    // Gauss-Newton refinement of an accepted candidate on top of `prior`: signatures are
    // recomputed at the current estimate until the step is small; held-out costs come from
    // leave-one-condition-out fits linearized at the final estimate.
    struct Refined {
        estimate: f64,
        interval: (f64, f64),
        heldout: Vec<f64>,
        gain: f64,
        gain_ci: (f64, f64),
    }
    let refine = |k: Candidate, start: f64, prior: &Perturbation, before: &[f64]| -> Refined {
        let info = k.info();
        let mut theta = start;
        let mut quads = Vec::new();
        let mut counts: Vec<usize> = Vec::new();
        for _ in 0..8 {
            let mut p0 = prior.clone();
            p0.add(k, theta);
            let h = if theta + info.step <= info.range.1 {
                info.step
            } else {
                -info.step
            };
            let mut p1 = prior.clone();
            p1.add(k, theta + h);
            (quads, counts) = cs
                .par_iter()
                .map(|case| {
                    let m0 = model_features(base, case, &p0);
                    let m1 = model_features(base, case, &p1);
                    quad(&case.data, &m0, Some(&signature(&m0, &m1, h)))
                })
                .unzip();
            let (a, b) = quads.iter().fold((0.0, 0.0), |s: (f64, f64), q| (s.0 + q.a, s.1 + q.b));
            let d = if a > 0.0 { b / a } else { 0.0 };
            let next = (theta + d).clamp(info.range.0, info.range.1);
            let done = (next - theta).abs() < info.step / 20.0;
            theta = next;
            if done {
                break;
            }
        }
        let heldout = loco(&quads, &cond, n_cond, (info.range.0 - theta, info.range.1 - theta), 0.0);
        let (g, gci) = gain(before, &heldout, &boots);
        let fit = |ix: &mut dyn Iterator<Item = usize>| {
            let (a, b) = ix.fold((0.0, 0.0), |s, i| (s.0 + quads[i].a, s.1 + quads[i].b));
            (theta + if a > 0.0 { b / a } else { 0.0 }).clamp(info.range.0, info.range.1)
        };
        let mut bs: Vec<f64> = boots.iter().map(|ix| fit(&mut ix.iter().copied())).collect();
        // The bootstrap over tests, widened where needed to the least-squares standard error
        // with the residual variance estimated from the fit (it also carries the misfit the
        // per-test nuisances and the features' correlations leave).
        let (sa, cost): (f64, f64) = quads.iter().fold((0.0, 0.0), |s, q| (s.0 + q.a, s.1 + q.c));
        let dof = counts.iter().map(|&m| m as f64 - 2.0).sum::<f64>().max(2.0) - 1.0;
        let se = if sa > 0.0 {
            (cost / dof / sa).sqrt()
        } else {
            f64::INFINITY
        };
        let interval = (
            percentile(&mut bs, 0.025).min(theta - 1.96 * se).max(info.range.0),
            percentile(&mut bs, 0.975).max(theta + 1.96 * se).min(info.range.1),
        );
        Refined {
            estimate: theta,
            interval,
            heldout,
            gain: g,
            gain_ci: gci,
        }
    };

    // Verdict, greedy: the best passing candidate, if it beats the runner-up clearly; then the
    // next on what is left.
    let mut causes: Vec<Candidate> = Vec::new();
    let mut refined: Vec<(Candidate, Refined)> = Vec::new();
    let mut status = "none";
    let mut reason;
    let mut separating = None;
    // The linear signatures rank the candidates; the leading three are refined (the model is
    // far from linear over a parameter's range) and ranked again on their refined gains.
    let mut order: Vec<usize> = (0..evals.len()).filter(|&i| passes(&evals[i])).collect();
    order.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    // (the lead: the three identifiable smooth candidates with the largest linear gains, passing
    // or not: with two effects present a linear signature can undersell the true one)
    let mut lead: Vec<usize> = (0..evals.len())
        .filter(|&i| evals[i].k != Candidate::Rupture && evals[i].identifiable && evals[i].gain > 0.0)
        .collect();
    lead.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    lead.truncate(3);
    let refined_lead: Vec<(usize, Refined)> = lead
        .iter()
        .map(|&i| {
            (
                i,
                refine(evals[i].k, evals[i].estimate, &Perturbation::default(), &base_cost),
            )
        })
        .collect();
    for (i, r) in refined_lead {
        let e = &mut evals[i];
        e.estimate = r.estimate;
        e.interval = r.interval;
        e.gain = r.gain;
        e.gain_ci = r.gain_ci;
        e.heldout = r.heldout;
    }
    let mut order: Vec<usize> = (0..evals.len()).filter(|&i| passes(&evals[i])).collect();
    order.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    let mut pert = Perturbation::default();
    let mut after_cost: Vec<f64> = base_cost.clone();
    if let Some(&best) = order.first() {
        let runner = order.get(1).copied();
        let clear = match runner {
            None => true,
            Some(r) => {
                let (_, dci) = gain(&evals[r].heldout, &evals[best].heldout, &boots);
                evals[best].gain >= MARGIN * evals[r].gain && dci.0 > 0.0
            }
        };
        if clear {
            status = "found";
            let k = evals[best].k;
            // already refined above (rupture is judged as it is)
            let e = &evals[best];
            let r1 = Refined {
                estimate: e.estimate,
                interval: e.interval,
                heldout: e.heldout.clone(),
                gain: e.gain,
                gain_ci: e.gain_ci,
            };
            causes.push(k);
            pert.add(k, r1.estimate);
            after_cost = r1.heldout.clone();
            reason = format!(
                "{} = {:.4} (95 % interval {:.4} to {:.4}) cuts the held-out error by {:.0} % (interval {:.0} to {:.0} %)",
                k.id(),
                r1.estimate,
                r1.interval.0,
                r1.interval.1,
                100.0 * r1.gain,
                100.0 * r1.gain_ci.0,
                100.0 * r1.gain_ci.1
            );
            refined.push((k, r1));
            // A second cause on what the first leaves: the others, judged against the extended model.
            let updated: Vec<Features> = cs.par_iter().map(|case| model_features(base, case, &pert)).collect();
            let second: Vec<Eval> = cands
                .iter()
                .enumerate()
                .filter(|(_, c)| **c != k)
                .map(|(ki, &c)| evaluate(c, ki, &updated))
                .collect();
            if let Some(s2) = second
                .iter()
                .filter(|e| passes(e))
                .max_by(|a, b| a.gain.total_cmp(&b.gain))
            {
                let r2 = refine(s2.k, s2.estimate, &pert, &after_cost);
                let info2 = s2.k.info();
                let ok = r2.gain >= SECOND_MIN_GAIN
                    && r2.gain_ci.0 > 0.0
                    && (info2.neutral < r2.interval.0 || info2.neutral > r2.interval.1);
                if ok {
                    causes.push(s2.k);
                    pert.add(s2.k, r2.estimate);
                    reason.push_str(&format!(
                        "; then {} = {:.4} cuts what is left by {:.0} % (interval {:.0} to {:.0} %)",
                        s2.k.id(),
                        r2.estimate,
                        100.0 * r2.gain,
                        100.0 * r2.gain_ci.0,
                        100.0 * r2.gain_ci.1
                    ));
                    after_cost = r2.heldout.clone();
                    refined.push((s2.k, r2));
                }
            }
        } else {
            let r = runner.unwrap();
            status = "ambiguous";
            causes = vec![evals[best].k, evals[r].k];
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
    } else if misfit.is_some_and(|m| m > MISFIT_RATIO) {
        let hidden: Vec<&Eval> = evals.iter().filter(|e| !e.identifiable).collect();
        if hidden.is_empty() {
            reason = format!(
                "the baseline misses systematically (misfit ratio {:.1}) but no candidate of the catalog explains it",
                misfit.unwrap()
            );
        } else {
            status = "not_identifiable";
            causes = hidden.iter().map(|e| e.k).collect();
            reason = format!(
                "the baseline misses systematically (misfit ratio {:.1}), no identifiable candidate explains it; these tests cannot reveal {}",
                misfit.unwrap(),
                causes.iter().map(|c| c.id()).collect::<Vec<_>>().join(", ")
            );
            separating = Some(
                hidden
                    .iter()
                    .map(|e| format!("{}: {}", e.k.id(), e.k.info().reveals))
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
    } else {
        reason = format!(
            "no candidate cuts the held-out error by {:.0} % with an interval above zero, and {}",
            100.0 * MIN_GAIN,
            misfit.map_or(
                "the campaign has no replicates to judge a systematic misfit".into(),
                |m| format!("the baseline's misfit is within replicate scatter (ratio {m:.2})")
            )
        );
    }
    // The accepted causes carry their refined numbers into the candidate table.
    for (k, r) in &refined {
        if let Some(e) = evals.iter_mut().find(|e| e.k == *k) {
            e.estimate = r.estimate;
            e.interval = r.interval;
            e.gain = r.gain;
            e.gain_ci = r.gain_ci;
        }
    }
    let (g_all, g_all_ci) = gain(&base_cost, &after_cost, &boots);

    // Extended material and the feature table.
    let mut extended = base.clone();
    for (k, v) in &pert.material {
        k.apply_to_material(&mut extended, *v);
        if let Some(e) = evals.iter().find(|e| e.k == *k) {
            k.annotate(
                &mut extended,
                crate::extensions::Fitted {
                    intervals: vec![e.interval],
                    gain_pct: 100.0 * e.gain,
                    gain_interval_pct: (100.0 * e.gain_ci.0, 100.0 * e.gain_ci.1),
                },
            );
        }
    }
    let ext_models: Vec<Features> = cs.par_iter().map(|case| model_features(base, case, &pert)).collect();
    let features = cs
        .iter()
        .zip(&sims)
        .zip(&ext_models)
        .map(|((case, s), e)| FeatureRow {
            id: case.id.clone(),
            condition: case.condition.clone(),
            data: case.data.values.to_vec(),
            baseline: s.0.values.to_vec(),
            extended: e.values.to_vec(),
        })
        .collect();
    let audit = cs
        .iter()
        .zip(&sims)
        .map(|(case, s)| match (&case.data_traces, &s.2) {
            (Some(d), Some(m)) => {
                let (gd, dd, ld) = audit_one(d, &case.setup);
                let (gm, dm, lm) = audit_one(m, &case.setup);
                Audit {
                    id: case.id.clone(),
                    load_gain_impulse: gd.zip(gm).map(|(a, b)| a / b),
                    displacement_gain: dd.zip(dm).map(|(a, b)| a / b),
                    lag_s: ld.zip(lm).map(|(a, b)| a - b),
                }
            }
            _ => Audit {
                id: case.id.clone(),
                load_gain_impulse: None,
                displacement_gain: None,
                lag_s: None,
            },
        })
        .collect();
    evals.sort_by(|a, b| b.gain.total_cmp(&a.gain));
    let candidates = evals
        .iter()
        .map(|e| {
            let info = e.k.info();
            let (decision, why) = if causes.contains(&e.k) && status == "found" {
                let first = causes.first() == Some(&e.k);
                let how = if first {
                    "clear of the runner-up"
                } else {
                    "judged on what the first cause leaves"
                };
                (
                    "accepted",
                    format!(
                        "held-out gain above {:.0} % with its interval above zero, {how}",
                        100.0 * MIN_GAIN
                    ),
                )
            } else if causes.contains(&e.k) && status == "ambiguous" {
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
            } else if e.k != Candidate::Rupture
                && (e.estimate <= info.range.0 + 1e-6 * (info.range.1 - info.range.0)
                    || e.estimate >= info.range.1 - 1e-6 * (info.range.1 - info.range.0))
            {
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
            let _ = &e.quads;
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
        })
        .collect();
    Diagnosis {
        material: c.material.clone(),
        tests: n,
        conditions: n_cond,
        feature_names: features::NAMES.to_vec(),
        audit,
        features,
        misfit_ratio: misfit,
        candidates,
        verdict: Verdict {
            status,
            causes: causes.iter().map(|c| c.id()).collect(),
            reason,
            separating_experiment: separating,
        },
        heldout_error_before: base_cost.iter().sum(),
        heldout_error_after: after_cost.iter().sum(),
        heldout_gain_pct: 100.0 * g_all,
        heldout_gain_interval_pct: (100.0 * g_all_ci.0, 100.0 * g_all_ci.1),
        extended_material: (!pert.material.is_empty()).then_some(extended),
    }
}

/// How many simulations `diagnose` will run (for a progress bar).
pub fn work(c: &Campaign, cfg: &DiagnoseConfig) -> usize {
    let n = c.tests.iter().filter(|t| t.drop_test().is_some()).count();
    n * (1 + cfg.candidates.len())
}
