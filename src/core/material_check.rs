//! The checks a material must pass on load: the structure and the numbers the model relies on
//! ([`Material::validate`], the first failure reported), and then its physics
//! ([`Material::physics`]: every check with its outcome, for `madlot check-material`).

use super::material::{Damping, MATERIAL_FORMAT, Material};
use super::spline::PiecewiseCubic;

/// A failed check: the field path and the reason.
type Failure = (String, String);

/// Largest relative miss of value and slope where one cubic piece meets the next: the
/// transcription's join check (docs/transcription.md; the printed digits leave at most 1.4e-4).
pub const JOIN_TOLERANCE: f64 = 2.0e-4;
/// How far the loading spline's load may fall below its running maximum, of its peak.
pub const LOADING_DIP: f64 = 0.01;
/// The accepted ratio of the loading spline's end load to the breaking strength.
pub const END_LOAD_RATIO: (f64, f64) = (0.25, 4.0);
/// The largest creep strain a creep table may build up (the report's gives about 0.12).
pub const MAX_CREEP_STRAIN: f64 = 1.0;

/// One physical rule and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsCheck {
    /// The field the rule is about.
    pub field: String,
    pub rule: &'static str,
    pub passed: bool,
    /// What was found: the miss where it fails, the margin where it passes.
    pub detail: String,
}

impl PhysicsCheck {
    fn pass(field: &str, rule: &'static str, detail: String) -> PhysicsCheck {
        PhysicsCheck {
            field: field.to_string(),
            rule,
            passed: true,
            detail,
        }
    }

    fn fail(field: &str, rule: &'static str, detail: String) -> PhysicsCheck {
        PhysicsCheck {
            passed: false,
            ..PhysicsCheck::pass(field, rule, detail)
        }
    }

    fn new(passed: bool, field: &str, rule: &'static str, detail: String) -> PhysicsCheck {
        PhysicsCheck {
            passed,
            ..PhysicsCheck::pass(field, rule, detail)
        }
    }
}

/// Each piece meets the next knot's value and slope within [`JOIN_TOLERANCE`] of the curve's
/// scale (as [`PiecewiseCubic::join_mismatch`] measures); a failure names the worst knot.
fn joins(field: &str, c: &PiecewiseCubic) -> PhysicsCheck {
    let m = c.join_mismatch();
    let rule = "every cubic piece meets the next in value and slope";
    if m[0] <= JOIN_TOLERANCE && m[1] <= JOIN_TOLERANCE {
        let detail = format!(
            "largest miss: value {:.2e}, slope {:.2e} of the curve's scale (tolerance {JOIN_TOLERANCE:.0e})",
            m[0], m[1]
        );
        return PhysicsCheck::pass(field, rule, detail);
    }
    // the knot where piece i ends and piece i + 1 begins, with the largest absolute miss
    let (mut at, mut worst) = (1, [0.0f64; 2]);
    for i in 0..c.coefficients.len() - 1 {
        let (r, l) = (c.right_end(i), c.left_end(i + 1));
        let miss = [(r[0] - l[0]).abs(), (r[1] - l[1]).abs()];
        if miss[0] + miss[1] > worst[0] + worst[1] {
            (at, worst) = (i + 1, miss);
        }
    }
    let detail = format!(
        "at knot [{at}] (strain {}): piece {} ends at value {:.6}, slope {:.6}; piece {} starts at \
         value {:.6}, slope {:.6} (misses {:.2e} and {:.2e} of the curve's scale, tolerance \
         {JOIN_TOLERANCE:.0e})",
        c.knots[at],
        at - 1,
        c.right_end(at - 1)[0],
        c.right_end(at - 1)[1],
        at,
        c.left_end(at)[0],
        c.left_end(at)[1],
        m[0],
        m[1]
    );
    PhysicsCheck::fail(&format!("{field}.knots[{at}]"), rule, detail)
}

/// (strain, load above the first ordinate) at 200 points per piece and at the end.
fn sample(c: &PiecewiseCubic) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in 0..c.coefficients.len() {
        let (a, b) = (c.knots[i], c.knots[i + 1]);
        for k in 0..200 {
            let e = a + (b - a) * k as f64 / 200.0;
            out.push((e, c.eval_piece(i, e) - c.values[0]));
        }
    }
    let n = c.coefficients.len();
    out.push((c.knots[n], c.right_end(n - 1)[0] - c.values[0]));
    out
}

/// Where a loading spline first fails to be positive and increasing, as `loading_rises` samples
/// it: (strain, load, running maximum). The material builder holds its fits to this same rule.
pub fn first_fall(c: &PiecewiseCubic) -> Option<(f64, f64, f64)> {
    let samples = sample(c);
    let peak = samples.iter().fold(0.0f64, |m, s| m.max(s.1));
    let mut top = f64::NEG_INFINITY;
    for &(e, f) in &samples[1..] {
        top = top.max(f);
        if f <= 0.0 || top - f > LOADING_DIP * peak {
            return Some((e, f, top));
        }
    }
    None
}

