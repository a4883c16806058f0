//! `madlot synth`: a campaign of drop tests from the model plus a planted effect, through a
//! realistic measurement chain: per-test calibration errors in Table 3's range, the
//! galvanometer channels, correlated reading noise, and a Table 2-like test matrix.

use crate::campaign::table2;
use crate::campaign::{Campaign, Launch, LoadTrace, StrainTrace, Test, TestData};
use crate::core::material::{Material, MaterialError};
use crate::core::units::DEFAULT_FABRIC_WIDTH_IN;
use crate::diagnose::cases::SLOW_DT;
use crate::diagnose::catalog::{Effect, Perturbation};
use crate::diagnose::measurement::ar1_noise;
use crate::diagnose::recorded::{Recording, Setup, record};
use crate::diagnose::slowtest::{simulate_creep, simulate_static};
use crate::sim::droptest::DropTest;
use crate::sim::slow::{CreepSetup, StaticSetup};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// The LVDT's range (Table 1: +-10 in), ft.
pub const LVDT_RANGE_FT: f64 = 10.0 / 12.0;

/// What to generate.
#[derive(Debug, Clone)]
pub struct SynthConfig {
    /// Built-in material name.
    pub material: String,
    pub effects: Vec<Effect>,
    pub seed: u64,
    /// Test conditions (mass and height pairs of Table 2 for the material), evenly chosen.
    pub conditions: usize,
    pub replicates: usize,
    pub recording: Recording,
    /// Reading noise, fraction of each channel's full scale (standard deviation).
    pub noise: f64,
    /// Lag-one correlation of the reading noise at the sampling rate.
    pub noise_rho: f64,
    /// Draw per-test calibration errors with Table 3's spread (load -5..+7 %, displacement -7..+7 %),
    /// centred on zero so that a planted gain is the only systematic one: uniform in +-6 % and +-7 %.
    pub calibration_errors: bool,
    /// Add the slow tests of `SLOW_CREEP_LOADS` and `SLOW_STATIC_RATE` to the drops.
    pub slow_tests: bool,
    /// Causes outside the catalog, for testing what `diagnose` says when none of its candidates
    /// holds the cause.
    pub hidden: Hidden,
}

/// What a campaign can hide that no candidate of the catalog represents.
#[derive(Debug, Clone, Default)]
pub struct Hidden {
    /// The material the data are simulated with, while the campaign names [`SynthConfig::material`].
    pub data_material: Option<Material>,
    /// The sample length the campaign file gives, as a fraction off the one simulated
    /// (0.05: every `sample_length` written 5 % long).
    pub sample_length_error: f64,
}

/// Creep tests of `slow_tests`: loads as fractions of the breaking strength, held 20 s (the
/// creep table's end), two replicates each. The report's model holds them all for 20 s; a
/// tertiary creep term shows as faster late creep, and at the higher loads as a break.
pub const SLOW_CREEP_LOADS: [f64; 3] = [0.10, 0.20, 0.30];
/// The static pull of `slow_tests`, 1/s (two replicates, to the end of the loading spline).
pub const SLOW_STATIC_RATE: f64 = 0.05;
/// Sample length of the slow tests, ft (a 20 in gauge length).
pub const SLOW_SAMPLE_LENGTH_FT: f64 = 1.67;
/// Sampling interval of the slow tests' records, s.
pub const SLOW_SAMPLE_DT: f64 = 0.01;

impl SynthConfig {
    pub fn new(material: &str, effects: Vec<Effect>, seed: u64) -> SynthConfig {
        SynthConfig {
            material: material.to_string(),
            effects,
            seed,
            conditions: 6,
            replicates: 3,
            recording: Recording {
                duration_s: 3.0,
                dt: 1e-5,
                sample_dt: 1e-3,
            },
            noise: 0.005,
            noise_rho: 0.9,
            calibration_errors: true,
            slow_tests: false,
            hidden: Hidden::default(),
        }
    }
}

/// What was planted, per test (kept apart from the campaign: `diagnose` never sees it).
#[derive(Debug, Clone, Serialize)]
pub struct Truth {
    pub material: String,
    pub seed: u64,
    pub effects: Vec<Effect>,
    /// (test id, load calibration error, displacement calibration error), fractions.
    pub calibration: Vec<(String, f64, f64)>,
}

