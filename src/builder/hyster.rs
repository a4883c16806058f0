//! HYSTER: the unloading decrement, the ratio against the cycle's maximum strain, and the
//! viscous damping law against strain rate.
//!
//! While the line shortens, the model's load is `FS(ELOT) - FD` with
//! `FD = DP(ELS) RATIO(ELM1) VSFD(DELOMAX) (DELO/RMAXD2)^p` on the first unloading (where
//! `ELM1 = ELM`). With the loading spline and the residual strain fitted, each drop's first
//! unloading gives `FD` at every sample: a curve against the normalized strain ELS. The curves
//! of all drops share one shape DP and differ by one factor each, the area-equalizing ratio:
//! shape and factors are fitted in turn. The factors are then the product
//! `RATIO(ELM) VSFD(DELOMAX)`: a cubic through the origin in ELM times a damping law in the
//! strain rate, one of the listings' two ([`RateLaw`]), whichever the factors support better.
//! Samples near zero load are left out: there the listing's `FD <= FS` clips the decrement, so
//! they do not show it.

use crate::builder::drops::Drop;
use crate::builder::extend::Spline;
use crate::builder::lsq;
use crate::core::material::Damping;
use serde::Serialize;

/// The powers `p` of `DELO/RMAXD2` tried; the one that fits the unloadings best is kept.
pub const RATE_EXPONENTS: [f64; 2] = [0.5, 1.0];

/// A usable sample of an unloading: (ELS, FD / rr, rr) with `rr = (DELO/RMAXD2)^p`.
type Sample = (f64, f64, f64);
/// A point of DP's fit: (ELS, FD / rr / factor, weight).
type Weighted = (f64, f64, f64);

/// One drop's unloading, as HYSTER reads it.
#[derive(Debug, Clone, Serialize)]
pub struct Unloading {
    pub id: String,
    pub elm: f64,
    pub delomax: f64,
    /// (ELS, FD / (DELO/RMAXD2)^p) per usable sample.
    #[serde(skip)]
    pub samples: Vec<(f64, f64)>,
    /// The area-equalizing factor (`RATIO * VSFD` of the drop).
    pub factor: f64,
}

/// HYSTER's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct Hysteresis {
    pub dp: Spline,
    pub ratio: [f64; 3],
    /// VSFD against DELOMAX.
    pub law: RateLaw,
    /// The small-sample Akaike criterion of each law's fit to the factors, linear then cubic
    /// (the lower is kept; NaN where a law was not fitted).
    pub law_aicc: (f64, f64),
    pub rate_exponent: f64,
    /// RMS of the decrement's fit over every usable sample, load unit.
    pub rms: f64,
    pub unloadings: Vec<Unloading>,
    pub note: Option<String>,
}

/// The damping law VSFD(DELOMAX), up to a factor that RATIO carries: the two laws of the
/// listings that depend on the strain rate alone. The cord's rises from a value at rest, the
/// warp's from zero and bends; which one a material follows is read from its drops, not
/// assumed (a linear law fitted to the warp's records left its traces three times the noise).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "law", rename_all = "snake_case")]
pub enum RateLaw {
    /// `VSFD = 1 + beta DELOMAX` (the cord's listing).
    Linear { beta: f64 },
    /// `VSFD = DELOMAX (1 + a DELOMAX + b DELOMAX^2)` (the warp's listing).
    Cubic { a: f64, b: f64 },
}

impl RateLaw {
    pub fn vsfd(&self, d: f64) -> f64 {
        match *self {
            RateLaw::Linear { beta } => 1.0 + beta * d,
            RateLaw::Cubic { a, b } => d * (1.0 + d * (a + b * d)),
        }
    }

    /// The material's damping of this law.
    pub fn damping(&self) -> Damping {
        match *self {
            RateLaw::Linear { beta } => Damping::Linear {
                intercept: 1.0,
                rate_slope: beta,
            },
            RateLaw::Cubic { a, b } => Damping::Cubic {
                coefficients: [1.0, a, b],
            },
        }
    }

