//! How well the material builder predicts what it has not seen, over seeds: the four round trips
//! of the acceptance (`builder::round_trip::CASES`) repeated with other seeds, each measured as
//! the round-trip tests measure it. One seed per material cannot tell two variants of the chain
//! apart (docs/build-material.md); the spread over seeds says how far a change must move a
//! figure to count (`madlot study build-heldout`).

use crate::builder::round_trip::{self, CASES, Measured};
use rayon::prelude::*;

/// Seeds per round trip: the acceptance's own, then this many more (its seed + 100 k).
pub const SEEDS: u64 = 4;

/// Round trips the study builds (for a progress bar).
pub fn count() -> usize {
    CASES.len() * SEEDS as usize
}

/// The figures of a round trip, as printed.
const LABELS: [&str; 7] = [
    "in sample, built / true trace error",
    "held-out trace ratio, median",
    "held-out trace ratio, largest",
    "held-out first peak, largest error %",
    "held-out second peaks, median error %",
    "loading curve, middle, largest error %",
    "calibration errors, RMS %",
];

/// The [`LABELS`] figures of one round trip.
fn figures(m: &Measured) -> [f64; 7] {
    [
        m.in_sample.0 / m.in_sample.1,
        m.trace_ratio_median,
        m.trace_ratio_max,
        100.0 * m.peak1_max,
        100.0 * m.peak2_median,
        100.0 * m.loading_middle,
        100.0 * m.cal_rms,
    ]
}

pub fn run(tick: &(dyn Fn() + Sync)) -> String {
    let jobs: Vec<(&str, &str, u64)> = CASES
        .iter()
        .flat_map(|&(name, matrix, seed)| (0..SEEDS).map(move |k| (name, matrix, seed + 100 * k)))
        .collect();
    let results: Vec<Result<Measured, String>> = jobs
        .par_iter()
        .map(|&(name, matrix, seed)| {
            let r = round_trip::material(name)
                .map_err(|e| e.to_string())
                .and_then(|data| round_trip::round_trip(&data, matrix, seed).map_err(|e| e.to_string()))
                .map(|(_, _, m)| m);
            tick();
            r
        })
        .collect();
    table(&results)
}

/// The study's table from its round trips' results, in the order of [`CASES`] times the seeds.
fn table(results: &[Result<Measured, String>]) -> String {
    let mut out = format!(
        "The builder's round trips over {SEEDS} seeds each (the acceptance's seed, then +100, +200, ...): \
         per material, each figure's mean over the seeds, its smallest and largest, and the acceptance seed's value \
         (the round-trip tests' figures; held-out: each condition predicted by a material built without it, \
         inside the built range).\n\n"
    );
    out.push_str("| material | figure | mean | smallest .. largest | acceptance seed |\n|---|---|---:|---|---:|\n");
    for (ci, &(name, _, seed)) in CASES.iter().enumerate() {
        let mine = &results[ci * SEEDS as usize..(ci + 1) * SEEDS as usize];
        let failed: Vec<String> = mine
            .iter()
            .zip(0..)
            .filter_map(|(r, k)| r.as_ref().err().map(|e| format!("seed {}: {e}", seed + 100 * k)))
            .collect();
        let ok: Vec<&Measured> = mine.iter().filter_map(|r| r.as_ref().ok()).collect();
        // no figures where no seed built (a mean of nothing is not a figure)
        for (f, label) in LABELS.iter().enumerate().filter(|_| !ok.is_empty()) {
            let vals: Vec<f64> = ok.iter().map(|m| figures(m)[f]).collect();
            let mean = vals.iter().sum::<f64>() / vals.len().max(1) as f64;
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let own = mine[0].as_ref().map_or(f64::NAN, |m| figures(m)[f]);
            out.push_str(&format!(
                "| {name} | {label} | {mean:.2} | {lo:.2} .. {hi:.2} | {own:.2} |\n"
            ));
        }
        for e in failed {
            out.push_str(&format!("| {name} | not built | {e} | | |\n"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(ratio: f64) -> Measured {
        Measured {
            cal_rms: 0.01,
            cal_max: 0.02,
            cal_bias: 0.0,
            loading_max: 0.03,
            loading_middle: 0.02,
            trace_ratio_median: ratio,
            trace_ratio_max: 2.0 * ratio,
            peak1_max: 0.03,
            peak2_median: 0.02,
            in_sample: (0.02, 0.01),
        }
    }

    #[test]
    fn the_table_gives_mean_range_and_the_acceptance_seed_and_says_what_did_not_build() {
        let n = SEEDS as usize;
        let mut results: Vec<Result<Measured, String>> = (0..CASES.len() * n)
            .map(|i| Ok(measured(1.0 + (i % n) as f64)))
            .collect();
        // the warp's second seed fails; the fill builds on no seed
        results[n + 1] = Err("check: it dipped".into());
        for r in &mut results[2 * n..3 * n] {
            *r = Err("refused".into());
        }
        let t = table(&results);
        // cord: ratios 1, 2, 3, 4 -> mean 2.50, range 1.00 .. 4.00, acceptance seed 1.00
        assert!(
            t.contains("| cord | held-out trace ratio, median | 2.50 | 1.00 .. 4.00 | 1.00 |"),
            "{t}"
        );
        // warp without its failed seed: 1, 3, 4
        assert!(
            t.contains("| warp | held-out trace ratio, median | 2.67 | 1.00 .. 4.00 | 1.00 |"),
            "{t}"
        );
        assert!(
            t.contains(&format!(
                "| warp | not built | seed {}: check: it dipped |",
                CASES[1].2 + 100
            )),
            "{t}"
        );
        assert!(
            !t.contains("| fill | held-out"),
            "no figures for a material that never built: {t}"
        );
        assert_eq!(t.matches("| fill | not built |").count(), n);
    }
}
