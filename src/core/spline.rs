//! Piecewise cubics as the listings store them: knots `A`, ordinates `O`, coefficients `C(5,3)`.

use serde::{Deserialize, Serialize};

/// `f(v) = O(I) + C(I,1) D + C(I,2) D^2 + C(I,3) D^3` with `D = v - A(I)` on piece `I`.
///
/// The JSON holds one `[c1, c2, c3]` row per piece; the FORTRAN `DATA C/.../` statement lists
/// the same numbers column by column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PiecewiseCubic {
    pub knots: Vec<f64>,
    pub values: Vec<f64>,
    pub coefficients: Vec<[f64; 3]>,
}

/// Where a value fell in the knot sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Located {
    /// 0-based piece index.
    pub piece: usize,
    /// `false` when no piece holds the value and the last one is extrapolated (the listing's
    /// `ELO EXCEEDS MODEL RANGE` case; also NaN).
    pub in_range: bool,
}

impl PiecewiseCubic {
    /// The listing's `DO 1 I=1,5 / IF(A(I).LE.V.AND.V.LT.A(I+1)) GO TO 10`, falling back to the
    /// last piece. A value at the last knot is therefore "out of range", as in the FORTRAN.
    #[inline]
    pub fn locate(&self, v: f64) -> Located {
        // The listings' five pieces as a fixed loop, which the compiler unrolls: one branch per
        // knot, each steady while the strain stays in its piece (the loop's one branch is not)
        if let (Ok(knots), 5) = (<&[f64; 6]>::try_from(self.knots.as_slice()), self.coefficients.len()) {
            return locate_in(knots.as_slice(), v);
        }
        locate_in(&self.knots[..self.coefficients.len() + 1], v)
    }

    /// The cubic part `((C3*D+C2)*D+C1)*D` in the listing's Horner order, plus `O(I)`.
    #[inline]
    pub fn eval_piece(&self, piece: usize, v: f64) -> f64 {
        let [c1, c2, c3] = self.coefficients[piece];
        let d = v - self.knots[piece];
        ((c3 * d + c2) * d + c1) * d + self.values[piece]
    }

    /// The curve at `v` above its value at the first knot, in the piece that holds `v` (the last
    /// one, extended, beyond the knots): `FS(v) - EXO(1)`, the load the model's first loading
    /// follows.
    #[inline]
    pub fn above_origin(&self, v: f64) -> f64 {
        self.eval_piece(self.locate(v).piece, v) - self.values[0]
    }

    /// Value, slope and second derivative at the right end of `piece` (for the join checks).
    pub fn right_end(&self, piece: usize) -> [f64; 3] {
        let [c1, c2, c3] = self.coefficients[piece];
        let h = self.knots[piece + 1] - self.knots[piece];
        [
            self.values[piece] + c1 * h + c2 * h * h + c3 * h * h * h,
            c1 + 2.0 * c2 * h + 3.0 * c3 * h * h,
            2.0 * c2 + 6.0 * c3 * h,
        ]
    }

    /// Value, slope and second derivative at the left end of `piece`.
    pub fn left_end(&self, piece: usize) -> [f64; 3] {
        let [c1, c2, _] = self.coefficients[piece];
        [self.values[piece], c1, 2.0 * c2]
    }

    /// Largest mismatch of value, slope and curvature over the interior knots, each relative to
    /// that quantity's scale on the curve (max |ordinate|, max |c1|, max |2 c2|).
    pub fn join_mismatch(&self) -> [f64; 3] {
        let scale = [
            self.values.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            self.coefficients.iter().fold(0.0f64, |m, c| m.max(c[0].abs())),
            self.coefficients.iter().fold(0.0f64, |m, c| m.max((2.0 * c[1]).abs())),
        ];
        let mut worst = [0.0f64; 3];
        for i in 0..self.coefficients.len() - 1 {
            let r = self.right_end(i);
            let l = self.left_end(i + 1);
            for k in 0..3 {
                worst[k] = worst[k].max((r[k] - l[k]).abs() / scale[k]);
            }
        }
        worst
    }
}

/// [`PiecewiseCubic::locate`] over `knots` (one more than the pieces).
#[inline(always)]
fn locate_in(knots: &[f64], v: f64) -> Located {
    let n = knots.len() - 1;
    for i in 0..n {
        if knots[i] <= v && v < knots[i + 1] {
            return Located {
                piece: i,
                in_range: true,
            };
        }
    }
    Located {
        piece: n - 1,
        in_range: false,
    }
}
