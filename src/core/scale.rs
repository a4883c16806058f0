//! McCarty's similarity rule (Section VII, Recommendations): "The subroutine models developed
//! should be used to roughly model other similar materials ... simply by scaling minimum breaking
//! strengths and strains."
//!
//! [`scale`] writes the material of a similar cord or fabric whose loads are `k` times the
//! original's (`k` = new breaking strength / old) and whose strains are `s` times. Every rule
//! below is derived from the force law of [`crate::core::model`] so that the scaled model,
//! driven along the strain history `s*e(t)` (same times), gives `k` times the original's loads
//! along `e(t)`, exactly but for rounding: strains enter the model only through their ratios to
//! the material's strain-valued data, and loads only through the load-valued data. Times are not
//! scaled.
//! `tests/model/scale.rs` checks the property; docs/scale.md tabulates the rules.

use crate::core::extensions::{Extensions, Fitted, Rupture, TertiaryCreep};
use crate::core::material::{Creep, Damping, Guards, LoadUnit, Material, ResidualStrain};
use crate::core::spline::PiecewiseCubic;

/// The strain factors accepted as "a similar material": outside them the construction (and so
/// the shape of the curves) cannot be the same.
pub const SIMILAR_STRAIN_FACTOR: (f64, f64) = (0.2, 5.0);

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScaleError {
    #[error("the new breaking strength must be a finite number above zero, got {0}")]
    Strength(f64),
    #[error("the strain factor must be a finite number above zero, got {0}")]
    StrainFactor(f64),
    #[error(
        "the strain factor {0} is outside {lo}..{hi}: a material whose strains are that many times \
         the original's is not a similar material (the rule assumes the same construction and nylon)",
        lo = SIMILAR_STRAIN_FACTOR.0,
        hi = SIMILAR_STRAIN_FACTOR.1
    )]
    NotSimilar(f64),
    #[error("the original material's breaking_strength must be a finite number above zero, got {0}")]
    OriginalStrength(f64),
    #[error("extension `{field}` cannot be scaled exactly: {reason}")]
    Extension { field: &'static str, reason: String },
}

/// The material scaled to breaking strength `strength` (loads times `strength /
/// m.breaking_strength`) and strains times `strain_factor`, named `<name>-<strength>`, its title
/// and source stating the assumption (the source names the original as material `<name>`).
pub fn scale(m: &Material, strength: f64, strain_factor: f64) -> Result<Material, ScaleError> {
    scale_from(m, &format!("material `{}`", m.name), strength, strain_factor)
}