fn bad(f: &str, r: String) -> Result<(), Failure> {
    Err((f.to_string(), r))
}

impl Material {
    /// Every structural, numeric and physical rule the model relies on; `Err((field, reason))`
    /// for the first that fails.
    pub fn validate(&self) -> Result<(), Failure> {
        self.validate_structure()?;
        match self.physics().into_iter().find(|c| !c.passed) {
            Some(c) => Err((c.field, format!("{}: {}", c.rule, c.detail))),
            None => Ok(()),
        }
    }

    /// The structural and numeric rules only: what [`Material::physics`] needs to run.
    pub fn validate_structure(&self) -> Result<(), Failure> {
        self.check_header()?;
        self.check_creep()?;
        self.check_scalars()?;
        self.check_damping()?;
        self.check_extensions()
    }

    /// The physics the transcription and the model rely on, each rule with its outcome (the
    /// material must pass [`Material::validate_structure`] first).
    pub fn physics(&self) -> Vec<PhysicsCheck> {
        let mut out = Vec::new();
        for (field, c) in [("loading", &self.loading), ("unloading", &self.unloading)] {
            out.push(joins(field, c));
        }
        out.push(self.loading_rises());
        out.push(self.end_load_near_strength());
        out.push(self.creep_rates_not_negative());
        out.push(self.creep_strain_bounded());
        out.push(self.residual_bounds_ordered());
        out
    }

    /// Along the loading spline the load is positive and does not fall: never below its running
    /// maximum by more than [`LOADING_DIP`] of the spline's peak (the fabrics' splines dip by 0.3 %
    /// in their last 2 % of strain, as printed).
    fn loading_rises(&self) -> PhysicsCheck {
        let c = &self.loading;
        let peak = sample(c).iter().fold(0.0f64, |m, s| m.max(s.1));
        let rule = "loads along the loading spline are positive and increasing";
        match first_fall(c) {
            None => PhysicsCheck::pass(
                "loading",
                rule,
                format!("from 0 to {peak:.4} over strains 0 to {}", c.knots[c.knots.len() - 1]),
            ),
            Some((e, f, top)) => PhysicsCheck::fail(
                "loading",
                rule,
                format!("load {f:.6} at strain {e:.6} (running maximum {top:.6}, peak {peak:.6})"),
            ),
        }
    }

    /// The load at the end of the loading spline is of the order of the breaking strength
    /// (between a quarter and four times it; the cord's spline ends at 0.63 of it, the fabrics'
    /// at 1.3).
    fn end_load_near_strength(&self) -> PhysicsCheck {
        let c = &self.loading;
        let n = c.coefficients.len();
        let end = c.right_end(n - 1)[0] - c.values[0];
        let ratio = end / self.breaking_strength;
        let rule = "the loading spline ends near the breaking strength";
        let detail = format!(
            "end load {end:.6} = {ratio:.3} x breaking_strength {} (accepted {}..{})",
            self.breaking_strength, END_LOAD_RATIO.0, END_LOAD_RATIO.1
        );
        let passed = (END_LOAD_RATIO.0..=END_LOAD_RATIO.1).contains(&ratio);
        PhysicsCheck::new(passed, "loading.values", rule, detail)
    }

    /// The creep strain the table can build up stays below [`MAX_CREEP_STRAIN`]: the integral
    /// of each row's rates over the table's times (the rate is zero after the last), times the
    /// rate factor where that is above 1. A rate far beyond any nylon's (found by fuzzing: 1e308
    /// in the cord's table) made TBL2's interpolation overflow to infinity, and that times a
    /// rate factor of 0 NaN: a material that passed its checks and could not be run.
    fn creep_strain_bounded(&self) -> PhysicsCheck {
        let c = &self.creep;
        let rule = "the creep strain the creep table builds up stays below 100 %";
        let scale = c.rate_factor.abs().max(1.0);
        let mut largest = 0.0f64;
        for (j, row) in c.rates.iter().enumerate() {
            let integral: f64 = c
                .times
                .windows(2)
                .zip(row.windows(2))
                .map(|(t, r)| 0.5 * (r[0] + r[1]) * (t[1] - t[0]))
                .sum();
            let strain = integral * scale;
            if strain.is_nan() || strain > MAX_CREEP_STRAIN {
                return PhysicsCheck::fail(
                    &format!("creep.rates[{j}]"),
                    rule,
                    format!(
                        "the rates integrate to {strain} over {} to {} s (rate_factor {})",
                        c.times[0],
                        c.times[c.times.len() - 1],
                        c.rate_factor
                    ),
                );
            }
            largest = largest.max(strain);
        }
        PhysicsCheck::pass("creep.rates", rule, format!("at most {largest:.4}"))
    }

