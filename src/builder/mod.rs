//! `madlot build-material`: a material model from a campaign of tests, by the report's chain of
//! data-processing programs (Section IV.1, Figure 43), automated:
//!
//! - [`okdata`]: each drop's load and displacement calibration errors from its own physics;
//! - [`creep`]: the creep strain-rate table from creep tests, or the report's own;
//! - [`extend`]: the loading spline from every first loading, creep taken out;
//! - [`bounce`]: the residual strain bounds from every first reloading;
//! - [`hyster`]: the unloading decrement, the ratio and the damping law from every first unloading;
//! - [`verify`]: MADLOT, every drop simulated with the new material against its record, and each
//!   condition predicted by a material built without it.
//!
//! Each stage fits from the data alone (no built-in material is read) and says what it could not
//! fit and which test would supply it; a stage that cannot be fitted is an error, unless a base
//! material is given to take that part from (and the file's `source` says so).

pub mod bounce;
pub mod creep;
pub mod drops;
pub mod extend;
pub mod hyster;
pub mod lsq;
pub mod okdata;
pub mod peaks;
pub mod refine;
pub mod round_trip;
pub mod summary;
pub mod verify;

use crate::campaign::{Campaign, Test, TestData};
use crate::core::material::{Creep, Factors, Guards, LoadUnit, MATERIAL_FORMAT, Material, ResidualStrain};
use crate::diagnose::Progress;
use drops::Drop;
use extend::Spline;
use okdata::Calibration;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// Seed of every bootstrap of the chain: the same campaign builds the same material and intervals.
pub const BOOTSTRAP_SEED: u64 = 0x0062_7569_6c64;
/// The listings' guards (the same small constants in all three): not material properties.
pub const GUARDS: Guards = Guards {
    elot: 1e-5,
    els: 1e-5,
    fd3: 1e-6,
    rmaxd1: 1e-5,
    rmaxd2: 1e-5,
};
/// The strain-rate limit is the largest rate the drops reached, times this: the model warns beyond.
pub const RATE_MARGIN: f64 = 1.05;
/// Drops with traces the chain needs at least (the spline has seven coefficients to place).
pub const MIN_DROPS: usize = 3;

/// What to build.
#[derive(Debug, Clone)]
pub struct BuildConfig {
    pub name: String,
    /// Minimum breaking strength in the material's load unit (lbf; lbf/in for a fabric). It sets
    /// the creep table's loads (FC(2) is 20 % of it); from `base` when absent.
    pub strength: Option<f64>,
    /// A material to take what the campaign cannot supply from (stated in `source`).
    pub base: Option<(String, Material)>,
    /// Bootstrap resamples for the uncertainties (0: none).
    pub bootstrap: usize,
    /// Predict each condition with a material built without it.
    pub heldout: bool,
    /// Also simulate every drop with this material, for comparison (e.g. the report's own).
    pub compare: Option<(String, Material)>,
    /// Where the campaign came from, for `source`.
    pub origin: String,
}

impl BuildConfig {
    pub fn new(name: &str) -> BuildConfig {
        BuildConfig {
            name: name.to_string(),
            strength: None,
            base: None,
            bootstrap: 100,
            heldout: true,
            compare: None,
            origin: String::new(),
        }
    }

    pub fn with_strength(mut self, strength: f64) -> BuildConfig {
        self.strength = Some(strength);
        self
    }
}

/// A stage that cannot be fitted, and why.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{stage}: {reason}")]
pub struct BuildError {
    pub stage: &'static str,
    pub reason: String,
}

fn err(stage: &'static str, reason: impl Into<String>) -> BuildError {
    BuildError {
        stage,
        reason: reason.into(),
    }
}

/// What each stage fitted from the drops (creep held fixed).
#[derive(Debug, Clone, Serialize)]
pub struct Stages {
    pub loading: Spline,
    /// The last knot: the largest loading strain of the data.
    pub strain_range: f64,
    pub loading_points: usize,
    pub readings: Vec<bounce::Reading>,
    pub bounds: bounce::Bounds,
    pub hysteresis: Option<hyster::Hysteresis>,
    /// Stages that took their part from the base material, and why.
    pub from_base: Vec<String>,
    pub notes: Vec<String>,
}

