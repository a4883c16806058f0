//! EXTEND from peaks only (a campaign like Table 2's): one point of the loading curve per test.
//!
//! At a drop's first peak the sled is at rest and the line on its first loading, so the peak
//! load is the loading curve at the peak's loading strain: the measured peak strain less the
//! creep strain gathered on the way up. That creep strain is not measured: it is taken from the
//! test simulated with the curve being fitted, which is refitted until the points settle. With
//! one point per test there is no calibration check (OKDATA needs the traces), nothing of the
//! unloading, the residual strain or the damping (they come from a base material), and the
//! curve is a cubic through the origin: the toe below the smallest peak is not measured.

use crate::builder::extend::{self, Spline};
use crate::campaign::Test;
use crate::core::material::{Creep, Material};
use crate::core::model::{Model, Options, Sample};
use crate::sim::droptest::{self, RunConfig};
use rayon::prelude::*;
use serde::Serialize;

/// Refits of the creep correction.
const ITERATIONS: usize = 4;

#[derive(Debug, Clone, Serialize)]
pub struct PeakPoint {
    pub id: String,
    /// Peak strain as measured (EL).
    pub strain: f64,
    /// Peak load, material unit.
    pub load: f64,
    /// EC at the peak, from the simulated test.
    pub creep_strain: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PeaksFit {
    pub points: Vec<PeakPoint>,
    pub loading: Spline,
    pub strain_range: f64,
    /// Tests left out, with the reason.
    pub left_out: Vec<String>,
    pub rms_load: f64,
}

/// The material of a peaks fit: the loading curve fitted, the rest from `base`.
pub fn assemble(f: &PeaksFit, base: &Material, creep: &Creep, head: (&str, &str, &str), strength: f64) -> Material {
    let mut m = base.clone();
    m.name = head.0.to_string();
    m.title = head.1.to_string();
    m.source = head.2.to_string();
    m.loading = f.loading.to_piecewise();
    m.creep = creep.clone();
    m.breaking_strength = strength;
    m.extensions = Default::default();
    m
}

/// EC when the simulated drop first reaches `strain` (or at its peak).
fn creep_at(m: &Material, t: &Test, width: f64, strain: f64) -> Option<f64> {
    let drop = t.drop_test()?;
    let model = Model::new(
        m.clone(),
        Sample {
            length: t.sample_length_ft,
            width,
        },
        Options::default(),
    );
    let cfg = RunConfig {
        duration: 1.0,
        dt: 1e-5,
        ..Default::default()
    };
    let mut best: Option<(f64, f64)> = None; // (strain, EC) at the running maximum
    let mut reached = None;
    droptest::run_with(&model, &drop, &cfg, |p| {
        if reached.is_none() {
            if p.strain >= strain {
                reached = Some(p.creep_strain);
            } else if best.is_none_or(|b| p.strain > b.0) {
                best = Some((p.strain, p.creep_strain));
            }
        }
    });
    reached.or(best.map(|b| b.1))
}

pub fn fit(tests: &[&Test], base: &Material, creep: &Creep, strength: f64, fabric: bool) -> Result<PeaksFit, String> {
    let mut left_out = Vec::new();
    let mut use_: Vec<(&Test, f64, f64, f64)> = Vec::new(); // test, width, strain, load
    for t in tests {
        let p = t.peaks().expect("peaks tests");
        let width = if fabric { t.width_in.unwrap_or(1.0) } else { 1.0 };
        let load = if fabric {
            t.peak_load_per_in()
        } else {
            t.peak_load_total_lbf()
        };
        match (load, t.drop_test()) {
            (Some(l), Some(d)) if l > 0.0 && p.peak_strain > 0.0 && d.mass.is_finite() => {
                use_.push((t, width, p.peak_strain, l))
            }
            _ => left_out.push(format!("{}: no mass, load or strain to use", t.id)),
        }
    }
    if use_.len() < 3 {
        return Err(format!(
            "{} peaks usable; a loading curve from peaks needs at least 3 at different peak strains",
            use_.len()
        ));
    }
    let terms = (use_.len() - 1).min(3);
    let mut ec = vec![0.0; use_.len()];
    let mut spline = None;
    for _ in 0..ITERATIONS {
        let pts: Vec<(f64, f64)> = use_.iter().zip(&ec).map(|(u, e)| (u.2 - e, u.3)).collect();
        let top = pts.iter().map(|p| p.0).fold(0.0, f64::max) * 1.0001;
        // with six peaks or more, a knot for the toe; fewer, a cubic
        let s = (pts.len() >= 6)
            .then(|| extend::fit_one_knot(&pts, top))
            .flatten()
            .or_else(|| extend::fit_cubic(&pts, top, terms))
            .ok_or_else(|| "the peaks do not determine a loading curve (too few distinct peak strains)".to_string())?;
        if let Some(e) = extend::not_rising(&s, top) {
            return Err(format!(
                "the peaks give a loading curve that does not rise at strain {e:.4}: they disagree with each other"
            ));
        }
        let mut m = base.clone();
        m.loading = s.to_piecewise();
        m.creep = creep.clone();
        m.breaking_strength = strength;
        m.extensions = Default::default();
        ec = use_
            .par_iter()
            .map(|u| creep_at(&m, u.0, u.1, u.2).unwrap_or(0.0))
            .collect();
        spline = Some((s, top));
    }
    let (loading, top) = spline.expect("iterated");
    let points: Vec<PeakPoint> = use_
        .iter()
        .zip(&ec)
        .map(|(u, e)| PeakPoint {
            id: u.0.id.clone(),
            strain: u.2,
            load: u.3,
            creep_strain: *e,
        })
        .collect();
    let rms = (points
        .iter()
        .map(|p| (loading.value(p.strain - p.creep_strain) - p.load).powi(2))
        .sum::<f64>()
        / points.len() as f64)
        .sqrt();
    Ok(PeaksFit {
        points,
        loading,
        strain_range: top,
        left_out,
        rms_load: rms,
    })
}