    fn creep_rates_not_negative(&self) -> PhysicsCheck {
        let rule = "creep rates are not negative";
        for (j, row) in self.creep.rates.iter().enumerate() {
            if let Some(i) = row.iter().position(|&r| r < 0.0) {
                return PhysicsCheck::fail(&format!("creep.rates[{j}][{i}]"), rule, format!("found {}", row[i]));
            }
        }
        PhysicsCheck::pass("creep.rates", rule, "every rate >= 0".into())
    }

    /// The residual strain's upper bound ELRL is not below its lower bound ELRR over the loading
    /// spline's strains (equal bounds, as the cord's, are ordered).
    fn residual_bounds_ordered(&self) -> PhysicsCheck {
        let rs = &self.residual_strain;
        let poly = crate::core::material::cubic_through_origin;
        let top = self.loading.knots[self.loading.knots.len() - 1];
        let rule = "residual-strain bounds are ordered (upper >= lower)";
        for k in 0..=200 {
            let e = top * k as f64 / 200.0;
            let (u, l) = (poly(&rs.upper, e), poly(&rs.lower, e));
            if u < l - 1e-9 {
                return PhysicsCheck::fail(
                    "residual_strain",
                    rule,
                    format!("at strain {e:.6}: upper {u:.6} below lower {l:.6}"),
                );
            }
        }
        PhysicsCheck::pass("residual_strain", rule, format!("over strains 0 to {top}"))
    }

    /// The format tag, the name and the two splines.
    fn check_header(&self) -> Result<(), Failure> {
        if self.format != MATERIAL_FORMAT {
            return bad(
                "format",
                format!("expected \"{MATERIAL_FORMAT}\", found \"{}\"", self.format),
            );
        }
        if self.name.trim().is_empty() {
            return bad("name", "must not be empty".into());
        }
        check_cubic("loading", &self.loading)?;
        check_cubic("unloading", &self.unloading)?;
        if self.loading.knots[0] != 0.0 {
            return bad("loading.knots[0]", "the loading curve must start at zero strain".into());
        }
        Ok(())
    }

    /// The creep table: increasing times and loads, one finite row of rates per load.
    fn check_creep(&self) -> Result<(), Failure> {
        let c = &self.creep;
        check_increasing("creep.times", &c.times)?;
        check_increasing("creep.loads", &c.loads)?;
        if c.rates.len() != c.loads.len() {
            return bad(
                "creep.rates",
                format!(
                    "needs one row per load: {} rows for {} loads",
                    c.rates.len(),
                    c.loads.len()
                ),
            );
        }
        for (j, row) in c.rates.iter().enumerate() {
            if row.len() != c.times.len() {
                return bad(
                    &format!("creep.rates[{j}]"),
                    format!("needs {} values (one per time), found {}", c.times.len(), row.len()),
                );
            }
            check_finite(&format!("creep.rates[{j}]"), row)?;
        }
        Ok(())
    }

    /// The scalar coefficients: finite, and positive or non-negative where the model divides or scales by them.
    fn check_scalars(&self) -> Result<(), Failure> {
        let scalars: [(&str, f64); 14] = [
            ("breaking_strength", self.breaking_strength),
            ("creep.rate_factor", self.creep.rate_factor),
            ("residual_strain.offset", self.residual_strain.offset),
            ("residual_strain.relaxation_time", self.residual_strain.relaxation_time),
            ("unloading_rate_exponent", self.unloading_rate_exponent),
            ("strain_rate_limit", self.strain_rate_limit),
            ("guards.elot", self.guards.elot),
            ("guards.els", self.guards.els),
            ("guards.fd3", self.guards.fd3),
            ("guards.rmaxd1", self.guards.rmaxd1),
            ("guards.rmaxd2", self.guards.rmaxd2),
            ("factors.krl", self.factors.krl),
            ("factors.kcr", self.factors.kcr),
            ("factors.kdp", self.factors.kdp),
        ];
        for (f, v) in scalars {
            if !v.is_finite() {
                return bad(f, format!("must be a finite number, found {v}"));
            }
        }
        for (f, v) in [
            ("breaking_strength", self.breaking_strength),
            ("residual_strain.relaxation_time", self.residual_strain.relaxation_time),
            ("strain_rate_limit", self.strain_rate_limit),
            ("guards.elot", self.guards.elot),
            ("guards.els", self.guards.els),
            ("guards.fd3", self.guards.fd3),
            ("guards.rmaxd1", self.guards.rmaxd1),
            ("guards.rmaxd2", self.guards.rmaxd2),
        ] {
            if v <= 0.0 {
                return bad(f, format!("must be positive, found {v}"));
            }
        }
        if self.unloading_rate_exponent <= 0.0 {
            return bad(
                "unloading_rate_exponent",
                format!("must be positive, found {}", self.unloading_rate_exponent),
            );
        }
        for (f, v) in [
            ("factors.krl", self.factors.krl),
            ("factors.kcr", self.factors.kcr),
            ("factors.kdp", self.factors.kdp),
        ] {
            if v < 0.0 {
                return bad(f, format!("must not be negative, found {v}"));
            }
        }
        Ok(())
    }

