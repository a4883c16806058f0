//! The three helper routines of Appendix B, with their exact FORTRAN semantics.
//!
//! Kept literal (branch for branch) because the model's behaviour hinges on their edge cases:
//! `fsw` switches on an exact zero, `rlim` lets NaN through, `tbl2` extrapolates linearly.

/// `FUNCTION FSW(A,B,C,D)`: the arithmetic IF. `B` if `A < 0`, `C` if `A == 0`, `D` if `A > 0`.
///
/// A NaN `A` falls through all three tests of `IF(A) 1,2,3`; CDC FORTRAN gave no defined
/// branch, we take the positive one (`D`). The model never feeds NaN here: inputs are checked.
#[inline]
pub fn fsw(a: f64, b: f64, c: f64, d: f64) -> f64 {
    if a < 0.0 {
        b
    } else if a == 0.0 {
        c
    } else {
        d
    }
}

/// `FUNCTION RLIM(AA,BB,CC)`: `BB` if `AA < BB`, else `CC` if `AA > CC`, else `AA`.
///
/// The listings call it as `RLIM(X, 0, X)` (a lower bound only) and `RLIM(ELOT, 0, ELO)`.
#[inline]
pub fn rlim(aa: f64, bb: f64, cc: f64) -> f64 {
    if aa < bb {
        bb
    } else if aa > cc {
        cc
    } else {
        aa
    }
}

/// What `SUBROUTINE TBL2` reports through `IER`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tbl2Status {
    /// `IER = 0`: `xo` inside the x table (the y test does not reset it, as in the listing).
    Inside,
    /// `IER = 1`: `xo` or `yo` outside its table; the end interval was extrapolated linearly.
    Extrapolated,
    /// `IER = 2`: table too small or not increasing; `ZO` is left untouched (`None` here).
    Degenerate,
}

/// `SUBROUTINE TBL2(X,Y,Z,NX,NY,NDX,XO,YO,ZO,IER)`: double linear interpolation of `z`,
/// stored column by column with leading dimension `ndx` (`z[(j-1)*ndx + i-1]` is Z(I,J)).
///
/// Outside the table the end interval is used, so the result extrapolates linearly in both
/// variables; there is no clamping. Binary search as in the listing: a value equal to an
/// interior abscissa lands in the interval to its right, `xo == x[nx-1]` in the last one.
pub fn tbl2(x: &[f64], y: &[f64], z: &[f64], ndx: usize, xo: f64, yo: f64) -> (Option<f64>, Tbl2Status) {
    let nx = x.len();
    let ny = y.len();
    if nx > ndx || nx < 2 || ny < 2 || z.len() < ndx * (ny - 1) + nx {
        return (None, Tbl2Status::Degenerate);
    }
    let mut status = Tbl2Status::Extrapolated;
    // 1-based indices, as in the listing.
    let i1 = if xo < x[0] {
        1
    } else if xo > x[nx - 1] {
        nx - 1
    } else {
        status = Tbl2Status::Inside;
        bisect(x, xo)
    };
    let j1 = if yo < y[0] {
        status = Tbl2Status::Extrapolated;
        1
    } else if yo > y[ny - 1] {
        status = Tbl2Status::Extrapolated;
        ny - 1
    } else {
        bisect(y, yo)
    };
    let div = (x[i1] - x[i1 - 1]) * (y[j1] - y[j1 - 1]);
    if div <= 0.0 || div.is_nan() {
        return (None, Tbl2Status::Degenerate);
    }
    let i11 = (j1 - 1) * ndx + i1; // 1-based position of Z(I1,J1)
    let i12 = i11 + ndx;
    let x20 = x[i1] - xo;
    let x01 = xo - x[i1 - 1];
    let zz = |k: usize| z[k - 1];
    let zo = ((y[j1] - yo) * (x20 * zz(i11) + x01 * zz(i11 + 1))
        + (yo - y[j1 - 1]) * (x20 * zz(i12) + x01 * zz(i12 + 1)))
        / div;
    (Some(zo), status)
}

