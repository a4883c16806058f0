//! Wall time of `diagnose` on an 18-test synthetic drop campaign (3 s records, the full
//! catalog), median of 3 runs: null, one cause, two causes (the pair stage), and with the
//! 8 slow tests added. A bench binary rather than criterion: one run takes seconds.
//! `cargo bench --bench diagnose`; the result goes into docs/performance.md.

use madlot::diagnose::catalog::{Candidate, Effect};
use madlot::diagnose::synth::{SynthConfig, planted_pair, synthesize};
use madlot::diagnose::{DiagnoseConfig, diagnose};
use std::time::Instant;

fn main() {
    let cases = [
        ("null", SynthConfig::new("cord", vec![], 1001)),
        (
            "reload_stiffening=1.6",
            SynthConfig::new(
                "cord",
                vec![Effect {
                    candidate: Candidate::ReloadStiffening,
                    value: 1.6,
                }],
                7,
            ),
        ),
        ("reload_stiffening=1.6 + damping_scale=1.3 (pairs)", planted_pair()),
        ("tertiary_creep=12 with slow tests", {
            let mut c = SynthConfig::new(
                "cord",
                vec![Effect {
                    candidate: Candidate::TertiaryCreep,
                    value: 12.0,
                }],
                1,
            );
            c.slow_tests = true;
            c
        }),
    ];
    for (name, cfg) in cases {
        let (c, _) = synthesize(&cfg).expect("built-in material");
        let mut times = Vec::new();
        let mut verdict = String::new();
        for _ in 0..3 {
            let t = Instant::now();
            let d = diagnose(&c, &DiagnoseConfig::default(), &|| {});
            times.push(t.elapsed().as_secs_f64());
            verdict = format!("{} {:?}", d.verdict.status, d.verdict.causes);
        }
        times.sort_by(|a, b| a.total_cmp(b));
        println!(
            "diagnose {name}: {} tests, median {:.1} s (runs {:.1} / {:.1} / {:.1} s), on {} threads; verdict {verdict}",
            c.tests.len(),
            times[1],
            times[0],
            times[1],
            times[2],
            rayon::current_num_threads()
        );
    }
}