    /// The residual-strain bounds, the ratio and the damping law.
    fn check_damping(&self) -> Result<(), Failure> {
        check_finite("residual_strain.upper", &self.residual_strain.upper)?;
        check_finite("residual_strain.lower", &self.residual_strain.lower)?;
        check_finite("ratio", &self.ratio)?;
        let damping_numbers: Vec<f64> = match &self.damping {
            Damping::Linear { intercept, rate_slope } => vec![*intercept, *rate_slope],
            Damping::Cubic { coefficients } => coefficients.to_vec(),
            Damping::StrainThreshold {
                intercept,
                strain_gain,
                strain_threshold,
                strain_scale,
                rate_slope,
            } => {
                if !strain_scale.is_finite() || *strain_scale <= 0.0 {
                    return bad(
                        "damping.strain_scale",
                        format!("must be positive, found {strain_scale}"),
                    );
                }
                vec![*intercept, *strain_gain, *strain_threshold, *strain_scale, *rate_slope]
            }
        };
        check_finite("damping", &damping_numbers)?;
        Ok(())
    }

    /// The named extensions' parameters.
    fn check_extensions(&self) -> Result<(), Failure> {
        for (field, v, positive) in self.extensions.parameters() {
            if !v.is_finite() {
                return bad(field, format!("must be a finite number, found {v}"));
            }
            if positive && v <= 0.0 {
                return bad(field, format!("must be positive, found {v}"));
            }
        }
        if let Some(h) = &self.extensions.hump_not_repeated {
            if !(0.0..=1.0).contains(&h.blend) {
                return bad(
                    "extensions.hump_not_repeated.blend",
                    format!("must be between 0 and 1, found {}", h.blend),
                );
            }
        }
        for (field, v) in [
            (
                "extensions.primary_creep_scale.factor",
                self.extensions.primary_creep_scale.as_ref().map(|e| e.factor),
            ),
            (
                "extensions.damping_scale.factor",
                self.extensions.damping_scale.as_ref().map(|e| e.factor),
            ),
            (
                "extensions.residual_strain_scale.factor",
                self.extensions.residual_strain_scale.as_ref().map(|e| e.factor),
            ),
            (
                "extensions.creep_scale.factor",
                self.extensions.creep_scale.as_ref().map(|e| e.factor),
            ),
        ] {
            if let Some(v) = v {
                if v < 0.0 {
                    return bad(field, format!("must not be negative, found {v}"));
                }
            }
        }
        Ok(())
    }
}

fn check_finite(field: &str, v: &[f64]) -> Result<(), Failure> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err((
            format!("{field}[{i}]"),
            format!("must be a finite number, found {}", v[i]),
        )),
        None => Ok(()),
    }
}

fn check_increasing(field: &str, v: &[f64]) -> Result<(), Failure> {
    if v.len() < 2 {
        return Err((field.to_string(), format!("needs at least 2 values, found {}", v.len())));
    }
    check_finite(field, v)?;
    // finite already, so `<=` is the negation of `>`
    match v.windows(2).position(|w| w[1] <= w[0]) {
        Some(i) => Err((
            field.to_string(),
            format!(
                "knots not increasing: [{}] = {} then [{}] = {}",
                i,
                v[i],
                i + 1,
                v[i + 1]
            ),
        )),
        None => Ok(()),
    }
}

fn check_cubic(field: &str, c: &PiecewiseCubic) -> Result<(), Failure> {
    check_increasing(&format!("{field}.knots"), &c.knots)?;
    let n = c.knots.len();
    if c.values.len() != n {
        return Err((
            format!("{field}.values"),
            format!("wrong array length: needs {n} (one per knot), found {}", c.values.len()),
        ));
    }
    if c.coefficients.len() != n - 1 {
        return Err((
            format!("{field}.coefficients"),
            format!(
                "wrong array length: needs {} (one row per piece), found {}",
                n - 1,
                c.coefficients.len()
            ),
        ));
    }
    check_finite(&format!("{field}.values"), &c.values)?;
    for (i, row) in c.coefficients.iter().enumerate() {
        check_finite(&format!("{field}.coefficients[{i}]"), row)?;
    }
    Ok(())
}