/// The listing's bisection: returns the 1-based `I1` with `t[I1-1] <= v` (interior case).
fn bisect(t: &[f64], v: f64) -> usize {
    let mut i1 = 1usize;
    let mut i2 = t.len();
    while i2 - i1 >= 2 {
        let i = (i1 + i2) / 2;
        if v < t[i - 1] {
            i2 = i;
        } else {
            i1 = i;
        }
    }
    i1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fsw_branches_on_sign_and_exact_zero() {
        assert_eq!(fsw(-1.0, 1.0, 2.0, 3.0), 1.0);
        assert_eq!(fsw(0.0, 1.0, 2.0, 3.0), 2.0);
        assert_eq!(fsw(-0.0, 1.0, 2.0, 3.0), 2.0);
        assert_eq!(fsw(1e-300, 1.0, 2.0, 3.0), 3.0);
        assert_eq!(fsw(-1e-300, 1.0, 2.0, 3.0), 1.0);
    }

    #[test]
    fn rlim_bounds() {
        assert_eq!(rlim(-0.5, 0.0, 1.0), 0.0);
        assert_eq!(rlim(0.5, 0.0, 1.0), 0.5);
        assert_eq!(rlim(1.5, 0.0, 1.0), 1.0);
        assert_eq!(rlim(0.0, 0.0, 1.0), 0.0);
        assert_eq!(rlim(1.0, 0.0, 1.0), 1.0);
        // RLIM(X,0,X): lower bound only
        assert_eq!(rlim(7.0, 0.0, 7.0), 7.0);
        assert_eq!(rlim(-7.0, 0.0, -7.0), 0.0);
    }

    // A 3 x 2 table: z(i,j) = 10*i + j, i over x = (0,1,3), j over y = (0,2). Hand-worked.
    fn table() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let x = vec![0.0, 1.0, 3.0];
        let y = vec![0.0, 2.0];
        // column-major: Z(1,1),Z(2,1),Z(3,1),Z(1,2),Z(2,2),Z(3,2)
        let z = vec![11.0, 21.0, 31.0, 12.0, 22.0, 32.0];
        (x, y, z)
    }

    #[test]
    fn tbl2_inside_on_and_beyond() {
        let (x, y, z) = table();
        // On a grid point.
        assert_eq!(tbl2(&x, &y, &z, 3, 1.0, 0.0), (Some(21.0), Tbl2Status::Inside));
        // Inside: x=2 is halfway between 21 and 31 along x; y=1 halfway between columns.
        // z = 0.5*(26) + 0.5*(27) = 26.5
        assert_eq!(tbl2(&x, &y, &z, 3, 2.0, 1.0), (Some(26.5), Tbl2Status::Inside));
        // Last abscissa exactly: stays inside, last interval.
        assert_eq!(tbl2(&x, &y, &z, 3, 3.0, 2.0), (Some(32.0), Tbl2Status::Inside));
        // Beyond x: linear extrapolation of the last interval: x=5 -> 31 + (5-3)*5 = 41.
        assert_eq!(tbl2(&x, &y, &z, 3, 5.0, 0.0), (Some(41.0), Tbl2Status::Extrapolated));
        // Below x: first interval extrapolated: x=-1 -> 11 - 10 = 1.
        assert_eq!(tbl2(&x, &y, &z, 3, -1.0, 0.0), (Some(1.0), Tbl2Status::Extrapolated));
        // Beyond y: y=4 -> z(1,.) = 11 + 4*0.5 = 13.
        assert_eq!(tbl2(&x, &y, &z, 3, 0.0, 4.0), (Some(13.0), Tbl2Status::Extrapolated));
        // Below y: y=-2 -> 11 - 1 = 10.
        assert_eq!(tbl2(&x, &y, &z, 3, 0.0, -2.0), (Some(10.0), Tbl2Status::Extrapolated));
    }

    #[test]
    fn tbl2_degenerate_tables() {
        let (x, y, z) = table();
        // NX > NDX
        assert_eq!(tbl2(&x, &y, &z, 2, 1.0, 1.0).1, Tbl2Status::Degenerate);
        // repeated abscissae give DIV = 0
        let xr = vec![0.0, 0.0, 3.0];
        assert_eq!(tbl2(&xr, &y, &z, 3, -1.0, 1.0), (None, Tbl2Status::Degenerate));
    }

    #[test]
    fn tbl2_leading_dimension_larger_than_nx() {
        // NDX=4 with NX=3: column stride 4, the 4th row is padding that must never be read.
        let x = vec![0.0, 1.0, 3.0];
        let y = vec![0.0, 2.0];
        let z = vec![11.0, 21.0, 31.0, f64::NAN, 12.0, 22.0, 32.0, f64::NAN];
        assert_eq!(tbl2(&x, &y, &z, 4, 2.0, 1.0).0, Some(26.5));
    }
}
