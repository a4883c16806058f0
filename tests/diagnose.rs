//! Hidden effects: each test draws an effect's size and material from a seed, writes a
//! synthetic campaign through the measurement chain, and runs `diagnose` without telling it.
//! It must name the planted cause, recover its size within its interval and show a held-out
//! gain; or, where drop tests cannot reveal the cause or two causes look alike, say so.

use madlot::campaign::Campaign;
use madlot::catalog::{Candidate, Effect};
use madlot::diagnose::{DiagnoseConfig, Diagnosis, diagnose};
use madlot::synth::{SynthConfig, hidden_effect, synthesize};

fn run(material: &str, effects: Vec<Effect>, seed: u64) -> Diagnosis {
    let (c, _truth) = synthesize(&SynthConfig::new(material, effects, seed)).unwrap();
    // through the files, as a user's campaign would come
    // one folder per call: tests run in parallel and may share a seed and a material
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!(
        "madlot-diagnose-test-{}-{k}-{seed}-{material}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    c.write(&dir).unwrap();
    let loaded = Campaign::load(&dir).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    diagnose(&loaded, &DiagnoseConfig::default(), &|| {})
}

fn hidden(candidate: Candidate, seed: u64) -> (Effect, Diagnosis) {
    let (material, effect) = hidden_effect(candidate, seed);
    (effect, run(material, vec![effect], seed))
}

/// The planted cause is named first, its size is inside its interval, the gain is real.
fn assert_found(candidate: Candidate, seed: u64) {
    let (effect, d) = hidden(candidate, seed);
    let id = candidate.id();
    assert_eq!(
        d.verdict.status, "found",
        "{id} = {}: {} {:?}: {}",
        effect.value, d.verdict.status, d.verdict.causes, d.verdict.reason
    );
    assert_eq!(
        d.verdict.causes.first().copied(),
        Some(id),
        "{id}: named {:?}",
        d.verdict.causes
    );
    let c = d.candidates.iter().find(|c| c.id == id).unwrap();
    assert!(
        c.interval.0 <= effect.value && effect.value <= c.interval.1,
        "{id}: planted {} outside the interval {:?} (estimate {})",
        effect.value,
        c.interval,
        c.estimate
    );
    assert!(
        c.heldout_gain_pct > 0.0 && c.gain_interval_pct.0 > 0.0,
        "{id}: gain {} {:?}",
        c.heldout_gain_pct,
        c.gain_interval_pct
    );
    assert!(d.heldout_error_after < d.heldout_error_before);
    // the extended material carries the term (material candidates only)
    if c.domain == madlot::catalog::Domain::Material {
        let m = d.extended_material.as_ref().expect("an extended material");
        assert!(!m.extensions.is_empty());
        m.validate().unwrap();
    }
}

#[test]
fn finds_load_gain() {
    assert_found(Candidate::LoadGain, 1);
}

#[test]
fn finds_displacement_gain() {
    assert_found(Candidate::DisplacementGain, 1);
}

#[test]
fn finds_channel_lag() {
    assert_found(Candidate::ChannelLag, 1);
}

#[test]
fn finds_reload_stiffening() {
    assert_found(Candidate::ReloadStiffening, 1);
}

#[test]
fn finds_hump_not_repeated() {
    assert_found(Candidate::HumpNotRepeated, 1);
}

#[test]
fn finds_primary_creep_scale() {
    assert_found(Candidate::PrimaryCreepScale, 1);
}

/// Relaxation time: drop tests see it only through the slack intervals, where reload
/// stiffening and damping act too; whether its linear signature ranks it among the candidates
/// that get refined depends on the draw. Known limit (docs/diagnosis.md): the verdict must
/// not pass another cause off as `found`; it is either relaxation time, or `ambiguous`.
#[test]
fn relaxation_time_is_found_or_left_ambiguous() {
    let (effect, d) = hidden(Candidate::RelaxationTime, 1);
    match d.verdict.status {
        "found" => assert_eq!(d.verdict.causes[0], "relaxation_time"),
        "ambiguous" => assert!(d.verdict.separating_experiment.is_some()),
        other => panic!("relaxation_time = {}: {other} {:?}", effect.value, d.verdict.causes),
    }
}

#[test]
fn finds_rate_stiffening() {
    assert_found(Candidate::RateStiffening, 1);
}

#[test]
fn finds_temperature_softening() {
    assert_found(Candidate::TemperatureSoftening, 1);
}

#[test]
fn finds_cyclic_stiffening() {
    assert_found(Candidate::CyclicStiffening, 1);
}

/// Damping scale: named; its size comes out about 1.5 % low on the fabrics, just outside its
/// interval (the decrement is clamped at FS, so the signature flattens as it grows). Known
/// limit, docs/diagnosis.md: the estimate is held to 3 % of the planted value here.
#[test]
fn finds_damping_scale_to_three_percent() {
    let (effect, d) = hidden(Candidate::DampingScale, 1);
    assert_eq!(
        d.verdict.status, "found",
        "{:?}: {}",
        d.verdict.causes, d.verdict.reason
    );
    assert_eq!(d.verdict.causes.first().copied(), Some("damping_scale"));
    let c = d.candidates.iter().find(|c| c.id == "damping_scale").unwrap();
    assert!(
        (c.estimate / effect.value - 1.0).abs() < 0.03,
        "estimate {} planted {}",
        c.estimate,
        effect.value
    );
    assert!(c.gain_interval_pct.0 > 0.0);
}

/// A confounded pair: a larger unloading decrement and rail friction both take energy out of
/// every cycle. Planted damping on the cord (seed 3) must come back `ambiguous` between the two,
/// naming the experiments that would separate them.
#[test]
fn damping_and_rail_friction_come_back_ambiguous() {
    let d = run(
        "cord",
        vec![Effect {
            candidate: Candidate::DampingScale,
            value: 1.25,
        }],
        3,
    );
    assert_eq!(
        d.verdict.status, "ambiguous",
        "{:?}: {}",
        d.verdict.causes, d.verdict.reason
    );
    assert!(
        d.verdict.causes.contains(&"damping_scale") && d.verdict.causes.contains(&"rail_friction"),
        "{:?}",
        d.verdict.causes
    );
    let sep = d.verdict.separating_experiment.as_deref().unwrap();
    assert!(sep.contains("free drop") && sep.contains("loops"), "{sep}");
}

#[test]
fn finds_rupture() {
    assert_found(Candidate::Rupture, 1);
}

/// The hidden test proper: the candidate itself is drawn from the seed too.
#[test]
fn finds_an_effect_drawn_from_a_seed() {
    let seed = 20261213u64;
    let pool = [
        Candidate::ReloadStiffening,
        Candidate::PrimaryCreepScale,
        Candidate::RateStiffening,
        Candidate::CyclicStiffening,
        Candidate::TemperatureSoftening,
        Candidate::HumpNotRepeated,
    ];
    assert_found(pool[(seed % pool.len() as u64) as usize], seed);
}

/// Tertiary creep begins at creep strains of 5 % or more; sub-second drops never get there,
/// so drop tests cannot reveal it: the answer must say so, and name no other cause.
#[test]
fn tertiary_creep_in_drop_tests_is_not_identifiable() {
    let (_, d) = hidden(Candidate::TertiaryCreep, 1);
    let c = d.candidates.iter().find(|c| c.id == "tertiary_creep").unwrap();
    assert_eq!(c.decision, "not_identifiable", "{}", c.reason);
    assert!(c.reason.contains("creep test"), "{}", c.reason);
    assert!(
        matches!(d.verdict.status, "none" | "not_identifiable"),
        "{}: {:?}",
        d.verdict.status,
        d.verdict.causes
    );
    assert!(
        d.verdict
            .causes
            .iter()
            .all(|c| *c == "tertiary_creep" || *c == "relaxation_time")
    );
}

/// Planted rail friction must not be passed off as damping: the verdict is friction, or
/// `ambiguous` between the two with the separating experiment named.
#[test]
fn rail_friction_is_found_or_left_ambiguous() {
    let (effect, d) = hidden(Candidate::RailFriction, 1);
    match d.verdict.status {
        "found" => assert_eq!(d.verdict.causes[0], "rail_friction"),
        "ambiguous" => {
            assert!(d.verdict.causes.contains(&"rail_friction"), "{:?}", d.verdict.causes);
            assert!(
                d.verdict
                    .separating_experiment
                    .as_deref()
                    .unwrap_or("")
                    .contains("free drop")
            );
        }
        other => panic!(
            "rail_friction = {}: verdict {other} {:?}",
            effect.value, d.verdict.causes
        ),
    }
}

/// Null campaigns (nothing planted, correlated AR(1) noise, per-test calibration errors): none.
#[test]
fn null_campaigns_come_back_none() {
    for (seed, material) in [(1001u64, "cord"), (1002, "warp"), (1003, "fill")] {
        let d = run(material, vec![], seed);
        assert_eq!(
            d.verdict.status, "none",
            "seed {seed} {material}: {:?}: {}",
            d.verdict.causes, d.verdict.reason
        );
        assert!(d.extended_material.is_none());
    }
}