    /// The law of a material's damping, when it is one of the two.
    pub fn of(d: &Damping) -> Option<RateLaw> {
        match *d {
            Damping::Linear { intercept, rate_slope } if intercept > 0.0 => Some(RateLaw::Linear {
                beta: rate_slope / intercept,
            }),
            Damping::Cubic {
                coefficients: [c1, c2, c3],
            } if c1 > 0.0 => Some(RateLaw::Cubic { a: c2 / c1, b: c3 / c1 }),
            _ => None,
        }
    }

    /// Its parameters, as the refinement adjusts them: beta, or a and b.
    pub fn parameters(&self) -> Vec<f64> {
        match *self {
            RateLaw::Linear { beta } => vec![beta],
            RateLaw::Cubic { a, b } => vec![a, b],
        }
    }

    /// The same law with the parameters `p` (in the order of [`RateLaw::parameters`]).
    pub fn with_parameters(&self, p: &[f64]) -> RateLaw {
        match self {
            RateLaw::Linear { .. } => RateLaw::Linear { beta: p[0] },
            RateLaw::Cubic { .. } => RateLaw::Cubic { a: p[0], b: p[1] },
        }
    }

    /// The listing it comes from, as the report and `source` name it.
    pub fn name(&self) -> &'static str {
        match self {
            RateLaw::Linear { .. } => "the cord's linear",
            RateLaw::Cubic { .. } => "the warp's cubic",
        }
    }

    /// Positive over rates up to `dmax` (a law that changes sign would turn the damping over).
    pub fn positive_to(&self, dmax: f64) -> bool {
        (1..=20).all(|i| self.vsfd(dmax * i as f64 / 20.0) > 0.0)
    }
}

/// Samples of one drop's first unloading with ELR at the upper bound `elr`.
fn samples(d: &Drop, fs: &Spline, elr: f64, p: f64) -> Vec<Sample> {
    let elm = d.elm();
    let peak = d.load[d.peak];
    let mut rmaxd2 = -1e-9f64;
    let mut out = Vec::new();
    for k in d.unloading() {
        let delo = d.strain_rate[k];
        if delo >= 0.0 {
            continue;
        }
        rmaxd2 = rmaxd2.min(delo);
        let rr = (delo / rmaxd2).powf(p);
        let elo = d.elo(k);
        let elot = ((elo - elr) * elm / (elm - elr)).clamp(0.0, elo.max(0.0));
        let els = ((elm - elo) / (elm - elr)).clamp(0.0, 1.0);
        if d.load[k] > 0.05 * peak && rr > 0.2 && els > 0.01 && els < 0.99 {
            out.push((els, (fs.value(elot) - d.load[k]) / rr, rr));
        }
    }
    out
}

/// DP's knots in ELS: the quartiles of the samples' ELS and the largest they reach, then 1.
/// The unloadings end where the load reaches zero, before ELS = 1 (there the listing's
/// `FD <= FS` clips the decrement), so the last piece only carries DP down to zero at 1.
fn dp_knots(points: &[Weighted]) -> [f64; 6] {
    let mut s: Vec<f64> = points.iter().map(|p| p.0).collect();
    let top = lsq::quantile(&mut s, 0.98).clamp(0.3, 0.95);
    let mut q = |p: f64| lsq::quantile(&mut s, p).clamp(0.05, top);
    let mut k = [0.0, q(0.25), q(0.5), q(0.75), top, 1.0];
    for j in 1..5 {
        // at least 4 % of ELS apart, in order
        k[j] = k[j].max(k[j - 1] + 0.04).min(top - 0.04 * (4 - j) as f64);
    }
    k
}