/// [`scale`], with `origin` (a built-in's or a file's name) written into the source.
pub fn scale_from(m: &Material, origin: &str, strength: f64, strain_factor: f64) -> Result<Material, ScaleError> {
    if !(strength.is_finite() && strength > 0.0) {
        return Err(ScaleError::Strength(strength));
    }
    let s = strain_factor;
    if !(s.is_finite() && s > 0.0) {
        return Err(ScaleError::StrainFactor(s));
    }
    if !(SIMILAR_STRAIN_FACTOR.0..=SIMILAR_STRAIN_FACTOR.1).contains(&s) {
        return Err(ScaleError::NotSimilar(s));
    }
    let b = m.breaking_strength;
    if !(b.is_finite() && b > 0.0) {
        return Err(ScaleError::OriginalStrength(b));
    }
    let k = strength / b;
    let unit = match m.load_unit {
        LoadUnit::Pound => "lbf",
        LoadUnit::PoundPerInch => "lbf/in",
    };
    let strains = if s == 1.0 {
        String::new()
    } else {
        format!(", strains x {s}")
    };
    let rs = &m.residual_strain;
    let g = &m.guards;
    Ok(Material {
        format: m.format.clone(),
        name: format!("{}-{strength}", m.name),
        title: format!(
            "{}, scaled to {strength} {unit} minimum breaking strength{strains}",
            m.title
        ),
        source: format!(
            "scaled from {origin} by McCarty's similarity rule (Section VII): loads x {k} (breaking \
             strength {b} -> {strength} {unit}), strains x {s}; assumes the same construction and \
             nylon, so the shape of every curve is the same (times and the dimensionless terms \
             unchanged). Original source: {}",
            m.source
        ),
        load_unit: m.load_unit,
        breaking_strength: strength,
        // FS(ELO): the argument is a strain, the value a load.
        loading: spline(&m.loading, s, k),
        // FD4(ELS): ELS = (ELM1-ELO)/(ELM1-ELR) is a ratio of strains, so only the load scales.
        unloading: spline(&m.unloading, 1.0, k),
        creep: Creep {
            // TC: time under load, not scaled.
            times: m.creep.times.clone(),
            // FC: loads.
            loads: m.creep.loads.iter().map(|f| f * k).collect(),
            // CSR: strain per second, so the creep strain EC scales as every other strain.
            rates: m
                .creep
                .rates
                .iter()
                .map(|row| row.iter().map(|r| r * s).collect())
                .collect(),
            rate_factor: m.creep.rate_factor,
        },
        // ELR(ELM) -> s*ELR(ELM/s): c1 ELM + c2 ELM^2 + c3 ELM^3 has [c1, c2/s, c3/s^2].
        residual_strain: ResidualStrain {
            upper: poly(&rs.upper, s, s),
            lower: poly(&rs.lower, s, s),
            offset: rs.offset * s,
            relaxation_time: rs.relaxation_time,
        },
        // RATIO(ELM1) is dimensionless -> RATIO(ELM1/s); FD3's (ELM1-ELR)/(ELM-ELR) is scale free.
        ratio: poly(&m.ratio, s, 1.0),
        damping: damping(&m.damping, s),
        // a power of DELO/RMAXD2, a ratio of strain rates
        unloading_rate_exponent: m.unloading_rate_exponent,
        // DELO, a strain rate: the warning flags the same steps
        strain_rate_limit: m.strain_rate_limit * s,
        guards: Guards {
            // added to ELM-ELR (a strain) in ELOT
            elot: g.elot * s,
            // added to ELM1-ELR (a strain) in ELS, a ratio of strains
            els: g.els * s,
            // added to ELM-ELR (a strain) in FD3's ratio of strains
            fd3: g.fd3 * s,
            // RMAXD1's floor, a strain rate (read only as such: DELO < 0 replaces it)
            rmaxd1: g.rmaxd1 * s,
            // RMAXD2's floor, a strain rate under DELO/RMAXD2
            rmaxd2: g.rmaxd2 * s,
        },
        // KRL, KCR, KDP: dimensionless factors
        factors: m.factors,
        extensions: extensions(&m.extensions, s)?,
    })
}

/// `f'(v) = k f(v/s)`: knots `x s`, values `x k`, coefficient of `D^n` `x k/s^n`.
fn spline(c: &PiecewiseCubic, s: f64, k: f64) -> PiecewiseCubic {
    PiecewiseCubic {
        knots: c.knots.iter().map(|a| a * s).collect(),
        values: c.values.iter().map(|o| o * k).collect(),
        coefficients: c
            .coefficients
            .iter()
            .map(|[c1, c2, c3]| [c1 * k / s, c2 * k / (s * s), c3 * k / (s * s * s)])
            .collect(),
    }
}

/// `p'(e) = out * p(e/s)` for `p(e) = ((c3 e + c2) e + c1) e`: `[c1 out/s, c2 out/s^2, c3 out/s^3]`.
fn poly(c: &[f64; 3], s: f64, out: f64) -> [f64; 3] {
    [c[0] * out / s, c[1] * out / (s * s), c[2] * out / (s * s * s)]
}

/// VSFD is dimensionless; DELOMAX (a strain rate) and ELM (a strain) scale by `s`.
fn damping(d: &Damping, s: f64) -> Damping {
    match *d {
        Damping::Linear { intercept, rate_slope } => Damping::Linear {
            intercept,
            rate_slope: rate_slope / s,
        },
        Damping::Cubic { coefficients } => Damping::Cubic {
            coefficients: poly(&coefficients, s, 1.0),
        },
        Damping::StrainThreshold {
            intercept,
            strain_gain,
            strain_threshold,
            strain_scale,
            rate_slope,
        } => Damping::StrainThreshold {
            intercept,
            // multiplies the dimensionless max(ELM-threshold, 0)/strain_scale
            strain_gain,
            strain_threshold: strain_threshold * s,
            strain_scale: strain_scale * s,
            rate_slope: rate_slope / s,
        },
    }
}

