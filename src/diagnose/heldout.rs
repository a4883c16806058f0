//! Held-out judgement of shared parameters: per-test quadratic forms with the per-test
//! calibration nuisances profiled out, leave-one-condition-out fits, and bootstrap gains.
//!
//! A test's scaled residual r (data minus model) and the signatures J (feature change per unit
//! of each shared parameter) give, with the nuisances profiled out, the cost
//! `(r - J d)' M (r - J d) = c - 2 d'b + d'A d`, M = W - W N (N'W N + P)^-1 N'W, where N holds
//! how the per-test load and displacement gains move the features and P their prior.

use crate::diagnose::features::Features;

/// Prior standard deviation of the per-test calibration gains (log), from Table 3's spread.
pub const NUISANCE_PRIOR: f64 = 0.04;

/// The profiled quadratic form of one test in `p` shared parameters.
#[derive(Debug, Clone, Default)]
pub struct Form {
    /// p x p, row-major.
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: f64,
    /// Features both data and model have.
    pub used: usize,
}

impl Form {
    pub fn p(&self) -> usize {
        self.b.len()
    }

    /// The cost at the parameter step `d` (from the point the form was taken at).
    pub fn at(&self, d: &[f64]) -> f64 {
        let p = self.p();
        let mut v = self.c;
        for i in 0..p {
            v -= 2.0 * d[i] * self.b[i];
            for j in 0..p {
                v += d[i] * self.a[i * p + j] * d[j];
            }
        }
        v
    }

    fn zero(p: usize) -> Form {
        Form {
            a: vec![0.0; p * p],
            b: vec![0.0; p],
            c: 0.0,
            used: 0,
        }
    }

    fn add(&mut self, o: &Form) {
        self.a.iter_mut().zip(&o.a).for_each(|(x, y)| *x += y);
        self.b.iter_mut().zip(&o.b).for_each(|(x, y)| *x += y);
        self.c += o.c;
        self.used += o.used;
    }

    fn sub(&mut self, o: &Form) {
        self.a.iter_mut().zip(&o.a).for_each(|(x, y)| *x -= y);
        self.b.iter_mut().zip(&o.b).for_each(|(x, y)| *x -= y);
        self.c -= o.c;
        self.used -= o.used;
    }
}

/// The sum of the forms of the tests in `idx`.
pub fn total(forms: &[Form], idx: &mut dyn Iterator<Item = usize>) -> Form {
    let mut s = Form::zero(forms.first().map_or(0, Form::p));
    for i in idx {
        s.add(&forms[i]);
    }
    s
}

/// Feature change per unit of a parameter, from two simulations `step` apart.
pub fn signature(m0: &Features, m1: &Features, step: f64) -> Vec<f64> {
    let mut s = vec![0.0; m0.values.len()];
    for k in 0..s.len() {
        if let (Some(a), Some(b)) = (m0.values[k], m1.values[k]) {
            s[k] = (b - a) / step;
        }
    }
    s
}

/// The profiled form of one test for the signatures `sigs` (none: just the cost).
pub fn profiled(data: &Features, model: &Features, sigs: &[Vec<f64>]) -> Form {
    let Scaled { idx, r, n_m } = scaled(data, model);
    let scales = data.kind.scales();
    let js: Vec<Vec<f64>> = sigs
        .iter()
        .map(|s| idx.iter().map(|&k| s[k] / scales[k]).collect())
        .collect();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    let mr = project(&n_m, &r);
    let mjs: Vec<Vec<f64>> = js.iter().map(|j| project(&n_m, j)).collect();
    let p = sigs.len();
    let mut f = Form::zero(p);
    f.c = dot(&r, &mr);
    f.used = idx.len();
    for i in 0..p {
        f.b[i] = dot(&js[i], &mr);
        for j in 0..p {
            f.a[i * p + j] = dot(&js[i], &mjs[j]);
        }
    }
    f
}

