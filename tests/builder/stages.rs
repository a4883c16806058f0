//! The stages read what the model does: checked against the true material's own run of each
//! drop of a synthetic campaign.

use madlot::builder::round_trip;
use madlot::builder::{BuildConfig, build};
use madlot::campaign::Test;
use madlot::diagnose::synth::synthesize;
use madlot::sim::droptest::{RunConfig, integrate_while};
use madlot::{Model, Options, Sample};

/// The time the true material's line is at zero load (FTR <= 0, what the model's relaxation
/// counts) between the first unloading and the second loading of drop `t`, s; None if the run
/// never reloads after a slack spell.
fn true_slack(truth: &madlot::Material, t: &Test) -> Option<f64> {
    let width = if truth.is_fabric() {
        t.width_in.unwrap_or(1.0)
    } else {
        1.0
    };
    let model = Model::new(
        truth.clone(),
        Sample {
            length: t.sample_length_ft,
            width,
        },
        Options::default(),
    );
    let cfg = RunConfig {
        duration: 2.0,
        dt: 1e-5,
        ..Default::default()
    };
    let (mut top, mut falling, mut slack, mut last, mut found) = (0.0f64, false, 0.0, 0.0, None);
    integrate_while(&model, &t.drop_test()?, &cfg, |_, time, _, e| {
        top = top.max(e.ftr);
        falling |= e.ftr < 0.7 * top;
        if falling && e.ftr <= 0.0 {
            slack += time - last;
        } else if falling && slack > 0.0 {
            found = Some(slack);
        }
        last = time;
        found.is_none()
    });
    found
}

/// BOUNCE weighs each reading by the time the line was slack before it. A slack line's reading
/// noise crosses the "under load" floor now and then, and the chain once counted the samples
/// below it: on the warp's campaign two conditions read 0.18 to 0.22 s where the line was
/// slack for 0.31 s, and their readings went to the wrong bound.
#[test]
fn bounce_reads_the_time_the_line_was_slack() {
    let truth = round_trip::material("warp").unwrap();
    let (campaign, _) = synthesize(&round_trip::synth_config(&truth, "warp", 12)).unwrap();
    let mut b = BuildConfig::new("warp-built").with_strength(truth.breaking_strength);
    b.bootstrap = 0;
    b.heldout = false;
    let built = build(&campaign, &b, &|| {}).unwrap();
    let readings = &built.report.stages.as_ref().unwrap().readings;
    let mut compared = 0;
    for r in readings {
        let t = campaign.tests.iter().find(|t| t.id == r.id).unwrap();
        let Some(slack) = true_slack(&truth, t) else {
            continue;
        };
        compared += 1;
        // the floor is 2 % of the peak: the first unloading's slow tail reaches it a little
        // before the load is zero
        assert!(
            (r.slack_s - slack).abs() < 0.03,
            "{}: slack read {:.3} s, the true line's {slack:.3} s",
            r.id,
            r.slack_s
        );
    }
    assert!(compared >= 12, "{compared} of {} readings compared", readings.len());
}

/// The creep strain `table` gives after `t` s under a held load `load` (midpoint rule).
fn held_creep(table: &madlot::core::material::Creep, load: f64, t: f64) -> f64 {
    let n = 4000;
    let dt = t / n as f64;
    (0..n).map(|k| dt * table.rate_at((k as f64 + 0.5) * dt, load)).sum()
}

/// CREEP fits the load levels together (one time shape, one amplitude per level, the form of the
/// report's table), so the early creep a drop feels comes out of the LVDT's noise. Fitted level
/// by level, the first two rates traded against each other: on these campaigns the creep strain
/// after 0.1 s came out between 0.23 and 2.8 times the truth's; now within 0.75 to 1.4.
#[test]
fn creep_gives_the_early_creep_of_every_level() {
    for (name, conditions_of, seed) in round_trip::CASES {
        let truth = round_trip::material(name).unwrap();
        let (campaign, _) = synthesize(&round_trip::synth_config(&truth, conditions_of, seed)).unwrap();
        let tests: Vec<&Test> = campaign.tests.iter().collect();
        let width = |t: &Test| {
            if truth.is_fabric() {
                t.width_in.unwrap_or(1.0)
            } else {
                1.0
            }
        };
        let fit = madlot::builder::creep::fit(&tests, truth.breaking_strength, width).unwrap();
        assert_eq!(fit.origin, "fitted");
        for level in &fit.levels {
            for t in [0.1, 0.2, 0.5] {
                let ratio = held_creep(&fit.table, level.load, t) / held_creep(&truth.creep, level.load, t);
                assert!(
                    (0.7..1.45).contains(&ratio),
                    "{name}: at load {:.1}, the creep strain after {t} s is {ratio:.3} times the truth's",
                    level.load
                );
            }
        }
    }
}

/// The creep records fix the creep table's first rate least: on the warp's campaigns of seeds 112
/// and 212 CREEP's came out at 0.45 and 0.56 of the truth's (its standard error 84 and 68 %).
/// The drops' first pulses lie in it, so the refinement reads it from them, within that error:
/// the built warp's first rate is within 10 % of the truth's on both (0.99 and 0.98 when
/// written). On the fill the drops pull it away from the truth: docs/build-material.md, "The
/// creep table's early rates read from the drops".
#[test]
fn the_refinement_reads_the_first_creep_rate_from_the_drops() {
    let truth = round_trip::material("warp").unwrap();
    let first = |m: &madlot::Material| m.creep.rates.last().unwrap()[0] * m.creep.rate_factor;
    for seed in [112, 212] {
        let (campaign, _) = synthesize(&round_trip::synth_config(&truth, "warp", seed)).unwrap();
        let mut cfg = BuildConfig::new("r0").with_strength(truth.breaking_strength);
        cfg.bootstrap = 0;
        cfg.heldout = false;
        let built = build(&campaign, &cfg, &|| {}).unwrap();
        let (t, b) = (first(&truth), first(&built.material));
        let stage = built.report.creep.table.rates.last().unwrap()[0];
        eprintln!("warp seed {seed}: truth {t:.4}, CREEP {stage:.4}, refined {b:.4}");
        assert!(
            stage < 0.7 * t,
            "seed {seed}: CREEP's first rate {stage:.4} already near the truth's {t:.4}"
        );
        assert!(
            (b / t - 1.0).abs() < 0.1,
            "seed {seed}: truth {t:.4}, CREEP {stage:.4}, refined {b:.4}"
        );
        assert!(
            built.material.source.contains("first two rates times"),
            "{}",
            built.material.source
        );
    }
}

/// Without creep tests nothing holds the creep rates, and the file says its table is the
/// report's: the refinement leaves it so.
#[test]
fn without_creep_tests_the_creep_table_stays_the_reports() {
    let truth = round_trip::material("warp").unwrap();
    let mut synth = round_trip::synth_config(&truth, "warp", 12);
    synth.slow_tests = false;
    let (campaign, _) = synthesize(&synth).unwrap();
    let mut cfg = BuildConfig::new("no creep tests").with_strength(truth.breaking_strength);
    cfg.bootstrap = 0;
    cfg.heldout = false;
    let built = build(&campaign, &cfg, &|| {}).unwrap();
    assert_eq!(built.report.creep.origin, "report");
    assert!(built.report.refinement.is_some(), "the drops were refined");
    assert_eq!(
        built.material.creep,
        madlot::builder::creep::report_table(truth.breaking_strength)
    );
    assert!(
        !built.material.source.contains("first two rates times"),
        "{}",
        built.material.source
    );
}
