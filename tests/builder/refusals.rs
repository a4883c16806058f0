//! What the chain cannot fit is refused with the stage and the test that would supply it, and
//! a peaks campaign builds the loading curve only.

use madlot::Material;
use madlot::builder::{BuildConfig, build};
use madlot::campaign::table2_campaign;
use madlot::diagnose::synth::{SynthConfig, synthesize};

#[test]
fn too_few_drops_name_the_stage_and_the_remedy() {
    let mut cfg = SynthConfig::new("cord", vec![], 3);
    cfg.conditions = 2;
    cfg.replicates = 1;
    let (c, _) = synthesize(&cfg).unwrap();
    let mut b = BuildConfig::new("x");
    b.strength = Some(400.0);
    let e = build(&c, &b, &|| {}).err().expect("two drops are refused");
    assert_eq!(e.stage, "EXTEND");
    assert!(e.reason.contains("at least 3"), "{e}");
}

#[test]
fn no_strength_is_refused_before_any_work() {
    let (c, _) = synthesize(&SynthConfig::new("cord", vec![], 3)).unwrap();
    let e = build(&c, &BuildConfig::new("x"), &|| {}).err().expect("no strength");
    assert!(e.reason.contains("--strength"), "{e}");
}

#[test]
fn peaks_alone_need_a_base_and_give_the_loading_curve() {
    let c = table2_campaign("cord").unwrap();
    let e = build(&c, &BuildConfig::new("x").with_strength(400.0), &|| {})
        .err()
        .expect("no base");
    assert_eq!(e.stage, "HYSTER");
    assert!(e.reason.contains("--base"), "{e}");
    let mut b = BuildConfig::new("table2-cord").with_strength(400.0);
    let cord = Material::builtin("cord").unwrap();
    b.base = Some(("cord".into(), cord.clone()));
    let built = build(&c, &b, &|| {}).unwrap();
    let p = built.report.peaks.as_ref().unwrap();
    // the curve goes through the peaks better than the report's own cord does (which the
    // report fitted to these tests and its static ones), and near it where the loads are
    // large (the toe below 25 % of the largest peak is where the two part most)
    let f = |m: &Material, e: f64| m.loading.eval_piece(m.loading.locate(e).piece, e) - m.loading.values[0];
    let top = p.points.iter().map(|pt| pt.load).fold(0.0, f64::max);
    let rms = |m: &Material| {
        (p.points
            .iter()
            .map(|pt| (f(m, pt.strain - pt.creep_strain) - pt.load).powi(2))
            .sum::<f64>()
            / p.points.len() as f64)
            .sqrt()
    };
    let worst = p
        .points
        .iter()
        .filter(|pt| pt.load >= 0.25 * top)
        .map(|pt| {
            let e = pt.strain - pt.creep_strain;
            (f(&built.material, e) / f(&cord, e) - 1.0).abs()
        })
        .fold(0.0, f64::max);
    let (mine, report) = (rms(&built.material), rms(&cord));
    eprintln!(
        "peaks: {} points, RMS {mine:.2} lbf (the report's cord {report:.2}), largest difference from it {worst:.3}",
        p.points.len()
    );
    assert!(p.points.len() >= 8);
    assert!(mine <= report, "{mine} vs {report}");
    assert!(worst < 0.08, "{worst}");
    assert_eq!(built.material.unloading, cord.unloading, "unloading from the base");
}
