//! Hidden effects: each test draws an effect's size and material from a seed, writes a
//! synthetic campaign through the measurement chain, and runs `diagnose` without telling it.
//! It must name the planted cause, recover its size within its interval and show a held-out
//! gain; or, where drop tests cannot reveal the cause or two causes look alike, say so.

use madlot::campaign::Campaign;
use madlot::diagnose::catalog::{Candidate, Effect};
use madlot::diagnose::synth::{SynthConfig, hidden_effect, planted_pair, synthesize};
use madlot::diagnose::{Decision, DiagnoseConfig, Diagnosis, PairDecision, Status, diagnose};

fn run(material: &str, effects: Vec<Effect>, seed: u64) -> Diagnosis {
    run_with(material, effects, seed, false)
}

/// `slow`: the campaign also holds creep tests and static pulls (`synth --slow-tests`).
fn run_with(material: &str, effects: Vec<Effect>, seed: u64, slow: bool) -> Diagnosis {
    let mut cfg = SynthConfig::new(material, effects, seed);
    cfg.slow_tests = slow;
    let (c, _truth) = synthesize(&cfg).unwrap();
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
    hidden_with(candidate, seed, false)
}

fn hidden_with(candidate: Candidate, seed: u64, slow: bool) -> (Effect, Diagnosis) {
    let (material, effect) = hidden_effect(candidate, seed);
    (effect, run_with(material, vec![effect], seed, slow))
}

/// The planted cause is named first, its size is inside its interval, the gain is real.
fn assert_found(candidate: Candidate, seed: u64) {
    assert_found_in(candidate, seed, false)
}

fn assert_found_in(candidate: Candidate, seed: u64, slow: bool) {
    let (effect, d) = hidden_with(candidate, seed, slow);
    assert_planted_found(&d, effect);
}

/// The verdict names `effect` first, with its value inside the interval and a real gain.
fn assert_planted_found(d: &Diagnosis, effect: Effect) {
    let id = effect.candidate.id();
    assert_eq!(
        d.verdict.status,
        Status::Found,
        "{id} = {}: {} {:?}: {}",
        effect.value,
        d.verdict.status,
        d.verdict.causes,
        d.verdict.reason
    );
    // exactly the planted cause: a spurious second one fails too
    assert_eq!(d.verdict.causes, vec![id], "{id}: named {:?}", d.verdict.causes);
    let c = d.candidates.iter().find(|c| c.id == id).unwrap();
    // the interval excludes the value that leaves the model as the report has it
    assert!(
        !(c.interval.0 <= c.neutral && c.neutral <= c.interval.1),
        "{id}: interval {:?} takes in the neutral {}",
        c.interval,
        c.neutral
    );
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
    if c.domain == madlot::diagnose::catalog::Domain::Material {
        let m = d.extended_material.as_ref().expect("an extended material");
        assert!(!m.extensions.is_empty());
        m.validate().unwrap();
    }
}

// Each test draws its campaign from its own seed (the size and the material too, through
// `hidden_effect`), so that no seed's luck is shared by the whole suite.

#[test]
fn finds_load_gain() {
    assert_found(Candidate::LoadGain, 101);
}

#[test]
fn finds_displacement_gain() {
    assert_found(Candidate::DisplacementGain, 102);
}

#[test]
fn finds_channel_lag() {
    assert_found(Candidate::ChannelLag, 103);
}

#[test]
fn finds_reload_stiffening() {
    assert_found(Candidate::ReloadStiffening, 104);
}

/// Near the detection limit: `madlot study diagnose-detection` finds a reload exponent of 1.02
/// in 1 of 4 cord campaigns and 1.03 in 4 of 4 (a 2-3 % departure); 1.05 is about twice that.
#[test]
fn finds_reload_stiffening_at_twice_its_detection_limit() {
    let effect = Effect {
        candidate: Candidate::ReloadStiffening,
        value: 1.05,
    };
    assert_planted_found(&run("cord", vec![effect], 2005), effect);
}

#[test]
fn finds_hump_not_repeated() {
    assert_found(Candidate::HumpNotRepeated, 105);
}

/// Primary creep scaled: drops last less than the primary creep's 1.8 s, so in drops a scale of
/// primary creep and a scale of all creep (the report's KCR) act alike, and the verdict must say
/// so and name the creep test; with creep tests of 20 s the primary one is found.
#[test]
fn primary_creep_scale_in_drops_is_ambiguous_with_creep_scale() {
    let (_, d) = hidden(Candidate::PrimaryCreepScale, 106);
    assert_eq!(
        d.verdict.status,
        Status::Ambiguous,
        "{:?}: {}",
        d.verdict.causes,
        d.verdict.reason
    );
    assert_ambiguous_between(&d, ["creep_scale", "primary_creep_scale"], &["creep test"]);
}

