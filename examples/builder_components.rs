//! Which part of a built material costs its agreement with the records: the round trips'
//! campaigns (`builder::round_trip`: every condition of the material's matrix, two
//! replicates, creep tests and static pulls, through `synth`'s chain) are built back, and each
//! part of the built material is put into the true one in turn, the rest kept true. Every drop
//! is simulated in sample with the calibrations the build recovered; printed per material:
//! the mean trace error (RMS over the first two pulses, over the first peak) and the median
//! first- and second-peak errors. The numbers of docs/build-material.md, "Where the misfit
//! comes from", come from
//!
//!     cargo run --release --example builder_components

use madlot::Material;
use madlot::builder::lsq::quantile;
use madlot::builder::round_trip;
use madlot::builder::{BuildConfig, build, verify};
use madlot::campaign::TestData;
use madlot::diagnose::synth::synthesize;

fn main() {
    println!(
        "| material (seed) | material simulated | trace error, mean | first peak, median error | second peak, median error |"
    );
    println!("|---|---|---:|---:|---:|");
    // the round trips of the three built-in materials
    for (name, conditions_of, seed) in round_trip::CASES.into_iter().filter(|c| c.0 != "made-up") {
        let truth = round_trip::material(name).expect("a round trip's material");
        let cfg = round_trip::synth_config(&truth, conditions_of, seed);
        let (campaign, _) = synthesize(&cfg).expect("synthetic campaign");
        let mut b = BuildConfig::new(name);
        b.strength = Some(truth.breaking_strength);
        b.bootstrap = 0;
        b.heldout = false;
        let built = build(&campaign, &b, &|| {}).expect("a build");
        let part = |put: &dyn Fn(&mut Material)| {
            let mut m = truth.clone();
            put(&mut m);
            m
        };
        let b = &built.material;
        let variants = [
            ("built", b.clone()),
            (
                "true, with the built loading curve (EXTEND)",
                part(&|m| m.loading = b.loading.clone()),
            ),
            (
                "true, with the built residual strain (BOUNCE, POLYFIT)",
                part(&|m| m.residual_strain = b.residual_strain.clone()),
            ),
            (
                "true, with the built creep table (CREEP)",
                part(&|m| m.creep = b.creep.clone()),
            ),
            (
                "true, with the built unloading (HYSTER: DP, RATIO, VSFD, power)",
                part(&|m| {
                    m.unloading = b.unloading.clone();
                    m.ratio = b.ratio;
                    m.damping = b.damping.clone();
                    m.unloading_rate_exponent = b.unloading_rate_exponent;
                }),
            ),
            ("built, with the true unloading", {
                let mut m = b.clone();
                m.unloading = truth.unloading.clone();
                m.ratio = truth.ratio;
                m.damping = truth.damping.clone();
                m.unloading_rate_exponent = truth.unloading_rate_exponent;
                m
            }),
            ("true", truth.clone()),
        ];
        for (label, m) in &variants {
            let (mut p1, mut p2, mut trace) = (vec![], vec![], vec![]);
            for t in &campaign.tests {
                let Some(cal) = built.report.calibration.iter().find(|c| c.id == t.id) else {
                    continue;
                };
                if !matches!(t.data, TestData::Drop { .. }) {
                    continue;
                }
                let width = if m.is_fabric() { t.width_in.unwrap_or(1.0) } else { 1.0 };
                if let Some(a) = verify::agreement(m, t, width, cal) {
                    p1.extend(a.peak_error(0).map(f64::abs));
                    p2.extend(a.peak_error(1).map(f64::abs));
                    trace.push(a.trace_error);
                }
            }
            let mean = trace.iter().sum::<f64>() / trace.len().max(1) as f64;
            println!(
                "| {name} ({seed}) | {label} | {mean:.4} | {:.2} % | {:.2} % |",
                100.0 * quantile(&mut p1, 0.5),
                100.0 * quantile(&mut p2, 0.5)
            );
        }
    }
}
