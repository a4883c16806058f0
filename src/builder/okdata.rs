//! OKDATA: each drop test's calibration errors from its own physics, and the test's motion
//! reconstructed with them corrected.
//!
//! The sled obeys `x'' = g - F/M` from load rise (`x = 0`, `x' = v0`), whatever the material.
//! With a load channel reading `(1 + e_F) F` and a displacement channel reading `(1 + e_D) x`,
//! both through their galvanometers, the recorded displacement is, exactly,
//!
//! `D = a G_D[v0 t + g t^2/2] - c G_D[II]`, with `a = 1 + e_D`, `c = (1 + e_D) / ((1 + e_F) M)`,
//!
//! where `G_D` is the displacement galvanometer and `II` the recorded load integrated twice with
//! the load galvanometer undone (`II + (2 zeta/w) I + F/w^2`, exact for a second-order channel
//! and benign to noise, since it needs no derivative). That is linear in `a` and `c`: one least
//! squares per test gives both errors, from the impulse (through `c`) and the whole motion,
//! periods and maximum displacement included (through `a`). No material enters.

use crate::builder::lsq;
use crate::campaign::{LoadTrace, Test};
use crate::core::units::G;
use crate::diagnose::measurement::{DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING, LOAD_CHANNEL_HZ, galvanometer};
use crate::diagnose::synth::LVDT_RANGE_FT;
use serde::Serialize;
use std::f64::consts::PI;

/// Time the galvanometers are resolved with when their response is rebuilt (a tenth of the
/// records' 1 ms).
const FILTER_SUBSTEPS: usize = 10;

/// A drop test's motion with its calibration errors corrected: the sled as the load says it moved.
#[derive(Debug, Clone, Serialize)]
pub struct Motion {
    /// s from load rise.
    pub time_s: Vec<f64>,
    /// Load on the sample, lbf, with the load galvanometer's delay removed.
    pub load_lbf: Vec<f64>,
    /// Sled displacement from the zero-strain point, ft (from the load integrated twice).
    pub displacement_ft: Vec<f64>,
    /// Sled velocity, ft/s.
    pub velocity_ftps: Vec<f64>,
}

/// OKDATA's result for one drop.
#[derive(Debug, Clone, Serialize)]
pub struct Calibration {
    pub id: String,
    /// Load channel error, fraction (the recorded load is `1 +` this times the true one).
    pub load_error: f64,
    /// Displacement channel error, fraction.
    pub displacement_error: f64,
    /// RMS of the displacement regression's residual, ft.
    pub residual_ft: f64,
    /// Samples used (the LVDT's clipped ones are left out).
    pub samples: usize,
}

/// Why a drop cannot be calibrated.
#[derive(Debug, Clone, thiserror::Error)]
#[error("drop test \"{id}\": {reason}")]
pub struct OkdataError {
    pub id: String,
    pub reason: String,
}

/// Cumulative trapezoidal integral of `y` on a uniform grid.
fn integrate(y: &[f64], dt: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(y.len());
    let mut s = 0.0;
    out.push(0.0);
    for k in 1..y.len() {
        s += 0.5 * dt * (y[k - 1] + y[k]);
        out.push(s);
    }
    out
}

/// `u` through the displacement galvanometer, resolved at a tenth of the sampling interval.
fn displacement_channel(u: &[f64], dt: f64) -> Vec<f64> {
    let n = FILTER_SUBSTEPS;
    let mut fine = Vec::with_capacity(u.len() * n);
    for k in 0..u.len() {
        if k + 1 < u.len() {
            for j in 0..n {
                fine.push(u[k] + (u[k + 1] - u[k]) * j as f64 / n as f64);
            }
        } else {
            fine.push(u[k]);
        }
    }
    let out = galvanometer(&fine, dt / n as f64, DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING);
    out.into_iter().step_by(n).collect()
}

/// The uniform sampling interval of a trace, or why it has none.
fn uniform_dt(tr: &LoadTrace) -> Result<f64, String> {
    let n = tr.time_s.len();
    if n < 50 {
        return Err(format!("{n} samples; OKDATA needs at least 50"));
    }
    let dt = (tr.time_s[n - 1] - tr.time_s[0]) / (n - 1) as f64;
    let off = tr.time_s.windows(2).any(|w| ((w[1] - w[0]) / dt - 1.0).abs() > 1e-3);
    if off {
        return Err("the trace is not sampled at a uniform interval".into());
    }
    if tr.time_s[0].abs() > 0.5 * dt {
        return Err(format!(
            "the trace starts at {} s, not at load rise (0 s)",
            tr.time_s[0]
        ));
    }
    Ok(dt)
}

/// The load with the reading noise of the first free flight taken out: between the first
/// pulse and the next the line is slack and carries nothing. Integrated twice, that noise would walk the sled away.
fn slack_zeroed(load: &[f64]) -> Vec<f64> {
    let n = load.len();
    let mut out = load.to_vec();
    let (ip, peak) = first_peak(load);
    let Some(end) = (ip..n).find(|&i| load[i] < 0.05 * peak) else {
        return out;
    };
    let back = (end..n).find(|&i| load[i] > 0.1 * peak).unwrap_or(n);
    if back - end < 10 {
        return out;
    }
    // from the first reading below zero to the last: the line is slack there (a true load is
    // never negative), while the small true loads at either end are kept
    let Some(a) = (end..back).find(|&i| load[i] < 0.0) else {
        return out;
    };
    let b = (end..back).rev().find(|&i| load[i] < 0.0).unwrap_or(a);
    for v in &mut out[a..=b] {
        *v = 0.0;
    }
    out
}