/// How many Table 2 conditions a synthetic campaign of `material` can draw from.
pub fn available_conditions(material: &str) -> usize {
    table2_conditions(material).len()
}

fn table2_conditions(material: &str) -> Vec<table2::TestRecord> {
    table2::records()
        .into_iter()
        .filter(|r| r.material == material && r.in_acceptance_band())
        .collect()
}

/// The Table 2 conditions a synthetic campaign draws from: dynamic, no rupture, no bungee.
fn conditions(material: &str, n: usize) -> Vec<table2::TestRecord> {
    let all = table2_conditions(material);
    if n >= all.len() {
        return all;
    }
    // evenly spread over the table's order (which runs over masses and heights)
    (0..n)
        .map(|k| all[(k * (all.len() - 1)) / (n - 1).max(1)].clone())
        .collect()
}

/// Generate the campaign (in memory) and its truth.
pub fn synthesize(cfg: &SynthConfig) -> Result<(Campaign, Truth), MaterialError> {
    let base = Material::builtin(&cfg.material)?;
    // the data's material: the campaign's own unless a hidden one is planted
    let data = cfg.hidden.data_material.clone().unwrap_or_else(|| base.clone());
    let width = if base.is_fabric() { DEFAULT_FABRIC_WIDTH_IN } else { 1.0 };
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut pert = Perturbation::default();
    for e in &cfg.effects {
        pert.add(e.candidate, e.value);
    }
    let plans = drop_plans(cfg, width, &mut rng);
    let tests: Vec<(Test, (String, f64, f64))> = plans
        .par_iter()
        .map(|p| drop_test(p, cfg, &data, &pert, width))
        .collect();
    let (mut tests, mut calibration): (Vec<Test>, Vec<_>) = tests.into_iter().unzip();
    if cfg.slow_tests {
        // drawn after every drop's numbers, so that adding them leaves the drops as they were
        let (t, c): (Vec<Test>, Vec<_>) = slow_tests(cfg, &data, &pert, width, &mut rng).into_iter().unzip();
        tests.extend(t);
        calibration.extend(c);
    }
    for t in &mut tests {
        t.sample_length_ft *= 1.0 + cfg.hidden.sample_length_error;
    }
    let campaign = Campaign {
        material: cfg.material.clone(),
        material_model: base,
        tests,
    };
    let truth = Truth {
        material: cfg.material.clone(),
        seed: cfg.seed,
        effects: cfg.effects.clone(),
        calibration,
    };
    Ok((campaign, truth))
}

/// One drop of the campaign, with every random number it needs drawn.
struct DropPlan {
    id: String,
    condition: String,
    setup: Setup,
    height: f64,
    load_cal: f64,
    disp_cal: f64,
    noise_seed: u64,
}

/// The calibration errors of one test's load and displacement channels (none unless asked).
fn calibration_errors(cfg: &SynthConfig, rng: &mut ChaCha8Rng) -> (f64, f64) {
    if cfg.calibration_errors {
        (rng.gen_range(-0.06..0.06), rng.gen_range(-0.07..0.07))
    } else {
        (0.0, 0.0)
    }
}

/// The planted effects with one test's calibration errors on top.
fn with_calibration(pert: &Perturbation, load_cal: f64, disp_cal: f64) -> Perturbation {
    let mut pt = pert.clone();
    pt.load_gain = (1.0 + pert.load_gain) * (1.0 + load_cal) - 1.0;
    pt.displacement_gain = (1.0 + pert.displacement_gain) * (1.0 + disp_cal) - 1.0;
    pt
}

