//! Small dense least squares and a one-dimensional minimizer: the numerical tools of the chain.

use nalgebra::{DMatrix, DVector};

/// The least-squares solution of `rows * x = rhs` (each row one observation, optionally
/// weighted), by SVD of the column-scaled system, so that badly scaled bases (powers of a strain)
/// stay well conditioned. `None` if the system has fewer observations than unknowns or is
/// rank-deficient.
/// A row is any slice of the unknowns' coefficients: a `Vec` or, where a fit is repeated many
/// times, a [`Row`] on the stack.
pub fn solve<R: AsRef<[f64]>>(rows: &[R], rhs: &[f64], weights: Option<&[f64]>) -> Option<Vec<f64>> {
    let n = rows.len();
    let p = rows.first()?.as_ref().len();
    if n < p || p == 0 {
        return None;
    }
    let w = |i: usize| weights.map_or(1.0, |w| w[i].sqrt());
    let mut scale = vec![0.0f64; p];
    for r in rows {
        let r = r.as_ref();
        for j in 0..p {
            scale[j] = scale[j].max(r[j].abs());
        }
    }
    if scale.iter().any(|s| *s == 0.0 || !s.is_finite()) {
        return None;
    }
    let a = DMatrix::from_fn(n, p, |i, j| w(i) * rows[i].as_ref()[j] / scale[j]);
    let b = DVector::from_fn(n, |i, _| w(i) * rhs[i]);
    let svd = a.svd(true, true);
    let smax = svd.singular_values.max();
    if smax == 0.0 || svd.singular_values.min() < 1e-12 * smax {
        return None;
    }
    let x = svd.solve(&b, 1e-14 * smax).ok()?;
    let out: Vec<f64> = (0..p).map(|j| x[j] / scale[j]).collect();
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Sum of squared residuals of `x` on the system.
pub fn sse<R: AsRef<[f64]>>(rows: &[R], rhs: &[f64], x: &[f64]) -> f64 {
    rows.iter()
        .zip(rhs)
        .map(|(r, y)| {
            let f: f64 = r.as_ref().iter().zip(x).map(|(a, b)| a * b).sum();
            (y - f).powi(2)
        })
        .sum()
}

/// A row of at most [`Row::MAX`] coefficients without a heap allocation of its own: the
/// knot search of EXTEND fits some 250 splines to every first-loading sample per search.
#[derive(Clone, Copy)]
pub struct Row {
    values: [f64; Row::MAX],
    len: usize,
}

impl Row {
    pub const MAX: usize = 8;

    /// The row of `values` (at most [`Row::MAX`] of them).
    pub fn new(values: impl IntoIterator<Item = f64>) -> Row {
        let mut row = Row {
            values: [0.0; Row::MAX],
            len: 0,
        };
        for v in values {
            row.values[row.len] = v;
            row.len += 1;
        }
        row
    }
}

impl AsRef<[f64]> for Row {
    fn as_ref(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

/// Golden-section search for the minimum of `f` on `[lo, hi]` (f unimodal there), to a bracket
/// of `tol`.
pub fn golden(lo: f64, hi: f64, tol: f64, f: impl FnMut(f64) -> f64) -> f64 {
    golden_with_value(lo, hi, tol, f).0
}

/// [`golden`] and the value of `f` at the point it returns (already evaluated there).
pub fn golden_with_value(mut lo: f64, mut hi: f64, tol: f64, mut f: impl FnMut(f64) -> f64) -> (f64, f64) {
    let r = (5.0f64.sqrt() - 1.0) / 2.0;
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while hi - lo > tol {
        if f1 <= f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - r * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + r * (hi - lo);
            f2 = f(x2);
        }
    }
    if f1 <= f2 { (x1, f1) } else { (x2, f2) }
}

/// The `p`-quantile of `v` (sorted in place), by linear interpolation.
pub fn quantile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let x = p * (v.len() - 1) as f64;
    let i = x.floor() as usize;
    let j = (i + 1).min(v.len() - 1);
    v[i] + (x - i as f64) * (v[j] - v[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_cubic_and_a_minimum() {
        let xs: Vec<f64> = (0..50).map(|i| i as f64 * 0.004).collect();
        let rows: Vec<Vec<f64>> = xs.iter().map(|&x| vec![x, x * x, x * x * x]).collect();
        let rhs: Vec<f64> = xs
            .iter()
            .map(|&x| 120.0 * x - 3000.0 * x * x + 2e5 * x * x * x)
            .collect();
        let c = solve(&rows, &rhs, None).unwrap();
        assert!((c[0] - 120.0).abs() < 1e-6 && (c[2] - 2e5).abs() < 1e-3, "{c:?}");
        assert!(sse(&rows, &rhs, &c) < 1e-12);
        let m = golden(0.0, 3.0, 1e-9, |x| (x - 1.234).powi(2));
        assert!((m - 1.234).abs() < 1e-8);
        assert!(solve(&rows[..2], &rhs[..2], None).is_none(), "fewer rows than unknowns");
        assert_eq!(quantile(&mut [3.0, 1.0, 2.0], 0.5), 2.0);
    }

    /// The stack rows give the heap rows' solution and SSE to the bit, and the search's value
    /// is the function's at the point it returns: the exactness EXTEND's knot search relies on.
    #[test]
    fn stack_rows_and_the_searched_value_are_exact() {
        let xs: Vec<f64> = (0..200).map(|i| i as f64 * 0.0011).collect();
        let heap: Vec<Vec<f64>> = xs
            .iter()
            .map(|&x| vec![x, x * x, (x - 0.07).max(0.0).powi(3)])
            .collect();
        let stack: Vec<Row> = heap.iter().map(|r| Row::new(r.iter().copied())).collect();
        let rhs: Vec<f64> = xs
            .iter()
            .map(|&x| 90.0 * x + 4000.0 * x * x + (7.0 * x).sin())
            .collect();
        let (a, b) = (solve(&heap, &rhs, None).unwrap(), solve(&stack, &rhs, None).unwrap());
        assert_eq!(
            a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(sse(&heap, &rhs, &a).to_bits(), sse(&stack, &rhs, &b).to_bits());
        let f = |x: f64| (x - 0.3).powi(2) + (5.0 * x).cos();
        let (x, fx) = golden_with_value(0.0, 2.0, 1e-6, f);
        assert_eq!(fx.to_bits(), f(x).to_bits());
        assert_eq!(x.to_bits(), golden(0.0, 2.0, 1e-6, f).to_bits());
    }
}
