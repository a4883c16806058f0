//! EXTEND: the loading characteristic `FS(ELO)` from every first loading, creep taken out.
//!
//! On first loading the model's load is the loading spline at `ELO = EL - EC` and nothing else
//! (no decrement while the line lengthens), so each drop's rise from load rise to its first
//! peak is a piece of that curve. The six-knot cubic spline is fitted to all of them by least
//! squares in the truncated-power form `a1 e + a2 e^2 + a3 e^3 + sum b_j (e - k_j)+^3`, which is
//! continuous in value, slope and curvature at every knot by construction, with `FS(0) = 0`.
//! The four interior knots are placed by the fit (a coordinate search on the residual from the
//! best placements on a grid); the last knot is the largest strain the data reach, so that the
//! model warns beyond what was tested.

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

/// [`fit_on`] by the column-scaled normal equations, several times faster than its SVD: the
/// knot search solves some five hundred of them per fit. The scaled basis's condition is some
/// 1e3 to 1e4, so the solution's relative error is some 1e-8, and the SSE, computed from the
/// residuals and first-order insensitive to it, moves by far less than between the search's
/// candidates.
fn fit_on_fast(points: &[(f64, f64)], knots: &[f64; 6], fixed_zero: &[usize]) -> Option<(Spline, f64)> {
    const N: usize = 7;
    let mut free = [0usize; N];
    let mut p = 0;
    for j in (0..N).filter(|j| !fixed_zero.contains(j)) {
        free[p] = j;
        p += 1;
    }
    if points.len() < p || p == 0 {
        return None;
    }
    let mut ata = [[0.0f64; N]; N];
    let mut aty = [0.0f64; N];
    let mut scale = [0.0f64; N];
    for &(e, y) in points {
        let b = basis(e, knots);
        let mut r = [0.0; N];
        for i in 0..p {
            r[i] = b[free[i]];
            scale[i] = scale[i].max(r[i].abs());
        }
        for i in 0..p {
            aty[i] += r[i] * y;
            for j in 0..=i {
                ata[i][j] += r[i] * r[j];
            }
        }
    }
    if scale[..p].iter().any(|s| *s == 0.0 || !s.is_finite()) {
        return None;
    }
    // scaled, then Cholesky (lower) in place
    for i in 0..p {
        aty[i] /= scale[i];
        for j in 0..=i {
            ata[i][j] /= scale[i] * scale[j];
        }
    }
    let mut diag = [0.0f64; N];
    for i in 0..p {
        for j in 0..=i {
            let mut v = ata[i][j];
            for k in 0..j {
                v -= ata[i][k] * ata[j][k];
            }
            if i == j {
                if v.is_nan() || v <= 0.0 {
                    return None;
                }
                ata[i][i] = v.sqrt();
                diag[i] = ata[i][i];
            } else {
                ata[i][j] = v / ata[j][j];
            }
        }
    }
    let (dmin, dmax) = diag[..p]
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    if dmin.is_nan() || dmin <= 1e-7 * dmax {
        return None;
    }
    let mut x = aty;
    for i in 0..p {
        for k in 0..i {
            x[i] -= ata[i][k] * x[k];
        }
        x[i] /= ata[i][i];
    }
    for i in (0..p).rev() {
        for k in i + 1..p {
            x[i] -= ata[k][i] * x[k];
        }
        x[i] /= ata[i][i];
    }
    let mut coef = [0.0; N];
    for i in 0..p {
        coef[free[i]] = x[i] / scale[i];
    }
    if !coef.iter().all(|c| c.is_finite()) {
        return None;
    }
    let s = Spline { knots: *knots, coef };
    let sse = points.iter().map(|&(e, y)| (y - s.value(e)).powi(2)).sum();
    Some((s, sse))
}

/// The least-squares spline on fixed knots, with a non-negative start (a toe that noise would
/// bend below zero gets `a1 = 0`, then `a2 = 0`).
pub fn fit_fixed(points: &[(f64, f64)], knots: &[f64; 6]) -> Option<(Spline, f64)> {
    fit_from_zero(points, knots, &[])
}

/// [`fit_fixed`] with the columns `zero` also held at zero.
fn fit_from_zero(points: &[(f64, f64)], knots: &[f64; 6], zero: &[usize]) -> Option<(Spline, f64)> {
    from_zero_with(points, knots, zero, fit_on)
}

type Solver = fn(&[(f64, f64)], &[f64; 6], &[usize]) -> Option<(Spline, f64)>;

