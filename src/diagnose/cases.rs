//! The tests of a campaign, ready to simulate: each test's setup and measured features, and
//! the model's features of it under a perturbation (drops through the rig's recording chain,
//! static pulls and creep tests through `slowtest`).

use crate::campaign::{Campaign, Test, TestData};
use crate::core::material::Material;
use crate::diagnose::catalog::{Perturbation, PerturbationBits};
use crate::diagnose::features::{self, Features};
use crate::diagnose::recorded::{
    Channels, Recording, Setup, Traces, record, sample, settled_samples, simulate, simulate_while,
};
use crate::diagnose::slowtest;
use crate::sim::droptest::DropTest;
use crate::sim::slow::{CreepSetup, StaticSetup};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// Integration step of the slow tests (static pulls, creep), s: `slowtest` shows features
/// converged to 0.002 of their scales at 1 ms.
pub const SLOW_DT: f64 = 1e-3;

/// A slow test's setup.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Slow {
    Static(StaticSetup),
    Creep(CreepSetup),
}

/// One test, ready to simulate.
pub(crate) struct Case {
    pub(crate) id: String,
    pub(crate) condition: String,
    /// The drop (for a slow test, only its sample fields are meaningful and `slow` says what runs).
    pub(crate) setup: Setup,
    pub(crate) recording: Recording,
    pub(crate) slow: Option<Slow>,
    pub(crate) data: Features,
    /// The drop's measured traces (drops only: the audit and rupture read them).
    pub(crate) data_traces: Option<Traces>,
    /// The baseline's channels, simulated once: every perturbation of the recording chain alone
    /// (gains, delay) is sampled from them (drops only; a case is judged against one material).
    baseline: OnceLock<Channels>,
    /// The features of every simulation so far but those of the chain alone: the stages ask
    /// for some perturbations again (an accepted cause at its estimate, where its fit ended),
    /// and a simulation is a function of the case and the perturbation only, so the features
    /// kept are the ones a second simulation would give, to the bit.
    simulated: Mutex<HashMap<PerturbationBits, Features>>,
}

impl Case {
    /// The baseline model's record of this drop, through `pert`'s chain terms, from the one
    /// baseline simulation (`pert` must not move the model).
    fn chain_only(&self, base: &Material, pert: &Perturbation) -> Traces {
        debug_assert!(!pert.moves_model());
        let ch = self
            .baseline
            .get_or_init(|| simulate(base, &self.setup, &Perturbation::default(), &self.recording));
        sample(ch, pert, &self.recording)
    }

    /// The baseline model's record of this drop through the default chain.
    pub(crate) fn baseline_record(&self, base: &Material) -> Traces {
        self.chain_only(base, &Perturbation::default())
    }
}
/// Feature vector of a peaks test: only the first peak load and strain are known.
pub(crate) fn peaks_features(peak_load_lbf: f64, peak_strain: f64) -> Features {
    let mut values = [None; features::DROP_SLOTS];
    values[0] = Some(peak_load_lbf.ln());
    values[3] = Some(peak_strain.ln());
    Features::of_drop(values, Vec::new())
}

/// A test of the campaign that `diagnose` does not use, and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LeftOut {
    pub id: String,
    pub reason: &'static str,
}

/// The tests of `c` that [`cases`] leaves out, with the reason: the same rules as
/// `drop_case` and `slow_case`, said in words.
pub fn left_out(c: &Campaign) -> Vec<LeftOut> {
    c.tests
        .iter()
        .filter_map(|t| {
            let reason = match &t.data {
                TestData::Static { .. } | TestData::Creep { .. } => return None,
                TestData::Peaks { launch, .. } if launch.bungee => {
                    "bungee-assisted: its launch velocity (the bungee's pull) is not known, so it cannot be simulated"
                }
                TestData::Peaks { .. } if t.ruptured => {
                    "ruptured: the model has no rupture, so its peaks are not the model's to compare"
                }
                _ if t.drop_test().is_none() => "no launch that can be simulated (no drop mass)",
                _ => return None,
            };
            Some(LeftOut {
                id: t.id.clone(),
                reason,
            })
        })
        .collect()
}

