//! MADLOT in the loop: the stages' material refined by least squares of the simulated against
//! the measured load over every drop's first two cycles.
//!
//! The stages read each part of the model from the part of the record where it acts alone, as
//! the report's programs did; what is left is how the parts act together (a percent of
//! stiffness moves the second pulse by a visible fraction of its width). So, as the report's
//! BOUNCE compared simulated with measured reloading, the loading spline's coefficients (knots
//! kept), one factor on the residual strain, the ratio's coefficients, a factor on each of the
//! creep table's first two rates (held to CREEP's standard errors) and the damping law's
//! parameters (HYSTER's law: one for the linear, two for the cubic) are adjusted together by
//! Levenberg-Marquardt on the records, each drop through the measurement chain with its own
//! calibration errors. Every trial is a full simulation at the fit's step (the Jacobian's
//! difference columns at twice it, [`Step`]); a trial curve that falls only beyond its last
//! interior knot is raised there just enough to rise ([`level_top`]), and a trial whose curve
//! falls before it is tried again with the curve kept.

use crate::builder::creep::EARLY;
use crate::builder::extend::{self, Spline};
use crate::builder::hyster::RateLaw;
use crate::builder::okdata::Calibration;
use crate::builder::verify::{self, two_peaks};
use crate::campaign::{Test, TestData};
use crate::core::material::Material;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

/// Integration step of the fit's simulations, s (a twentieth of the verification's resolution
/// would do; this one moves peaks by less than 0.1 %).
pub const FIT_DT: f64 = 1e-4;

/// Which simulations a residual comes from: the fit's, or the Jacobian's difference columns,
/// at twice [`FIT_DT`] where a record's samples fall on that step too (the steps only need to
/// point downhill; every step taken is judged on the fit's own residual). Half the cost of
/// most of the refinement's simulations.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Step {
    Fit,
    Jacobian,
}

/// The integration step of `step`'s simulations of a record sampled every `sample_dt`: the
/// Jacobian's is twice the fit's if the interval holds an even number of the fit's steps (so
/// that both sample the run at the same times), else the fit's.
fn step_dt(step: Step, sample_dt: f64) -> f64 {
    let every = (sample_dt / FIT_DT).round();
    let aligned = every >= 2.0 && every % 2.0 == 0.0 && (sample_dt - every * FIT_DT).abs() < 1e-9 * sample_dt;
    if step == Step::Jacobian && aligned {
        2.0 * FIT_DT
    } else {
        FIT_DT
    }
}

/// Levenberg-Marquardt iterations at most: the held-out folds gain nothing beyond six (the
/// study's figures level with 12 and 18, docs/build-material.md "Six iterations at most").
pub const MAX_ITERATIONS: usize = 6;

/// One drop as the fit sees it.
pub struct Case<'a> {
    pub test: &'a Test,
    pub width_in: f64,
    pub cal: &'a Calibration,
    /// The measured load over the first two cycles.
    pub measured: Vec<f64>,
    pub scale: f64,
    pub sample_dt: f64,
}

impl<'a> Case<'a> {
    pub fn new(test: &'a Test, width_in: f64, cal: &'a Calibration) -> Option<Case<'a>> {
        let TestData::Drop { trace, .. } = &test.data else {
            return None;
        };
        let n = trace.time_s.len();
        let (peaks, end) = two_peaks(&trace.load_lbf);
        Some(Case {
            test,
            width_in,
            cal,
            measured: trace.load_lbf[..end].to_vec(),
            scale: peaks[0]?.max(1e-9),
            sample_dt: (trace.time_s[n - 1] - trace.time_s[0]) / (n - 1) as f64,
        })
    }

    fn residuals(&self, m: &Material, step: Step, out: &mut Vec<f64>) {
        let dur = self.sample_dt * self.measured.len() as f64;
        let sim = verify::simulate(
            m,
            self.test,
            self.width_in,
            self.cal,
            dur,
            self.sample_dt,
            step_dt(step, self.sample_dt),
        )
        .map(|(_, traces)| traces);
        for (k, y) in self.measured.iter().enumerate() {
            let s = sim.as_ref().and_then(|s| s.load_lbf.get(k)).copied().unwrap_or(0.0);
            out.push((s - y) / self.scale);
        }
    }
}