fn first_peak(load: &[f64]) -> (usize, f64) {
    load.iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |m, (i, &v)| if v > m.1 { (i, v) } else { m })
}

/// The samples the regression uses: load rise to the end of the first pulse (the load back
/// under 5 % of its peak), then as long again. The load integrated twice carries the reading
/// noise as a random walk that grows as `t^1.5`, so later samples add noise, not information.
fn fit_window(load: &[f64]) -> usize {
    let n = load.len();
    let (ip, peak) = first_peak(load);
    let end = (ip..n).find(|&i| load[i] < 0.05 * peak).unwrap_or(n);
    // the free flight that follows, whose parabola has the known curvature g
    let back = (end..n).find(|&i| load[i] > 0.1 * peak).unwrap_or(n);
    back.max(2 * end).min(n)
}

/// The calibration errors of one drop and its corrected motion. `mass` in slug, `v0` in ft/s.
pub fn calibrate(test: &Test, tr: &LoadTrace, mass: f64, v0: f64) -> Result<(Calibration, Motion), OkdataError> {
    let fail = |reason: String| OkdataError {
        id: test.id.clone(),
        reason,
    };
    let dt = uniform_dt(tr).map_err(fail)?;
    let t = &tr.time_s;
    let w = 2.0 * PI * LOAD_CHANNEL_HZ;
    let tau = 2.0 * GALVANOMETER_DAMPING / w;
    let load = slack_zeroed(&tr.load_lbf);
    let i1 = integrate(&load, dt);
    let i2 = integrate(&i1, dt);
    // the load channel undone on the integrals: G^-1[y] = y + tau y' + y''/w^2
    let ii: Vec<f64> = (0..t.len()).map(|k| i2[k] + tau * i1[k] + load[k] / (w * w)).collect();
    let kin: Vec<f64> = t.iter().map(|&s| v0 * s + 0.5 * G * s * s).collect();
    let gk = displacement_channel(&kin, dt);
    let gii = displacement_channel(&ii, dt);
    let end = fit_window(&tr.load_lbf);
    let usable: Vec<usize> = (0..end)
        .filter(|&k| tr.displacement_ft[k].abs() < 0.98 * LVDT_RANGE_FT)
        .collect();
    let row = |k: usize| [gk[k], -gii[k], tr.displacement_ft[k]];
    let none = || fail("its displacement does not determine the calibration (too few unclipped samples)".into());
    // ordinary least squares, then again on the residual's AR(1) whitened (Cochrane-Orcutt):
    // the reading noise is correlated from sample to sample, and whitening weighs the samples
    // by what each adds
    let mut x = vec![1.0, 1.0 / mass];
    let mut rho = 0.0;
    let (mut rows, mut rhs) = (Vec::new(), Vec::new());
    for pass in 0..2 {
        rows.clear();
        rhs.clear();
        for (i, &k) in usable.iter().enumerate() {
            let r = row(k);
            if pass == 1 && i > 0 && usable[i - 1] + 1 == k {
                let p = row(k - 1);
                rows.push(vec![r[0] - rho * p[0], r[1] - rho * p[1]]);
                rhs.push(r[2] - rho * p[2]);
            } else if pass == 0 {
                rows.push(vec![r[0], r[1]]);
                rhs.push(r[2]);
            }
        }
        x = lsq::solve(&rows, &rhs, None).ok_or_else(none)?;
        if pass == 0 {
            let e: Vec<f64> = usable
                .iter()
                .map(|&k| row(k)[2] - x[0] * gk[k] + x[1] * gii[k])
                .collect();
            let (num, den) = e
                .windows(2)
                .fold((0.0, 0.0), |(n, d), w| (n + w[0] * w[1], d + w[0] * w[0]));
            rho = if den > 0.0 { (num / den).clamp(0.0, 0.99) } else { 0.0 };
        }
    }
    let (a, c) = (x[0], x[1]);
    if !(a > 0.0 && c > 0.0) {
        return Err(fail(format!(
            "the motion does not fit the sled's equation (displacement gain {a:.3}, load term {c:.3e}): \
             check the mass, the drop height and the channels' signs"
        )));
    }
    let load_gain = a / (c * mass);
    let residual = (usable
        .iter()
        .map(|&k| (row(k)[2] - a * gk[k] + c * gii[k]).powi(2))
        .sum::<f64>()
        / usable.len() as f64)
        .sqrt();
    let cal = Calibration {
        id: test.id.clone(),
        load_error: load_gain - 1.0,
        displacement_error: a - 1.0,
        residual_ft: residual,
        samples: usable.len(),
    };
    // the load advanced by the channel's delay, then corrected
    let shift = |k: usize| {
        let s = t[k] + tau;
        let j = ((s / dt).floor() as usize).min(t.len() - 2);
        let f = (s - t[j]) / dt;
        tr.load_lbf[j] + f * (tr.load_lbf[j + 1] - tr.load_lbf[j])
    };
    let motion = Motion {
        time_s: t.clone(),
        load_lbf: (0..t.len()).map(|k| shift(k) / load_gain).collect(),
        displacement_ft: (0..t.len()).map(|k| kin[k] - ii[k] / (load_gain * mass)).collect(),
        velocity_ftps: (0..t.len())
            .map(|k| v0 + G * t[k] - (i1[k] + tau * load[k]) / (load_gain * mass))
            .collect(),
    };
    Ok((cal, motion))
}