/// The bootstrap's 95 % intervals of what the stages fitted.
#[derive(Debug, Clone, Serialize, Default)]
pub struct Uncertainty {
    pub resamples: usize,
    /// (strain, load, low, high) along the loading curve.
    pub loading: Vec<(f64, f64, f64, f64)>,
    /// (maximum strain, upper bound, low, high) of the residual strain.
    pub residual_upper: Vec<(f64, f64, f64, f64)>,
    pub residual_lower: Vec<(f64, f64, f64, f64)>,
    /// (maximum strain, RATIO, low, high), each resample's RATIO and DP put on the full fit's
    /// scale (they are determined as a product).
    pub ratio: Vec<(f64, f64, f64, f64)>,
    /// (DELOMAX, VSFD, low, high) over the drops' strain rates, each law as a ratio to its
    /// value at the drops' median rate (RATIO carries the scale); each resample chooses its law.
    pub damping: Vec<(f64, f64, f64, f64)>,
    /// Resamples whose HYSTER chose the linear law, and the cubic one.
    pub damping_laws: (usize, usize),
    /// (ELS, DP, low, high).
    pub unloading: Vec<(f64, f64, f64, f64)>,
}

/// The agreement of one material over the drops, and held out.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    pub material: String,
    pub tests: Vec<verify::Agreement>,
}

/// Everything the build found, for the report.
#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    pub name: String,
    pub origin: String,
    pub load_unit: LoadUnit,
    pub breaking_strength: f64,
    pub tests: Vec<(String, String)>,
    pub calibration: Vec<Calibration>,
    /// Drops OKDATA could not use, with the reason.
    pub rejected: Vec<String>,
    pub creep: creep::CreepFit,
    pub stages: Option<Stages>,
    pub peaks: Option<peaks::PeaksFit>,
    /// MADLOT in the loop: the stages' material refined on the records.
    pub refinement: Option<refine::Refinement>,
    pub uncertainty: Uncertainty,
    pub verification: Vec<Verification>,
    /// Each drop predicted by the material built without its condition.
    pub heldout: Option<Verification>,
    pub seconds: f64,
    #[serde(skip)]
    pub drops: Vec<Drop>,
}

/// A built material and its report.
pub struct Built {
    pub material: Material,
    pub report: BuildReport,
}

use crate::core::material::cubic_through_origin as cubic;

/// The width of a test's sample: as given for a fabric, 1 for a cord.
fn width_of(t: &Test, fabric: bool) -> f64 {
    if fabric { t.width_in.unwrap_or(1.0) } else { 1.0 }
}

