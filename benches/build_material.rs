//! Wall time of `build-material` on a 20-test synthetic cord campaign (10 Table 2 conditions,
//! 2 replicates, 3 s records), the whole chain: OKDATA to MADLOT, the refinement, 100 bootstrap
//! resamples and the held-out predictions; and with the 8 slow tests added. Median of 3 runs.
//! A bench binary rather than criterion: one run takes tens of seconds.
//! `cargo bench --bench build_material`; the result goes into docs/performance.md.

use madlot::builder::{BuildConfig, build};
use madlot::diagnose::synth::{SynthConfig, synthesize};
use std::time::Instant;

fn main() {
    let threads = rayon::current_num_threads();
    for slow in [false, true] {
        let mut cfg = SynthConfig::new("cord", vec![], 11);
        cfg.conditions = 10;
        cfg.replicates = 2;
        cfg.slow_tests = slow;
        let (c, _) = synthesize(&cfg).expect("cord");
        let b = BuildConfig::new("bench").with_strength(400.0);
        let mut times: Vec<f64> = (0..3)
            .map(|_| {
                let t0 = Instant::now();
                build(&c, &b, &|| {}).expect("builds");
                t0.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!(
            "build-material, {} tests ({}), {threads} threads: median {:.1} s (runs {:.1}, {:.1}, {:.1})",
            c.tests.len(),
            if slow { "20 drops + 8 slow tests" } else { "20 drops" },
            times[1],
            times[0],
            times[1],
            times[2]
        );
    }
}
