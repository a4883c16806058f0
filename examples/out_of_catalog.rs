//! `diagnose` on campaigns that hide a cause outside its catalog (and, for comparison, on an
//! in-catalog one and a null one): the verdict, the baseline's misfit ratio, what the verdict's
//! causes leave held out, the partial candidates and the largest misses. The numbers of
//! docs/diagnosis.md, "When the catalog does not hold the cause", come from
//!
//!     cargo run --release --example out_of_catalog -- length8 stretch10 softer krl reload null
//!     SEED=1 cargo run --release --example out_of_catalog -- creep1 rupture1
//!
//! (SEED=N picks the campaign's seed, default 3.)

use madlot::Material;
use madlot::diagnose::catalog::Effect;
use madlot::diagnose::synth::{Hidden, SynthConfig, synthesize};
use madlot::diagnose::{DiagnoseConfig, diagnose};

fn main() {
    let seed: u64 = std::env::var("SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    for name in std::env::args().skip(1) {
        let Some((material, effects, hidden, what)) = case(&name) else {
            eprintln!("unknown case {name}: lengthN, stretchN (N %), softer, krl, reload, null, creep1, rupture1");
            std::process::exit(2);
        };
        let mut cfg = SynthConfig::new(material, effects, seed);
        cfg.hidden = hidden;
        cfg.slow_tests = std::env::var("SLOW").is_ok();
        let (c, _) = synthesize(&cfg).expect("built-in material");
        let mut dc = DiagnoseConfig::default();
        if let Some(dt) = std::env::var("DT").ok().and_then(|s| s.parse().ok()) {
            dc.dt = dt;
        }
        let d = diagnose(&c, &dc, &|| {});
        let ratio = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{r:.2}"));
        println!("== {name} (seed {seed}): {what}");
        println!("  verdict: {} {:?}", d.verdict.status, d.verdict.causes);
        println!(
            "  misfit ratio: baseline {}, left by the verdict's causes held out {}",
            ratio(d.misfit_ratio),
            ratio(d.residual_misfit_ratio)
        );
        for p in &d.verdict.partial {
            println!(
                "  partial: {} = {:.4}, held-out gain {:.1} %",
                p.id, p.estimate, p.heldout_gain_pct
            );
        }
        if std::env::var("TABLE").is_ok() {
            for c in d.candidates.iter().take(6) {
                println!(
                    "  {:24} {:10.4} ({:.4} .. {:.4}) gain {:5.1} % ({:.1} .. {:.1}) {:?}",
                    c.id,
                    c.estimate,
                    c.interval.0,
                    c.interval.1,
                    c.heldout_gain_pct,
                    c.gain_interval_pct.0,
                    c.gain_interval_pct.1,
                    c.decision
                );
            }
        }
        for m in d.misses.iter().take(4) {
            println!("  misses: {}", m.sentence());
        }
    }
}

/// A campaign: its material, planted catalog effects, hidden effects, and what it is.
fn case(name: &str) -> Option<(&'static str, Vec<Effect>, Hidden, &'static str)> {
    let mut h = Hidden::default();
    Some(match name {
        // lengthN: every sample length in the file N % long
        n if n.starts_with("length") => {
            h.sample_length_error = n["length".len()..].parse::<f64>().ok()? / 100.0;
            ("cord", vec![], h, "every sample length in the file this many % long")
        }
        // stretchN: the loading curve stretched N % along the strain axis
        n if n.starts_with("stretch") => {
            let s = 1.0 + n["stretch".len()..].parse::<f64>().ok()? / 100.0;
            h.data_material = Some(stretched("cord", s));
            (
                "cord",
                vec![],
                h,
                "the loading curve stretched this many % along the strain axis",
            )
        }
        "softer" => {
            let mut m = Material::builtin("cord").ok()?;
            for v in &mut m.loading.values {
                *v *= 0.93;
            }
            for c in &mut m.loading.coefficients {
                for x in c.iter_mut() {
                    *x *= 0.93;
                }
            }
            h.data_material = Some(m);
            ("cord", vec![], h, "the loading curve 7 % lower at every strain")
        }
        "krl" => {
            let mut m = Material::builtin("fill").ok()?;
            m.factors.krl = 1.4;
            h.data_material = Some(m);
            ("fill", vec![], h, "residual strain 1.4 times the report's (KRL)")
        }
        "reload" => (
            "cord",
            vec!["reload_stiffening=1.6".parse().ok()?],
            h,
            "in the catalog: reload_stiffening = 1.6",
        ),
        "null" => ("cord", vec![], h, "nothing planted"),
        // hidden:ID: the hidden-effect test's campaign for candidate ID at SEED (material, size)
        n if n.starts_with("hidden:") => {
            let c = madlot::diagnose::catalog::Candidate::from_id(&n["hidden:".len()..])?;
            let seed = std::env::var("SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
            let (m, e) = madlot::diagnose::synth::hidden_effect(c, seed);
            println!("  (planted {} = {} on {m})", c.id(), e.value);
            (m, vec![e], h, "a hidden-effect test's campaign")
        }
        "creep1" => {
            let (m, e) =
                madlot::diagnose::synth::hidden_effect(madlot::diagnose::catalog::Candidate::PrimaryCreepScale, 1);
            (m, vec![e], h, "primary creep, seed-1 size")
        }
        "rupture1" => {
            let (m, e) = madlot::diagnose::synth::hidden_effect(madlot::diagnose::catalog::Candidate::Rupture, 1);
            (m, vec![e], h, "rupture, seed-1 size")
        }
        _ => return None,
    })
}

/// `material`'s loading curve with each load reached at `s` times the strain: F(x / s).
fn stretched(material: &str, s: f64) -> Material {
    let mut m = Material::builtin(material).expect("built-in");
    for k in &mut m.loading.knots {
        *k *= s;
    }
    for c in &mut m.loading.coefficients {
        c[0] /= s;
        c[1] /= s * s;
        c[2] /= s * s * s;
    }
    m
}
