//! McCarty's similarity rule (`madlot::core::scale`, docs/scale.md): the scaled model along the
//! strain history `s*e(t)` gives `k` times the original's loads along `e(t)`, at the same times;
//! with `s = 1` a drop of `k` times the mass repeats the original's drop with `k` times its loads;
//! and `madlot scale` writes such a material, or refuses with the flag named.

use madlot::Material;
use madlot::core::extensions::{
    CreepScale, CyclicStiffening, DampingScale, Extensions, HumpNotRepeated, PrimaryCreepScale, RateStiffening,
    RelaxationTime, ReloadStiffening, ResidualStrainScale, Rupture, StiffnessScale, TertiaryCreep,
};
use madlot::core::model::{History, Inputs, Model, Options, Sample, TurnTest};
use madlot::core::scale::{ScaleError, scale};
use madlot::sim::droptest::{self, DropTest, RunConfig, TurnChoice};
use proptest::prelude::*;
use std::process::Command;

/// The relative agreement asked of every load and strain.
const REL: f64 = 1e-9;
/// The absolute floor, as a fraction of the (scaled) breaking strength for loads and of 1 for
/// strains, for values that pass through zero. `x/LO - 1` carries an absolute rounding error of
/// about 2e-16 in each strain, and the steepest loading slope of the three materials is 11
/// breaking strengths per unit strain (warp), 55 once scaled with s = 0.2, so rounding alone moves
/// a load by about 1e-14 of the breaking strength; 1e-12 leaves 100 times that. (Over 20 000
/// cases the largest miss was 2 % of the bound.)
const FLOOR: f64 = 1e-12;

fn material() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("cord"), Just("warp"), Just("fill")]
}

/// Every extension that scales exactly, switched on (rate stiffening only with `s = 1`).
fn with_extensions(mut m: Material, rate_stiffening: bool) -> Material {
    m.extensions = Extensions {
        reload_stiffening: Some(ReloadStiffening {
            exponent: 1.4,
            fitted: None,
        }),
        hump_not_repeated: Some(HumpNotRepeated {
            blend: 0.3,
            fitted: None,
        }),
        primary_creep_scale: Some(PrimaryCreepScale {
            factor: 3.0,
            fitted: None,
        }),
        tertiary_creep: Some(TertiaryCreep {
            onset_strain: 0.1,
            fitted: None,
        }),
        relaxation_time: Some(RelaxationTime {
            seconds: 0.5,
            fitted: None,
        }),
        rate_stiffening: rate_stiffening.then_some(RateStiffening {
            beta: 0.04,
            fitted: None,
        }),
        temperature_softening: None,
        cyclic_stiffening: Some(CyclicStiffening {
            gain: 0.1,
            fitted: None,
        }),
        damping_scale: Some(DampingScale {
            factor: 1.2,
            fitted: None,
        }),
        rupture: Some(Rupture {
            strain: 0.235,
            fitted: None,
        }),
        residual_strain_scale: Some(ResidualStrainScale {
            factor: 0.9,
            fitted: None,
        }),
        creep_scale: Some(CreepScale {
            factor: 1.3,
            fitted: None,
        }),
        stiffness_scale: Some(StiffnessScale {
            factor: 1.05,
            fitted: None,
        }),
    };
    m
}

/// `got` is `want` within [`REL`] of it, or [`FLOOR`] of `scale`.
fn close(got: f64, want: f64, scale: f64) -> bool {
    (got - want).abs() <= REL * want.abs() + FLOOR * scale
}