/// The refined parameters and the fit's course.
#[derive(Debug, Clone, Serialize)]
pub struct Refinement {
    /// RMS of the normalized residual before and after.
    pub rms_before: f64,
    pub rms_after: f64,
    pub iterations: usize,
    pub residual_factor: f64,
    /// The factors on the creep table's first two rates (TC = 0, 0.2 s).
    pub creep_factors: [f64; EARLY],
    /// The damping law refined (none when the material's is not one HYSTER fits).
    pub law: Option<RateLaw>,
    pub loading: Spline,
}

/// θ: the loading spline's seven coefficients (its knots kept), a factor on the residual
/// strain, the ratio's three coefficients, a factor on each of the creep table's first two
/// rates and the damping law's parameters (one or two: [`RateLaw::parameters`]).
const P: usize = 15;
/// Where θ holds the factors on the creep table's first rates (TC = 0 and 0.2 s, every load).
const CREEP: usize = 11;
/// Where the law's parameters start in θ.
const LAW: usize = CREEP + EARLY;

fn material_of(template: &Material, loading: &Spline, law: RateLaw, theta: &[f64; P]) -> Option<(Material, Spline)> {
    let mut coef = [0.0; 7];
    coef.copy_from_slice(&theta[..7]);
    let s = Spline {
        knots: loading.knots,
        coef,
    };
    let law = law.with_parameters(&theta[LAW..]);
    let s = level_top(s)?;
    if extend::not_rising(&s, s.knots[5]).is_some() || theta[7] <= 0.0 || !law.positive_to(template.strain_rate_limit) {
        return None;
    }
    let mut m = template.clone();
    m.loading = s.to_piecewise();
    m.residual_strain.upper = template.residual_strain.upper.map(|c| c * theta[7]);
    m.residual_strain.lower = template.residual_strain.lower.map(|c| c * theta[7]);
    m.ratio = [theta[8], theta[9], theta[10]];
    m.damping = law.damping();
    let factors = &theta[CREEP..CREEP + EARLY];
    if factors.iter().any(|&f| f <= 0.0) {
        return None;
    }
    // the early rates are the ones the creep records determine least (docs/build-material.md,
    // "The creep table's early rates read from the drops"); a drop's first pulses lie in them
    for row in &mut m.creep.rates {
        for (r, f) in row.iter_mut().zip(factors) {
            *r *= f;
        }
    }
    Some((m, s))
}

/// A trial curve that falls only beyond its last interior knot, raised there by the least last
/// knot term that makes it rise (`None` if it falls before). Beyond that knot only the highest
/// conditions' first loadings lie, and EXTEND's best rising curve often ends level there (the
/// cord's true curve turns over just past its own range): without this, every step that
/// lowered that end slope was refused and the refinement kept EXTEND's curve whole
/// (docs/build-material.md, "The curve's top kept rising").
fn level_top(s: Spline) -> Option<Spline> {
    let top = s.knots[5];
    match extend::not_rising(&s, top) {
        None => return Some(s),
        Some(e) if e < s.knots[4] => return None,
        _ => {}
    }
    let span = top - s.knots[4];
    let with = |d: f64| {
        let mut t = s.clone();
        t.coef[6] += d;
        t
    };
    let mut hi = (s.slope(top).abs() + 1e-9) / (3.0 * span * span);
    let mut n = 0;
    while extend::not_rising(&with(hi), top).is_some() {
        hi *= 2.0;
        n += 1;
        if n > 40 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if extend::not_rising(&with(mid), top).is_some() {
            lo = mid
        } else {
            hi = mid
        }
    }
    Some(with(hi))
}

/// The loading curve as EXTEND measured it, with its bootstrap spread: the refinement may move
/// the curve only as far as the first loadings allow. Without it, the coefficients would bend
/// the curve to make up for what the other parts miss (seen in the round trips: 4 to 7 % off
/// the true curve for a few percent less residual). The same for the creep table's first two
/// rates, as far as the creep records allow.
#[derive(Debug, Clone)]
pub struct Prior {
    /// (strain, load, standard deviation).
    pub points: Vec<(f64, f64, f64)>,
    /// The standard errors of CREEP's first two rates as fractions of themselves; none (no
    /// creep tests: the report's table) keeps the rates as they are.
    pub creep_sd: Option<[f64; EARLY]>,
}

