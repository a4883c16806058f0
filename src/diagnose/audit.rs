//! The measurement-chain audit, as the report's OKDATA did it, per drop test: the load gain
//! from impulse and momentum, the displacement gain from the load integrated twice, and the
//! lag between the channels, each on the data over the same estimate on the baseline record;
//! and over the campaign, which of them is systematic (a cause rather than a nuisance).

use crate::core::units::G;
use crate::diagnose::catalog::Candidate;
use crate::diagnose::heldout::percentile;
use crate::diagnose::recorded::{Setup, Traces};
use serde::Serialize;

/// A calibration error is systematic when the audit's campaign mean departs from neutral by
/// more than this (half of Table 3's spread of a single test's gain) with its interval
/// excluding neutral; smaller departures are within calibration tolerance.
pub const AUDIT_GAIN_FLOOR: f64 = 0.03;
/// The same for the lag between the channels, s (two samples at 1 kHz).
pub const AUDIT_LAG_FLOOR: f64 = 0.002;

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

/// The audit of one calibration over the campaign.
#[derive(Debug, Clone, Serialize)]
pub struct AuditSummary {
    /// The rig candidate it speaks for.
    pub candidate: &'static str,
    /// Campaign mean, in the candidate's parameter (gain - 1, or lag in s).
    pub mean: f64,
    /// Bootstrap interval over tests.
    pub interval: (f64, f64),
    pub tests: usize,
    pub systematic: bool,
}

/// Load gain of a record from impulse and momentum over the first pulse: the impulse against
/// `m (v_in + v_out) + m g t_pulse`, the rebound speed from the free-flight time.
fn impulse_estimate(tr: &Traces, setup: &Setup) -> Option<f64> {
    let n = tr.time_s.len();
    if n < 20 {
        return None;
    }
    let dt = (tr.time_s[n - 1] - tr.time_s[0]) / (n - 1) as f64;
    let (ip, peak) = first_peak(tr);
    let low = 0.05 * peak;
    let m = setup.drop.mass;
    let e = (ip..n).find(|&i| tr.load_lbf[i] < low)?;
    let back = (e..n).find(|&i| tr.load_lbf[i] > 2.0 * low)?;
    let tf = tr.time_s[back] - tr.time_s[e];
    let impulse: f64 = tr.load_lbf[..e].iter().sum::<f64>() * dt;
    Some(impulse / (m * (setup.drop.initial_velocity + G * tf / 2.0) + m * G * tr.time_s[e]))
}

fn first_peak(tr: &Traces) -> (usize, f64) {
    tr.load_lbf
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or((0, 0.0), |(i, &v)| (i, v))
}

/// Displacement gain and channel lag of a record over its first pulse: the measured maximum
/// displacement over that of the load (divided by `load_scale`) integrated twice, and the shift
/// that best aligns the two.
fn displacement_check(tr: &Traces, setup: &Setup, load_scale: f64) -> (Option<f64>, Option<f64>) {
    let n = tr.time_s.len();
    if n < 20 {
        return (None, None);
    }
    let dt = (tr.time_s[n - 1] - tr.time_s[0]) / (n - 1) as f64;
    let (ip, peak) = first_peak(tr);
    let stop = (ip..n).find(|&i| tr.load_lbf[i] < 0.05 * peak).unwrap_or(n - 1);
    let m = setup.drop.mass;
    let mut v = setup.drop.initial_velocity;
    let mut x = 0.0;
    let mut xi = Vec::with_capacity(stop + 1);
    for i in 0..=stop {
        xi.push(x);
        let a = G - tr.load_lbf[i] / load_scale / m;
        x += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
    }
    let xmax_int = xi.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let xmax_meas = tr.displacement_ft[..=stop]
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let dgain = (xmax_int > 0.0).then(|| xmax_meas / xmax_int);
    let max_shift = ((0.01 / dt) as isize).max(1);
    let mut best = (f64::INFINITY, 0isize);
    for s in -max_shift..=max_shift {
        let (mut e, mut cnt) = (0.0, 0);
        for (i, xv) in xi.iter().enumerate() {
            let j = i as isize + s;
            if j >= 0 && (j as usize) < n {
                let d = tr.displacement_ft[j as usize] / dgain.unwrap_or(1.0) - xv;
                e += d * d;
                cnt += 1;
            }
        }
        if cnt > 0 && e / (cnt as f64) < best.0 {
            best = (e / cnt as f64, s);
        }
    }
    (dgain, Some(best.1 as f64 * dt))
}