/// A strain-valued extension parameter times `s`, its fitted interval with it.
fn strain_fitted(f: &Option<Fitted>, s: f64) -> Option<Fitted> {
    f.as_ref().map(|f| Fitted {
        intervals: f.intervals.iter().map(|(a, b)| (a * s, b * s)).collect(),
        ..f.clone()
    })
}

/// The named extensions: strains times `s`, dimensionless terms and times unchanged; a term that
/// reads an absolute strain rate (rate stiffening) is refused unless `s` is 1.
fn extensions(e: &Extensions, s: f64) -> Result<Extensions, ScaleError> {
    // Destructured without `..`: a new extension must be given its rule here to compile.
    let Extensions {
        reload_stiffening,
        hump_not_repeated,
        primary_creep_scale,
        tertiary_creep,
        relaxation_time,
        rate_stiffening,
        temperature_softening,
        cyclic_stiffening,
        damping_scale,
        rupture,
        residual_strain_scale,
        creep_scale,
        stiffness_scale,
    } = e;
    if rate_stiffening.is_some() && s != 1.0 {
        return Err(ScaleError::Extension {
            field: "extensions.rate_stiffening.beta",
            reason: format!(
                "it multiplies the stiffness by 1 + beta*log10(DELOMAX / 1 s^-1), an absolute strain \
                 rate, which no beta reproduces with DELOMAX x {s}; remove it, or keep the strain \
                 factor 1"
            ),
        });
    }
    Ok(Extensions {
        // ELOT' = ELM (ELOT/ELM)^exponent: a power of a ratio of strains
        reload_stiffening: reload_stiffening.clone(),
        // a blend of two loads with the ratio ELOT/ELM
        hump_not_repeated: hump_not_repeated.clone(),
        // a factor on the creep rate, switched by time
        primary_creep_scale: primary_creep_scale.clone(),
        // (EC/onset_strain)^3: a creep strain over a strain
        tertiary_creep: tertiary_creep.as_ref().map(|t| TertiaryCreep {
            onset_strain: t.onset_strain * s,
            fitted: strain_fitted(&t.fitted, s),
        }),
        // a time
        relaxation_time: relaxation_time.clone(),
        // refused above unless s is 1, where it is unchanged
        rate_stiffening: rate_stiffening.clone(),
        // per degree of temperature, on a dimensionless factor
        temperature_softening: temperature_softening.clone(),
        // a dimensionless factor per loading cycle
        cyclic_stiffening: cyclic_stiffening.clone(),
        // a factor on FD
        damping_scale: damping_scale.clone(),
        // compared with EL, a strain
        rupture: rupture.as_ref().map(|r| Rupture {
            strain: r.strain * s,
            fitted: strain_fitted(&r.fitted, s),
        }),
        // a factor on ELR
        residual_strain_scale: residual_strain_scale.clone(),
        // a factor on the creep rate
        creep_scale: creep_scale.clone(),
        // a factor on FS
        stiffness_scale: stiffness_scale.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_factors_change_nothing_but_the_text() {
        for name in ["cord", "warp", "fill"] {
            let m = Material::builtin(name).unwrap();
            let same = scale(&m, m.breaking_strength, 1.0).unwrap();
            let text = Material {
                name: m.name.clone(),
                title: m.title.clone(),
                source: m.source.clone(),
                ..same
            };
            assert_eq!(text, m, "{name}");
        }
    }

    #[test]
    fn bad_factors_are_refused() {
        let m = Material::builtin("cord").unwrap();
        for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(scale(&m, v, 1.0), Err(ScaleError::Strength(_))));
            assert!(matches!(scale(&m, 550.0, v), Err(ScaleError::StrainFactor(_))));
        }
        assert_eq!(scale(&m, 550.0, 5.5), Err(ScaleError::NotSimilar(5.5)));
        assert_eq!(scale(&m, 550.0, 0.1), Err(ScaleError::NotSimilar(0.1)));
    }
}