impl Prior {
    /// From the bootstrap band (95 % intervals): the deviation is a quarter of the interval,
    /// at least 0.5 % of the load.
    pub fn from_band(band: &[(f64, f64, f64, f64)], creep_sd: Option<[f64; EARLY]>) -> Prior {
        Prior {
            points: band
                .iter()
                .map(|&(e, v, lo, hi)| (e, v, ((hi - lo) / 3.92).max(0.005 * v.abs()).max(1e-9)))
                .collect(),
            creep_sd,
        }
    }
}

/// Correlation time of a record's residual, s: what one independent reading spans, the reading
/// noise's 10 ms. A longer time (a model's misfit is smooth over a pulse) weighs EXTEND's band
/// more: at 50 ms the cord round trip's curve stays within 2.5 % of the true one instead of 4 %,
/// but its records' misfit doubles (3.3 instead of 1.8 times the true material's). Predicting
/// the records is what the material is for, so the noise's time it is.
const CORRELATION_S: f64 = 0.01;

/// Every drop's residuals as they are, one vector per case: one simulation of each drop.
fn residual_parts(cases: &[Case], m: &Material, step: Step) -> Vec<Vec<f64>> {
    cases
        .par_iter()
        .map(|c| {
            let mut r = Vec::with_capacity(c.measured.len());
            c.residuals(m, step, &mut r);
            r
        })
        .collect()
}

/// Every drop's residuals at the Jacobian's step for material `m`, whose residuals at the fit's
/// step are `parts`: those drops whose two steps are the same are not simulated again.
fn jacobian_base(cases: &[Case], m: &Material, parts: &[Vec<f64>]) -> Vec<Vec<f64>> {
    cases
        .par_iter()
        .zip(parts)
        .map(|(c, fit)| {
            if step_dt(Step::Jacobian, c.sample_dt) == step_dt(Step::Fit, c.sample_dt) {
                return fit.clone();
            }
            let mut r = Vec::with_capacity(c.measured.len());
            c.residuals(m, Step::Jacobian, &mut r);
            r
        })
        .collect()
}

/// The residual vector from each drop's residuals `parts`, weighted so that a drop counts by
/// its independent readings (duration over the correlation time) at the misfit `sigma`,
/// followed by the prior's terms (the curve `s`, the creep factors of `theta`).
fn weighted_cost(
    cases: &[Case],
    parts: &[Vec<f64>],
    s: &Spline,
    theta: &[f64; P],
    prior: Option<&Prior>,
    sigma: f64,
) -> Vec<f64> {
    let mut r = Vec::with_capacity(parts.iter().map(Vec::len).sum::<usize>());
    for (c, part) in cases.iter().zip(parts) {
        let n = part.len().max(1) as f64;
        let independent = (n * c.sample_dt / CORRELATION_S).max(1.0);
        let w = (independent / n).sqrt() / sigma;
        r.extend(part.iter().map(|v| v * w));
    }
    if let Some(p) = prior {
        r.extend(p.points.iter().map(|&(e, v, sd)| (s.value(e) - v) / sd));
        if let Some(sd) = p.creep_sd {
            r.extend((0..EARLY).map(|j| (theta[CREEP + j] - 1.0) / sd[j]));
        }
    }
    r
}

fn rms(r: &[f64]) -> f64 {
    (r.iter().map(|v| v * v).sum::<f64>() / r.len().max(1) as f64).sqrt()
}

