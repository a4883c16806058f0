//! The classical fourth-order Runge-Kutta step that every simulation of the model uses (the drop
//! test, the line the FMU steps, the slow tests, the parachute), with the one rule for the
//! model's history.
//!
//! [`rk4`] is the plain step of `y' = f(t, y)`, for systems without history (the parachute's
//! bodies); [`rk4_from`] is the same step when the caller already has the first stage. [`step`]
//! is [`rk4_from`] with the model's history threaded through the stages: the same arithmetic in
//! the same order, so the drop test and the line give the same bits as before the split.
//!
//! The model's history (`History`: peaks, phase, cumulative times) is not an integrated state: it
//! is what the last call of the force law left. Which history a stage sees is the policy:
//! - [`HistoryPolicy::PerStep`]: every stage sees the history committed at the last accepted
//!   point, so a step's result does not depend on its own trial stages;
//! - [`HistoryPolicy::Faithful`]: each stage sees the history the previous call left, as the
//!   FORTRAN's COMMON blocks do.

use crate::core::model::{History, HistoryPolicy};

/// One classical RK4 step of `y' = f(t, y)` from `(t, y)` over `h`: stages at `t`, `t + h/2`
/// (twice) and `t + h`.
#[inline]
pub fn rk4<const N: usize>(t: f64, y: [f64; N], h: f64, mut f: impl FnMut(f64, [f64; N]) -> [f64; N]) -> [f64; N] {
    let k1 = f(t, y);
    rk4_from(y, k1, h, t + h / 2.0, t + h, f)
}

/// The RK4 step of `y' = f(t, y)` over `d` from `y` whose first stage `k1` the caller has already
/// evaluated; `t_mid` and `t_end` are the times of the middle and last stages, as the caller's
/// clock gives them.
#[inline]
pub fn rk4_from<const N: usize>(
    y: [f64; N],
    k1: [f64; N],
    d: f64,
    t_mid: f64,
    t_end: f64,
    mut f: impl FnMut(f64, [f64; N]) -> [f64; N],
) -> [f64; N] {
    let k2 = f(t_mid, add(y, k1, d / 2.0));
    let k3 = f(t_mid, add(y, k2, d / 2.0));
    let k4 = f(t_end, add(y, k3, d));
    let mut out = y;
    for j in 0..N {
        out[j] += d / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    out
}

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
    let out = rk4_from(y, k1, d, t_mid, t_end, |t, y| {
        let (k, after) = f(t, y, &seen);
        if policy == HistoryPolicy::Faithful {
            seen = after;
        }
        k
    });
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_exact_on_a_cubic() {
        // y' = 3 t^2: RK4 integrates polynomials up to degree 3 in t exactly (Simpson's rule)
        let [y] = rk4(1.0, [1.0], 0.5, |t, _| [3.0 * t * t]);
        assert!((y - 1.5f64.powi(3)).abs() < 1e-15, "{y}");
    }

    #[test]
    fn rk4_matches_the_exponential_to_fifth_order() {
        // y' = y over h: one step is the Taylor series to h^4, the error h^5/120
        let h = 0.1;
        let [y] = rk4(0.0, [1.0], h, |_, [y]| [y]);
        let taylor = 1.0 + h + h * h / 2.0 + h.powi(3) / 6.0 + h.powi(4) / 24.0;
        assert!((y - taylor).abs() < 1e-15, "{y} vs {taylor}");
    }
}
