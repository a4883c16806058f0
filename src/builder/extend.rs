//! EXTEND: the loading characteristic `FS(ELO)` from every first loading, creep taken out.
//!
//! On first loading the model's load is the loading spline at `ELO = EL - EC` and nothing else
//! (no decrement while the line lengthens), so each drop's rise from load rise to its first
//! peak is a piece of that curve. The six-knot cubic spline is fitted to all of them by least
//! squares in the truncated-power form `a1 e + a2 e^2 + a3 e^3 + sum b_j (e - k_j)+^3`, which is
//! continuous in value, slope and curvature at every knot by construction, with `FS(0) = 0`.
//! The four interior knots are placed by the fit (coordinate search on the residual); the last
//! knot is the largest strain the data reach, so that the model warns beyond what was tested.

use crate::builder::lsq;
use crate::core::material_check::first_fall;
use crate::core::spline::PiecewiseCubic;
use serde::Serialize;

/// Interior knots keep this fraction of the range from each other.
const MIN_GAP: f64 = 0.05;

/// A cubic spline with knots `k[0] = 0 < ... < k[5]` in truncated-power coefficients.
#[derive(Debug, Clone, Serialize)]
pub struct Spline {
    pub knots: [f64; 6],
    /// `a1, a2, a3, b1..b4`.
    pub coef: [f64; 7],
}

fn basis(e: f64, k: &[f64; 6]) -> [f64; 7] {
    let p = |j: usize| (e - k[j]).max(0.0).powi(3);
    [e, e * e, e * e * e, p(1), p(2), p(3), p(4)]
}

impl Spline {
    pub fn value(&self, e: f64) -> f64 {
        basis(e, &self.knots).iter().zip(&self.coef).map(|(b, c)| b * c).sum()
    }

    pub fn slope(&self, e: f64) -> f64 {
        let c = &self.coef;
        let mut s = c[0] + 2.0 * c[1] * e + 3.0 * c[2] * e * e;
        for j in 1..5 {
            s += 3.0 * c[2 + j] * (e - self.knots[j]).max(0.0).powi(2);
        }
        s
    }

    fn curvature(&self, e: f64) -> f64 {
        let c = &self.coef;
        let mut s = 2.0 * c[1] + 6.0 * c[2] * e;
        for j in 1..5 {
            s += 6.0 * c[2 + j] * (e - self.knots[j]).max(0.0);
        }
        s
    }

    /// The listing's form: ordinates at the knots and `[c1, c2, c3]` per piece.
    pub fn to_piecewise(&self) -> PiecewiseCubic {
        let k = &self.knots;
        let mut coefficients = Vec::new();
        for i in 0..5 {
            let third: f64 = 6.0 * self.coef[2] + (1..=i).map(|j| 6.0 * self.coef[2 + j]).sum::<f64>();
            coefficients.push([self.slope(k[i]), self.curvature(k[i]) / 2.0, third / 6.0]);
        }
        PiecewiseCubic {
            knots: k.to_vec(),
            values: k.iter().map(|&e| self.value(e)).collect(),
            coefficients,
        }
    }
}

/// The fitted spline on `knots`, with the columns in `fixed_zero` held at zero; and its SSE.
fn fit_on(points: &[(f64, f64)], knots: &[f64; 6], fixed_zero: &[usize]) -> Option<(Spline, f64)> {
    let free: Vec<usize> = (0..7).filter(|j| !fixed_zero.contains(j)).collect();
    let rows: Vec<lsq::Row> = points
        .iter()
        .map(|&(e, _)| {
            let b = basis(e, knots);
            lsq::Row::new(free.iter().map(|&j| b[j]))
        })
        .collect();
    let rhs: Vec<f64> = points.iter().map(|p| p.1).collect();
    let x = lsq::solve(&rows, &rhs, None)?;
    let mut coef = [0.0; 7];
    for (i, &j) in free.iter().enumerate() {
        coef[j] = x[i];
    }
    Some((Spline { knots: *knots, coef }, lsq::sse(&rows, &rhs, &x)))
}

/// The least-squares spline on fixed knots, with a non-negative start (a toe that noise would
/// bend below zero gets `a1 = 0`, then `a2 = 0`).
pub fn fit_fixed(points: &[(f64, f64)], knots: &[f64; 6]) -> Option<(Spline, f64)> {
    fit_from_zero(points, knots, &[])
}

/// [`fit_fixed`] with the columns `zero` also held at zero.
fn fit_from_zero(points: &[(f64, f64)], knots: &[f64; 6], zero: &[usize]) -> Option<(Spline, f64)> {
    let mut z = zero.to_vec();
    let (s, e) = fit_on(points, knots, &z)?;
    if s.coef[0] >= 0.0 {
        return Some((s, e));
    }
    z.push(0);
    let (s, e) = fit_on(points, knots, &z)?;
    if s.coef[1] >= 0.0 {
        return Some((s, e));
    }
    z.push(1);
    fit_on(points, knots, &z)
}