/// The tests of `c` that `diagnose` can simulate, drops at the integration step `dt`.
pub(crate) fn cases(c: &Campaign, dt: f64) -> Vec<Case> {
    let m = &c.material_model;
    let width = if m.is_fabric() { None } else { Some(1.0) };
    c.tests
        .iter()
        .filter_map(|t| {
            let w = width
                .or(t.width_in)
                .unwrap_or(crate::core::units::DEFAULT_FABRIC_WIDTH_IN);
            match &t.data {
                TestData::Static { .. } | TestData::Creep { .. } => slow_case(m, t, w),
                _ => drop_case(t, w, dt),
            }
        })
        .collect()
}

/// The sample of test `t`, `w` in wide, on the drop `drop`.
fn sample_setup(t: &Test, w: f64, drop: DropTest) -> Setup {
    Setup {
        sample_length_ft: t.sample_length_ft,
        width_in: w,
        temperature_degf: t.temperature_degf,
        drop,
    }
}

/// A static pull or a creep test (None for any other kind).
fn slow_case(m: &Material, t: &Test, w: f64) -> Option<Case> {
    let (slow, time_s, data) = match &t.data {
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
            (Slow::Static(s), &trace.time_s, Features::of_static(values))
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
            (Slow::Creep(s), &trace.time_s, Features::of_creep(values))
        }
        _ => return None,
    };
    Some(Case {
        id: t.id.clone(),
        condition: t.condition.clone(),
        setup: sample_setup(t, w, DropTest::free_drop(0.0, 0.0)),
        // (the slow simulations take their durations from their setups)
        recording: Recording::like(time_s, SLOW_DT),
        slow: Some(slow),
        data,
        data_traces: None,
        baseline: OnceLock::new(),
        simulated: Mutex::default(),
    })
}

/// A drop with its trace, or a peaks test (not bungee-launched, not broken); None otherwise.
fn drop_case(t: &Test, w: f64, dt: f64) -> Option<Case> {
    let drop = t.drop_test()?;
    let setup = sample_setup(t, w, drop);
    match &t.data {
        TestData::Drop { trace, .. } => {
            let tr = Traces {
                time_s: trace.time_s.clone(),
                load_lbf: trace.load_lbf.clone(),
                displacement_ft: trace.displacement_ft.clone(),
            };
            Some(Case {
                id: t.id.clone(),
                condition: t.condition.clone(),
                setup,
                recording: Recording::like(&trace.time_s, dt),
                slow: None,
                data: features::extract(&tr, t.sample_length_ft),
                data_traces: Some(tr),
                baseline: OnceLock::new(),
                simulated: Mutex::default(),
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
            baseline: OnceLock::new(),
            simulated: Mutex::default(),
        }),
        _ => None,
    }
}

pub(crate) fn model_features(base: &Material, case: &Case, pert: &Perturbation) -> Features {
    if case.slow.is_none() && !pert.moves_model() {
        // sampled from the one baseline simulation: nothing to keep
        return simulated_features(base, case, pert);
    }
    let kept = || case.simulated.lock().unwrap_or_else(|e| e.into_inner());
    let key = pert.bits();
    if let Some(f) = kept().get(&key) {
        return f.clone();
    }
    let f = simulated_features(base, case, pert);
    kept().insert(key, f.clone());
    f
}

/// The features of `case` simulated under `pert`.
fn simulated_features(base: &Material, case: &Case, pert: &Perturbation) -> Features {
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
            return Features::of_static(v);
        }
        Some(Slow::Creep(s)) => {
            let (t, e) = slowtest::simulate_creep(base, &s, pert, rec.dt, rec.sample_dt);
            return Features::of_creep(slowtest::creep_features(&t, &e));
        }
        None => {}
    }
    let lo = case.setup.sample_length_ft;
    if case.data_traces.is_none() {
        // peaks: the model's first peak load and strain, from the record
        let tr = if pert.moves_model() {
            record(base, &case.setup, pert, &case.recording)
        } else {
            case.chain_only(base, pert)
        };
        let pl = tr.load_lbf.iter().cloned().fold(0.0, f64::max);
        let ps = tr.displacement_ft.iter().cloned().fold(0.0, f64::max) / lo;
        return peaks_features(pl, ps);
    }
    if !pert.moves_model() {
        return features::extract(&case.chain_only(base, pert), lo);
    }
    features::extract_at(
        &record_to_horizon(base, case, pert),
        lo,
        case.recording.whole_interval(),
    )
}

