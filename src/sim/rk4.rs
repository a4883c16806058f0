//! The classical fourth-order Runge-Kutta step that every simulation of the model uses (the drop
//! test, the line the FMU steps, the slow tests), with the one rule for the model's history.
//!
//! The model's history (`History`: peaks, phase, cumulative times) is not an integrated state: it
//! is what the last call of the force law left. Which history a stage sees is the policy:
//! - [`HistoryPolicy::PerStep`]: every stage sees the history committed at the last accepted
//!   point, so a step's result does not depend on its own trial stages;
//! - [`HistoryPolicy::Faithful`]: each stage sees the history the previous call left, as the
//!   FORTRAN's COMMON blocks do.

use crate::core::model::{History, HistoryPolicy};

/// One step of `y' = f(t, y, history)` over `d` from `y`, whose first stage `k1` the caller has
/// already evaluated (at the accepted point). `t_mid` and `t_end` are the times of the middle and
/// last stages, computed by the caller as its own clock runs. `f` returns the derivative and the
/// history its call left. Returns the new state and the history for the call at the new point:
/// the last stage's under `Faithful`, the committed one under `PerStep`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn step<const N: usize>(
    y: [f64; N],
    k1: [f64; N],
    d: f64,
    t_mid: f64,
    t_end: f64,
    committed: &History,
    policy: HistoryPolicy,
    mut f: impl FnMut(f64, [f64; N], &History) -> ([f64; N], History),
) -> ([f64; N], History) {
    let mut seen = *committed;
    let mut stage = |t: f64, y: [f64; N]| {
        let (k, after) = f(t, y, &seen);
        if policy == HistoryPolicy::Faithful {
            seen = after;
        }
        k
    };
    let k2 = stage(t_mid, add(y, k1, d / 2.0));
    let k3 = stage(t_mid, add(y, k2, d / 2.0));
    let k4 = stage(t_end, add(y, k3, d));
    let mut out = y;
    for j in 0..N {
        out[j] += d / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    (out, seen)
}

#[inline]
fn add<const N: usize>(y: [f64; N], k: [f64; N], s: f64) -> [f64; N] {
    let mut out = y;
    for j in 0..N {
        out[j] += s * k[j];
    }
    out
}