/// The non-negative start of [`fit_fixed`] with `solve` for each least squares.
fn from_zero_with(points: &[(f64, f64)], knots: &[f64; 6], zero: &[usize], solve: Solver) -> Option<(Spline, f64)> {
    let mut z = zero.to_vec();
    let (s, e) = solve(points, knots, &z)?;
    if s.coef[0] >= 0.0 {
        return Some((s, e));
    }
    z.push(0);
    let (s, e) = solve(points, knots, &z)?;
    if s.coef[1] >= 0.0 {
        return Some((s, e));
    }
    z.push(1);
    solve(points, knots, &z)
}

/// The spline with its interior knots placed by the fit, over `[0, top]`. The residual has
/// several valleys in the knots, so the coordinate search starts from the best [`STARTS`] of
/// every placement on the range's tenths; or, with `from` (a bootstrap resample of a campaign
/// whose knots are `from`), from those knots alone, scaled to this range.
pub fn fit(points: &[(f64, f64)], top: f64, from: Option<&[f64; 6]>) -> Option<Spline> {
    // a placement whose curve does not rise over the data is no candidate; the search's
    // spline is the one returned, since the best placement's curve is often just level at the
    // top, where a second solver's last digits could tip it over
    let spline = |k: &[f64; 6]| match from_zero_with(points, k, &[], fit_on_fast) {
        Some((s, e)) if not_rising(&s, top).is_none() => Some((s, e)),
        _ => None,
    };
    let sse = |k: &[f64; 6]| spline(k).map_or(f64::INFINITY, |f| f.1);
    let best = |k: [f64; 6]| spline(&search_from(top, k, sse(&k), &sse).0).map(|f| f.0);
    if let Some(f) = from {
        let k = f.map(|x| x / f[5] * top);
        if sse(&k).is_finite() {
            return best(k);
        }
    }
    let tenth = |i: usize| top * i as f64 / GRID as f64;
    let mut grid: Vec<([f64; 6], f64)> = Vec::new();
    for a in 1..GRID {
        for b in a + 1..GRID {
            for c in b + 1..GRID {
                for d in c + 1..GRID {
                    let k = [0.0, tenth(a), tenth(b), tenth(c), tenth(d), top];
                    grid.push((k, sse(&k)));
                }
            }
        }
    }
    grid.sort_by(|x, y| x.1.total_cmp(&y.1));
    grid.iter()
        .take(STARTS)
        .filter(|g| g.1.is_finite())
        .map(|g| search_from(top, g.0, g.1, &sse))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .and_then(|(k, _)| spline(&k).map(|f| f.0))
}

/// Placements tried before the search: every four of the range's tenths (126 of them).
const GRID: usize = 10;
/// The search starts from the best few of them. From evenly spaced knots alone it settled, on
/// the cord's round trips, in valleys with the curve 2 to 5 % off the true one near the toe
/// (docs/build-material.md, "EXTEND's knots"); eight starts did no better held out.
const STARTS: usize = 3;

/// The coordinate search on the knots from `k` (whose SSE is `k_sse`): the knots and their SSE.
fn search_from(top: f64, mut k: [f64; 6], mut k_sse: f64, sse: &dyn Fn(&[f64; 6]) -> f64) -> ([f64; 6], f64) {
    let gap = MIN_GAP * top;
    // `sse` is a pure function of the knots: the current placement's value is kept, and the
    // candidate's is the one the search evaluated at its minimum (the same knots, the same bits)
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
    (k, k_sse)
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
    // the common case first: a slope that is nowhere negative (each piece's quadratic at its
    // ends and its vertex) and a positive start pass both rules below
    let first = (top / 500.0).min(s.knots[1] / 200.0);
    if slope_never_negative(s, top) && s.value(first) > 0.0 {
        return None;
    }
    (1..=500)
        .map(|i| top * i as f64 / 500.0)
        .find(|&e| s.value(e) <= 0.0 || s.slope(e) < 0.0)
        .or_else(|| first_fall(&s.to_piecewise()).map(|(e, _, _)| e))
}

