//! The checks a material must pass on load: the structure and the numbers the model relies on.
//! Each failure names the field and the reason, and the first one found is reported.

use super::material::{Damping, MATERIAL_FORMAT, Material};
use super::spline::PiecewiseCubic;

/// A failed check: the field path and the reason.
type Failure = (String, String);

fn bad(f: &str, r: String) -> Result<(), Failure> {
    Err((f.to_string(), r))
}

impl Material {
    /// Every structural and numeric rule the model relies on; `Err((field, reason))`.
    pub fn validate(&self) -> Result<(), Failure> {
        self.check_header()?;
        self.check_creep()?;
        self.check_scalars()?;
        self.check_damping()?;
        self.check_extensions()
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