/// Refine `template` (the stages' material, with `loading` its spline) on `cases`.
pub fn refine(
    template: &Material,
    loading: &Spline,
    cases: &[Case],
    prior: Option<&Prior>,
    max_iter: usize,
) -> (Material, Refinement) {
    let mut theta = [0.0; P];
    theta[..7].copy_from_slice(&loading.coef);
    theta[7] = 1.0;
    theta[8..11].copy_from_slice(&template.ratio);
    theta[CREEP..CREEP + EARLY].fill(1.0);
    let law = RateLaw::of(&template.damping).unwrap_or(RateLaw::Linear { beta: 0.0 });
    let law_params = law.parameters();
    theta[LAW..LAW + law_params.len()].copy_from_slice(&law_params);
    let np = LAW + law_params.len();
    // without creep tests the table is the report's, and stays it
    let creep_fixed = prior.and_then(|p| p.creep_sd).is_none();
    // typical sizes for the difference steps: each coefficient's contribution at the range's end
    let top = loading.knots[5];
    let mut typical = [0.0; P];
    for j in 0..7 {
        let pw = if j < 3 { (j + 1) as i32 } else { 3 };
        let span = if j < 3 { top } else { top - loading.knots[j - 2] };
        typical[j] = (loading.value(top).abs() / span.powi(pw).max(1e-12)).max(theta[j].abs());
    }
    typical[7] = 1.0;
    typical[CREEP..CREEP + EARLY].fill(1.0);
    for j in 8..11 {
        typical[j] = theta[j].abs().max(1.0 / top.powi((j - 7) as i32));
    }
    // the law's parameters: their effect over the drops' rates (the rate limit, a margin above)
    let rate = template.strain_rate_limit.max(1e-6);
    match law {
        RateLaw::Linear { .. } => typical[LAW] = theta[LAW].abs().max(0.05),
        RateLaw::Cubic { .. } => {
            typical[LAW] = theta[LAW].abs().max(0.1 / rate);
            typical[LAW + 1] = theta[LAW + 1].abs().max(0.1 / (rate * rate));
        }
    }
    let (mut m, mut s) = match material_of(template, loading, law, &theta) {
        Some(x) => x,
        None => return (template.clone(), no_refinement(loading)),
    };
    // the misfit's scale: the stages' material's own, unweighted; the simulations are kept
    // (`parts`) for the weighted residual and, at the end, the accepted material's misfit
    let mut parts = residual_parts(cases, &m, Step::Fit);
    let sigma = rms(&parts.concat()).max(1e-6);
    let before = sigma;
    let mut r = weighted_cost(cases, &parts, &s, &theta, prior, sigma);
    let mut lambda = 1e-2;
    let mut iterations = 0;
    for _ in 0..max_iter {
        iterations += 1;
        // the differences from the base at the Jacobian's step, its simulations beside the
        // columns' (a drop whose Jacobian step is the fit's has its base in `parts` already)
        let (rj0, cols) = rayon::join(
            || weighted_cost(cases, &jacobian_base(cases, &m, &parts), &s, &theta, prior, sigma),
            || {
                (0..np)
                    .into_par_iter()
                    .map(|j| {
                        if (CREEP..CREEP + EARLY).contains(&j) && creep_fixed {
                            return None;
                        }
                        let h = 1e-3 * typical[j];
                        let mut t = theta;
                        t[j] += h;
                        let (mj, sj) = material_of(template, loading, law, &t)?;
                        let rj = weighted_cost(
                            cases,
                            &residual_parts(cases, &mj, Step::Jacobian),
                            &sj,
                            &t,
                            prior,
                            sigma,
                        );
                        Some((rj, h))
                    })
                    .collect::<Vec<Option<(Vec<f64>, f64)>>>()
            },
        );
        let n = r.len();
        let jac = DMatrix::from_fn(n, np, |i, j| cols[j].as_ref().map_or(0.0, |(c, h)| (c[i] - rj0[i]) / h));
        let a = jac.transpose() * &jac;
        let g = jac.transpose() * DVector::from_column_slice(&r);
        let c0 = r.iter().map(|v| v * v).sum::<f64>();
        let mut improved = false;
        for _ in 0..6 {
            let mut damped = a.clone();
            for j in 0..np {
                damped[(j, j)] += lambda * a[(j, j)].max(1e-12);
            }
            let Some(delta) = damped.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let mut t = theta;
            for j in 0..np {
                t[j] += delta[j];
            }
            let mut trial = material_of(template, loading, law, &t);
            if trial.is_none() {
                // the step would make the curve fall (where a fold's data end, EXTEND's curve
                // can be nearly flat, and then every step does): the rest of it, the curve kept
                t[..7].copy_from_slice(&theta[..7]);
                trial = material_of(template, loading, law, &t);
            }
            if let Some((mt, st)) = trial {
                let pt = residual_parts(cases, &mt, Step::Fit);
                let rt = weighted_cost(cases, &pt, &st, &t, prior, sigma);
                let c1 = rt.iter().map(|v| v * v).sum::<f64>();
                if c1 < c0 {
                    (theta, m, s, r, parts) = (t, mt, st, rt, pt);
                    lambda = (lambda / 3.0).max(1e-6);
                    improved = c1 < c0 * (1.0 - 1e-4);
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    let after = rms(&parts.concat());
    let out = Refinement {
        rms_before: before,
        rms_after: after,
        iterations,
        residual_factor: theta[7],
        creep_factors: std::array::from_fn(|j| theta[CREEP + j]),
        law: Some(law.with_parameters(&theta[LAW..])),
        loading: s,
    };
    (m, out)
}

fn no_refinement(loading: &Spline) -> Refinement {
    Refinement {
        rms_before: f64::NAN,
        rms_after: f64::NAN,
        iterations: 0,
        residual_factor: 1.0,
        creep_factors: [1.0; EARLY],
        law: None,
        loading: loading.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A curve that falls in its last interval only is raised there, no more than it must be
    /// and nowhere else; one that falls before its last interior knot is refused.
    #[test]
    fn the_top_is_raised_just_enough_to_rise() {
        let knots = [0.0, 0.035, 0.066, 0.122, 0.214, 0.242];
        // rising to the last knot (slope 4400 there), then turning over: -4450 at the top
        let falls = Spline {
            knots,
            coef: [120.0, 1.0e4, 0.0, 0.0, 0.0, 0.0, -4.0e6],
        };
        let top = knots[5];
        let e = extend::not_rising(&falls, top).expect("it falls");
        assert!(e > knots[4], "falls at {e}");
        let raised = level_top(falls.clone()).expect("raised");
        assert_eq!(extend::not_rising(&raised, top), None);
        assert!(raised.coef[6] > falls.coef[6]);
        assert_eq!(raised.coef[..6], falls.coef[..6]);
        for i in 0..=100 {
            let x = knots[4] * i as f64 / 100.0;
            assert_eq!(raised.value(x), falls.value(x), "changed at {x}");
        }
        let mut less = raised.clone();
        less.coef[6] -= 1e-6 * (raised.coef[6] - falls.coef[6]) + 1.0;
        assert!(extend::not_rising(&less, top).is_some(), "a smaller raise would do");
        // a fall in the middle of the range is not the top's
        let middle = Spline {
            knots,
            coef: [120.0, 1.0e4, 0.0, -3.0e6, 0.0, 0.0, 0.0],
        };
        let e = extend::not_rising(&middle, top).expect("it falls");
        assert!(e < knots[4], "falls at {e}");
        assert!(level_top(middle).is_none());
    }
    use crate::diagnose::recorded::Recording;

    /// The Jacobian's simulations sample a record at the fit's own times, or are the fit's:
    /// twice the step only where the sampling interval holds an even number of fit steps.
    #[test]
    fn the_jacobians_step_samples_where_the_fits_does() {
        for sample_dt in [1e-3, 2e-4, 5e-4, 1.0 / 1200.0, 1e-4, 2.5e-3] {
            let (fit, jac) = (step_dt(Step::Fit, sample_dt), step_dt(Step::Jacobian, sample_dt));
            assert_eq!(fit, FIT_DT);
            let rec = |dt| Recording {
                duration_s: 0.5,
                dt,
                sample_dt,
            };
            let times = |r: &Recording| {
                (0..=r.steps())
                    .step_by(r.steps_per_sample())
                    .map(|i| i as f64 * r.dt)
                    .collect::<Vec<_>>()
            };
            let (tf, tj) = (times(&rec(fit)), times(&rec(jac)));
            assert_eq!(tf.len(), tj.len(), "sample_dt {sample_dt}");
            for (a, b) in tf.iter().zip(&tj) {
                assert!((a - b).abs() < 1e-12, "sample_dt {sample_dt}: {a} against {b}");
            }
        }
        assert_eq!(step_dt(Step::Jacobian, 1e-3), 2.0 * FIT_DT);
        assert_eq!(step_dt(Step::Jacobian, 5e-4), FIT_DT);
        assert_eq!(step_dt(Step::Jacobian, 1.0 / 1200.0), FIT_DT);
    }
}