/// The slope is nowhere negative on `[0, top]`: on each piece it is a quadratic, whose least
/// value is at an end or at its vertex.
fn slope_never_negative(s: &Spline, top: f64) -> bool {
    // the pieces below `top`, cut there, and the last one's extension to a `top` beyond the
    // knots (no allocation: the knot search asks this of every candidate)
    let k = &s.knots;
    let pieces = (0..5).map(|i| (k[i], k[i + 1].min(top))).filter(|p| p.0 < top);
    pieces.chain((top > k[5]).then_some((k[5], top))).all(|(a, b)| {
        // the slope on (a, b) as `sm + p u + q u^2`, u from -1 to 1, from its ends and middle
        let (sa, sm, sb) = (s.slope(a), s.slope(0.5 * (a + b)), s.slope(b));
        let (p, q) = (0.5 * (sb - sa), 0.5 * (sa + sb) - sm);
        let vertex = if q > 0.0 && p.abs() < 2.0 * q {
            sm - p * p / (4.0 * q)
        } else {
            f64::INFINITY
        };
        sa.min(sb).min(vertex) >= 0.0
    })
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

    /// Points of the report's cord loading curve over its own range, with a deterministic
    /// reading error of some 0.3 % of its top load.
    fn cord_points() -> (Vec<(f64, f64)>, f64) {
        let m = crate::core::material::Material::builtin("cord").unwrap();
        let c = &m.loading;
        let top = c.knots[5];
        let noise = |i: usize| 0.75 * ((i as f64 * 12.9898).sin() * 43758.5453).fract();
        let points = (1..=600)
            .map(|i| {
                let e = top * i as f64 / 600.0;
                (e, c.above_origin(e) + noise(i))
            })
            .collect();
        (points, top)
    }

    /// The normal equations agree with the SVD: the same curve to 1e-7 of its top load and the
    /// same residual, on the cord's points and several placements.
    #[test]
    fn the_fast_least_squares_is_the_svds() {
        let (points, top) = cord_points();
        for inner in [[0.2, 0.4, 0.6, 0.8], [0.1, 0.2, 0.7, 0.9], [0.05, 0.1, 0.15, 0.95]] {
            let k = [0.0, inner[0] * top, inner[1] * top, inner[2] * top, inner[3] * top, top];
            for zero in [&[][..], &[0], &[0, 1]] {
                let (a, ea) = fit_on(&points, &k, zero).unwrap();
                let (b, eb) = fit_on_fast(&points, &k, zero).unwrap();
                let scale = a.value(top).abs();
                for &(e, _) in points.iter().step_by(7) {
                    assert!(
                        (a.value(e) - b.value(e)).abs() < 1e-7 * scale,
                        "{inner:?} {zero:?} at {e}"
                    );
                }
                assert!((ea - eb).abs() < 1e-9 * ea, "{inner:?} {zero:?}: {ea} against {eb}");
            }
        }
    }

    /// From evenly spaced knots the coordinate search settles in a valley of the residual three
    /// times the reading error's; from the grid's best starts it reaches the true curve's.
    #[test]
    fn the_knot_search_starts_from_the_grids_best() {
        let (points, top) = cord_points();
        let sse = |k: &[f64; 6]| match from_zero_with(&points, k, &[], fit_on_fast) {
            Some((s, e)) if not_rising(&s, top).is_none() => e,
            _ => f64::INFINITY,
        };
        let even = [0.0, 0.2 * top, 0.4 * top, 0.6 * top, 0.8 * top, top];
        let (_, from_even) = search_from(top, even, sse(&even), &sse);
        let s = fit(&points, top, None).unwrap();
        let best = sse(&s.knots);
        // the true curve's own residual: the reading error's
        let m = crate::core::material::Material::builtin("cord").unwrap();
        let c = &m.loading;
        let truth: f64 = points.iter().map(|&(e, y)| (y - c.above_origin(e)).powi(2)).sum();
        assert!(
            best < 1.02 * truth,
            "the fit's residual {best} against the truth's {truth}"
        );
        assert!(
            from_even > 2.0 * truth,
            "from even knots {from_even}: no longer a shallower valley"
        );
    }

    /// The quadratic test of the slope agrees with a fine grid on splines that dip a little.
    #[test]
    fn the_slope_test_sees_what_a_fine_grid_sees() {
        let (points, top) = cord_points();
        let mut seen = (0, 0);
        for a in 1..8 {
            for d in a + 1..10 {
                let k = [
                    0.0,
                    0.1 * a as f64 * top,
                    (0.1 * a as f64 + 0.05) * top,
                    0.1 * d as f64 * top,
                    (0.1 * d as f64 + 0.05).min(0.97) * top,
                    top,
                ];
                let Some((s, _)) = fit_on(&points, &k, &[]) else {
                    continue;
                };
                let grid = (0..=20000).all(|i| s.slope(top * i as f64 / 20000.0) >= 0.0);
                assert_eq!(slope_never_negative(&s, top), grid, "knots {k:?}");
                seen.0 += grid as usize;
                seen.1 += !grid as usize;
            }
        }
        assert!(seen.0 > 0 && seen.1 > 0, "both kinds among the splines: {seen:?}");
    }
}
