//! Round trips: a campaign synthesized from a known material through `synth`'s realistic chain
//! (per-test calibration errors, galvanometers, correlated reading noise, Table 2's matrix, creep
//! tests and static pulls), built back without reading the material, and measured against it.
//! The acceptance tests of the builder (tests/builder/round_trip.rs) and the study that repeats
//! them over seeds (`madlot study build-heldout`) measure the same way, here.

use crate::builder::{BuildConfig, BuildError, Built, Verification, build};
use crate::core::material::{Damping, Material, MaterialError};
use crate::diagnose::synth::{SynthConfig, Truth, available_conditions, synthesize};
use serde::Serialize;

/// The four round trips of the acceptance: (name, the Table 2 matrix it is dropped through,
/// seed). `made-up` is [`made_up`].
pub const CASES: [(&str, &str, u64); 4] = [
    ("cord", "cord", 11),
    ("warp", "warp", 12),
    ("fill", "fill", 13),
    ("made-up", "cord", 14),
];

/// Bootstrap resamples of a round trip's build (fewer than the command's 100: the round trips
/// measure the material, not its intervals).
pub const BOOTSTRAP: usize = 20;

/// What a round trip measured.
#[derive(Debug, Clone, Serialize)]
pub struct Measured {
    /// RMS and largest error of the recovered calibration errors, and the mean error (bias), fractions.
    pub cal_rms: f64,
    pub cal_max: f64,
    pub cal_bias: f64,
    /// Largest relative error of the loading curve over the data's strains where the true load
    /// is at least 10 % of its value at the range's end; and over the middle of the range (20 to
    /// 80 % of its strain), where most drops' loadings lie.
    pub loading_max: f64,
    pub loading_middle: f64,
    /// Held-out conditions inside the built range: median and largest ratio of the held-out
    /// trace error to the true material's on the same records.
    pub trace_ratio_median: f64,
    pub trace_ratio_max: f64,
    /// Largest held-out first-peak error, and the median of the second-peak errors' magnitude.
    pub peak1_max: f64,
    pub peak2_median: f64,
    /// In sample: mean trace error of the built and of the true material.
    pub in_sample: (f64, f64),
}

/// The material of a round trip by its name in [`CASES`]: a built-in one, or `made-up`.
pub fn material(name: &str) -> Result<Material, MaterialError> {
    if name == "made-up" {
        Ok(made_up())
    } else {
        Material::builtin(name)
    }
}

/// A material that is none of the three: stiffer by a quarter, more damping at rate, a smaller
/// residual strain, a breaking strength of 500 lb; dropped through the cord's matrix.
pub fn made_up() -> Material {
    let mut m = Material::builtin("cord").expect("built-in");
    m.name = "made-up".into();
    m.breaking_strength = 500.0;
    for v in &mut m.loading.values {
        *v *= 1.25;
    }
    for c in &mut m.loading.coefficients {
        c.iter_mut().for_each(|x| *x *= 1.25);
    }
    m.residual_strain.upper = m.residual_strain.upper.map(|c| 0.7 * c);
    m.residual_strain.lower = m.residual_strain.upper;
    m.residual_strain.offset = 0.0;
    m.damping = Damping::Linear {
        intercept: 0.7,
        rate_slope: 0.3,
    };
    m.creep.loads = vec![0.0, 100.0, 1250.0];
    m.validate().expect("a valid material");
    m
}

/// A round trip's campaign: `data` dropped through `conditions_of`'s matrix (every condition,
/// two replicates) with the slow tests, through `synth`'s chain.
pub fn synth_config(data: &Material, conditions_of: &str, seed: u64) -> SynthConfig {
    let mut cfg = SynthConfig::new(conditions_of, vec![], seed);
    cfg.conditions = available_conditions(conditions_of);
    cfg.replicates = 2;
    cfg.slow_tests = true;
    cfg.hidden.data_material = Some(data.clone());
    cfg
}

/// Synthesize the round trip's campaign ([`synth_config`]), build it back and measure it.
pub fn round_trip(data: &Material, conditions_of: &str, seed: u64) -> Result<(Built, Truth, Measured), BuildError> {
    let (campaign, truth) = synthesize(&synth_config(data, conditions_of, seed)).map_err(|e| BuildError {
        stage: "synth",
        reason: format!("no Table 2 matrix of \"{conditions_of}\": {e}"),
    })?;
    let mut b = BuildConfig::new("round-trip");
    b.strength = Some(data.breaking_strength);
    b.bootstrap = BOOTSTRAP;
    b.compare = Some(("truth".into(), data.clone()));
    let built = build(&campaign, &b, &|| {})?;
    let m = measure(&built, &truth, data);
    Ok((built, truth, m))
}

/// Measure a built material against the truth it was synthesized from.
pub fn measure(built: &Built, truth: &Truth, data: &Material) -> Measured {
    let r = &built.report;
    let mut errs = Vec::new();
    for cal in &r.calibration {
        if let Some((_, lc, dc)) = truth.calibration.iter().find(|c| c.0 == cal.id) {
            errs.push(cal.load_error - lc);
            errs.push(cal.displacement_error - dc);
        }
    }
    let n = errs.len() as f64;
    let cal_rms = (errs.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    let cal_max = errs.iter().map(|e| e.abs()).fold(0.0, f64::max);
    let cal_bias = errs.iter().sum::<f64>() / n;
    let (t, b) = (&data.loading, &built.material.loading);
    let top = b.knots[5];
    let floor = 0.1 * t.above_origin(top);
    let off = |lo: f64, hi: f64| {
        (1..=400)
            .map(|i| top * i as f64 / 400.0)
            .filter(|&e| t.above_origin(e) >= floor && e >= lo * top && e <= hi * top)
            .map(|e| (b.above_origin(e) / t.above_origin(e) - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (loading_max, loading_middle) = (off(0.0, 1.0), off(0.2, 0.8));
    let mut ratios = Vec::new();
    let mut p1 = 0.0f64;
    let mut p2 = Vec::new();
    let truth_v = r.verification.get(1);
    if let (Some(held), Some(truth_v)) = (&r.heldout, truth_v) {
        for a in held.tests.iter().filter(|a| !a.outside_model) {
            let Some(tv) = truth_v.tests.iter().find(|x| x.id == a.id) else {
                continue;
            };
            ratios.push(a.trace_error / tv.trace_error);
            p1 = p1.max(a.peak_error(0).map_or(f64::NAN, f64::abs));
            if let Some(e) = a.peak_error(1) {
                p2.push(e.abs());
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let mean_trace = |v: Option<&Verification>| {
        v.map_or(f64::NAN, |v| {
            v.tests.iter().map(|a| a.trace_error).sum::<f64>() / v.tests.len() as f64
        })
    };
    Measured {
        cal_rms,
        cal_max,
        cal_bias,
        loading_max,
        loading_middle,
        trace_ratio_max: ratios.iter().cloned().fold(0.0, f64::max),
        trace_ratio_median: median(&mut ratios),
        peak1_max: p1,
        peak2_median: median(&mut p2),
        in_sample: (mean_trace(r.verification.first()), mean_trace(truth_v)),
    }
}
