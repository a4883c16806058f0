//! MADLOT: every drop simulated with a material, through the rig's measurement chain with the
//! test's own calibration errors (OKDATA's), against the record as measured.

use crate::builder::okdata::Calibration;
use crate::campaign::{Test, TestData};
use crate::core::material::Material;
use crate::diagnose::catalog::Perturbation;
use crate::diagnose::recorded::{self, Channels, Recording, Setup, Traces};
use serde::Serialize;

/// Integration step of the verification runs, s (the synthetic records' own).
pub const VERIFY_DT: f64 = 1e-5;

/// One drop's agreement.
#[derive(Debug, Clone, Serialize)]
pub struct Agreement {
    pub id: String,
    pub condition: String,
    /// RMS of simulated minus measured load over the first two cycles (load rise to the end of
    /// the second pulse), over the measured first peak.
    pub trace_error: f64,
    /// First and second peak load, measured and simulated, lbf (None where the record has no
    /// second peak).
    pub peaks_measured: [Option<f64>; 2],
    pub peaks_simulated: [Option<f64>; 2],
    /// The run left the material's range (strain or strain rate): extrapolated.
    pub outside_model: bool,
}

impl Agreement {
    /// Relative error of peak `i` (0 first, 1 second).
    pub fn peak_error(&self, i: usize) -> Option<f64> {
        Some(self.peaks_simulated[i]? / self.peaks_measured[i]? - 1.0)
    }
}

/// The first two load peaks of a record: maxima separated by a fall of at least 30 % of the
/// first, on the load smoothed over five samples (so that reading noise does not raise them);
/// and the index where the second pulse has ended (its load back within 10 % of the first
/// peak above the trough before it), the record's length if it has none.
pub fn two_peaks(load: &[f64]) -> ([Option<f64>; 2], usize) {
    let n = load.len();
    if n < 5 {
        return ([None, None], n);
    }
    let s: Vec<f64> = (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(2), (k + 3).min(n));
            load[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect();
    let top = s.iter().cloned().fold(0.0, f64::max);
    // the first pulse: its running maximum, until the load falls 30 % below it
    let (mut p1, mut fall) = (0.0f64, None);
    for k in 0..n {
        p1 = p1.max(s[k]);
        if p1 > 0.5 * top && s[k] < 0.7 * p1 {
            fall = Some(k);
            break;
        }
    }
    let Some(fall) = fall else {
        return ([Some(p1), None], n);
    };
    // then the next maximum that rises 10 % of the first above the trough, until it falls 30 %
    let mut best: Option<(usize, f64)> = None;
    let mut trough = s[fall];
    for k in fall..n {
        if let Some((_, b)) = best {
            if s[k] < b - 0.3 * p1 {
                break;
            }
        }
        trough = trough.min(s[k]);
        if s[k] > trough + 0.1 * p1 && best.is_none_or(|(_, b)| s[k] > b) {
            best = Some((k, s[k]));
        }
    }
    let end = best.map_or(n, |(i, _)| (i..n).find(|&k| s[k] < trough + 0.1 * p1).unwrap_or(n));
    ([Some(p1), best.map(|b| b.1)], end)
}

/// A drop's setup as the simulation needs it.
pub fn setup_of(t: &Test, width_in: f64) -> Option<Setup> {
    Some(Setup {
        sample_length_ft: t.sample_length_ft,
        width_in,
        temperature_degf: t.temperature_degf,
        drop: t.drop_test()?,
    })
}

/// The record of `material` on drop `t` through the chain with calibration `cal`, and the
/// channels before sampling (which say where the run left the model).
pub fn simulate(
    material: &Material,
    t: &Test,
    width_in: f64,
    cal: &Calibration,
    duration_s: f64,
    sample_dt: f64,
    dt: f64,
) -> Option<(Channels, Traces)> {
    let setup = setup_of(t, width_in)?;
    let pert = Perturbation {
        load_gain: cal.load_error,
        displacement_gain: cal.displacement_error,
        ..Default::default()
    };
    let rec = Recording {
        duration_s,
        dt,
        sample_dt,
    };
    let ch = recorded::simulate(material, &setup, &pert, &rec);
    let traces = recorded::sample(&ch, &pert, &rec);
    Some((ch, traces))
}

/// How long the agreement looks for the run leaving the model, s (at most the record).
const RANGE_CHECK_S: f64 = 1.0;

/// The agreement of `material` with drop `t`.
pub fn agreement(material: &Material, t: &Test, width_in: f64, cal: &Calibration) -> Option<Agreement> {
    let TestData::Drop { trace, .. } = &t.data else {
        return None;
    };
    let n = trace.time_s.len();
    let dt = (trace.time_s[n - 1] - trace.time_s[0]) / (n - 1) as f64;
    let (ch, sim) = simulate(material, t, width_in, cal, trace.time_s[n - 1], dt, VERIFY_DT)?;
    let m = n.min(sim.load_lbf.len());
    let (measured, end) = two_peaks(&trace.load_lbf);
    let m = m.min(end);
    let scale = measured[0].unwrap_or(1.0).abs().max(1e-9);
    let sse: f64 = (0..m).map(|k| (sim.load_lbf[k] - trace.load_lbf[k]).powi(2)).sum();
    // whether the run left the material's range in its first second (the drop's cycles that
    // carry load), read from the same run
    let checked_steps = (trace.time_s[n - 1].min(RANGE_CHECK_S) / VERIFY_DT).round() as usize;
    let outside_model = ch.left_model_step.is_some_and(|i| i <= checked_steps);
    Some(Agreement {
        id: t.id.clone(),
        condition: t.condition.clone(),
        trace_error: (sse / m as f64).sqrt() / scale,
        peaks_measured: measured,
        peaks_simulated: two_peaks(&sim.load_lbf).0,
        outside_model,
    })
}