/// The least-squares step of a summed form, each component kept within `[lo, hi]`. With two
/// parameters, a component pinned at its bound is held there and the other refitted.
pub fn fit(f: &Form, lo: &[f64], hi: &[f64]) -> Vec<f64> {
    let p = f.p();
    let solve1 = |a: f64, b: f64, i: usize| if a > 0.0 { (b / a).clamp(lo[i], hi[i]) } else { 0.0 };
    match p {
        0 => Vec::new(),
        1 => vec![solve1(f.a[0], f.b[0], 0)],
        2 => {
            let (a, b) = (&f.a, &f.b);
            let det = a[0] * a[3] - a[1] * a[2];
            // a nearly singular pair (confounded signatures) is fitted along its better-determined
            // direction only: the smaller eigenvalue must be a fair fraction of the larger
            let trace = a[0] + a[3];
            if det <= 1e-6 * trace * trace {
                let d0 = solve1(a[0], b[0], 0);
                let d1 = solve1(a[3], b[1], 1);
                // keep the one that lowers the cost more
                return if d0 * b[0] >= d1 * b[1] {
                    vec![d0, 0.0]
                } else {
                    vec![0.0, d1]
                };
            }
            let d = [(a[3] * b[0] - a[1] * b[1]) / det, (a[0] * b[1] - a[2] * b[0]) / det];
            let out0 = d[0] < lo[0] || d[0] > hi[0];
            let out1 = d[1] < lo[1] || d[1] > hi[1];
            if !out0 && !out1 {
                return d.to_vec();
            }
            // hold the component that left its range at the bound, refit the other, and keep the
            // cheaper of the candidates
            let mut best: Option<(f64, Vec<f64>)> = None;
            for (i, out) in [(0usize, out0), (1, out1)] {
                if !out {
                    continue;
                }
                let di = d[i].clamp(lo[i], hi[i]);
                let o = 1 - i;
                let dj = if a[o * 2 + o] > 0.0 {
                    ((b[o] - a[o * 2 + i] * di) / a[o * 2 + o]).clamp(lo[o], hi[o])
                } else {
                    0.0
                };
                let mut v = vec![0.0; 2];
                v[i] = di;
                v[o] = dj;
                let cost = f.at(&v);
                if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                    best = Some((cost, v));
                }
            }
            best.unwrap().1
        }
        // (diagnose fits one or two parameters; more are solved without the bound handling
        // beyond a final clamp)
        _ => solve(&f.a, &f.b, p)
            .unwrap_or_else(|| vec![0.0; p])
            .iter()
            .enumerate()
            .map(|(i, d)| d.clamp(lo[i], hi[i]))
            .collect(),
    }
}

/// `A x = b` by Gaussian elimination with partial pivoting; None if A is singular.
fn solve(a: &[f64], b: &[f64], p: usize) -> Option<Vec<f64>> {
    let mut m: Vec<Vec<f64>> = (0..p)
        .map(|i| {
            let mut row = a[i * p..(i + 1) * p].to_vec();
            row.push(b[i]);
            row
        })
        .collect();
    for c in 0..p {
        let piv = (c..p).max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs()))?;
        if m[piv][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, piv);
        for r in c + 1..p {
            let f = m[r][c] / m[c][c];
            for k in c..=p {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    let mut x = vec![0.0; p];
    for c in (0..p).rev() {
        x[c] = (m[c][p] - (c + 1..p).map(|k| m[c][k] * x[k]).sum::<f64>()) / m[c][c];
    }
    Some(x)
}

/// Leave-one-condition-out: the held-out cost of each test with the step fitted on the tests
/// of the other conditions.
/// Also returns the step fitted without each condition, per condition.
pub fn loco(forms: &[Form], cond: &[usize], n_cond: usize, lo: &[f64], hi: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let steps = loco_steps(forms, cond, n_cond, lo, hi);
    let held = forms.iter().zip(cond).map(|(f, &c)| f.at(&steps[c])).collect();
    (held, steps)
}

fn loco_steps(forms: &[Form], cond: &[usize], n_cond: usize, lo: &[f64], hi: &[f64]) -> Vec<Vec<f64>> {
    let all = total(forms, &mut (0..forms.len()));
    (0..n_cond)
        .map(|c| {
            let mut others = all.clone();
            others.sub(&total(forms, &mut (0..forms.len()).filter(|&i| cond[i] == c)));
            fit(&others, lo, hi)
        })
        .collect()
}

/// A test's scaled residuals per feature slot (data minus model, over the scale) with its
/// calibration nuisances removed at their profiled estimates; None where either lacks the slot.
pub fn residuals(data: &Features, model: &Features) -> Vec<Option<f64>> {
    let Scaled { idx, r, n_m } = scaled(data, model);
    let e = project(&n_m, &r);
    let mut out = vec![None; data.values.len()];
    for (j, &k) in idx.iter().enumerate() {
        out[k] = Some(e[j]);
    }
    out
}

/// The slots both data and model have, the scaled residuals there, and how the per-test
/// load and displacement gains move them (scaled alike).
struct Scaled {
    idx: Vec<usize>,
    r: Vec<f64>,
    n_m: Vec<[f64; 2]>,
}

fn scaled(data: &Features, model: &Features) -> Scaled {
    let scales = data.kind.scales();
    let design = data.kind.design(data);
    let idx: Vec<usize> = (0..data.values.len())
        .filter(|&k| data.values[k].is_some() && model.values[k].is_some())
        .collect();
    let r = idx
        .iter()
        .map(|&k| (data.values[k].unwrap() - model.values[k].unwrap()) / scales[k])
        .collect();
    let n_m = idx
        .iter()
        .map(|&k| [design[k][0] / scales[k], design[k][1] / scales[k]])
        .collect();
    Scaled { idx, r, n_m }
}

/// `M x = x - N (N'N + P)^-1 N' x`: x with the nuisances' least-squares part (under their
/// prior) removed.
fn project(n_m: &[[f64; 2]], x: &[f64]) -> Vec<f64> {
    let prior = 1.0 / (NUISANCE_PRIOR * NUISANCE_PRIOR);
    let mut nn = [[prior, 0.0], [0.0, prior]];
    for row in n_m {
        for u in 0..2 {
            for v in 0..2 {
                nn[u][v] += row[u] * row[v];
            }
        }
    }
    let det = nn[0][0] * nn[1][1] - nn[0][1] * nn[1][0];
    let inv = [[nn[1][1] / det, -nn[0][1] / det], [-nn[1][0] / det, nn[0][0] / det]];
    let nt = [
        n_m.iter().zip(x).map(|(r, v)| r[0] * v).sum::<f64>(),
        n_m.iter().zip(x).map(|(r, v)| r[1] * v).sum::<f64>(),
    ];
    let z = [
        inv[0][0] * nt[0] + inv[0][1] * nt[1],
        inv[1][0] * nt[0] + inv[1][1] * nt[1],
    ];
    x.iter().zip(n_m).map(|(v, r)| v - r[0] * z[0] - r[1] * z[1]).collect()
}

/// The p-th quantile (nearest rank) of `v`, sorted in place.
pub fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[((p * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)]
}

/// Held-out gain of `after` against `before` (per-test costs), with a bootstrap over tests.
pub fn gain(before: &[f64], after: &[f64], boots: &[Vec<usize>]) -> (f64, (f64, f64)) {
    let g = |idx: &mut dyn Iterator<Item = usize>| {
        let (b, a) = idx.fold((0.0, 0.0), |s, i| (s.0 + before[i], s.1 + after[i]));
        if b > 0.0 { 1.0 - a / b } else { 0.0 }
    };
    let point = g(&mut (0..before.len()));
    let mut bs: Vec<f64> = boots.iter().map(|ix| g(&mut ix.iter().copied())).collect();
    (point, (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975)))
}