/// The audit of one drop: each estimate on the data over the same estimate on its baseline
/// record (which removes the method's own bias). The displacement check uses the load
/// corrected by the test's impulse gain, so that a load calibration error is not read as a
/// displacement one.
pub fn audit_test(id: &str, setup: &Setup, data: Option<&Traces>, model: Option<&Traces>) -> Audit {
    let none = Audit {
        id: id.to_string(),
        load_gain_impulse: None,
        displacement_gain: None,
        lag_s: None,
    };
    let (Some(data), Some(model)) = (data, model) else {
        return none;
    };
    let g = impulse_estimate(data, setup)
        .zip(impulse_estimate(model, setup))
        .map(|(a, b)| a / b);
    let (dd, ld) = displacement_check(data, setup, g.unwrap_or(1.0));
    let (dm, lm) = displacement_check(model, setup, 1.0);
    Audit {
        load_gain_impulse: g,
        displacement_gain: dd.zip(dm).map(|(a, b)| a / b),
        lag_s: ld.zip(lm).map(|(a, b)| a - b),
        ..none
    }
}

/// The audit's per-test readings for one rig candidate, in its parameter (gain - 1 as a log
/// gain, lag in s); None where the audit has no reading.
pub fn audit_readings(audit: &[Audit], k: Candidate) -> Vec<Option<f64>> {
    audit
        .iter()
        .map(|a| match k {
            Candidate::LoadGain => a.load_gain_impulse.filter(|g| *g > 0.0).map(f64::ln),
            Candidate::DisplacementGain => a.displacement_gain.filter(|g| *g > 0.0).map(f64::ln),
            Candidate::ChannelLag => a.lag_s,
            _ => None,
        })
        .collect()
}

/// The rig candidates the audit speaks for.
pub const AUDITED: [Candidate; 3] = [Candidate::LoadGain, Candidate::DisplacementGain, Candidate::ChannelLag];

pub fn summary(audit: &[Audit], k: Candidate, boots: &[Vec<usize>]) -> AuditSummary {
    let r = audit_readings(audit, k);
    let mean_of = |ix: &mut dyn Iterator<Item = usize>| {
        let (s, c) = ix.filter_map(|i| r[i]).fold((0.0, 0usize), |a, v| (a.0 + v, a.1 + 1));
        (c > 0).then(|| s / c as f64)
    };
    let to_param = |v: f64| if k == Candidate::ChannelLag { v } else { v.exp() - 1.0 };
    let tests = r.iter().flatten().count();
    let Some(mean) = mean_of(&mut (0..r.len())) else {
        return AuditSummary {
            candidate: k.id(),
            mean: 0.0,
            interval: (0.0, 0.0),
            tests,
            systematic: false,
        };
    };
    let mut bs: Vec<f64> = boots.iter().filter_map(|ix| mean_of(&mut ix.iter().copied())).collect();
    let interval = (
        to_param(percentile(&mut bs, 0.025)),
        to_param(percentile(&mut bs, 0.975)),
    );
    let floor = if k == Candidate::ChannelLag {
        AUDIT_LAG_FLOOR
    } else {
        AUDIT_GAIN_FLOOR
    };
    let mean = to_param(mean);
    AuditSummary {
        candidate: k.id(),
        mean,
        interval,
        tests,
        systematic: tests >= 3 && mean.abs() >= floor && (interval.0 > 0.0 || interval.1 < 0.0),
    }
}