/// Every drop's random numbers, drawn up front in a fixed order, so that the campaign depends
/// on the seed only.
fn drop_plans(cfg: &SynthConfig, width: f64, rng: &mut ChaCha8Rng) -> Vec<DropPlan> {
    let mut plans = Vec::new();
    for rec in conditions(&cfg.material, cfg.conditions) {
        // each Table 2 row is one condition; its replicates are r1, r2, ...
        let condition = rec.id.clone();
        for r in 0..cfg.replicates {
            let lo = rec.sample_length_ft + rng.gen_range(-0.02..0.02);
            let h = rec.drop_height_ft.expect("free drop") * (1.0 + rng.gen_range(-0.01..0.01));
            let temp = rng.gen_range(66.0..88.0);
            let (lc, dc) = calibration_errors(cfg, rng);
            plans.push(DropPlan {
                id: format!("{}-r{}", rec.id, r + 1),
                condition: condition.clone(),
                setup: Setup {
                    sample_length_ft: lo,
                    width_in: width,
                    temperature_degf: Some(temp),
                    drop: DropTest::free_drop(rec.drop_mass_slug.expect("drop"), h),
                },
                height: h,
                load_cal: lc,
                disp_cal: dc,
                noise_seed: rng.r#gen(),
            });
        }
    }
    plans
}

/// One drop simulated and recorded through the chain, with its calibration errors.
fn drop_test(
    p: &DropPlan,
    cfg: &SynthConfig,
    base: &Material,
    pert: &Perturbation,
    width: f64,
) -> (Test, (String, f64, f64)) {
    let pt = with_calibration(pert, p.load_cal, p.disp_cal);
    let mut tr = record(base, &p.setup, &pt, &cfg.recording);
    let mut nrng = ChaCha8Rng::seed_from_u64(p.noise_seed);
    // the smallest load link that holds the peak: 60, 140 or 300 lb
    add_reading_noise(
        &mut tr.load_lbf,
        &mut tr.displacement_ft,
        &[60.0, 140.0, 300.0],
        cfg,
        &mut nrng,
    );
    let test = Test {
        id: p.id.clone(),
        condition: p.condition.clone(),
        sample_length_ft: p.setup.sample_length_ft,
        width_in: base.is_fabric().then_some(width),
        temperature_degf: p.setup.temperature_degf,
        ruptured: false,
        load_cal_error_pct: None,
        displacement_cal_error_pct: None,
        data: TestData::Drop {
            launch: Launch {
                drop_mass_slug: p.setup.drop.mass,
                drop_height_ft: Some(p.height),
                initial_strain_rate: None,
                bungee: false,
            },
            trace: LoadTrace {
                file: format!("{}.csv", p.id),
                time_s: tr.time_s,
                load_lbf: tr.load_lbf,
                displacement_ft: tr.displacement_ft,
            },
        },
    };
    (test, (p.id.clone(), p.load_cal, p.disp_cal))
}

/// Reading noise in % of each channel's full scale (Table 1), AR(1): the load on the smallest
/// of `links` (lb) that holds 1.1 times the peak (else the largest), the displacement on the
/// LVDT's +-10 in, which also clips. The load channel's noise is drawn first.
fn add_reading_noise(
    load: &mut [f64],
    displacement: &mut [f64],
    links: &[f64],
    cfg: &SynthConfig,
    rng: &mut ChaCha8Rng,
) {
    let peak = load.iter().cloned().fold(0.0, f64::max);
    let largest = links[links.len() - 1];
    let load_fs = links.iter().copied().find(|&r| r >= 1.1 * peak).unwrap_or(largest);
    let n = load.len();
    for (x, e) in load
        .iter_mut()
        .zip(ar1_noise(n, cfg.noise * load_fs, cfg.noise_rho, rng))
    {
        *x += e;
    }
    let n = displacement.len();
    for (x, e) in displacement
        .iter_mut()
        .zip(ar1_noise(n, cfg.noise * LVDT_RANGE_FT, cfg.noise_rho, rng))
    {
        *x = (*x + e).clamp(-LVDT_RANGE_FT, LVDT_RANGE_FT);
    }
}