/// `record` of a drop stopped at its features' horizon (`features::horizon`): the samples up to
/// there are those of the whole run, so its features are the whole run's.
fn record_to_horizon(base: &Material, case: &Case, pert: &Perturbation) -> Traces {
    let rec = &case.recording;
    let (lo, dt) = (case.setup.sample_length_ft, rec.whole_interval());
    let chunk = features::horizon_chunk(dt);
    let settled = |ch: &Channels| {
        let mut tr = sample(ch, pert, rec);
        let n = settled_samples(ch, pert, rec);
        tr.time_s.truncate(n);
        tr.load_lbf.truncate(n);
        tr.displacement_ft.truncate(n);
        tr
    };
    // the chunks tried so far, so that each prefix is read once
    let mut tried = 0;
    let ch = simulate_while(base, &case.setup, pert, rec, chunk * rec.steps_per_sample(), |ch| {
        let tr = settled(ch);
        let reached = features::horizon(&tr, lo, dt, tried + 1).is_some();
        tried = tr.time_s.len() / chunk;
        reached
    });
    settled(&ch)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::catalog::Candidate;
    use crate::diagnose::synth::{SynthConfig, synthesize};

    fn bits(f: &Features) -> Vec<Option<u64>> {
        f.values.iter().map(|v| v.map(f64::to_bits)).collect()
    }

    /// A drop recorded to its features' horizon has the features of the whole run, bit for bit:
    /// under the model's terms alone, with the rail's friction, and with the chain's delay either
    /// way (an advanced displacement reads ahead of the run); and the runs stop, on the whole, before
    /// half their records, which is what the horizon is for.
    #[test]
    fn a_run_stopped_at_its_horizon_has_the_whole_runs_features() {
        let mut cfg = SynthConfig::new("cord", vec![], 21);
        cfg.conditions = 3;
        cfg.replicates = 1;
        let (c, _) = synthesize(&cfg).unwrap();
        let base = &c.material_model;
        let with = |terms: &[(Candidate, f64)]| {
            let mut p = Perturbation::default();
            for &(k, v) in terms {
                p.add(k, v);
            }
            p
        };
        let perturbations = [
            with(&[(Candidate::DampingScale, 1.3)]),
            with(&[(Candidate::ReloadStiffening, 1.6), (Candidate::ChannelLag, -0.004)]),
            with(&[(Candidate::TertiaryCreep, 12.0), (Candidate::ChannelLag, 0.004)]),
            with(&[(Candidate::RailFriction, 0.03), (Candidate::LoadGain, 0.02)]),
        ];
        let drops: Vec<Case> = cases(&c, 4e-5)
            .into_iter()
            .filter(|c| c.data_traces.is_some())
            .collect();
        assert_eq!(drops.len(), 3);
        // (samples recorded to the horizons, samples of the whole runs)
        let mut samples = [0, 0];
        for case in &drops {
            let (lo, rec) = (case.setup.sample_length_ft, &case.recording);
            for p in &perturbations {
                let cut = record_to_horizon(base, case, p);
                let whole = record(base, &case.setup, p, rec);
                assert_eq!(
                    rec.whole_interval().to_bits(),
                    features::interval(&whole.time_s).to_bits()
                );
                samples[0] += cut.time_s.len();
                samples[1] += whole.time_s.len();
                let (a, b) = (
                    features::extract_at(&cut, lo, rec.whole_interval()),
                    features::extract(&whole, lo),
                );
                assert_eq!(bits(&a), bits(&b), "{} under {p:?}", case.id);
                assert!(a.values[..3].iter().all(Option::is_some), "{}: {:?}", case.id, a.values);
            }
        }
        assert!(
            samples[0] * 2 < samples[1],
            "recorded {} of {} samples",
            samples[0],
            samples[1]
        );
    }
}