/// DP through zero at ELS = 0 and 1: the truncated-power basis with `a1` eliminated by
/// `f(1) = 0`, weighted least squares; the last knot's term is left out (no data beyond it).
fn fit_dp(points: &[Weighted]) -> Option<Spline> {
    let k = dp_knots(points);
    let full = |s: f64| -> [f64; 7] {
        let p = |j: usize| (s - k[j]).max(0.0).powi(3);
        [s, s * s, s * s * s, p(1), p(2), p(3), p(4)]
    };
    let at1 = full(1.0);
    let rows: Vec<Vec<f64>> = points
        .iter()
        .map(|&(s, _, _)| {
            let b = full(s);
            (1..6).map(|j| b[j] - at1[j] * s).collect()
        })
        .collect();
    let rhs: Vec<f64> = points.iter().map(|p| p.1).collect();
    let w: Vec<f64> = points.iter().map(|p| p.2).collect();
    let x = lsq::solve(&rows, &rhs, Some(&w))?;
    let mut coef = [0.0; 7];
    coef[1..6].copy_from_slice(&x);
    coef[0] = -(1..6).map(|j| x[j - 1] * at1[j]).sum::<f64>();
    Some(Spline { knots: k, coef })
}

/// Shape and factors in turn; the factors normalized to a median of 1.
/// Samples are (ELS, FD / rr, rr); the RMS is of FD itself, so that powers `p` compare.
fn shape_and_factors(sets: &[Vec<Sample>]) -> Option<(Spline, Vec<f64>, f64)> {
    let mut a = vec![1.0; sets.len()];
    let mut dp = None;
    for _ in 0..6 {
        let pts: Vec<Weighted> = sets
            .iter()
            .zip(&a)
            .flat_map(|(s, &ai)| s.iter().map(move |&(x, y, _)| (x, y / ai, ai * ai)))
            .collect();
        let shape = fit_dp(&pts)?;
        for (s, ai) in sets.iter().zip(a.iter_mut()) {
            let (num, den) = s.iter().fold((0.0, 0.0), |(n, d), &(x, y, _)| {
                let v = shape.value(x);
                (n + y * v, d + v * v)
            });
            if den > 0.0 && num > 0.0 {
                *ai = num / den;
            }
        }
        let mut sorted = a.clone();
        let med = lsq::quantile(&mut sorted, 0.5);
        a.iter_mut().for_each(|x| *x /= med);
        dp = Some(shape);
    }
    let mut dp = dp?;
    // the median scale moves into the shape
    let (num, den) = sets.iter().zip(&a).fold((0.0, 0.0), |(n, d), (s, &ai)| {
        s.iter().fold((n, d), |(n, d), &(x, y, _)| {
            let v = ai * dp.value(x);
            (n + y * v, d + v * v)
        })
    });
    let g = if den > 0.0 { num / den } else { 1.0 };
    dp.coef.iter_mut().for_each(|c| *c *= g);
    let n: usize = sets.iter().map(|s| s.len()).sum();
    let sse: f64 = sets
        .iter()
        .zip(&a)
        .map(|(s, &ai)| {
            s.iter()
                .map(|&(x, y, rr)| (rr * (y - ai * dp.value(x))).powi(2))
                .sum::<f64>()
        })
        .sum();
    Some((dp, a, (sse / n.max(1) as f64).sqrt()))
}

/// RATIO and the damping law from the drops' factors.
struct RateFit {
    ratio: [f64; 3],
    law: RateLaw,
    /// AICc of the linear and the cubic law (NaN when no law was fitted).
    aicc: (f64, f64),
    note: Option<String>,
}

/// The small-sample Akaike criterion of a least-squares fit: `n` points, `k` parameters.
fn aicc(sse: f64, n: usize, k: usize) -> f64 {
    let (n, k) = (n as f64, k as f64);
    if n <= k + 1.0 {
        return f64::INFINITY;
    }
    n * (sse.max(1e-300) / n).ln() + 2.0 * k + 2.0 * k * (k + 1.0) / (n - k - 1.0)
}