/// The slow tests: creep at `SLOW_CREEP_LOADS` and a static pull at `SLOW_STATIC_RATE`, two
/// replicates each, through the same kind of chain as the drops (calibration errors; the load
/// link's and the LVDT's reading noise, correlated; a creep load is a hanging weight, exact).
fn slow_tests(
    cfg: &SynthConfig,
    base: &Material,
    pert: &Perturbation,
    width: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<(Test, (String, f64, f64))> {
    let plans = slow_plans(cfg, base, width, rng);
    plans
        .par_iter()
        .map(|p| {
            let pt = with_calibration(pert, p.load_cal, p.disp_cal);
            let mut nrng = ChaCha8Rng::seed_from_u64(p.noise_seed);
            let (data, broke) = match p.load {
                Some(load) => creep_data(p, load, cfg, base, &pt, width, &mut nrng),
                None => (static_data(p, cfg, base, &pt, width, &mut nrng), false),
            };
            let test = Test {
                id: p.id.clone(),
                condition: p.condition.clone(),
                sample_length_ft: p.length,
                width_in: base.is_fabric().then_some(width),
                temperature_degf: Some(p.temp),
                ruptured: broke,
                load_cal_error_pct: None,
                displacement_cal_error_pct: None,
                data,
            };
            (test, (p.id.clone(), p.load_cal, p.disp_cal))
        })
        .collect()
}

/// One slow test, with every random number it needs drawn.
struct SlowPlan {
    id: String,
    condition: String,
    /// The creep load, lbf, or `None` for the static pull.
    load: Option<f64>,
    length: f64,
    temp: f64,
    load_cal: f64,
    disp_cal: f64,
    noise_seed: u64,
}

fn slow_plans(cfg: &SynthConfig, base: &Material, width: f64, rng: &mut ChaCha8Rng) -> Vec<SlowPlan> {
    let strength = base.breaking_strength * if base.is_fabric() { width } else { 1.0 };
    // (condition, creep load or None for the static pull)
    let mut matrix: Vec<(String, Option<f64>)> = SLOW_CREEP_LOADS
        .iter()
        .map(|f| (format!("C{:.0}", 100.0 * f), Some(f * strength)))
        .collect();
    matrix.push(("S".to_string(), None));
    let mut plans = Vec::new();
    for (condition, load) in matrix {
        for r in 0..2 {
            let length = SLOW_SAMPLE_LENGTH_FT + rng.gen_range(-0.02..0.02);
            let temp = rng.gen_range(66.0..88.0);
            let (lc, dc) = calibration_errors(cfg, rng);
            plans.push(SlowPlan {
                id: format!("{condition}-r{}", r + 1),
                condition: condition.clone(),
                load,
                length,
                temp,
                load_cal: lc,
                disp_cal: dc,
                noise_seed: rng.r#gen(),
            });
        }
    }
    plans
}

/// A creep test's record, and whether the sample broke (the record ends early).
fn creep_data(
    p: &SlowPlan,
    load: f64,
    cfg: &SynthConfig,
    base: &Material,
    pt: &Perturbation,
    width: f64,
    nrng: &mut ChaCha8Rng,
) -> (TestData, bool) {
    let s = CreepSetup {
        sample_length_ft: p.length,
        width_in: width,
        temperature_degf: Some(p.temp),
        load_lbf: load,
        duration_s: 20.0,
    };
    let (t, mut e) = simulate_creep(base, &s, pt, SLOW_DT, SLOW_SAMPLE_DT);
    let broke = t.last().is_some_and(|&end| end < s.duration_s - SLOW_SAMPLE_DT / 2.0);
    // the LVDT's reading noise, as strain of this sample
    let sd = cfg.noise * LVDT_RANGE_FT / p.length;
    for (x, n) in e.iter_mut().zip(ar1_noise(t.len(), sd, cfg.noise_rho, nrng)) {
        *x += n;
    }
    let data = TestData::Creep {
        load_lbf: load,
        trace: StrainTrace {
            file: format!("{}.csv", p.id),
            time_s: t,
            strain: e,
        },
    };
    (data, broke)
}

/// A static pull's record.
fn static_data(
    p: &SlowPlan,
    cfg: &SynthConfig,
    base: &Material,
    pt: &Perturbation,
    width: f64,
    nrng: &mut ChaCha8Rng,
) -> TestData {
    let s = StaticSetup {
        sample_length_ft: p.length,
        width_in: width,
        temperature_degf: Some(p.temp),
        strain_rate: SLOW_STATIC_RATE,
        duration_s: 10.0,
    };
    let mut tr = simulate_static(base, &s, pt, SLOW_DT, SLOW_SAMPLE_DT);
    add_reading_noise(
        &mut tr.load_lbf,
        &mut tr.displacement_ft,
        &[60.0, 140.0, 300.0, 600.0],
        cfg,
        nrng,
    );
    TestData::Static {
        strain_rate: SLOW_STATIC_RATE,
        trace: LoadTrace {
            file: format!("{}.csv", p.id),
            time_s: tr.time_s,
            load_lbf: tr.load_lbf,
            displacement_ft: tr.displacement_ft,
        },
    }
}

/// The campaign of two causes planted together whose signatures overlap (more reload stiffness
/// after slack and more damping, cord, seed 5): no single candidate explains it, so diagnose
/// fits pairs. One definition for the hidden-effect test, the diagnose bench and the step study.
pub fn planted_pair() -> SynthConfig {
    use crate::diagnose::catalog::Candidate;
    let effect = |candidate, value| Effect { candidate, value };
    SynthConfig::new(
        "cord",
        vec![
            effect(Candidate::ReloadStiffening, 1.6),
            effect(Candidate::DampingScale, 1.3),
        ],
        5,
    )
}

/// A hidden effect drawn from a seed: the material it acts on and its size, inside the range
/// where 18 drop tests with the chain's noise can see it (`docs/diagnosis.md` measures the
/// detection rate against size). Candidates a drop campaign cannot reveal get their
/// plausible range.
pub fn hidden_effect(candidate: crate::diagnose::catalog::Candidate, seed: u64) -> (&'static str, Effect) {
    use crate::diagnose::catalog::Candidate::*;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6d61_646c_6f74);
    let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    let any = ["cord", "warp", "fill"];
    let (materials, value): (&[&'static str], f64) = match candidate {
        LoadGain => (&any, sign * rng.gen_range(0.08..0.14)),
        DisplacementGain => (&any, sign * rng.gen_range(0.06..0.12)),
        RailFriction => (&any, rng.gen_range(0.02..0.05)),
        ChannelLag => (&any, sign * rng.gen_range(0.003..0.006)),
        ReloadStiffening => (
            &any,
            if sign > 0.0 {
                rng.gen_range(1.4..2.0)
            } else {
                rng.gen_range(0.5..0.7)
            },
        ),
        HumpNotRepeated => (&["warp"], rng.gen_range(0.4..0.9)),
        PrimaryCreepScale => (&any, rng.gen_range(2.0..4.0)),
        // onset at 5 to 7.7 % creep strain: creep tests of 20 s at up to 30 % of the breaking
        // strength reach it on every material (on the fill an onset at 9.4 % is not seen: a
        // later onset needs longer tests); drops never do
        TertiaryCreep => (&any, rng.gen_range(13.0..20.0)),
        // cord has equal residual-strain bounds: relaxation cannot act there
        RelaxationTime => (&["warp", "fill"], rng.gen_range(1.5..3.0)),
        RateStiffening => (&any, sign * rng.gen_range(0.06..0.15)),
        TemperatureSoftening => (&any, sign * rng.gen_range(0.006..0.015)),
        CyclicStiffening => (&any, rng.gen_range(0.2..0.5)),
        // above about 1.3 the decrement saturates at FS (FD3 <= FS) on the fabrics, and the
        // data stop telling sizes apart (docs/diagnosis.md, known limits)
        DampingScale => (
            &any,
            if sign > 0.0 {
                rng.gen_range(1.15..1.3)
            } else {
                rng.gen_range(0.6..0.85)
            },
        ),
        // low enough that three of the six cord conditions break
        Rupture => (&["cord"], rng.gen_range(0.12..0.155)),
        ResidualStrainScale => (
            &any,
            if sign > 0.0 {
                rng.gen_range(1.3..1.8)
            } else {
                rng.gen_range(0.5..0.75)
            },
        ),
        CreepScale => (&any, rng.gen_range(2.0..4.0)),
        // on the fill's drops a scale of the load law and of the unloading decrement trade off
        // (seed 118: 0.911 comes back ambiguous with damping_scale 1.10; docs/diagnosis.md)
        StiffnessScale => (&["cord", "warp"], 1.0 + sign * rng.gen_range(0.05..0.12)),
    };
    let material = materials[rng.gen_range(0..materials.len())];
    (material, Effect { candidate, value })
}
