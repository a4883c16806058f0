//! What POLYFIT's bounds predict for a condition they were not fitted on: the round trips'
//! campaigns (`builder::round_trip`, 4 seeds each as in `madlot study build-heldout`) are
//! calibrated and read once, then for each condition the stages are fitted to the drops of the
//! other conditions, as the held-out folds fit them, and the fold's residual strain at the
//! condition's first reloading (its ELM and slack time) is compared with the true material's.
//! Printed per material and seed: what the full campaign's bounds are, the folds, how many fell
//! back to one curve for both bounds, and the RMS and largest error of the held-out residual
//! strain. The numbers of
//! docs/build-material.md, "POLYFIT's folds", come from
//!
//!     cargo run --release --example polyfit_folds

use madlot::builder::{BuildConfig, build, fit_stages, round_trip};
use madlot::core::material::{ResidualStrain, cubic_through_origin as cubic};
use madlot::diagnose::synth::synthesize;

/// The residual strain after `slack` s at zero load from a cycle to `elm`, as the model mixes
/// and limits it.
fn elr(rs: &ResidualStrain, elm: f64, slack: f64) -> f64 {
    let u = cubic(&rs.upper, elm) + rs.offset;
    let l = cubic(&rs.lower, elm) + rs.offset;
    (u - (slack / rs.relaxation_time).min(1.0) * (u - l).abs()).max(0.0)
}

fn main() {
    println!("| material | seed | full campaign | folds | one curve for both | held-out ELR error, RMS | largest |");
    println!("|---|---:|---|---:|---:|---:|---:|");
    for (name, conditions_of, seed0) in round_trip::CASES {
        let truth = round_trip::material(name).expect("a round trip's material");
        for seed in [0, 100, 200, 300].map(|d| seed0 + d) {
            let (campaign, _) = synthesize(&round_trip::synth_config(&truth, conditions_of, seed)).expect("a campaign");
            let mut b = BuildConfig::new(name);
            b.strength = Some(truth.breaking_strength);
            b.bootstrap = 0;
            b.heldout = false;
            let built = build(&campaign, &b, &|| {}).expect("a build");
            let drops = &built.report.drops;
            // the build's own stages, fitted to every drop
            let full = built.report.stages.as_ref().expect("the full campaign's stages");
            let mut conditions: Vec<&str> = drops.iter().map(|d| d.condition.as_str()).collect();
            conditions.sort();
            conditions.dedup();
            let (mut errors, mut one_curve) = (Vec::new(), 0);
            for c in &conditions {
                let others: Vec<_> = drops.iter().filter(|d| d.condition != *c).collect();
                let Ok(fold) = fit_stages(&others, None, None) else {
                    continue;
                };
                one_curve += usize::from(fold.bounds.determined == "one curve");
                let bounds = ResidualStrain {
                    upper: fold.bounds.upper,
                    lower: fold.bounds.lower,
                    offset: 0.0,
                    relaxation_time: truth.residual_strain.relaxation_time,
                };
                for r in full
                    .readings
                    .iter()
                    .filter(|r| drops.iter().any(|d| d.id == r.id && d.condition == *c))
                {
                    errors.push(elr(&bounds, r.elm, r.slack_s) - elr(&truth.residual_strain, r.elm, r.slack_s));
                }
            }
            let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len().max(1) as f64).sqrt();
            let largest = errors.iter().map(|e| e.abs()).fold(0.0, f64::max);
            println!(
                "| {name} | {seed} | {} | {} | {one_curve} | {rms:.4} | {largest:.4} |",
                full.bounds.determined,
                conditions.len()
            );
        }
    }
}