/// A strain history from strain 0: segments `(target strain, duration s)`, each at the constant
/// rate that reaches its target at its end (a target equal to the strain before is a hold).
/// Returns, per step of `dt`, the time, the strain and the strain rate.
fn history(segments: &[(f64, f64)], dt: f64) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let (mut i, mut e) = (0usize, 0.0f64);
    for &(target, dur) in segments {
        let n = (dur / dt).ceil().max(1.0) as usize;
        let rate = (target - e) / (n as f64 * dt);
        for _ in 0..n {
            out.push((i as f64 * dt, e, rate));
            e += rate * dt;
            i += 1;
        }
        e = target;
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Along a load-unload-reload history with varying rates (and holds under load), the scaled
    /// model at strains `s*e(t)` gives `k` times the original's FS, FD, FT and FTR at strains `e(t)`,
    /// `s` times its strains (EL, ELR, ELOT, ELM, ELM1), strain rates and creep rate, the same
    /// times under load and warnings, at every step; the creep strain of each is its own creep rate
    /// integrated by the same explicit Euler rule, so it is `s` times too.
    #[test]
    fn scaled_model_along_scaled_strains_gives_scaled_loads(
        name in material(),
        log_k in (0.1f64).ln()..(10.0f64).ln(),
        log_s in (0.2f64).ln()..(5.0f64).ln(),
        unit_s in any::<bool>(),
        extended in any::<bool>(),
        lo in 1.0f64..5.0,
        first in 0.08f64..0.22,
        back in 0.0f64..0.9,
        again in 0.0f64..1.0,
        more in prop::collection::vec((0.0f64..0.23, 0.002f64..0.3, any::<bool>()), 0..6),
        accel in prop_oneof![Just(None), (-50.0f64..50.0).prop_map(Some)],
    ) {
        let (k, s) = (log_k.exp(), if unit_s { 1.0 } else { log_s.exp() });
        let mut m = Material::builtin(name).unwrap();
        if extended {
            m = with_extensions(m, s == 1.0);
        }
        let scaled = scale(&m, k * m.breaking_strength, s).unwrap();
        prop_assert!(scaled.validate().is_ok(), "{:?}", scaled.validate());
        let width = if m.is_fabric() { 2.17 } else { 1.0 };
        let sample = Sample { length: lo, width };
        let (a, b) = (Model::new(m.clone(), sample, Options::default()),
                      Model::new(scaled.clone(), sample, Options::default()));
        // load, unload, reload at three rates, then random loads, unloads and holds
        let mut segments = vec![(first, 0.05), (first * back, 0.02), (first * back + (0.23 - first * back) * again, 0.2)];
        let mut last = segments[2].0;
        for (target, dur, hold) in more {
            let target = if hold { last } else { target };
            segments.push((target, dur));
            last = target;
        }
        let dt = 1e-3;
        let (mut ha, mut hb) = (History::initial(0.0), History::initial(0.0));
        let (mut eca, mut ecb) = (0.0f64, 0.0f64);
        let fb = scaled.breaking_strength;
        for (t, e, rate) in history(&segments, dt) {
            let (turn_a, turn_b) = match accel {
                None => (TurnTest::StrainRateHistory, TurnTest::StrainRateHistory),
                Some(a) => (TurnTest::RelativeAcceleration(a), TurnTest::RelativeAcceleration(k * a)),
            };
            let ia = Inputs { t, velocity: lo * rate, length: lo * (1.0 + e), creep_strain: eca };
            let ib = Inputs { t, velocity: lo * (s * rate), length: lo * (1.0 + s * e), creep_strain: ecb };
            let (ea, na) = a.evaluate(&ha, &ia, turn_a);
            let (eb, nb) = b.evaluate(&hb, &ib, turn_b);
            let at = format!("{name}, k {k}, s {s}, extended {extended}, t {t}, strain {e}, rate {rate}");
            for (what, got, want, scale) in [
                ("FS", eb.fs, k * ea.fs, fb),
                ("FD", eb.fd, k * ea.fd, fb),
                ("FT", eb.ft, k * ea.ft, fb),
                ("FTR", eb.ftr, k * ea.ftr, fb * width),
            ] {
                prop_assert!(close(got, want, scale), "{what}: {got} vs k x {} = {want} ({at})", want / k);
            }
            // Strains to FLOOR; the creep rate to FLOOR x 10/s: below 20 % of the breaking strength
            // it is linear in the load, at most about 5/s per breaking strength here (0.068/s at
            // 20 %, times 1.8, the extensions' 3 x 1.3 and the tertiary term), so the loads' floor
            // moves it by at most 5e-12/s.
            // ELS is not compared: a ratio of strain differences, it can be one creep increment
            // over another (1e-9 / 1e-6, after a hold at a nearly zero load) and so be rounded at
            // 1e-8 relative; it enters the loads only through FD, compared above.
            for (what, got, want, scale) in [
                ("EL", eb.el, s * ea.el, 1.0),
                ("ELR", eb.elr, s * ea.elr, 1.0),
                ("ELOT", eb.elot, s * ea.elot, 1.0),
                ("creep rate", eb.creep_rate, s * ea.creep_rate, 10.0),
            ] {
                prop_assert!(close(got, want, scale), "{what}: {got} vs {want} ({at})");
            }
            // the history the model carries: strains and strain rates x s (RMAXD2 is the
            // rmaxd2 guard whenever the line is not shortening), times the same
            for (what, got, want) in [
                ("ELM", nb.elm, s * na.elm),
                ("ELM1", nb.elm1, s * na.elm1),
                ("DELOMAX", nb.delomax, s * na.delomax),
                ("RMAXD2", nb.rmaxd2, s * na.rmaxd2),
            ] {
                prop_assert!(close(got, want, 1.0), "{what}: {got} vs {want} ({at})");
            }
            prop_assert_eq!(ea.warnings, eb.warnings, "{}", at);
            prop_assert_eq!((na.tf, na.tt, na.ruptured, na.slack_since_peak, na.loading_cycle), (nb.tf, nb.tt, nb.ruptured, nb.slack_since_peak, nb.loading_cycle));
            eca += dt * ea.creep_rate;
            ecb += dt * eb.creep_rate;
            prop_assert!(close(ecb, s * eca, 1.0), "creep strain {ecb} vs {} ({at})", s * eca);
            (ha, hb) = (na, nb);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// With the strains unchanged (`s = 1`), a drop of `k` times the mass from the same height on
    /// the same sample is the original drop with every load times `k`: `M x'' = M g - FTR` keeps
    /// its solution when M and FTR scale together. Same strains, loads x k, at every step.
    #[test]
    fn drop_of_k_times_the_mass_gives_k_times_the_loads(
        name in material(),
        log_k in (0.2f64).ln()..(5.0f64).ln(),
        lo in 2.7f64..3.3,
        mass in 0.05f64..0.6,
        height in 0.2f64..2.7,
        acceleration in any::<bool>(),
    ) {
        let k = log_k.exp();
        let m = Material::builtin(name).unwrap();
        let scaled = scale(&m, k * m.breaking_strength, 1.0).unwrap();
        let width = if m.is_fabric() { 2.17 } else { 1.0 };
        let sample = Sample { length: lo, width };
        // the listing's turn test reads M g - FTR, which scales by k too
        let turn = if acceleration { TurnChoice::Acceleration } else { TurnChoice::StrainRate };
        let cfg = RunConfig { duration: 0.6, turn, ..RunConfig::default() };
        let a = droptest::run(&Model::new(m.clone(), sample, Options::default()), &DropTest::free_drop(mass, height), &cfg);
        let b = droptest::run(&Model::new(scaled, sample, Options::default()), &DropTest::free_drop(k * mass, height), &cfg);
        prop_assert_eq!(a.series.len(), b.series.len());
        // loads to REL, or FLOOR of the peak load
        let peak = k * a.peak_load_lbf;
        for (p, q) in a.series.iter().zip(&b.series) {
            prop_assert_eq!(p.time_s, q.time_s);
            prop_assert!(close(q.strain, p.strain, 1.0), "strain {} vs {} at t {}", q.strain, p.strain, p.time_s);
            prop_assert!(close(q.load_lbf, k * p.load_lbf, peak), "load {} vs k x {} at t {}", q.load_lbf, p.load_lbf, p.time_s);
        }
        prop_assert!(close(b.peak_load_lbf, peak, 0.0));
        prop_assert!(close(b.peak_strain, a.peak_strain, 0.0));
        prop_assert_eq!(a.cycles.len(), b.cycles.len());
    }
}

#[test]
fn rate_stiffening_scales_only_with_the_strains_unchanged() {
    let m = with_extensions(Material::builtin("cord").unwrap(), true);
    assert!(scale(&m, 550.0, 1.0).is_ok());
    let e = scale(&m, 550.0, 1.2).unwrap_err();
    assert!(
        matches!(
            e,
            ScaleError::Extension {
                field: "extensions.rate_stiffening.beta",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn strain_valued_extensions_and_strains_scale_and_the_text_states_the_rule() {
    let m = with_extensions(Material::builtin("fill").unwrap(), false);
    let x = scale(&m, 50.0, 1.5).unwrap();
    assert_eq!(x.name, "fill-50");
    assert_eq!(x.breaking_strength, 50.0);
    assert_eq!(x.extensions.rupture.as_ref().unwrap().strain, 0.235 * 1.5);
    assert_eq!(x.extensions.tertiary_creep.as_ref().unwrap().onset_strain, 0.1 * 1.5);
    assert_eq!(x.extensions.reload_stiffening, m.extensions.reload_stiffening);
    assert_eq!(x.valid_strain().1, m.valid_strain().1 * 1.5);
    assert_eq!(x.creep.times, m.creep.times);
    assert_eq!(x.factors, m.factors);
    for needle in [
        "Section VII",
        "loads x 1.25",
        "40 -> 50 lbf/in",
        "strains x 1.5",
        "same construction",
    ] {
        assert!(x.source.contains(needle), "{needle} not in {}", x.source);
    }
    assert!(x.title.contains("scaled to 50 lbf/in"), "{}", x.title);
}

/// One run of the binary.
fn madlot(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_madlot"))
        .args(args)
        .output()
        .expect("run madlot")
}

/// A fresh scratch folder for `what` in this process's temporary folder.
fn scratch(what: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("madlot-scale-{}-{what}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn cli_writes_a_valid_material_and_refuses_bad_input_without_touching_files() {
    let d = scratch("cli");
    let out = d.join("my-550.json");
    let o = out.to_str().unwrap();
    let r = madlot(&["scale", "--from", "cord", "--strength", "550", "--out", o]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let m = Material::from_file(&out).unwrap();
    m.validate().unwrap();
    assert_eq!((m.name.as_str(), m.breaking_strength), ("cord-550", 550.0));
    assert!(m.source.contains("Section VII") && m.source.contains("built-in `cord`"));
    let written = std::fs::read(&out).unwrap();

    // from a file, with a strain factor and a name
    let second = d.join("second.json");
    let r = madlot(&[
        "scale",
        "--from",
        o,
        "--strength",
        "275",
        "--strain-factor",
        "1.1",
        "--name",
        "cord-275-soft",
        "--out",
        second.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let m2 = Material::from_file(&second).unwrap();
    assert_eq!((m2.name.as_str(), m2.breaking_strength), ("cord-275-soft", 275.0));
    assert_eq!(m2.valid_strain().1, m.valid_strain().1 * 1.1);

    let refused = |args: &[&str], flag: &str| {
        let r = madlot(args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{args:?} succeeded");
        assert!(err.contains(flag), "{args:?}: error does not name {flag}: {err}");
    };
    let fresh = d.join("fresh.json");
    let f = fresh.to_str().unwrap();
    for bad in ["0", "-1", "nan", "inf"] {
        refused(
            &["scale", "--from", "cord", "--strength", bad, "--out", f],
            "--strength",
        );
        refused(
            &["scale", "--from", "cord", "--strength", bad, "--out", o, "--force"],
            "--strength",
        );
    }
    for bad in ["0", "-2", "nan", "7", "0.1"] {
        refused(
            &[
                "scale",
                "--from",
                "cord",
                "--strength",
                "550",
                "--strain-factor",
                bad,
                "--out",
                f,
            ],
            "--strain-factor",
        );
    }
    refused(&["scale", "--from", "warp", "--strength", "100", "--out", o], "--out");
    refused(
        &["scale", "--from", "cord", "--strength", "550", "--name", "", "--out", f],
        "name",
    );
    assert!(!fresh.exists(), "a refused run wrote {f}");
    assert_eq!(std::fs::read(&out).unwrap(), written, "a refused run changed {o}");

    // --force replaces it
    let r = madlot(&["scale", "--from", "warp", "--strength", "100", "--out", o, "--force"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(Material::from_file(&out).unwrap().name, "warp-100");
    let _ = std::fs::remove_dir_all(&d);
}