/// RATIO (cubic through the origin, fewer terms with few distinct ELM) and the damping law from
/// the factors: `A_i = R(ELM_i) VSFD(D_i)`. Both laws are fitted (each law's own parameters by
/// golden section, RATIO by least squares inside) and the one with the lower AICc is kept: the
/// cubic law has one parameter more, so it must earn it.
fn ratio_and_damping(u: &[Unloading]) -> Option<RateFit> {
    let mut e: Vec<f64> = u.iter().map(|x| x.elm).collect();
    e.sort_by(f64::total_cmp);
    e.dedup_by(|a, b| (*a - *b).abs() < 0.05 * b.abs());
    let terms = e.len().clamp(1, 3);
    let fit_r = |law: RateLaw| -> Option<([f64; 3], f64)> {
        // on the stack: the cubic law's search fits RATIO some 600 times per HYSTER
        let rows: Vec<lsq::Row> = u
            .iter()
            .map(|x| {
                let v = law.vsfd(x.delomax);
                lsq::Row::new((1..=terms).map(|p| x.elm.powi(p as i32) * v))
            })
            .collect();
        let rhs: Vec<f64> = u.iter().map(|x| x.factor).collect();
        let c = lsq::solve(&rows, &rhs, None)?;
        let mut r = [0.0; 3];
        r[..terms].copy_from_slice(&c);
        Some((r, lsq::sse(&rows, &rhs, &c)))
    };
    let mut d: Vec<f64> = u.iter().map(|x| x.delomax).collect();
    d.sort_by(f64::total_cmp);
    let spread = d.last()? / d.first()?.max(1e-9);
    let flat = RateLaw::Linear { beta: 0.0 };
    if u.len() < terms + 2 || spread < 1.3 {
        let (r, _) = fit_r(flat)?;
        let note = "the drops' strain rates are too few or too alike to fit the damping law: VSFD = 1".to_string();
        return Some(RateFit {
            ratio: r,
            law: flat,
            aicc: (f64::NAN, f64::NAN),
            note: Some(note),
        });
    }
    let dmax = *d.last()?;
    let sse_of = |law: RateLaw| {
        if !law.positive_to(dmax) {
            return f64::INFINITY;
        }
        fit_r(law).map_or(f64::INFINITY, |f| f.1)
    };
    let beta = lsq::golden(-0.9 / dmax, 3.0, 1e-5, |b| sse_of(RateLaw::Linear { beta: b }));
    let linear = RateLaw::Linear { beta };
    let n = u.len();
    let linear_aicc = aicc(sse_of(linear), n, terms + 1);
    // the cubic law's two parameters in the drops' rate scale (x = D / dmax): VSFD is
    // proportional to x (1 + a' x + b' x^2), searched over bends that keep it positive
    let cubic_at = |a1: f64, b1: f64| RateLaw::Cubic {
        a: a1 / dmax,
        b: b1 / (dmax * dmax),
    };
    let best_b = |a1: f64| lsq::golden_with_value(-1.0, 3.0, 1e-4, |b1| sse_of(cubic_at(a1, b1)));
    let a1 = lsq::golden(-2.0, 4.0, 1e-4, |a1| best_b(a1).1);
    let (b1, cubic_sse) = best_b(a1);
    let cubic = cubic_at(a1, b1);
    let cubic_aicc = if u.len() < terms + 3 {
        f64::INFINITY
    } else {
        aicc(cubic_sse, n, terms + 2)
    };
    let law = if cubic_aicc < linear_aicc { cubic } else { linear };
    let (ratio, _) = fit_r(law)?;
    Some(RateFit {
        ratio,
        law,
        aicc: (linear_aicc, cubic_aicc),
        note: None,
    })
}