/// The spline with its interior knots placed by the fit, over `[0, top]`.
pub fn fit(points: &[(f64, f64)], top: f64) -> Option<Spline> {
    let gap = MIN_GAP * top;
    let mut k = [0.0, 0.2 * top, 0.4 * top, 0.6 * top, 0.8 * top, top];
    // a placement whose curve does not rise over the data is no candidate
    let sse = |k: &[f64; 6]| match fit_fixed(points, k) {
        Some((s, e)) if not_rising(&s, top).is_none() => e,
        _ => f64::INFINITY,
    };
    // `sse` is a pure function of the knots: the current placement's value is kept, and the
    // candidate's is the one the search evaluated at its minimum (the same knots, the same bits)
    let mut k_sse = sse(&k);
    for _ in 0..3 {
        for j in 1..5 {
            let (lo, hi) = (k[j - 1] + gap, k[j + 1] - gap);
            if hi <= lo {
                continue;
            }
            let mut trial = k;
            let (best, best_sse) = lsq::golden_with_value(lo, hi, 1e-4 * top, |x| {
                trial[j] = x;
                sse(&trial)
            });
            let mut cand = k;
            cand[j] = best;
            if best_sse <= k_sse {
                k = cand;
                k_sse = best_sse;
            }
        }
    }
    fit_fixed(points, &k).map(|f| f.0)
}

/// A cubic through the origin with one more knot, placed by the fit, where the slope may
/// change its growth (the toe of a nylon line): four coefficients, for a few points such as a
/// campaign of peaks. `None` if no placement rises over `[0, top]`.
pub fn fit_one_knot(points: &[(f64, f64)], top: f64) -> Option<Spline> {
    let knots_at = |k: f64| {
        let step = (top - k) / 4.0;
        [0.0, k, k + step, k + 2.0 * step, k + 3.0 * step, top]
    };
    let sse = |k: f64| match fit_from_zero(points, &knots_at(k), &[4, 5, 6]) {
        Some((s, e)) if not_rising(&s, top).is_none() => e,
        _ => f64::INFINITY,
    };
    let k = lsq::golden(0.1 * top, 0.9 * top, 1e-4 * top, sse);
    let (s, _) = fit_from_zero(points, &knots_at(k), &[4, 5, 6])?;
    not_rising(&s, top).is_none().then_some(s)
}

/// A single cubic through the origin over `[0, top]` (for few points: a campaign of peaks),
/// in the spline's form with evenly spaced knots and no knot terms; `terms` of 1 to 3.
pub fn fit_cubic(points: &[(f64, f64)], top: f64, terms: usize) -> Option<Spline> {
    let knots = [0.0, 0.2 * top, 0.4 * top, 0.6 * top, 0.8 * top, top];
    let mut zero: Vec<usize> = (terms.clamp(1, 3)..3).collect();
    zero.extend([3, 4, 5, 6]);
    let (s, _) = fit_on(points, &knots, &zero)?;
    if s.coef[0] >= 0.0 || terms == 1 {
        return Some(s);
    }
    zero.push(0);
    fit_on(points, &knots, &zero).map(|f| f.0)
}

/// Where the spline fails to be positive and rising over `(0, top]`, if anywhere: the strain.
/// Its slope on a grid of the range, and the material check's own rule on its pieces (which
/// samples the first piece more finely: a fit that dipped below zero just after the origin,
/// between this grid's points, once passed here and failed the check, `madlot study
/// build-heldout`, warp seed 212).
pub fn not_rising(s: &Spline, top: f64) -> Option<f64> {
    (1..=500)
        .map(|i| top * i as f64 / 500.0)
        .find(|&e| s.value(e) <= 0.0 || s.slope(e) < 0.0)
        .or_else(|| first_fall(&s.to_piecewise()).map(|(e, _, _)| e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spline that falls below zero just after the origin (slope -1 there) and rises past
    /// the first grid point: the grid alone passed it, the material check does not.
    #[test]
    fn a_dip_after_the_origin_is_not_rising() {
        let s = Spline {
            knots: [0.0, 0.017, 0.089, 0.117, 0.216, 0.241],
            coef: [-1.0, 5000.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        };
        let top = s.knots[5];
        let grid = (1..=500)
            .map(|i| top * i as f64 / 500.0)
            .find(|&e| s.value(e) <= 0.0 || s.slope(e) < 0.0);
        assert_eq!(grid, None, "the grid alone sees no dip");
        let e = not_rising(&s, top).expect("the dip");
        assert!(e > 0.0 && s.value(e) <= 0.0, "at {e}: {}", s.value(e));
        assert!(first_fall(&s.to_piecewise()).is_some());
    }

    #[test]
    fn recovers_a_spline_and_writes_joined_pieces() {
        let truth = Spline {
            knots: [0.0, 0.03, 0.07, 0.12, 0.17, 0.22],
            coef: [150.0, -2000.0, 1.5e5, -1e5, 2e4, -3e4, 1e4],
        };
        let points: Vec<(f64, f64)> = (0..400)
            .map(|i| {
                let e = 0.22 * i as f64 / 399.0;
                (e, truth.value(e))
            })
            .collect();
        let (s, sse) = fit_fixed(&points, &truth.knots).unwrap();
        assert!(sse < 1e-12, "{sse}");
        let pc = s.to_piecewise();
        let m = pc.join_mismatch();
        assert!(m.iter().all(|v| *v < 1e-10), "{m:?}");
        for &(e, f) in points.iter().step_by(37) {
            let at = pc.locate(e);
            assert!((pc.eval_piece(at.piece, e) - f).abs() < 1e-9 * (1.0 + f.abs()));
        }
    }
}