/// Condition-mean misfit over within-condition scatter: `own[i]` is a test's own profiled
/// cost, `of_means[c]` the cost of condition c's mean residual times its replicates.
pub fn misfit_ratio(own: &[f64], of_means: &[f64], n_cond: usize) -> Option<f64> {
    let n = own.len();
    if n <= n_cond {
        return None;
    }
    let between: f64 = of_means.iter().sum::<f64>();
    let within: f64 = own.iter().sum::<f64>() - between;
    Some((between / n_cond as f64) / (within / (n - n_cond) as f64).max(1e-12))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn form(a: [f64; 4], b: [f64; 2], c: f64) -> Form {
        Form {
            a: a.to_vec(),
            b: b.to_vec(),
            c,
            used: 4,
        }
    }

    #[test]
    fn two_parameter_fit_is_the_least_squares_solution_inside_the_box() {
        // cost = (d0 - 1)^2 + (d1 + 2)^2 + d0 d1 terms: A = [[2,0.5],[0.5,1]], b = A x*, x* = (1, -2)
        let a = [2.0, 0.5, 0.5, 1.0];
        let x = [1.0, -2.0];
        let b = [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]];
        let f = form(a, b, 10.0);
        let d = fit(&f, &[-5.0, -5.0], &[5.0, 5.0]);
        assert!((d[0] - 1.0).abs() < 1e-12 && (d[1] + 2.0).abs() < 1e-12, "{d:?}");
        // box cuts the second: d1 held at -1, d0 refitted: (b0 - a01 d1) / a00
        let d = fit(&f, &[-5.0, -1.0], &[5.0, 5.0]);
        assert_eq!(d[1], -1.0);
        assert!((d[0] - (b[0] + 0.5) / 2.0).abs() < 1e-12, "{d:?}");
        // the cost at the fit is below the cost at zero
        assert!(f.at(&d) < f.at(&[0.0, 0.0]));
    }

    #[test]
    fn three_parameters_are_solved_exactly_inside_the_box() {
        // A = diag(2, 3, 4) + 0.5 off the diagonal, x* = (1, -1, 0.5)
        let a = vec![2.0, 0.5, 0.5, 0.5, 3.0, 0.5, 0.5, 0.5, 4.0];
        let x = [1.0, -1.0, 0.5];
        let b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum()).collect();
        let f = Form { a, b, c: 0.0, used: 3 };
        let d = fit(&f, &[-5.0; 3], &[5.0; 3]);
        for i in 0..3 {
            assert!((d[i] - x[i]).abs() < 1e-12, "{d:?}");
        }
    }

    #[test]
    fn loco_leaves_the_own_condition_out() {
        // two conditions: condition 0 says d = 1, condition 1 says d = 3 (1-D forms a=1, b=d*)
        let f = |b: f64| Form {
            a: vec![1.0],
            b: vec![b],
            c: b * b,
            used: 1,
        };
        let forms = vec![f(1.0), f(1.0), f(3.0)];
        let (held, _) = loco(&forms, &[0, 0, 1], 2, &[-10.0], &[10.0]);
        // tests of condition 0 get d = 3 (from condition 1): cost (1-3)^2 = 4
        assert!((held[0] - 4.0).abs() < 1e-12 && (held[1] - 4.0).abs() < 1e-12);
        // the test of condition 1 gets d = 1: cost (3-1)^2 = 4
        assert!((held[2] - 4.0).abs() < 1e-12, "{held:?}");
    }
}
