//! How well OKDATA can recover a drop's calibration errors under `synth`'s reading noise: each
//! round trip's drops (the campaigns of `builder::round_trip`) simulated once without
//! noise, then given 100 draws of the noise (0.5 % of each channel's full scale, lag-one
//! correlation 0.9) and calibrated each time. The spread of the recovered errors per test is
//! what the records can tell, whatever the method; docs/build-material.md compares the round
//! trips' own errors with it.
//!
//!     cargo run --release --example okdata_noise

use madlot::builder::{okdata, round_trip};
use madlot::campaign::TestData;
use madlot::diagnose::measurement::ar1_noise;
use madlot::diagnose::synth::{LVDT_RANGE_FT, synthesize};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const DRAWS: u64 = 100;

fn main() {
    println!(
        "| material (seed) | drops | load error, RMS of the per-test spread | displacement error, the same | largest per-test spread (drop: mass slug, height ft, sled travel ft) | mean bias, load / displacement |"
    );
    println!("|---|---:|---:|---:|---|---|");
    for (mat, conditions_of, seed) in round_trip::CASES.into_iter().filter(|c| c.0 != "made-up") {
        let mut cfg = round_trip::synth_config(
            &round_trip::material(mat).expect("a round trip's material"),
            conditions_of,
            seed,
        );
        // the noise is drawn below, many times; its size and correlation are synth's
        let noise = cfg.clone();
        cfg.noise = 0.0;
        let (c, truth) = synthesize(&cfg).expect("built-in");
        let (mut sl, mut sd, mut bl, mut bd, mut n) = (0.0, 0.0, 0.0, 0.0, 0usize);
        let mut worst = (0.0, String::new());
        for t in &c.tests {
            let TestData::Drop { launch, trace } = &t.data else {
                continue;
            };
            let drop = t.drop_test().expect("a drop");
            let (_, lc, dc) = truth.calibration.iter().find(|x| x.0 == t.id).expect("planted");
            // synth's load link: the smallest of 60, 140 and 300 lb that holds the peak
            let peak = trace.load_lbf.iter().copied().fold(f64::MIN, f64::max);
            let link = [60.0, 140.0, 300.0]
                .into_iter()
                .find(|&r| r >= 1.1 * peak)
                .unwrap_or(300.0);
            let (mut el, mut ed) = (Vec::new(), Vec::new());
            for k in 0..DRAWS {
                let mut rng = ChaCha8Rng::seed_from_u64(k);
                let mut tr = trace.clone();
                let m = tr.load_lbf.len();
                for (x, e) in tr
                    .load_lbf
                    .iter_mut()
                    .zip(ar1_noise(m, noise.noise * link, noise.noise_rho, &mut rng))
                {
                    *x += e;
                }
                for (x, e) in tr.displacement_ft.iter_mut().zip(ar1_noise(
                    m,
                    noise.noise * LVDT_RANGE_FT,
                    noise.noise_rho,
                    &mut rng,
                )) {
                    *x = (*x + e).clamp(-LVDT_RANGE_FT, LVDT_RANGE_FT);
                }
                let (cal, _) =
                    okdata::calibrate(t, &tr, launch.drop_mass_slug, drop.initial_velocity).expect("calibrates");
                el.push(cal.load_error - lc);
                ed.push(cal.displacement_error - dc);
            }
            let (ml, vl) = mean_var(&el);
            let (md, vd) = mean_var(&ed);
            sl += vl;
            sd += vd;
            bl += ml;
            bd += md;
            n += 1;
            let travel = trace.displacement_ft.iter().copied().fold(f64::MIN, f64::max);
            let spread = vl.sqrt().max(vd.sqrt());
            if spread > worst.0 {
                let h = launch.drop_height_ft.unwrap_or(f64::NAN);
                worst = (
                    spread,
                    format!(
                        "{:.1} % ({}: {:.3}, {h:.2}, {travel:.3})",
                        100.0 * spread,
                        t.id,
                        launch.drop_mass_slug
                    ),
                );
            }
        }
        let nf = n as f64;
        println!(
            "| {mat} ({seed}) | {n} | {:.2} % | {:.2} % | {} | {:+.2} / {:+.2} % |",
            100.0 * (sl / nf).sqrt(),
            100.0 * (sd / nf).sqrt(),
            worst.1,
            100.0 * bl / nf,
            100.0 * bd / nf
        );
    }
}

fn mean_var(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (m, v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64)
}