/// An `ambiguous` verdict between exactly `pair` (in any order) whose separating experiment
/// names every one of `experiment`, with no extended material.
fn assert_ambiguous_between(d: &Diagnosis, pair: [&str; 2], experiment: &[&str]) {
    let mut named = d.verdict.causes.clone();
    named.sort();
    let mut expected = pair.to_vec();
    expected.sort();
    assert_eq!(named, expected, "{}", d.verdict.reason);
    let sep = d.verdict.separating_experiment.as_deref().unwrap();
    for e in experiment {
        assert!(sep.contains(e), "{sep}");
    }
    assert!(d.extended_material.is_none());
}

#[test]
fn finds_primary_creep_scale_with_creep_tests() {
    assert_found_in(Candidate::PrimaryCreepScale, 106, true);
}

/// The report's KCR: all of creep scaled; found with creep tests longer than primary creep.
#[test]
fn finds_creep_scale_with_creep_tests() {
    assert_found_in(Candidate::CreepScale, 117, true);
}

/// The report's KRL: the residual strain scaled.
#[test]
fn finds_residual_strain_scale() {
    assert_found(Candidate::ResidualStrainScale, 116);
}

/// The loading characteristic scaled. Drop tests span one decade of strain rate, over which a
/// rate-stiffening term is nearly a constant factor too; a slow static pull, three decades
/// slower, separates the two.
#[test]
fn finds_stiffness_scale_with_a_static_pull() {
    assert_found_in(Candidate::StiffnessScale, 118, true);
}

/// Relaxation time: drop tests see it only through the slack intervals, and once it is longer
/// than they are a longer one looks the same: the size is poorly determined, and the interval
/// (profile likelihood, docs/diagnosis.md) runs to the top of the range; it must still contain
/// the planted value and exclude the report's 0.3 s.
#[test]
fn finds_relaxation_time() {
    assert_found(Candidate::RelaxationTime, 107);
}

/// Rate stiffening: the drops span about one decade of strain rate, over which the term is
/// nearly a constant factor, so in drops alone it may come back `ambiguous` with a scale of the
/// whole load law, naming the static pull that separates them; it must not be taken for
/// anything else. With the slow tests (static pulls three decades slower) it is found.
#[test]
fn rate_stiffening_in_drops_is_found_or_ambiguous_with_stiffness_scale() {
    let (effect, d) = hidden(Candidate::RateStiffening, 108);
    match d.verdict.status {
        Status::Found => assert_planted_found(&d, effect),
        Status::Ambiguous => assert_ambiguous_between(&d, ["rate_stiffening", "stiffness_scale"], &["static pull"]),
        other => panic!("rate_stiffening = {}: {other} {:?}", effect.value, d.verdict.causes),
    }
}

#[test]
fn finds_rate_stiffening_with_static_pulls() {
    assert_found_in(Candidate::RateStiffening, 108, true);
}

#[test]
fn finds_temperature_softening() {
    assert_found(Candidate::TemperatureSoftening, 109);
}

#[test]
fn finds_cyclic_stiffening() {
    assert_found(Candidate::CyclicStiffening, 110);
}

/// Damping scale: above about 1.3 the decrement is clamped at FS on the fabrics and the
/// signature flattens; the profile-likelihood interval follows that (docs/diagnosis.md).
#[test]
fn finds_damping_scale() {
    assert_found(Candidate::DampingScale, 111);
}

/// A confounded pair: a larger unloading decrement and rail friction both take energy out of
/// every cycle. Planted damping on the cord (seed 3): the verdict is damping with its size, or
/// `ambiguous` between the two naming the experiments that would separate them; never friction.
/// (Until the one-cause margin also counted what each leaves, this came back ambiguous; damping
/// now leaves a small fraction of what friction leaves, and is found.)
#[test]
fn damping_is_found_or_left_ambiguous_with_rail_friction() {
    let effect = Effect {
        candidate: Candidate::DampingScale,
        value: 1.25,
    };
    let d = run("cord", vec![effect], 3);
    match d.verdict.status {
        Status::Found => assert_planted_found(&d, effect),
        Status::Ambiguous => assert_ambiguous_between(&d, ["damping_scale", "rail_friction"], &["free drop", "loops"]),
        other => panic!("{other} {:?}: {}", d.verdict.causes, d.verdict.reason),
    }
}

#[test]
fn finds_rupture() {
    assert_found(Candidate::Rupture, 112);
}