/// EXTEND, BOUNCE and HYSTER on `drops`, creep fixed.
pub fn fit_stages(
    drops: &[&Drop],
    base: Option<&Material>,
    knots_from: Option<&[f64; 6]>,
) -> Result<Stages, BuildError> {
    if drops.len() < MIN_DROPS {
        return Err(err(
            "EXTEND",
            format!(
                "{} drop test(s) with traces; the loading spline needs at least {MIN_DROPS}, at different heights or \
                 masses so that their peaks spread over the strains of interest",
                drops.len()
            ),
        ));
    }
    let points: Vec<(f64, f64)> = drops
        .iter()
        .flat_map(|d| (0..=d.peak).map(move |k| (d.elo(k), d.load[k])))
        .collect();
    let top = points.iter().map(|p| p.0).fold(0.0, f64::max) * 1.0001;
    let loading = extend::fit(&points, top, knots_from).ok_or_else(|| {
        err(
            "EXTEND",
            "no placement of the knots gives a loading curve that rises over the data: the first loadings disagree \
             (check the calibration and the sample lengths)",
        )
    })?;
    let mut notes = Vec::new();
    let mut from_base = Vec::new();
    let readings: Vec<bounce::Reading> = drops.iter().filter_map(|d| bounce::read(d, &loading)).collect();
    let bounds = match (readings.len() >= 2).then(|| bounce::fit(&readings)).flatten() {
        Some(b) => {
            if let Some(n) = &b.note {
                notes.push(format!("BOUNCE: {n}"));
            }
            b
        }
        None => match base {
            Some(m) => {
                from_base.push("residual strain (BOUNCE: fewer than two drops reload)".to_string());
                bounce::Bounds {
                    upper: m.residual_strain.upper,
                    lower: m.residual_strain.lower,
                    determined: "from the base material",
                    note: None,
                }
            }
            None => {
                return Err(err(
                    "BOUNCE",
                    format!(
                        "{} drop(s) reload after the first unloading; the residual strain needs at least two: records \
                         long enough to hold the second loading (or give --base to take it from a material)",
                        readings.len()
                    ),
                ));
            }
        },
    };
    let upper = bounds.upper;
    let hysteresis = hyster::fit(drops, &loading, |e| cubic(&upper, e).max(0.0));
    match &hysteresis {
        Some(h) => {
            if let Some(n) = &h.note {
                notes.push(format!("HYSTER: {n}"));
            }
        }
        None if base.is_some() => {
            from_base.push("unloading, ratio and damping (HYSTER: no usable unloading)".to_string());
        }
        None => {
            return Err(err(
                "HYSTER",
                "no drop has a first unloading with enough load to read the decrement (at least five samples above 5 % \
                 of its peak): records sampled faster, or drops with a heavier mass",
            ));
        }
    }
    Ok(Stages {
        strain_range: top,
        loading_points: points.len(),
        loading,
        readings,
        bounds,
        hysteresis,
        from_base,
        notes,
    })
}

/// The material of the fitted stages.
pub fn assemble(
    s: &Stages,
    creep: &Creep,
    drops: &[&Drop],
    head: (&str, &str, &str),
    fabric: bool,
    strength: f64,
    base: Option<&Material>,
) -> Material {
    let (name, title, source) = head;
    let rate_limit = drops.iter().map(|d| d.delomax()).fold(0.0, f64::max) * RATE_MARGIN;
    let (unloading, ratio, damping, exponent) = match (&s.hysteresis, base) {
        (Some(h), _) => (h.dp.to_piecewise(), h.ratio, h.law.damping(), h.rate_exponent),
        (None, Some(b)) => (
            b.unloading.clone(),
            b.ratio,
            b.damping.clone(),
            b.unloading_rate_exponent,
        ),
        (None, None) => unreachable!("fit_stages refuses a build without hysteresis or base"),
    };
    Material {
        format: MATERIAL_FORMAT.to_string(),
        name: name.to_string(),
        title: title.to_string(),
        source: source.to_string(),
        load_unit: if fabric {
            LoadUnit::PoundPerInch
        } else {
            LoadUnit::Pound
        },
        breaking_strength: strength,
        loading: s.loading.to_piecewise(),
        unloading,
        creep: creep.clone(),
        residual_strain: ResidualStrain {
            upper: s.bounds.upper,
            lower: s.bounds.lower,
            offset: 0.0,
            relaxation_time: bounce::RELAXATION_TIME_S,
        },
        ratio,
        damping,
        unloading_rate_exponent: exponent,
        strain_rate_limit: rate_limit,
        guards: GUARDS,
        factors: Factors::default(),
        extensions: Default::default(),
    }
}

