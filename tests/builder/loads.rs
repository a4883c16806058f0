//! A built material is a material like any other: the checks pass, `madlot droptest` runs it,
//! and the FMU's line (`sim::line::Line`, what NylonLine.fmu steps) takes it.

use madlot::Material;
use madlot::builder::{BuildConfig, build};
use madlot::diagnose::synth::{SynthConfig, synthesize};
use madlot::sim::line::{Line, LineParams};

#[test]
fn a_built_material_runs_in_droptest_and_in_the_fmu_line() {
    let mut cfg = SynthConfig::new("cord", vec![], 21);
    cfg.conditions = 6;
    cfg.replicates = 2;
    let (c, _) = synthesize(&cfg).unwrap();
    let mut b = BuildConfig::new("built-cord").with_strength(400.0);
    b.bootstrap = 0;
    b.heldout = false;
    let built = build(&c, &b, &|| {}).unwrap();
    let text = serde_json::to_string_pretty(&built.material).unwrap();
    let m = Material::from_json(&text, "built").unwrap();
    assert!(m.physics().iter().all(|c| c.passed));
    assert!(m.source.contains("build-material") && m.source.contains("report's material-independent table"));

    // the report gives each stage's own figures under its stage and the refined ones under the
    // refinement (it once printed the refined RATIO and residual strain as HYSTER's and BOUNCE's)
    let report = madlot::builder::summary::text(&built.report, &built.material);
    let stages = built.report.stages.as_ref().unwrap();
    let h = stages.hysteresis.as_ref().unwrap();
    assert_ne!(h.ratio, built.material.ratio, "the refinement moves RATIO");
    let line_of = |head: &str| {
        report
            .lines()
            .find(|l| l.trim_start().starts_with(head))
            .unwrap()
            .to_string()
    };
    assert!(line_of("RATIO [").contains(&format!("{:?}", h.ratio)), "{report}");
    assert!(
        line_of("upper ELRL").contains(&format!("{:?}", stages.bounds.upper)),
        "{report}"
    );
    let refined = line_of("RATIO refined");
    assert!(refined.contains(&format!("{:?}", built.material.ratio)), "{report}");
    assert!(
        refined.contains(&format!("{:?}", built.material.residual_strain.upper)),
        "{report}"
    );

    // the FMU's line: stretched 5 % over 50 ms and held, its tension rises and stays
    let params = LineParams {
        unstretched_length: 1.0,
        ..Default::default()
    };
    let mut line = Line::new(&text, "built", params, 1.0, 1.0).unwrap();
    let mut last = 0.0;
    for k in 1..=50 {
        line.do_step(1.0 + 0.001 * k as f64, 1.0, 1e-3).unwrap();
        let t = line.outputs().tension;
        assert!(t >= last && t.is_finite(), "step {k}: {t} after {last}");
        last = t;
    }
    assert!(
        last > 50.0,
        "a 5 % stretch of a 400 lb cord carries tens of newtons: {last}"
    );

    // and `madlot droptest` runs it (test 8-2)
    let dir = std::env::temp_dir().join(format!("madlot-built-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("built.json");
    std::fs::write(&file, &text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_madlot"))
        .args(["droptest", "--material"])
        .arg(&file)
        .args(["--mass", "0.274", "--height", "2.86", "--length", "3.28"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
