//! The report's adjustment factors as fitted terms: `residual_strain_scale` is KRL,
//! `creep_scale` is KCR and `stiffness_scale` scales the loading characteristic. With the factor
//! in the extension or in `factors`, a drop test must be the same to the bit; at 1 the term
//! leaves the report's model unchanged; and each acts on what it names.

use madlot::Material;
use madlot::core::extensions::{CreepScale, ResidualStrainScale, StiffnessScale};
use madlot::core::model::{Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, RunConfig};

fn drop(m: Material) -> droptest::Run {
    let width = if m.is_fabric() { 2.17 } else { 1.0 };
    let model = Model::new(m, Sample { length: 3.28, width }, Options::default());
    droptest::run(&model, &DropTest::free_drop(0.274, 2.86), &RunConfig::default())
}

fn loads(r: &droptest::Run) -> Vec<u64> {
    r.series.iter().map(|p| p.load_lbf.to_bits()).collect()
}

#[test]
fn residual_strain_scale_is_krl_and_creep_scale_is_kcr() {
    for name in ["cord", "warp", "fill"] {
        let base = Material::builtin(name).unwrap();
        let mut ext = base.clone();
        ext.extensions.residual_strain_scale = Some(ResidualStrainScale {
            factor: 1.4,
            fitted: None,
        });
        let mut krl = base.clone();
        krl.factors.krl = 1.4;
        let reference = loads(&drop(base.clone()));
        let with_krl = loads(&drop(krl));
        // not vacuous: the factor moves the drop
        assert_ne!(with_krl, reference, "{name}: KRL 1.4 changes nothing");
        assert_eq!(loads(&drop(ext)), with_krl, "{name}: KRL");

        let mut ext = base.clone();
        ext.extensions.creep_scale = Some(CreepScale {
            factor: 2.5,
            fitted: None,
        });
        let mut kcr = base.clone();
        kcr.factors.kcr = 2.5;
        let with_kcr = loads(&drop(kcr));
        assert_ne!(with_kcr, reference, "{name}: KCR 2.5 changes nothing");
        assert_eq!(loads(&drop(ext)), with_kcr, "{name}: KCR");
    }
}

#[test]
fn factor_terms_at_one_leave_the_report_model() {
    let base = Material::builtin("cord").unwrap();
    let reference = loads(&drop(base.clone()));
    let mut m = base.clone();
    m.extensions.residual_strain_scale = Some(ResidualStrainScale {
        factor: 1.0,
        fitted: None,
    });
    m.extensions.creep_scale = Some(CreepScale {
        factor: 1.0,
        fitted: None,
    });
    m.extensions.stiffness_scale = Some(StiffnessScale {
        factor: 1.0,
        fitted: None,
    });
    assert_eq!(loads(&drop(m)), reference);
}

#[test]
fn stiffness_scale_softens_the_line() {
    let base = drop(Material::builtin("cord").unwrap());
    let mut m = Material::builtin("cord").unwrap();
    m.extensions.stiffness_scale = Some(StiffnessScale {
        factor: 0.9,
        fitted: None,
    });
    let soft = drop(m);
    // a softer line stretches further and stops the sled with a lower peak
    assert!(
        soft.peak_load_lbf < base.peak_load_lbf,
        "{} {}",
        soft.peak_load_lbf,
        base.peak_load_lbf
    );
    assert!(
        soft.peak_strain > base.peak_strain,
        "{} {}",
        soft.peak_strain,
        base.peak_strain
    );
}

#[test]
fn factor_terms_are_checked_like_the_other_extensions() {
    let mut m = Material::builtin("cord").unwrap();
    m.extensions.stiffness_scale = Some(StiffnessScale {
        factor: 0.0,
        fitted: None,
    });
    let e = format!("{:?}", m.validate().unwrap_err());
    assert!(e.contains("extensions.stiffness_scale.factor"), "{e}");
    let mut m = Material::builtin("cord").unwrap();
    m.extensions.residual_strain_scale = Some(ResidualStrainScale {
        factor: -1.0,
        fitted: None,
    });
    let e = format!("{:?}", m.validate().unwrap_err());
    assert!(e.contains("extensions.residual_strain_scale.factor"), "{e}");
}