/// The campaign's drops through OKDATA, each with its calibration, or the reason it was left out.
fn calibrate_drops(c: &Campaign, creep: &Creep, fabric: bool) -> (Vec<(usize, Calibration, Drop)>, Vec<String>) {
    let results: Vec<_> = c
        .tests
        .par_iter()
        .enumerate()
        .filter_map(|(i, t)| {
            let TestData::Drop { launch, trace } = &t.data else {
                return None;
            };
            let drop = t.drop_test()?;
            if launch.bungee {
                return Some(Err(format!(
                    "drop test \"{}\": bungee-assisted (the bungee's force is not recorded, so the sled's equation is \
                     unknown)",
                    t.id
                )));
            }
            let w = width_of(t, fabric);
            Some(
                okdata::calibrate(t, trace, launch.drop_mass_slug, drop.initial_velocity)
                    .map_err(|e| e.to_string())
                    .and_then(|(cal, motion)| {
                        Drop::new(t, w, launch.drop_mass_slug, drop.initial_velocity, &motion, creep)
                            .map(|d| (i, cal, d))
                            .ok_or_else(|| format!("drop test \"{}\": the record ends before the first peak", t.id))
                    }),
            )
        })
        .collect();
    let mut ok = Vec::new();
    let mut rejected = Vec::new();
    for r in results {
        match r {
            Ok(x) => ok.push(x),
            Err(e) => rejected.push(e),
        }
    }
    (ok, rejected)
}