/// HYSTER over the drops, with the loading spline `fs` and the upper bound `elr_upper(ELM)`.
pub fn fit(drops: &[&Drop], fs: &Spline, elr_upper: impl Fn(f64) -> f64) -> Option<Hysteresis> {
    let mut best: Option<Hysteresis> = None;
    for p in RATE_EXPONENTS {
        let sets: Vec<(usize, Vec<Sample>)> = drops
            .iter()
            .enumerate()
            .map(|(i, d)| (i, samples(d, fs, elr_upper(d.elm()), p)))
            .filter(|(_, s)| s.len() >= 5)
            .collect();
        if sets.len() < 2 {
            continue;
        }
        let data: Vec<Vec<Sample>> = sets.iter().map(|s| s.1.clone()).collect();
        let Some((dp, a, rms)) = shape_and_factors(&data) else {
            continue;
        };
        let unloadings: Vec<Unloading> = sets
            .iter()
            .zip(&a)
            .map(|((i, s), &f)| Unloading {
                id: drops[*i].id.clone(),
                elm: drops[*i].elm(),
                delomax: drops[*i].delomax(),
                samples: s.iter().map(|&(x, y, _)| (x, y)).collect(),
                factor: f,
            })
            .collect();
        let Some(RateFit {
            ratio,
            law,
            aicc: law_aicc,
            note,
        }) = ratio_and_damping(&unloadings)
        else {
            continue;
        };
        if best.as_ref().is_none_or(|b| rms < b.rms) {
            best = Some(Hysteresis {
                dp,
                ratio,
                law,
                law_aicc,
                rate_exponent: p,
                rms,
                unloadings,
                note,
            });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Factors of drops over a Table 2 like spread of maximum strains and rates, made by `law`
    /// and a RATIO, with a deterministic 1 % scatter.
    fn factors(law: RateLaw) -> Vec<Unloading> {
        let ratio = [10.0, -20.0, 15.0];
        (0..18)
            .map(|i| {
                let elm = 0.06 + 0.012 * (i % 9) as f64;
                let delomax = 0.4 + 0.25 * i as f64;
                let scatter = 1.0 + 0.01 * ((i * 7 % 5) as f64 - 2.0) / 2.0;
                Unloading {
                    id: format!("d{i}"),
                    elm,
                    delomax,
                    samples: vec![],
                    factor: crate::core::material::cubic_through_origin(&ratio, elm) * law.vsfd(delomax) * scatter,
                }
            })
            .collect()
    }

    #[test]
    fn the_factors_choose_the_law_they_were_made_with() {
        // the warp's law (its listing's coefficients over c1) and the cord's
        let warp = RateLaw::Cubic {
            a: -0.148 / 0.619,
            b: 0.013 / 0.619,
        };
        let f = ratio_and_damping(&factors(warp)).unwrap();
        let (law, (lin, cub)) = (f.law, f.aicc);
        assert!(f.note.is_none());
        assert!(cub < lin, "AICc linear {lin}, cubic {cub}");
        let RateLaw::Cubic { a, b } = law else {
            panic!("chose {law:?}")
        };
        assert!((a + 0.239).abs() < 0.03 && (b - 0.021).abs() < 0.005, "a {a} b {b}");
        let cord = RateLaw::Linear { beta: 0.1775 / 0.9 };
        let f = ratio_and_damping(&factors(cord)).unwrap();
        let (law, (lin, cub)) = (f.law, f.aicc);
        assert!(lin < cub, "AICc linear {lin}, cubic {cub}");
        let RateLaw::Linear { beta } = law else {
            panic!("chose {law:?}")
        };
        assert!((beta - 0.197).abs() < 0.02, "beta {beta}");
    }

    #[test]
    fn a_law_is_the_materials_damping_and_back() {
        for law in [RateLaw::Linear { beta: 0.3 }, RateLaw::Cubic { a: -0.2, b: 0.02 }] {
            assert_eq!(RateLaw::of(&law.damping()), Some(law));
            let d = law.damping();
            for x in [0.5, 2.0, 4.0] {
                assert!((d.vsfd(0.1, x) - law.vsfd(x)).abs() < 1e-12);
            }
        }
        // the warp's listing over its first coefficient
        let warp = Damping::Cubic {
            coefficients: [0.619, -0.148, 0.013],
        };
        let law = RateLaw::of(&warp).unwrap();
        assert!((law.vsfd(3.0) * 0.619 - warp.vsfd(0.1, 3.0)).abs() < 1e-12);
        // a bend that turns the damping negative within the rates is no law
        assert!(!RateLaw::Cubic { a: -1.0, b: 0.1 }.positive_to(3.0));
        assert!(RateLaw::Cubic { a: -0.239, b: 0.021 }.positive_to(6.0));
    }
}
