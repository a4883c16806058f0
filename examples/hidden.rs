//! Plant a hidden effect drawn from a seed, diagnose, print the verdict (for exploring;
//! `cargo run --release --example hidden -- ID SEED [slow]`;
//! the tests in tests/diagnose.rs assert on the same).
use madlot::campaign::Campaign;
use madlot::diagnose::catalog::Candidate;
use madlot::diagnose::synth::{SynthConfig, hidden_effect, synthesize};
use madlot::diagnose::{DiagnoseConfig, diagnose};

fn main() {
    let id = std::env::args().nth(1).expect("candidate id or null");
    let seed: u64 = std::env::args().nth(2).map_or(1, |s| s.parse().unwrap());
    let (material, effects) = if id == "null" {
        (["cord", "warp", "fill"][(seed % 3) as usize], vec![])
    } else {
        let (m, e) = hidden_effect(Candidate::from_id(&id).expect("candidate"), seed);
        (m, vec![e])
    };
    let mut cfg = SynthConfig::new(material, effects.clone(), seed);
    // a third argument `slow` adds the creep and static tests
    cfg.slow_tests = std::env::args().nth(3).as_deref() == Some("slow");
    let (c, _) = synthesize(&cfg).unwrap();
    let dir = std::env::temp_dir().join(format!("madlot-hidden-{id}-{seed}"));
    let _ = std::fs::remove_dir_all(&dir);
    c.write(&dir).unwrap();
    let c = Campaign::load(&dir).unwrap();
    let d = diagnose(&c, &DiagnoseConfig::default(), &|| {});
    let planted = effects
        .first()
        .map(|e| format!("{}={:.4}", e.candidate.id(), e.value))
        .unwrap_or("none".into());
    let top = d
        .candidates
        .iter()
        .find(|k| Some(k.id) == d.verdict.causes.first().copied());
    println!(
        "{id} seed {seed} {material}: planted {planted} -> {} {:?} {}",
        d.verdict.status,
        d.verdict.causes,
        top.map(|k| format!(
            "est {:.4} [{:.4}, {:.4}] gain {:.0}%",
            k.estimate, k.interval.0, k.interval.1, k.heldout_gain_pct
        ))
        .unwrap_or_default()
    );
    let _ = std::fs::remove_dir_all(&dir);
}