/// Build the material of campaign `c`.
pub fn build(c: &Campaign, cfg: &BuildConfig, progress: &dyn Progress) -> Result<Built, BuildError> {
    let started = std::time::Instant::now();
    let fabric = c.tests.iter().any(|t| t.width_in.is_some());
    let base = cfg.base.as_ref().map(|b| &b.1);
    let strength = cfg.strength.or(base.map(|b| b.breaking_strength)).ok_or_else(|| {
        err(
            "CREEP",
            "the breaking strength is needed (it sets the creep table's loads and the check of the loading curve): give \
             --strength, the line's minimum breaking strength",
        )
    })?;
    if !(strength.is_finite() && strength > 0.0) {
        return Err(err(
            "CREEP",
            format!("the breaking strength must be positive, got {strength}"),
        ));
    }
    progress.stage("CREEP", None);
    let tests: Vec<&Test> = c.tests.iter().collect();
    let creep = creep::fit(&tests, strength, |t| width_of(t, fabric)).map_err(|r| err("CREEP", r))?;
    progress.stage("OKDATA", None);
    let (calibrated, rejected) = calibrate_drops(c, &creep.table, fabric);
    let peaks_tests: Vec<&Test> = c.tests.iter().filter(|t| t.peaks().is_some()).collect();
    let unit = if fabric { "lbf/in" } else { "lbf" };
    let head_source = |what: &str| {
        format!(
            "built by madlot build-material from {} ({what}); creep table: {}; residual strain offset 0, relaxation \
             time {} s (the report's), guards the listings'",
            cfg.origin,
            if creep.origin == "report" {
                "the report's material-independent table (no creep tests)"
            } else {
                "fitted from the creep tests"
            },
            bounce::RELAXATION_TIME_S
        )
    };
    let title = format!("{} (built from tests; loads in {unit})", cfg.name);
    let mut report = BuildReport {
        name: cfg.name.clone(),
        origin: cfg.origin.clone(),
        load_unit: if fabric {
            LoadUnit::PoundPerInch
        } else {
            LoadUnit::Pound
        },
        breaking_strength: strength,
        tests: c.tests.iter().map(|t| (t.id.clone(), t.kind().to_string())).collect(),
        calibration: calibrated.iter().map(|x| x.1.clone()).collect(),
        rejected,
        creep: creep.clone(),
        stages: None,
        peaks: None,
        refinement: None,
        uncertainty: Uncertainty::default(),
        verification: Vec::new(),
        heldout: None,
        seconds: 0.0,
        drops: calibrated.iter().map(|x| x.2.clone()).collect(),
    };
    let material = if calibrated.is_empty() && !peaks_tests.is_empty() {
        // peaks only
        let base = base.ok_or_else(|| {
            err(
                "HYSTER",
                "a campaign of peaks gives the loading curve at its peaks only, nothing of unloading, residual strain or \
                 damping: give --base to take those from a material (or add drop tests with traces)",
            )
        })?;
        progress.stage("EXTEND (peaks)", None);
        let fit = peaks::fit(&peaks_tests, base, &creep.table, strength, fabric).map_err(|r| err("EXTEND", r))?;
        let source = format!(
            "{}; loading curve from {} peaks only; unloading, residual strain and damping from the base material {}",
            head_source("peaks"),
            peaks_tests.len(),
            cfg.base.as_ref().map_or("", |b| b.0.as_str())
        );
        let m = peaks::assemble(&fit, base, &creep.table, (&cfg.name, &title, &source), strength);
        report.peaks = Some(fit);
        m
    } else {
        let drops: Vec<&Drop> = calibrated.iter().map(|x| &x.2).collect();
        progress.stage("EXTEND, BOUNCE, HYSTER", None);
        let stages = fit_stages(&drops, base, None)?;
        let mut source = head_source(&format!("{} drop tests", drops.len()));
        if let Some(h) = &stages.hysteresis {
            if h.law_aicc.0.is_nan() {
                source.push_str("; damping law VSFD = 1 (the drops' strain rates too alike to fit one)");
            } else {
                let other = match h.law {
                    hyster::RateLaw::Linear { .. } => hyster::RateLaw::Cubic { a: 0.0, b: 0.0 },
                    hyster::RateLaw::Cubic { .. } => hyster::RateLaw::Linear { beta: 0.0 },
                }
                .name();
                source.push_str(&format!(
                    "; damping law VSFD: {} one (chosen by AICc over {other})",
                    h.law.name()
                ));
            }
        }
        if !stages.from_base.is_empty() {
            source.push_str(&format!(
                "; from the base material {}: {}",
                cfg.base.as_ref().map_or("", |b| b.0.as_str()),
                stages.from_base.join(", ")
            ));
        }
        let m = assemble(
            &stages,
            &creep.table,
            &drops,
            (&cfg.name, &title, &source),
            fabric,
            strength,
            base,
        );
        if cfg.bootstrap > 0 {
            progress.stage("bootstrap", Some(cfg.bootstrap));
            report.uncertainty = bootstrap(&drops, &stages, base, cfg.bootstrap, progress);
        }
        progress.stage("MADLOT in the loop", None);
        let prior = prior_of(&drops, &stages, base, &report.uncertainty, &creep);
        let cases = cases_of(c, &calibrated, None, fabric);
        let (mut m, refinement) = refined(m, &stages, &cases, &prior, refine::MAX_ITERATIONS);
        if let (Some(f), Some(_)) = (&refinement, creep.early_rate_sd) {
            m.source.push_str(&format!(
                "; refined on the drops' records (MADLOT in the loop), the creep table's first two rates times {:.3} and {:.3}",
                f.creep_factors[0], f.creep_factors[1]
            ));
        }
        report.refinement = refinement;
        report.stages = Some(stages);
        m
    };
    material.validate().map_err(|(field, reason)| {
        err(
            "check",
            format!("the built material fails its checks: field `{field}`: {reason}"),
        )
    })?;
    // MADLOT: the agreement
    let drops_of: Vec<(&Test, &Calibration)> = calibrated.iter().map(|(i, cal, _)| (&c.tests[*i], cal)).collect();
    if !drops_of.is_empty() {
        progress.stage("MADLOT", Some(drops_of.len()));
        let agree = |m: &Material| -> Vec<verify::Agreement> {
            drops_of
                .par_iter()
                .filter_map(|(t, cal)| {
                    let a = verify::agreement(m, t, width_of(t, fabric), cal);
                    progress.tick();
                    a
                })
                .collect()
        };
        report.verification.push(Verification {
            material: cfg.name.clone(),
            tests: agree(&material),
        });
        if let Some((name, m)) = &cfg.compare {
            report.verification.push(Verification {
                material: name.clone(),
                tests: agree(m),
            });
        }
        if cfg.heldout && report.stages.is_some() {
            progress.stage("held out", Some(drops_of.len()));
            report.heldout = Some(heldout(c, &calibrated, &creep, cfg, fabric, strength, progress));
        }
    }
    report.seconds = started.elapsed().as_secs_f64();
    Ok(Built { material, report })
}

