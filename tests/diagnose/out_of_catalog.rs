//! Causes outside the catalog: the campaign hides an effect no candidate represents, and
//! `diagnose` must say that the catalog does not explain the data (`unexplained`), name no
//! cause, write no extension, and describe where the model misses.

use madlot::Material;
use madlot::diagnose::synth::{Hidden, SynthConfig, synthesize};
use madlot::diagnose::{ADEQUACY_RATIO, Decision, DiagnoseConfig, Diagnosis, MISFIT_RATIO, Status, diagnose};

fn run(material: &str, hidden: Hidden, seed: u64) -> Diagnosis {
    let mut cfg = SynthConfig::new(material, vec![], seed);
    cfg.hidden = hidden;
    let (c, _) = synthesize(&cfg).unwrap();
    diagnose(&c, &DiagnoseConfig::default(), &|| {})
}

/// No cause named, nothing accepted or written, the misfit left systematic, and the misses
/// listed; returns the features that miss, with their direction.
fn assert_unexplained(d: &Diagnosis) -> Vec<(&'static str, &'static str)> {
    assert_eq!(
        d.verdict.status,
        Status::Unexplained,
        "{:?}: {}",
        d.verdict.causes,
        d.verdict.reason
    );
    assert!(d.verdict.causes.is_empty());
    assert!(
        d.verdict.reason.starts_with("the catalog does not explain the data"),
        "{}",
        d.verdict.reason
    );
    assert!(d.extended_material.is_none());
    assert!(d.candidates.iter().all(|c| c.decision != Decision::Accepted));
    // every partial candidate is in the table as partial, and leaves the misfit systematic
    for p in &d.verdict.partial {
        let c = d.candidates.iter().find(|c| c.id == p.id).unwrap();
        assert_eq!(c.decision, Decision::Partial, "{}", p.id);
    }
    assert!(d.misfit_ratio.unwrap() > MISFIT_RATIO);
    if let Some(r) = d.residual_misfit_ratio {
        assert!(r > ADEQUACY_RATIO, "left {r}");
    }
    assert!(!d.misses.is_empty());
    for m in &d.misses {
        assert!(m.misfit_ratio > MISFIT_RATIO);
        assert!(m.conditions_in_direction * 2 >= m.conditions);
    }
    d.misses.iter().map(|m| (m.feature, m.direction)).collect()
}

/// The campaign file gives every sample 12 % longer than the one tested (8 % leaves a misfit
/// ratio of 4.85, just above the adequacy threshold: docs/diagnosis.md). No candidate is a
/// sample length: `displacement_gain` rescales the recorded displacement only, while a shorter
/// sample is stiffer (k = EA/LO), so the sled's motion itself differs. `stiffness_scale`
/// multiplies the load at a given strain, but a wrong length misreads the strain itself, so the
/// load law is read along a compressed strain axis (a change of shape for a curve that is no
/// power law), and creep and residual strain, lengths too, are misread alike. The real, shorter
/// sample is stiffer: its pulses and periods are shorter than the model's.
#[test]
fn a_wrong_sample_length_is_unexplained_with_shorter_pulses() {
    let d = run(
        "cord",
        Hidden {
            sample_length_error: 0.12,
            ..Hidden::default()
        },
        5,
    );
    let misses = assert_unexplained(&d);
    let top: Vec<_> = misses.iter().take(4).collect();
    assert!(top.contains(&&("log pulse width 1", "below")), "{misses:?}");
    assert!(top.contains(&&("period 1-2 (s)", "below")), "{misses:?}");
}

/// The loading curve stretched along the strain axis by 15 % (each load reached at 15 % more
/// strain): a change of the force law's shape with strain, the same in every test. The catalog's
/// material terms act on the reload after slack, on rates, temperature, cycles, creep or the
/// unloading decrement; the one on the first loading at every rate, `stiffness_scale`,
/// multiplies the load by one factor at every strain, while the stretch's ratio F(x/s)/F(x)
/// follows the curve's local exponent, which is not constant on a curve that is no power law
/// (and `diagnose` reports it unexplained, not stiffness_scale). The measurement terms rescale records,
/// not the sled's motion. The softer line carries less load at the peaks.
#[test]
fn a_stretched_loading_curve_is_unexplained_with_lower_peak_loads() {
    let mut m = Material::builtin("cord").unwrap();
    let s = 1.15;
    for k in &mut m.loading.knots {
        *k *= s;
    }
    // F_new(x) = F(x / s): the cubic in (x - knot) rescaled term by term, continuity kept
    for c in &mut m.loading.coefficients {
        c[0] /= s;
        c[1] /= s * s;
        c[2] /= s * s * s;
    }
    m.validate_structure().unwrap();
    let d = run(
        "cord",
        Hidden {
            data_material: Some(m),
            ..Hidden::default()
        },
        3,
    );
    let misses = assert_unexplained(&d);
    assert!(
        misses
            .iter()
            .any(|(f, dir)| f.starts_with("log peak load") && *dir == "below"),
        "{misses:?}"
    );
}