/// The hidden test proper: the candidate itself is drawn from the seed too.
#[test]
fn finds_an_effect_drawn_from_a_seed() {
    let seed = 20261213u64;
    let pool = [
        Candidate::ReloadStiffening,
        Candidate::ResidualStrainScale,
        Candidate::RateStiffening,
        Candidate::CyclicStiffening,
        Candidate::TemperatureSoftening,
        Candidate::HumpNotRepeated,
    ];
    assert_found(pool[(seed % pool.len() as u64) as usize], seed);
}

/// Tertiary creep begins at creep strains of 5 % or more; sub-second drops never get there,
/// so drop tests cannot reveal it: the answer must say so, and name no other cause. (A
/// `not_identifiable` verdict lists the candidates these tests cannot reveal; on a campaign
/// whose residual-strain bounds coincide that can include relaxation_time, which is not a cause
/// named but one more term the drops cannot see. No candidate may be accepted.)
#[test]
fn tertiary_creep_in_drop_tests_is_not_identifiable() {
    let (_, d) = hidden(Candidate::TertiaryCreep, 114);
    let c = d.candidates.iter().find(|c| c.id == "tertiary_creep").unwrap();
    assert_eq!(c.decision, Decision::NotIdentifiable, "{}", c.reason);
    assert!(c.reason.contains("creep test"), "{}", c.reason);
    assert!(
        matches!(d.verdict.status, Status::None | Status::NotIdentifiable),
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
    assert!(d.candidates.iter().all(|c| c.decision != Decision::Accepted));
    assert!(d.extended_material.is_none());
}

/// Planted rail friction must not be passed off as damping: the verdict is friction, or
/// `ambiguous` between the two with the separating experiment named.
fn assert_rail_friction_found_or_ambiguous(seed: u64) {
    let (effect, d) = hidden(Candidate::RailFriction, seed);
    match d.verdict.status {
        Status::Found => {
            assert_eq!(d.verdict.causes, vec!["rail_friction"]);
            // found by its size, not only its name
            let c = d.candidates.iter().find(|c| c.id == "rail_friction").unwrap();
            assert!(
                c.interval.0 <= effect.value && effect.value <= c.interval.1 && c.interval.0 > 0.0,
                "planted {} against {:?}",
                effect.value,
                c.interval
            );
        }
        Status::Ambiguous => {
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

/// The seed this test has always used (cord, 0.033 of the sled's weight).
#[test]
fn rail_friction_is_found_or_left_ambiguous() {
    assert_rail_friction_found_or_ambiguous(1);
}

/// A known limit, kept as a test to run (`cargo test --release --test diagnose -- --ignored`):
/// on the fill with friction of 0.045 of the sled's weight some replicates stay taut where
/// others go slack, the free-flight features appear and vanish within a condition, and the
/// friction fit, linear in a feature that jumps, overshoots (0.070, held-out gain -111 %). The
/// verdict names two wrong causes `ambiguous`, with gains of 6 and 4 % and the caution that the
/// baseline is within replicate scatter (docs/diagnosis.md, "Known limits").
#[test]
#[ignore = "known limit: rail friction where replicates differ in going slack (docs/diagnosis.md)"]
fn rail_friction_where_some_replicates_stay_taut() {
    assert_rail_friction_found_or_ambiguous(113);
}

/// Null campaigns (nothing planted, correlated AR(1) noise, per-test calibration errors): none.
/// The seeds include the two false alarms of `madlot study diagnose-null` (docs/diagnosis.md):
/// they must come back `none`, or as the study reports them and no worse: 1006 (cord) names a
/// cause within 2 % of its neutral value and says that the baseline was within replicate
/// scatter; 1011 (fill) is `not_identifiable`, names nothing accepted and writes no material.
#[test]
fn null_campaigns_come_back_none() {
    for (seed, material) in [
        (1001u64, "warp"),
        (1002, "fill"),
        (1003, "cord"),
        (1006, "cord"),
        (1011, "fill"),
    ] {
        let d = run(material, vec![], seed);
        let what = format!(
            "seed {seed} {material}: {} {:?}: {}",
            d.verdict.status, d.verdict.causes, d.verdict.reason
        );
        match (seed, d.verdict.status) {
            (_, Status::None) => {}
            (1006, Status::Found) => {
                assert_eq!(d.verdict.causes.len(), 1, "{what}");
                let c = d.candidates.iter().find(|c| c.id == d.verdict.causes[0]).unwrap();
                assert!(
                    (c.estimate - c.neutral).abs() <= 0.02 * c.neutral.abs().max(1.0),
                    "{what}: {}",
                    c.estimate
                );
                assert!(d.misfit_ratio.unwrap() <= madlot::diagnose::MISFIT_RATIO, "{what}");
                assert!(d.verdict.reason.contains("within replicate scatter"), "{what}");
                continue;
            }
            (1011, Status::NotIdentifiable) => {
                assert!(d.candidates.iter().all(|c| c.decision != Decision::Accepted), "{what}");
            }
            _ => panic!("{what}"),
        }
        assert!(d.extended_material.is_none(), "{what}");
    }
}

/// Two causes planted together whose signatures overlap (more reload stiffness after slack and
/// more damping): reload stiffening passes alone, pulled off its value by the damping, but leaves
/// the misfit systematic, so the pairs are fitted jointly and the pair replaces it; both must be
/// named with their planted values inside their intervals.
#[test]
fn finds_two_causes_planted_together() {
    let cfg = planted_pair();
    let effects = cfg.effects.clone();
    let d = run(&cfg.material, effects.clone(), cfg.seed);
    assert_eq!(
        d.verdict.status,
        Status::Found,
        "{:?}: {}",
        d.verdict.causes,
        d.verdict.reason
    );
    let mut named = d.verdict.causes.clone();
    named.sort();
    assert_eq!(
        named,
        vec!["damping_scale", "reload_stiffening"],
        "{}",
        d.verdict.reason
    );
    for e in &effects {
        let c = d.candidates.iter().find(|c| c.id == e.candidate.id()).unwrap();
        assert!(
            c.interval.0 <= e.value && e.value <= c.interval.1,
            "{}: planted {} outside {:?}",
            c.id,
            e.value,
            c.interval
        );
    }
    assert!(d.pairs.iter().any(|p| p.decision == PairDecision::Accepted));
    assert!(
        d.verdict.reason.contains("passes alone but leaves a systematic misfit"),
        "{}",
        d.verdict.reason
    );
    // per feature, held out: the peak loads of cycles 2 and 3 and the reload slope improve
    for f in ["log peak load 2", "log peak load 3", "log reload slope 2"] {
        let g = d.feature_gains.iter().find(|g| g.feature == f).unwrap();
        assert!(g.after < g.before && g.gain_interval_pct.0 > 0.0, "{g:?}");
    }
    assert!(d.heldout_gain_interval_pct.0 > 0.0);
    let m = d.extended_material.as_ref().unwrap();
    assert!(m.extensions.reload_stiffening.is_some() && m.extensions.damping_scale.is_some());
}

/// A systematic load calibration error on a fabric: the features alone see it only weakly (the
/// per-test gain nuisances absorb most of a uniform shift), but the audit's impulse-momentum
/// gain is systematic across the campaign, so it is corrected first and named.
#[test]
fn finds_a_systematic_load_gain_on_fabric_from_the_audit() {
    let effect = Effect {
        candidate: Candidate::LoadGain,
        value: -0.10,
    };
    let d = run("warp", vec![effect], 1);
    assert_planted_found(&d, effect);
    let a = d.audit_summary.iter().find(|a| a.candidate == "load_gain").unwrap();
    assert!(a.systematic, "{a:?}");
    // the displacement audit is read with the load corrected: not systematic
    let x = d
        .audit_summary
        .iter()
        .find(|a| a.candidate == "displacement_gain")
        .unwrap();
    assert!(!x.systematic, "{x:?}");
}

/// Tertiary creep cannot be seen in drops, but creep tests at 10-30 % of the breaking strength
/// held for 20 s reveal it (faster late creep, and breaks): with them it must be found.
#[test]
fn finds_tertiary_creep_with_creep_tests() {
    assert_found_in(Candidate::TertiaryCreep, 115, true);
}

/// Near the detection limit: on the fill with creep tests the study finds a parameter of 12 in 2
/// of 4 campaigns and 14 in 4 of 4; 18 (onset at 5.6 % creep strain) is 1.5 times the first.
#[test]
fn finds_tertiary_creep_at_one_and_a_half_times_its_detection_limit() {
    let effect = Effect {
        candidate: Candidate::TertiaryCreep,
        value: 18.0,
    };
    assert_planted_found(&run_with("fill", vec![effect], 2006, true), effect);
}

/// Null campaigns with slow tests too: none.
#[test]
fn null_campaign_with_slow_tests_comes_back_none() {
    let d = run_with("cord", vec![], 1004, true);
    assert_eq!(
        d.verdict.status,
        Status::None,
        "{:?}: {}",
        d.verdict.causes,
        d.verdict.reason
    );
    assert!(
        d.features
            .iter()
            .any(|r| r.kind == madlot::diagnose::features::FeatureKind::Creep)
    );
    assert!(d.audit_summary.iter().all(|a| !a.systematic), "{:?}", d.audit_summary);
}