/// The drops (those not of condition `without`) as the refinement sees them.
fn cases_of<'a>(
    c: &'a Campaign,
    calibrated: &'a [(usize, Calibration, Drop)],
    without: Option<&str>,
    fabric: bool,
) -> Vec<refine::Case<'a>> {
    calibrated
        .iter()
        .filter(|x| Some(x.2.condition.as_str()) != without)
        .filter_map(|(i, cal, _)| {
            let t = &c.tests[*i];
            refine::Case::new(t, width_of(t, fabric), cal)
        })
        .collect()
}

/// The stages' material refined on `cases`, when the stages fitted the hysteresis themselves.
fn refined(
    m: Material,
    stages: &Stages,
    cases: &[refine::Case],
    prior: &refine::Prior,
    iterations: usize,
) -> (Material, Option<refine::Refinement>) {
    if stages.hysteresis.is_none() {
        return (m, None);
    }
    let (r, info) = refine::refine(&m, &stages.loading, cases, Some(prior), iterations);
    (r, Some(info))
}

/// Resamples for the refinement's prior when the build asked for no bootstrap (and in each
/// held-out fold).
const PRIOR_RESAMPLES: usize = 30;

/// The refinement's prior on the loading curve: the bootstrap band of EXTEND, computed here when
/// `have` has none.
fn prior_of(
    drops: &[&Drop],
    stages: &Stages,
    base: Option<&Material>,
    have: &Uncertainty,
    creep: &creep::CreepFit,
) -> refine::Prior {
    if have.loading.is_empty() {
        refine::Prior::from_band(
            &bootstrap(drops, stages, base, PRIOR_RESAMPLES, &|| {}).loading,
            creep.early_rate_sd,
        )
    } else {
        refine::Prior::from_band(&have.loading, creep.early_rate_sd)
    }
}

/// Each condition predicted by the material built from the other conditions' drops.
fn heldout(
    c: &Campaign,
    calibrated: &[(usize, Calibration, Drop)],
    creep: &creep::CreepFit,
    cfg: &BuildConfig,
    fabric: bool,
    strength: f64,
    progress: &dyn Progress,
) -> Verification {
    let mut conditions: Vec<&str> = calibrated.iter().map(|x| x.2.condition.as_str()).collect();
    conditions.sort();
    conditions.dedup();
    let base = cfg.base.as_ref().map(|b| &b.1);
    let tests: Vec<verify::Agreement> = conditions
        .par_iter()
        .flat_map(|cond| {
            let others: Vec<&Drop> = calibrated
                .iter()
                .filter(|x| x.2.condition != *cond)
                .map(|x| &x.2)
                .collect();
            let Ok(stages) = fit_stages(&others, base, None) else {
                return Vec::new();
            };
            let m = assemble(
                &stages,
                &creep.table,
                &others,
                ("heldout", "", ""),
                fabric,
                strength,
                base,
            );
            let prior = prior_of(&others, &stages, base, &Uncertainty::default(), creep);
            let cases = cases_of(c, calibrated, Some(cond), fabric);
            let (m, _) = refined(m, &stages, &cases, &prior, refine::MAX_ITERATIONS);
            calibrated
                .iter()
                .filter(|x| x.2.condition == *cond)
                .filter_map(|(i, cal, _)| {
                    let t = &c.tests[*i];
                    let a = verify::agreement(&m, t, width_of(t, fabric), cal);
                    progress.tick();
                    a
                })
                .collect::<Vec<_>>()
        })
        .collect();
    Verification {
        material: format!("{} without the condition", cfg.name),
        tests,
    }
}

/// Percentile band of `draws` (one row per resample) around `centre`, at the columns' points.
fn band(points: &[f64], centre: &[f64], draws: &[Vec<f64>]) -> Vec<(f64, f64, f64, f64)> {
    points
        .iter()
        .enumerate()
        .map(|(j, &x)| {
            let mut col: Vec<f64> = draws.iter().map(|d| d[j]).collect();
            (
                x,
                centre[j],
                lsq::quantile(&mut col, 0.025),
                lsq::quantile(&mut col, 0.975),
            )
        })
        .collect()
}

/// The stages refitted on resamples of the drops (by test, with replacement).
fn bootstrap(
    drops: &[&Drop],
    full: &Stages,
    base: Option<&Material>,
    n: usize,
    progress: &dyn Progress,
) -> Uncertainty {
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    let picks: Vec<Vec<usize>> = (0..n)
        .map(|_| (0..drops.len()).map(|_| rng.gen_range(0..drops.len())).collect())
        .collect();
    let top = full.strain_range;
    let strains: Vec<f64> = (1..=10).map(|i| top * i as f64 / 10.0).collect();
    let elms: Vec<f64> = (1..=5).map(|i| top * i as f64 / 5.0).collect();
    let els: Vec<f64> = (1..10).map(|i| i as f64 / 10.0).collect();
    let fits: Vec<Stages> = picks
        .par_iter()
        .filter_map(|p| {
            let sample: Vec<&Drop> = p.iter().map(|&i| drops[i]).collect();
            let s = fit_stages(&sample, base, Some(&full.loading.knots)).ok();
            progress.tick();
            s
        })
        .collect();
    let of = |f: &dyn Fn(&Stages, f64) -> f64, xs: &[f64]| -> (Vec<f64>, Vec<Vec<f64>>) {
        (
            xs.iter().map(|&x| f(full, x)).collect(),
            fits.iter().map(|s| xs.iter().map(|&x| f(s, x)).collect()).collect(),
        )
    };
    let (c, d) = of(&|s, e| s.loading.value(e), &strains);
    let loading = band(&strains, &c, &d);
    let (c, d) = of(&|s, e| cubic(&s.bounds.upper, e), &elms);
    let residual_upper = band(&elms, &c, &d);
    let (c, d) = of(&|s, e| cubic(&s.bounds.lower, e), &elms);
    let residual_lower = band(&elms, &c, &d);
    // DP and RATIO are determined only as a product (a factor can move from one to the other),
    // so each resample's pair is put on the full fit's scale: DP at its largest on the grid
    let h = |s: &Stages| s.hysteresis.clone();
    let dp_top = |s: &Stages| h(s).map_or(f64::NAN, |h| els.iter().map(|&x| h.dp.value(x)).fold(0.0, f64::max));
    let full_top = dp_top(full);
    let (c, d) = of(
        &|s, e| h(s).map_or(f64::NAN, |h| cubic(&h.ratio, e) * dp_top(s) / full_top),
        &elms,
    );
    let ratio = band(&elms, &c, &d);
    let (c, d) = of(
        &|s, x| h(s).map_or(f64::NAN, |h| h.dp.value(x) * full_top / dp_top(s)),
        &els,
    );
    let unloading = band(&els, &c, &d);
    let mut rates: Vec<f64> = drops.iter().map(|d| d.delomax()).collect();
    let mid = lsq::quantile(&mut rates, 0.5);
    let fastest = rates.last().copied().unwrap_or(0.0);
    let grid: Vec<f64> = (1..=8).map(|i| fastest * i as f64 / 8.0).collect();
    let law_at = |s: &Stages, x: f64| h(s).map_or(f64::NAN, |h| h.law.vsfd(x) / h.law.vsfd(mid));
    let (c, d) = of(&law_at, &grid);
    let damping = band(&grid, &c, &d);
    let cubic_laws = fits
        .iter()
        .filter(|s| {
            matches!(
                s.hysteresis.as_ref().map(|h| h.law),
                Some(hyster::RateLaw::Cubic { .. })
            )
        })
        .count();
    let laws = fits.iter().filter(|s| s.hysteresis.is_some()).count();
    Uncertainty {
        resamples: fits.len(),
        loading,
        residual_upper,
        residual_lower,
        ratio,
        damping,
        damping_laws: (laws - cubic_laws, cubic_laws),
        unloading,
    }
}
