//! `madlot diagnose`: what the simulation gets wrong on a campaign, which named cause explains
//! it, and how much an extension gains on tests it did not see.
//!
//! Method (docs/diagnosis.md): every test is simulated with the baseline model and recorded
//! through the same chain as the data; both give the same feature vector. Per-test load and
//! displacement gains are nuisances, fitted per test under a prior from Table 3's spread and
//! profiled out (src/diagnose/heldout.rs). Each candidate's signature (feature change per unit of its
//! parameter) comes from one extra simulation per test; its parameter is shared by all tests.
//! Candidates are judged by their gain on held-out conditions (leave one condition out), with a
//! bootstrap over tests; never by an information criterion on time samples. The judgement runs
//! in stages: the measurement-chain audit (a calibration error systematic across the campaign),
//! one cause (and a second on what it leaves), and, when no single cause passes, pairs fitted
//! jointly.

pub mod audit;
pub mod cases;
pub mod catalog;
pub mod features;
pub mod heldout;
pub mod judge;
pub mod measurement;
pub mod misses;
pub mod recorded;
pub mod slowtest;
pub mod synth;

use crate::campaign::Campaign;
use crate::core::material::Material;
use crate::diagnose::audit::{AUDITED, Audit, AuditSummary, audit_readings};
use crate::diagnose::catalog::{Candidate, Domain, Perturbation};
use crate::diagnose::features::{FeatureKind, Features};
use crate::diagnose::heldout::gain;
use crate::diagnose::recorded::Traces;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;

pub use crate::diagnose::cases::SLOW_DT;
use crate::diagnose::cases::{cases, model_features};
pub use crate::diagnose::heldout::NUISANCE_PRIOR;
use crate::diagnose::judge::{CandidateEval, Fit, Judge, at_edge, excludes_neutral, passes, rupture_eval};
pub use crate::diagnose::judge::{GRID, MIN_GAIN};

/// The best must cut the held-out error at least this many times as much as the runner-up,
/// with the paired bootstrap interval of the difference above zero, else `ambiguous`.
pub const MARGIN: f64 = 1.3;
/// A second cause must cut what the first leaves by at least this fraction; so must each
/// member of a pair cut what the other alone leaves.
pub const SECOND_MIN_GAIN: f64 = 0.25;
/// Condition-mean misfit against replicate scatter above this ratio is systematic: of the
/// baseline before any cause, and of each feature in the misfit description. (For 6 conditions
/// of 3 replicates it is the 95 % point of F(6, 12); the null study's largest is 3.33.)
pub const MISFIT_RATIO: f64 = 3.0;
/// The adequacy check: what a verdict's causes leave, held out, above this misfit ratio is a
/// systematic misfit the catalog does not explain (`unexplained`). Chosen from the largest
/// ratio the true model itself left in the studies, 4.07 (a planted primary creep scale of
/// 3.85, where the true value leaves 4.01; the 40 null campaigns reach 3.33), plus 10 %
/// (docs/diagnosis.md, "When the catalog does not hold the cause").
pub const ADEQUACY_RATIO: f64 = 4.5;
/// Candidates whose pairs are fitted jointly when no single cause passes (3 pairs of 3).
pub const PAIR_POOL: usize = 3;
/// Integration step of the drops, s. `madlot study diagnose-step` diagnosed null, one-cause and
/// pair campaigns at 1e-5 to 5e-5 s: the same verdicts at each step, and at this one every
/// estimate within 0.35 half-widths of its interval of the 1e-5 s result, most within 0.05
/// (docs/performance.md). At 5e-5 one hidden-effect test's verdict moved (ambiguous to found,
/// on the edge of the margin), so not that. Those drops (Table 2's) take at least 500 steps of
/// it to their first peak.
pub const STEP: f64 = 4e-5;
/// Steps to the first peak a drop must have at the diagnosis's step: 4 times the
/// [`crate::sim::droptest::MIN_STEPS_TO_PEAK`] that resolves a drop (the step study's drops had
/// at least 5 times).
pub const STEPS_TO_PEAK: f64 = 400.0;

/// The step for campaign `c`: [`STEP`], halved until the fastest drop has [`STEPS_TO_PEAK`]
/// steps to its first peak (halving keeps the step a divisor of the usual sampling intervals).
pub fn step_for(c: &Campaign) -> f64 {
    let mut dt = STEP;
    if let Some(limit) = c.max_drop_step().filter(|l| l.is_finite() && *l > 0.0) {
        let steps = |dt: f64| limit * crate::sim::droptest::MIN_STEPS_TO_PEAK / dt;
        // bounded: a drop too fast for any sensible step is then refused by the caller's check
        for _ in 0..64 {
            if steps(dt) >= STEPS_TO_PEAK {
                break;
            }
            dt /= 2.0;
        }
    }
    dt
}

#[derive(Debug, Clone)]
pub struct DiagnoseConfig {
    /// Integration step of the drops, s ([`STEP`]; [`step_for`] a campaign).
    pub dt: f64,
    pub candidates: Vec<Candidate>,
    pub bootstrap: usize,
    pub seed: u64,
}

impl Default for DiagnoseConfig {
    fn default() -> Self {
        DiagnoseConfig {
            dt: STEP,
            candidates: catalog::ALL.to_vec(),
            bootstrap: 2000,
            seed: 1978,
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct CandidateResult {
    pub id: &'static str,
    pub domain: Domain,
    pub parameter: &'static str,
    pub neutral: f64,
    pub estimate: f64,
    pub interval: (f64, f64),
    /// Held-out error reduction, % of the baseline held-out error.
    pub heldout_gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
    pub identifiable: bool,
    pub decision: Decision,
    pub reason: String,
}

/// The held-out error of one feature slot before and after the extension.
#[derive(Debug, Clone, Serialize)]
pub struct FeatureGain {
    pub kind: FeatureKind,
    pub feature: &'static str,
    /// Tests that have the feature in data and model.
    pub tests: usize,
    /// Sum over those tests of the squared scaled residual (calibration nuisances removed),
    /// baseline and extended with each condition's parameters fitted without it.
    pub before: f64,
    pub after: f64,
    pub gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
}

/// Two candidates fitted together.
#[derive(Debug, Clone, Serialize)]
pub struct PairResult {
    pub ids: [&'static str; 2],
    pub estimates: [f64; 2],
    pub intervals: [(f64, f64); 2],
    pub heldout_gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
    /// What each member cuts from the held-out error the other leaves alone, %.
    pub member_gain_pct: [f64; 2],
    pub member_gain_interval_pct: [(f64, f64); 2],
    pub decision: PairDecision,
}

#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    pub status: Status,
    /// The candidates' ids: the accepted causes, the two ambiguous ones, or those these tests
    /// cannot reveal.
    pub causes: Vec<&'static str>,
    pub reason: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separating_experiment: Option<String>,
    /// `unexplained`: the best candidates, each explaining part of the misfit and leaving a
    /// systematic rest.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub partial: Vec<Partial>,
}

/// A candidate that explains part of the misfit, not all of it.
#[derive(Debug, Clone, Serialize)]
pub struct Partial {
    pub id: &'static str,
    pub estimate: f64,
    pub interval: (f64, f64),
    /// Its held-out error reduction, % of the baseline's.
    pub heldout_gain_pct: f64,
}

/// What the diagnosis concludes. Serialized and displayed as its snake-case name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// One or more causes accepted.
    Found,
    /// Nothing passes, and the misfit is within replicate scatter or no candidate could explain it.
    None,
    /// Two candidates, or two pairs, explain the data about equally.
    Ambiguous,
    /// The misfit is systematic and the candidates these tests cannot see are named.
    NotIdentifiable,
    /// Held-out judgement needs at least two conditions; the campaign has fewer.
    TooFewConditions,
    /// The misfit is systematic and the catalog does not explain it: no candidate (or what the
    /// best leave, held out, is still systematic).
    Unexplained,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Found => "found",
            Status::None => "none",
            Status::Ambiguous => "ambiguous",
            Status::NotIdentifiable => "not_identifiable",
            Status::TooFewConditions => "too_few_conditions",
            Status::Unexplained => "unexplained",
        }
    }
}

/// What became of one candidate. Serialized and displayed as its snake-case name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    Accepted,
    /// Passes, but is not clearly better than the other candidate the verdict names.
    Ambiguous,
    NotIdentifiable,
    Rejected,
    /// Explains part of the misfit; what it leaves is still systematic (verdict `unexplained`).
    Partial,
}

impl Decision {
    pub fn as_str(self) -> &'static str {
        match self {
            Decision::Accepted => "accepted",
            Decision::Ambiguous => "ambiguous",
            Decision::NotIdentifiable => "not_identifiable",
            Decision::Rejected => "rejected",
            Decision::Partial => "partial",
        }
    }
}

/// What became of one pair fitted jointly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PairDecision {
    #[serde(rename = "accepted")]
    Accepted,
    /// Passes, but does not cut what the other passing pair leaves by SECOND_MIN_GAIN.
    #[serde(rename = "passes, not clear of the other passing pair")]
    NotClear,
    #[serde(rename = "rejected")]
    Rejected,
}

impl PairDecision {
    pub fn as_str(self) -> &'static str {
        match self {
            PairDecision::Accepted => "accepted",
            PairDecision::NotClear => "passes, not clear of the other passing pair",
            PairDecision::Rejected => "rejected",
        }
    }
}

// The text and report print these as the JSON spells them (`pad` keeps width and alignment).
impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl fmt::Display for Decision {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.pad(self.as_str())
    }
}

impl fmt::Display for PairDecision {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.pad(self.as_str())
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct FeatureRow {
    pub id: String,
    /// Which slots: drop (`feature_names`), static or creep (`static_feature_names`, `creep_feature_names`).
    pub kind: FeatureKind,
    pub condition: String,
    /// Data, baseline model, extended model, one value per slot of its kind; None where a
    /// feature is absent.
    #[serde(serialize_with = "features::serialize_values")]
    pub data: Vec<Option<f64>>,
    #[serde(serialize_with = "features::serialize_values")]
    pub baseline: Vec<Option<f64>>,
    #[serde(serialize_with = "features::serialize_values")]
    pub extended: Vec<Option<f64>>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    pub material: String,
    /// The tests used.
    pub tests: usize,
    /// The campaign's tests not used, and why (absent from the JSON when none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub left_out: Vec<cases::LeftOut>,
    pub conditions: usize,
    /// Integration step of the drops, s.
    pub step_s: f64,
    #[serde(serialize_with = "features::serialize_names")]
    pub feature_names: Vec<&'static str>,
    #[serde(serialize_with = "features::serialize_names")]
    pub static_feature_names: Vec<&'static str>,
    #[serde(serialize_with = "features::serialize_names")]
    pub creep_feature_names: Vec<&'static str>,
    pub audit: Vec<Audit>,
    pub features: Vec<FeatureRow>,
    /// Condition-mean misfit over replicate scatter of the baseline (about 1 when the model is right).
    pub misfit_ratio: Option<f64>,
    /// The same of what the verdict's causes leave, each condition predicted by the causes
    /// fitted without it (for `found`; for `unexplained`, of the best partial cause).
    pub residual_misfit_ratio: Option<f64>,
    /// Where the baseline misses: the features whose condition means depart beyond the
    /// replicate scatter, the largest first.
    pub misses: Vec<misses::Miss>,
    /// The audit's campaign means: which calibration errors are systematic.
    pub audit_summary: Vec<AuditSummary>,
    pub candidates: Vec<CandidateResult>,
    /// Pairs fitted jointly (only when the misfit is systematic and no single cause passes, or
    /// the one that passes leaves it systematic).
    pub pairs: Vec<PairResult>,
    pub verdict: Verdict,
    /// Held-out error of the baseline and of the extended model (scaled squared residuals, sum).
    pub heldout_error_before: f64,
    pub heldout_error_after: f64,
    pub heldout_gain_pct: f64,
    pub heldout_gain_interval_pct: (f64, f64),
    /// The same per feature.
    pub feature_gains: Vec<FeatureGain>,
    #[serde(skip)]
    pub extended_material: Option<Material>,
}

/// A held-out gain and its bootstrap interval.
type Gain = (f64, (f64, f64));

/// How a cause was accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Acceptance {
    /// A calibration error the audit finds systematic (stage 1).
    Audit,
    /// The one cause clear of the runner-up (stage 2).
    Single,
    /// A second cause, on what the first leaves.
    Second,
    /// A member of a pair fitted jointly (stage 3).
    Pair,
}

impl Partial {
    /// A candidate's fit as a partial cause.
    fn of(e: &CandidateEval) -> Partial {
        Partial {
            id: e.k.id(),
            estimate: e.estimate,
            interval: e.interval,
            heldout_gain_pct: 100.0 * e.gain,
        }
    }
}

/// An accepted cause: its estimate, interval, held-out gain and how it was accepted.
#[derive(Clone)]
struct Cause {
    k: Candidate,
    estimate: f64,
    interval: (f64, f64),
    gain: Gain,
    how: Acceptance,
    /// Per condition, the value fitted without it.
    loco: Vec<f64>,
}

/// The accepted causes so far, in order, with what they leave.
#[derive(Clone)]
struct Accepted {
    causes: Vec<Cause>,
    pert: Perturbation,
    /// Per test, the held-out cost the accepted causes leave.
    after: Vec<f64>,
    reasons: Vec<String>,
}

impl Accepted {
    /// Nothing accepted yet: the baseline's costs are what is left.
    fn none(base_cost: &[f64]) -> Accepted {
        Accepted {
            causes: Vec::new(),
            pert: Perturbation::default(),
            after: base_cost.to_vec(),
            reasons: Vec::new(),
        }
    }

    /// Accept `cause`: the following stages judge on top of it.
    fn accept(&mut self, cause: Cause) {
        self.pert.add(cause.k, cause.estimate);
        self.causes.push(cause);
    }

    fn has(&self, k: Candidate) -> bool {
        self.causes.iter().any(|c| c.k == k)
    }
}

fn describe(k: Candidate, estimate: f64, interval: (f64, f64), g: f64, gci: (f64, f64)) -> String {
    format!(
        "{} = {:.4} (95 % interval {:.4} to {:.4}), held-out gain {:.0} % (interval {:.0} to {:.0} %)",
        k.id(),
        estimate,
        interval.0,
        interval.1,
        100.0 * g,
        100.0 * gci.0,
        100.0 * gci.1
    )
}

/// What a diagnosis tells about its progress: each stage as it begins, with the number of
/// simulations it runs where that is known, and each simulation as it finishes. A closure
/// `Fn()` is a `Progress` that counts simulations only.
pub trait Progress: Sync {
    fn stage(&self, _name: &str, _simulations: Option<usize>) {}
    fn tick(&self);
}

impl<F: Fn() + Sync> Progress for F {
    fn tick(&self) {
        self()
    }
}

/// Run the diagnosis, telling `progress` what it does.
pub fn diagnose(c: &Campaign, cfg: &DiagnoseConfig, progress: &dyn Progress) -> Diagnosis {
    let judge = prepare(c, cfg, progress);
    let cands: Vec<Candidate> = cfg
        .candidates
        .iter()
        .copied()
        .filter(|c| *c != Candidate::Rupture)
        .collect();
    progress.stage("baseline and candidate signatures", Some(judge.n() * (1 + cands.len())));
    let base = Baseline::simulate(&judge, &cands);
    let mut evals = screen(&judge, &base, &cands, cfg.candidates.contains(&Candidate::Rupture));
    let mut acc = Accepted::none(&base.cost);

    progress.stage("measurement-chain audit", None);
    let stage = audit_stage(&judge, &base, &cands, &mut evals, &mut acc);
    progress.stage("refining the leading candidates", None);
    refine_leaders(&judge, &mut evals, &acc, &stage.cost);
    let mut pairs = Vec::new();
    progress.stage("one cause, held out", None);
    let before_one = acc.clone();
    let ambiguity = match one_cause(&judge, &mut evals, &mut acc) {
        OneCause::Accepted(best) => {
            progress.stage("a second cause", None);
            second_cause(&judge, &base, &cands, &mut evals, &mut acc);
            // One cause that leaves the misfit systematic, with no second found on top of it:
            // two effects whose signatures overlap can make one of them pass alone, pulled off
            // its value by the other. The pairs are fitted as if none had passed, and a pair that
            // cuts what the one cause leaves replaces it.
            let one = acc.causes.len() == before_one.causes.len() + 1;
            let left = || {
                let held = held_out_models(&judge, &base.models, &acc);
                misfit_left(&judge, &base, &held, acc.causes.iter().map(|c| c.k))
            };
            let mut replaced = None;
            if one && stage.misfit.is_some_and(|m| m > MISFIT_RATIO) {
                if let Some(left) = left().filter(|m| *m > MISFIT_RATIO) {
                    progress.stage("pairs of causes", None);
                    let (outcome, tried) = pair_stage(&judge, &evals, &stage.cost, &before_one);
                    pairs = tried;
                    replaced = pair_over_one(&judge, outcome, &mut evals, &acc, &before_one, left);
                }
            }
            match replaced {
                Some(r) => acc = r,
                None => settle_one(&judge, &mut evals, &mut acc, best, before_one.causes.len(), &before_one),
            }
            None
        }
        OneCause::Ambiguous(a) => Some(a),
        // Stage 3, pairs: the misfit is systematic and no single cause explains it.
        OneCause::NonePasses if stage.misfit.is_some_and(|m| m > MISFIT_RATIO) => {
            progress.stage("pairs of causes", None);
            let (outcome, tried) = pair_stage(&judge, &evals, &stage.cost, &acc);
            pairs = tried;
            accept_pair(outcome, &mut evals, &mut acc)
        }
        OneCause::NonePasses => None,
    };
    let verdict = if judge.n_cond < 2 {
        too_few_conditions(judge.n_cond)
    } else {
        verdict(&acc, ambiguity, stage.misfit, &evals)
    };
    progress.stage("adequacy: what the verdict leaves, held out", None);
    let misses = misses::misses(&judge, &base.models);
    let (mut verdict, acc, residual) = adequacy(&judge, &base, &evals, acc, verdict, &misses);
    if let (Status::Found | Status::Ambiguous, Some(m)) = (verdict.status, stage.misfit) {
        if m <= MISFIT_RATIO {
            // The held-out gain passed, but the condition means did not call for a cause: the
            // kind of finding the null study's one false discovery is (docs/diagnosis.md).
            verdict.reason.push_str(&format!(
                "; note: the baseline's misfit ratio {m:.2} is within replicate scatter (at most {MISFIT_RATIO}), so the condition means do not call for a cause: treat it as a small refinement to confirm"
            ));
        }
    }
    progress.stage("held-out gains per feature", None);
    let mut d = assemble(c, &judge, base, evals, &acc, pairs, verdict);
    d.residual_misfit_ratio = residual;
    d.misses = misses;
    d
}

/// The adequacy check: a `found` (or `ambiguous`) verdict stands only if what its causes leave,
/// each condition predicted by the causes fitted without it, is not a systematic misfit
/// (misfit ratio at most [`ADEQUACY_RATIO`], the statistic the baseline's misfit is judged by
/// before). Otherwise the catalog does not explain the data: `unexplained`, with the causes as
/// partial ones, and nothing accepted (no extended material is written from a partial fit).
fn adequacy(
    judge: &Judge,
    base: &Baseline,
    evals: &[CandidateEval],
    acc: Accepted,
    verdict: Verdict,
    misses: &[misses::Miss],
) -> (Verdict, Accepted, Option<f64>) {
    let partial: Vec<Partial> = match verdict.status {
        Status::Found => acc
            .causes
            .iter()
            .map(|c| Partial {
                id: c.k.id(),
                estimate: c.estimate,
                interval: c.interval,
                heldout_gain_pct: 100.0 * c.gain.0,
            })
            .collect(),
        Status::Ambiguous => verdict
            .causes
            .iter()
            .filter_map(|id| evals.iter().find(|e| e.k.id() == *id))
            .map(Partial::of)
            .collect(),
        Status::Unexplained => verdict.partial.clone(),
        _ => return (verdict, acc, None),
    };
    // what is left: the accepted causes together, or the best of the named ones alone
    let held: Vec<Features> = match verdict.status {
        Status::Found => held_out_models(judge, &base.models, &acc),
        _ => match partial
            .iter()
            .filter_map(|p| evals.iter().find(|e| e.k.id() == p.id))
            .max_by(|a, b| a.gain.total_cmp(&b.gain))
        {
            Some(best) => held_out_with(judge, &base.models, &[(best.k, &best.loco, best.estimate)]),
            None => base.models.clone(),
        },
    };
    let residual = misfit_left(
        judge,
        base,
        &held,
        partial.iter().filter_map(|p| Candidate::from_id(p.id)),
    );
    let Some(r) = residual.filter(|r| *r > ADEQUACY_RATIO) else {
        return (verdict, acc, residual);
    };
    let named: Vec<String> = partial
        .iter()
        .map(|p| format!("{} {:.0} %", p.id, p.heldout_gain_pct))
        .collect();
    let whats = if named.is_empty() {
        "no candidate explains it".to_string()
    } else {
        format!(
            "the best candidates explain only part of it (held-out gain {}) and leave a systematic misfit (held-out misfit ratio {r:.1}, above {ADEQUACY_RATIO})",
            named.join(", ")
        )
    };
    let verdict = Verdict {
        status: Status::Unexplained,
        causes: Vec::new(),
        reason: unexplained_reason(base.misfit, &whats, misses),
        separating_experiment: None,
        partial,
    };
    (verdict, Accepted::none(&base.cost), residual)
}

/// The misfit ratio of `held`, what causes `ks` leave held out. A test that broke is judged by
/// the breaking term's own rule (rupture: the strain at the break; tertiary creep: its onset):
/// its features after the break (a sled in free fall, a creep record cut short) move by cliffs
/// whose scatter no misfit ratio measures.
fn misfit_left(
    judge: &Judge,
    base: &Baseline,
    held: &[Features],
    mut ks: impl Iterator<Item = Candidate>,
) -> Option<f64> {
    let breaks = ks.any(|k| k == Candidate::Rupture || k.has_threshold());
    let keep: Vec<bool> = if breaks {
        judge.broke(&base.models).iter().map(|b| !b).collect()
    } else {
        vec![true; judge.n()]
    };
    judge.misfit_over(held, &keep)
}

/// The reason of an `unexplained` verdict: that the catalog does not hold the cause, what the
/// candidates do, and the three largest misses.
fn unexplained_reason(base_misfit: Option<f64>, whats: &str, misses: &[misses::Miss]) -> String {
    let base = base_misfit.map_or("no replicates to judge it".to_string(), |m| {
        format!("misfit ratio {m:.1}")
    });
    let top: Vec<String> = misses.iter().take(3).map(|m| m.sentence()).collect();
    format!(
        "the catalog does not explain the data: the baseline misses systematically ({base}) and {whats}; where the model misses: {}",
        if top.is_empty() {
            "no single feature stands out".to_string()
        } else {
            top.join("; ")
        }
    )
}

/// The campaign's cases, their conditions and the bootstrap draws over tests.
fn prepare<'a>(c: &'a Campaign, cfg: &DiagnoseConfig, progress: &'a dyn Progress) -> Judge<'a> {
    let cs = cases(c, cfg.dt);
    let n = cs.len();
    let mut conds: Vec<String> = cs.iter().map(|x| x.condition.clone()).collect();
    conds.sort();
    conds.dedup();
    let cond: Vec<usize> = cs.iter().map(|x| conds.binary_search(&x.condition).unwrap()).collect();
    // The bootstrap over tests keeps the campaign's design: tests are drawn within their kind
    // (drop, static, creep), as many of each as the campaign has. (One kind: a plain bootstrap.)
    let mut strata: Vec<Vec<usize>> = Vec::new();
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        let members: Vec<usize> = (0..n).filter(|&i| cs[i].data.kind == kind).collect();
        if !members.is_empty() {
            strata.push(members);
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(cfg.seed);
    let boots: Vec<Vec<usize>> = (0..cfg.bootstrap)
        .map(|_| {
            strata
                .iter()
                .flat_map(|m| (0..m.len()).map(|_| m[rng.gen_range(0..m.len())]).collect::<Vec<_>>())
                .collect()
        })
        .collect();
    Judge {
        base: &c.material_model,
        dt: cfg.dt,
        cs,
        cond,
        n_cond: conds.len(),
        boots,
        progress,
    }
}

/// The baseline model on every test, with the simulations the later stages start from.
struct Baseline {
    /// Per test, the baseline's features.
    models: Vec<Features>,
    /// Per test, per candidate (in the order screened), the features one step from neutral.
    signatures: Vec<Vec<Features>>,
    /// Per test, its profiled cost.
    cost: Vec<f64>,
    misfit: Option<f64>,
    /// Per test, the measurement-chain audit, data against its baseline record.
    audit: Vec<Audit>,
    /// Per audited candidate, the audit over the campaign.
    summaries: Vec<AuditSummary>,
}

impl Baseline {
    /// Baseline, and one signature simulation per candidate, per test.
    fn simulate(judge: &Judge, cands: &[Candidate]) -> Baseline {
        let base = judge.base;
        let perts: Vec<Perturbation> = std::iter::once(Perturbation::default())
            .chain(cands.iter().map(|&k| {
                let info = k.info();
                let mut p = Perturbation::default();
                p.add(k, info.neutral + info.step);
                p
            }))
            .collect();
        let sims: Vec<(Features, Vec<Features>, Option<Traces>)> = judge
            .simulate_all(&perts)
            .into_par_iter()
            .zip(&judge.cs)
            .map(|(mut sig, case)| {
                let m0 = sig.remove(0);
                // (data_traces is Some for drops only)
                let base_tr = case.data_traces.as_ref().map(|_| case.baseline_record(base));
                (m0, sig, base_tr)
            })
            .collect();
        let audit: Vec<Audit> = judge
            .cs
            .iter()
            .zip(&sims)
            .map(|(case, s)| audit::audit_test(&case.id, &case.setup, case.data_traces.as_ref(), s.2.as_ref()))
            .collect();
        let summaries: Vec<AuditSummary> = AUDITED
            .iter()
            .filter(|k| cands.contains(k))
            .map(|&k| audit::summary(&audit, k, &judge.boots))
            .collect();
        let (models, signatures): (Vec<Features>, Vec<Vec<Features>>) = sims.into_iter().map(|s| (s.0, s.1)).unzip();
        Baseline {
            cost: judge.costs(&models),
            misfit: judge.misfit(&models),
            models,
            signatures,
            audit,
            summaries,
        }
    }

    /// Per test, the baseline's features and those of candidate `ki`'s signature run.
    fn signature_pairs(&self, ki: usize) -> Vec<(Features, Features)> {
        self.models
            .iter()
            .zip(&self.signatures)
            .map(|(m, s)| (m.clone(), s[ki].clone()))
            .collect()
    }
}

/// Every candidate, linear about the baseline (rupture, judged from the tests that broke, last).
fn screen(judge: &Judge, base: &Baseline, cands: &[Candidate], rupture: bool) -> Vec<CandidateEval> {
    let mut evals: Vec<CandidateEval> = cands
        .iter()
        .enumerate()
        .map(|(ki, &k)| judge.linear(k, &base.models, &base.signature_pairs(ki)))
        .collect();
    if rupture {
        evals.push(rupture_eval(
            &judge.cs,
            &judge.cond,
            &base.cost,
            &judge.boots,
            judge.base,
        ));
    }
    evals
}

/// Where the later stages start: the baseline with the audit's corrections held.
struct Stage {
    /// Per test, the profiled cost.
    cost: Vec<f64>,
    misfit: Option<f64>,
}

/// Stage 1, the audit: a calibration error systematic across the campaign, corrected first
/// (as OKDATA did), in order of its departure. The other candidates are linearized again about
/// the corrected model.
fn audit_stage(
    judge: &Judge,
    base: &Baseline,
    cands: &[Candidate],
    evals: &mut [CandidateEval],
    acc: &mut Accepted,
) -> Stage {
    let mut audited: Vec<(usize, &AuditSummary)> = base
        .summaries
        .iter()
        .filter(|s| s.systematic)
        .filter_map(|s| evals.iter().position(|e| e.k.id() == s.candidate).map(|i| (i, s)))
        .collect();
    audited.sort_by(|a, b| b.1.mean.abs().total_cmp(&a.1.mean.abs()));
    for (i, s) in audited {
        let k = evals[i].k;
        let led = judge.audit_led(&evals[i], &audit_readings(&base.audit, k), s);
        if passes(&led) {
            acc.reasons.push(format!(
                "the audit finds {} systematic in {} tests; {}",
                k.id(),
                s.tests,
                describe(k, led.estimate, led.interval, led.gain, led.gain_ci)
            ));
            acc.accept(Cause {
                k,
                estimate: led.estimate,
                interval: led.interval,
                gain: (led.gain, led.gain_ci),
                how: Acceptance::Audit,
                loco: led.loco.clone(),
            });
            // what is left, with this correction held
            acc.after = led.heldout.clone();
            evals[i] = led;
        }
    }
    if acc.causes.is_empty() {
        return Stage {
            cost: base.cost.clone(),
            misfit: base.misfit,
        };
    }
    let models = judge.models(&acc.pert);
    let cost = judge.costs(&models);
    for (ki, &k) in cands.iter().enumerate() {
        if !acc.has(k) {
            let e = judge.linear(k, &models, &base.signature_pairs(ki));
            if let Some(slot) = evals.iter_mut().find(|x| x.k == k) {
                *slot = e;
            }
        }
    }
    Stage {
        cost,
        misfit: judge.misfit(&models),
    }
}

/// Stage 2 begins: the linear signatures rank the candidates; the leading three identifiable
/// ones (passing or not: with two effects present a linear signature can undersell the true
/// one) are refined, so that they are ranked again on their refined gains.
fn refine_leaders(judge: &Judge, evals: &mut [CandidateEval], acc: &Accepted, stage_cost: &[f64]) {
    let mut lead: Vec<usize> = (0..evals.len())
        .filter(|&i| {
            let k = evals[i].k;
            k != Candidate::Rupture && !acc.has(k) && evals[i].identifiable && evals[i].gain > 0.0
        })
        .collect();
    lead.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    lead.truncate(3);
    let refined_lead: Vec<(usize, Fit)> = lead
        .iter()
        .map(|&i| {
            (
                i,
                judge.refine(&[evals[i].k], &[evals[i].estimate], &acc.pert, stage_cost),
            )
        })
        .collect();
    for (i, r) in refined_lead {
        // Where the decision hinges on the interval (the gain passes but the linearized interval
        // takes in the neutral value), the profile likelihood decides: the linearization fails
        // for a term that saturates, such as a relaxation time longer than the slack intervals.
        let mut interval = r.interval[0];
        if r.gain >= MIN_GAIN && r.gain_ci.0 > 0.0 && !excludes_neutral(r.ks[0], interval) {
            let pr = judge.profile(r.ks[0], r.estimate[0], &acc.pert);
            interval = (r.boot_interval[0].0.min(pr.0), r.boot_interval[0].1.max(pr.1));
        }
        let e = &mut evals[i];
        e.estimate = r.estimate[0];
        e.interval = interval;
        e.gain = r.gain;
        e.gain_ci = r.gain_ci;
        e.heldout = r.heldout;
        e.loco = r.loco_values.iter().map(|v| v[0]).collect();
    }
}

/// Two candidates (or the members in which two pairs differ) that explain the data about
/// equally, and the experiments that would tell them apart.
struct Ambiguity {
    named: [Candidate; 2],
    reason: String,
    separating: String,
}

impl Ambiguity {
    fn new(a: Candidate, b: Candidate, reason: String) -> Ambiguity {
        Ambiguity {
            named: [a, b],
            reason,
            separating: format!("{}; or {}", a.info().reveals, b.info().reveals),
        }
    }
}

/// What the one-cause stage found.
enum OneCause {
    /// The best passing candidate, clear of the runner-up, is accepted (its index in the
    /// evaluations); its profile interval and reason are still to come ([`settle_one`]).
    Accepted(usize),
    /// The two best pass about equally.
    Ambiguous(Ambiguity),
    /// No candidate passes.
    NonePasses,
}

/// Stage 2, one cause: the best passing candidate is accepted if it cuts the held-out error
/// MARGIN times as much as the runner-up, or leaves at most 1/MARGIN of what the runner-up
/// leaves, with the paired bootstrap interval of the difference above zero; its interval is
/// widened to the profile likelihood's later, if it stays ([`settle_one`]).
fn one_cause(judge: &Judge, evals: &mut [CandidateEval], acc: &mut Accepted) -> OneCause {
    let mut order: Vec<usize> = (0..evals.len())
        .filter(|&i| !acc.has(evals[i].k) && passes(&evals[i]))
        .collect();
    order.sort_by(|&a, &b| evals[b].gain.total_cmp(&evals[a].gain));
    let Some(&best) = order.first() else {
        return OneCause::NonePasses;
    };
    let runner = order.get(1).copied();
    let clear = runner.is_none_or(|r| {
        // d: how much of what the runner-up leaves the best removes. Near a full explanation
        // the gains crowd together (98 % against 80 %) while one leaves ten times the other's
        // error: that separates them as well. The same form as the pairs' rule (cut what the
        // other leaves), at the one-cause margin: 1 - 1/MARGIN = 0.23, near SECOND_MIN_GAIN.
        let (d, dci) = gain(&evals[r].heldout, &evals[best].heldout, &judge.boots);
        dci.0 > 0.0 && (evals[best].gain >= MARGIN * evals[r].gain || d >= 1.0 - 1.0 / MARGIN)
    });
    if !clear {
        let (b, r) = (&evals[best], &evals[runner.unwrap()]);
        return OneCause::Ambiguous(Ambiguity::new(
            b.k,
            r.k,
            format!(
                "{} and {} explain the data about equally (held-out gains {:.0} % and {:.0} %)",
                b.k.id(),
                r.k.id(),
                100.0 * b.gain,
                100.0 * r.gain
            ),
        ));
    }
    let e = &evals[best];
    acc.accept(Cause {
        k: e.k,
        estimate: e.estimate,
        interval: e.interval,
        gain: (e.gain, e.gain_ci),
        how: Acceptance::Single,
        loco: e.loco.clone(),
    });
    acc.after = e.heldout.clone();
    OneCause::Accepted(best)
}

/// The one cause kept (`evals[best]`, the `at`-th accepted, `prior` the causes before it): its
/// interval widened to the profile likelihood's, and its reason. Done once the pairs cannot
/// replace it, since the profile costs as many simulations as the baseline.
fn settle_one(
    judge: &Judge,
    evals: &mut [CandidateEval],
    acc: &mut Accepted,
    best: usize,
    at: usize,
    prior: &Accepted,
) {
    let k = evals[best].k;
    // the profile interval, hull with the linearized one
    let mut interval = evals[best].interval;
    if k != Candidate::Rupture {
        let pr = judge.profile(k, evals[best].estimate, &prior.pert);
        interval = (interval.0.min(pr.0), interval.1.max(pr.1));
        evals[best].interval = interval;
    }
    let e = &evals[best];
    acc.causes[at].interval = interval;
    acc.reasons.insert(
        prior.reasons.len(),
        format!(
            "{}, clear of the runner-up",
            describe(k, e.estimate, interval, e.gain, e.gain_ci)
        ),
    );
}

/// A second cause on what the first leaves: the others, linear about the extended model, the
/// best passing one refined; it must cut what is left by SECOND_MIN_GAIN.
fn second_cause(judge: &Judge, base: &Baseline, cands: &[Candidate], evals: &mut [CandidateEval], acc: &mut Accepted) {
    let updated = judge.models(&acc.pert);
    let second: Vec<CandidateEval> = cands
        .iter()
        .enumerate()
        .filter(|(_, c)| !acc.has(**c))
        .map(|(ki, &c)| judge.linear(c, &updated, &base.signature_pairs(ki)))
        .collect();
    let Some(s2) = second
        .iter()
        .filter(|e| passes(e))
        .max_by(|a, b| a.gain.total_cmp(&b.gain))
    else {
        return;
    };
    let r2 = judge.refine(&[s2.k], &[s2.estimate], &acc.pert, &acc.after);
    if r2.gain >= SECOND_MIN_GAIN && r2.gain_ci.0 > 0.0 && excludes_neutral(s2.k, r2.interval[0]) {
        let pr = judge.profile(s2.k, r2.estimate[0], &acc.pert);
        let interval = (r2.interval[0].0.min(pr.0), r2.interval[0].1.max(pr.1));
        acc.reasons.push(format!(
            "{}, on what the first leaves",
            describe(s2.k, r2.estimate[0], interval, r2.gain, r2.gain_ci)
        ));
        acc.accept(Cause {
            k: s2.k,
            estimate: r2.estimate[0],
            interval,
            gain: (r2.gain, r2.gain_ci),
            how: Acceptance::Second,
            loco: r2.loco_values.iter().map(|v| v[0]).collect(),
        });
        acc.after = r2.heldout.clone();
        if let Some(e) = evals.iter_mut().find(|e| e.k == s2.k) {
            e.gain = r2.gain;
            e.gain_ci = r2.gain_ci;
        }
    }
}

enum PairOutcome {
    /// The pair, and what each member cuts from the other alone (gain, interval).
    Found(Box<Fit>, [Gain; 2]),
    Ambiguous(Candidate, Candidate),
    None,
}

/// One pair fitted jointly, what each member cuts from the other alone, and whether it passes.
struct PairFit {
    fit: Fit,
    member: [Gain; 2],
    passes: bool,
}

/// Pairs fitted jointly by Gauss-Newton, among the PAIR_POOL leading single candidates. A pair
/// passes if its joint gain passes like a single cause's, each parameter's interval excludes
/// neutral and neither is pinned at its edge, and each member cuts what the other alone leaves
/// by SECOND_MIN_GAIN with its interval above zero.
fn pair_stage(
    judge: &Judge,
    evals: &[CandidateEval],
    before: &[f64],
    acc: &Accepted,
) -> (PairOutcome, Vec<PairResult>) {
    let fits: Vec<PairFit> = pair_pool(evals, acc)
        .into_iter()
        .map(|(ka, kb)| fit_pair(judge, evals, before, acc, ka, kb))
        .collect();
    let outcome = choose_pair(&fits, &judge.boots);
    let chosen: Option<&[Candidate]> = match &outcome {
        PairOutcome::Found(f, _) => Some(&f.ks),
        _ => None,
    };
    let tried = fits.iter().map(|p| pair_result(p, chosen)).collect();
    (outcome, tried)
}

/// The pairs to fit. The pool: the identifiable candidates with a positive gain alone whose
/// estimates are not pinned at an edge (a pinned one is a stand-in), best first. Their pairs are
/// fitted from the single estimates: a linear screen of pairs about the baseline misjudges them,
/// since two effects together move the model far from where its signatures were taken.
fn pair_pool(evals: &[CandidateEval], acc: &Accepted) -> Vec<(Candidate, Candidate)> {
    let mut pool: Vec<usize> = (0..evals.len())
        .filter(|&i| {
            let e = &evals[i];
            e.k != Candidate::Rupture && !acc.has(e.k) && e.identifiable && e.gain > 0.0 && !at_edge(e.k, e.estimate)
        })
        .collect();
    pool.sort_by(|&x, &y| evals[y].gain.total_cmp(&evals[x].gain));
    pool.truncate(PAIR_POOL);
    let mut screened: Vec<(Candidate, Candidate)> = Vec::new();
    for a in 0..pool.len() {
        for b in a + 1..pool.len() {
            screened.push((evals[pool[a]].k, evals[pool[b]].k));
        }
    }
    screened
}

/// The pair `(ka, kb)` fitted jointly from their single estimates, judged against `before`.
fn fit_pair(
    judge: &Judge,
    evals: &[CandidateEval],
    before: &[f64],
    acc: &Accepted,
    ka: Candidate,
    kb: Candidate,
) -> PairFit {
    let single = |k: Candidate| evals.iter().find(|e| e.k == k);
    let start = [
        single(ka).map_or(ka.info().neutral, |e| e.estimate),
        single(kb).map_or(kb.info().neutral, |e| e.estimate),
    ];
    let fit = judge.refine(&[ka, kb], &start, &acc.pert, before);
    // what each member adds to the other alone (the other's held-out costs, refined or linear)
    let member = |other: Candidate| -> Gain {
        let alone = single(other).map_or(before.to_vec(), |e| e.heldout.clone());
        gain(&alone, &fit.heldout, &judge.boots)
    };
    let mg = [member(kb), member(ka)];
    let passes = fit.gain >= MIN_GAIN
        && fit.gain_ci.0 > 0.0
        && (0..2).all(|i| {
            excludes_neutral(fit.ks[i], fit.interval[i])
                && !at_edge(fit.ks[i], fit.estimate[i])
                && mg[i].0 >= SECOND_MIN_GAIN
                && mg[i].1.0 > 0.0
        });
    PairFit {
        fit,
        member: mg,
        passes,
    }
}

/// The best passing pair, if it cuts what the runner-up pair leaves by SECOND_MIN_GAIN;
/// else the members in which the two differ are ambiguous.
fn choose_pair(fits: &[PairFit], boots: &[Vec<usize>]) -> PairOutcome {
    let mut passing: Vec<usize> = (0..fits.len()).filter(|&i| fits[i].passes).collect();
    passing.sort_by(|&x, &y| fits[y].fit.gain.total_cmp(&fits[x].fit.gain));
    match passing.as_slice() {
        [] => PairOutcome::None,
        [only] => PairOutcome::Found(Box::new(fits[*only].fit.clone()), fits[*only].member),
        [best, runner, ..] => {
            let (g, ci) = gain(&fits[*runner].fit.heldout, &fits[*best].fit.heldout, boots);
            if g >= SECOND_MIN_GAIN && ci.0 > 0.0 {
                PairOutcome::Found(Box::new(fits[*best].fit.clone()), fits[*best].member)
            } else {
                let (b, r) = (&fits[*best].fit.ks, &fits[*runner].fit.ks);
                // name the members in which the two pairs differ
                let diff_b = b.iter().find(|k| !r.contains(k)).copied().unwrap_or(b[0]);
                let diff_r = r.iter().find(|k| !b.contains(k)).copied().unwrap_or(r[0]);
                PairOutcome::Ambiguous(diff_b, diff_r)
            }
        }
    }
}

/// A fitted pair as reported; `chosen` is the accepted pair, if any.
fn pair_result(p: &PairFit, chosen: Option<&[Candidate]>) -> PairResult {
    let (f, mg) = (&p.fit, &p.member);
    PairResult {
        ids: [f.ks[0].id(), f.ks[1].id()],
        estimates: [f.estimate[0], f.estimate[1]],
        intervals: [f.interval[0], f.interval[1]],
        heldout_gain_pct: 100.0 * f.gain,
        gain_interval_pct: (100.0 * f.gain_ci.0, 100.0 * f.gain_ci.1),
        member_gain_pct: [100.0 * mg[0].0, 100.0 * mg[1].0],
        member_gain_interval_pct: [
            (100.0 * mg[0].1.0, 100.0 * mg[0].1.1),
            (100.0 * mg[1].1.0, 100.0 * mg[1].1.1),
        ],
        decision: if chosen == Some(f.ks.as_slice()) {
            PairDecision::Accepted
        } else if p.passes {
            PairDecision::NotClear
        } else {
            PairDecision::Rejected
        },
    }
}

/// Stage 3's outcome taken into the accepted causes: a found pair's members are accepted with
/// what each cuts from the other alone; an ambiguous one is returned.
fn accept_pair(outcome: PairOutcome, evals: &mut [CandidateEval], acc: &mut Accepted) -> Option<Ambiguity> {
    accept_pair_as(outcome, evals, acc, "no single cause passes".to_string())
}

/// A found pair, accepted in place of the one cause that left the misfit systematic
/// (`left`, the held-out misfit ratio of what it leaves), if it cuts what that cause leaves by
/// SECOND_MIN_GAIN with its interval above zero: the accepted causes then, else None.
fn pair_over_one(
    judge: &Judge,
    outcome: PairOutcome,
    evals: &mut [CandidateEval],
    one: &Accepted,
    before: &Accepted,
    left: f64,
) -> Option<Accepted> {
    let PairOutcome::Found(fit, _) = &outcome else {
        return None;
    };
    let (g, ci) = gain(&one.after, &fit.heldout, &judge.boots);
    if g < SECOND_MIN_GAIN || ci.0 <= 0.0 {
        return None;
    }
    let single = one.causes.last().expect("the one cause").k.id();
    let lead = format!(
        "{single} passes alone but leaves a systematic misfit (held-out misfit ratio {left:.2}, above {MISFIT_RATIO})"
    );
    let mut before = before.clone();
    accept_pair_as(outcome, evals, &mut before, lead);
    if let Some(r) = before.reasons.last_mut() {
        r.push_str(&format!(
            "; the pair cuts what {single} alone leaves by {:.0} % (interval {:.0} to {:.0} %)",
            100.0 * g,
            100.0 * ci.0,
            100.0 * ci.1
        ));
    }
    Some(before)
}

/// [`accept_pair`] with the reason's opening clause.
fn accept_pair_as(
    outcome: PairOutcome,
    evals: &mut [CandidateEval],
    acc: &mut Accepted,
    lead: String,
) -> Option<Ambiguity> {
    let (fit, member_gains) = match outcome {
        PairOutcome::Found(fit, member_gains) => (fit, member_gains),
        PairOutcome::Ambiguous(a, b) => {
            let reason = format!(
                "no single cause passes; pairs with {} and with {} explain the data about equally",
                a.id(),
                b.id()
            );
            return Some(Ambiguity::new(a, b, reason));
        }
        PairOutcome::None => return None,
    };
    for i in 0..2 {
        let k = fit.ks[i];
        if let Some(e) = evals.iter_mut().find(|e| e.k == k) {
            e.estimate = fit.estimate[i];
            e.interval = fit.interval[i];
            e.gain = fit.gain;
            e.gain_ci = fit.gain_ci;
        }
        acc.accept(Cause {
            k,
            estimate: fit.estimate[i],
            interval: fit.interval[i],
            gain: member_gains[i],
            how: Acceptance::Pair,
            loco: fit.loco_values.iter().map(|v| v[i]).collect(),
        });
    }
    acc.reasons.push(format!(
        "{lead}, but {} = {:.4} (interval {:.4} to {:.4}) and {} = {:.4} (interval {:.4} to {:.4}) fitted together cut the held-out error by {:.0} % (interval {:.0} to {:.0} %), each cutting what the other alone leaves by {:.0} % and {:.0} %",
        fit.ks[0].id(),
        fit.estimate[0],
        fit.interval[0].0,
        fit.interval[0].1,
        fit.ks[1].id(),
        fit.estimate[1],
        fit.interval[1].0,
        fit.interval[1].1,
        100.0 * fit.gain,
        100.0 * fit.gain_ci.0,
        100.0 * fit.gain_ci.1,
        100.0 * member_gains[0].0,
        100.0 * member_gains[1].0
    ));
    acc.after = fit.heldout.clone();
    None
}

/// The verdict: `found` if any cause was accepted (an ambiguity left after the audit's
/// corrections still names its separating experiment), else `ambiguous`, else `unexplained`'s.
/// No verdict can be held out: every candidate is fitted and judged on conditions it was not
/// fitted on, so one condition leaves nothing to judge on.
fn too_few_conditions(n_cond: usize) -> Verdict {
    Verdict {
        status: Status::TooFewConditions,
        causes: Vec::new(),
        reason: format!(
            "held-out judgement fits each candidate without one condition and judges it on that one, so it needs at least two conditions; this campaign has {n_cond}"
        ),
        separating_experiment: Some("tests at a second condition (another drop height or sled mass)".into()),
        partial: Vec::new(),
    }
}

fn verdict(acc: &Accepted, ambiguity: Option<Ambiguity>, misfit: Option<f64>, evals: &[CandidateEval]) -> Verdict {
    if !acc.causes.is_empty() {
        return Verdict {
            status: Status::Found,
            causes: acc.causes.iter().map(|c| c.k.id()).collect(),
            reason: acc.reasons.join("; then "),
            separating_experiment: ambiguity.map(|a| a.separating),
            partial: Vec::new(),
        };
    }
    match ambiguity {
        Some(a) => Verdict {
            status: Status::Ambiguous,
            causes: a.named.iter().map(|c| c.id()).collect(),
            reason: a.reason,
            separating_experiment: Some(a.separating),
            partial: Vec::new(),
        },
        None => unexplained(misfit, evals),
    }
}

/// The verdict when nothing passes: `not_identifiable` if the misfit is systematic and some
/// candidates cannot be seen in these tests, else `none`.
fn unexplained(misfit: Option<f64>, evals: &[CandidateEval]) -> Verdict {
    let none = |reason: String| Verdict {
        status: Status::None,
        causes: Vec::new(),
        reason,
        separating_experiment: None,
        partial: Vec::new(),
    };
    let Some(m) = misfit.filter(|m| *m > MISFIT_RATIO) else {
        return none(format!(
            "no candidate cuts the held-out error by {:.0} % with an interval above zero, and {}",
            100.0 * MIN_GAIN,
            misfit.map_or(
                "the campaign has no replicates to judge a systematic misfit".into(),
                |m| format!("the baseline's misfit is within replicate scatter (ratio {m:.2})")
            )
        ));
    };
    let hidden: Vec<&CandidateEval> = evals.iter().filter(|e| !e.identifiable).collect();
    if hidden.is_empty() {
        // the adequacy check names the best partial candidates and the misses
        let mut best: Vec<&CandidateEval> = evals.iter().filter(|e| e.identifiable && e.gain > 0.0).collect();
        best.sort_by(|a, b| b.gain.total_cmp(&a.gain));
        return Verdict {
            status: Status::Unexplained,
            causes: Vec::new(),
            reason: format!(
                "the catalog does not explain the data: the baseline misses systematically (misfit ratio {m:.1}) and no candidate passes"
            ),
            separating_experiment: None,
            partial: best.iter().take(2).map(|e| Partial::of(e)).collect(),
        };
    }
    let causes: Vec<&'static str> = hidden.iter().map(|e| e.k.id()).collect();
    Verdict {
        status: Status::NotIdentifiable,
        reason: format!(
            "the baseline misses systematically (misfit ratio {m:.1}), no identifiable candidate or pair explains it; these tests cannot reveal {}",
            causes.join(", ")
        ),
        causes,
        separating_experiment: Some(
            hidden
                .iter()
                .map(|e| format!("{}: {}", e.k.id(), e.k.info().reveals))
                .collect::<Vec<_>>()
                .join("; "),
        ),
        partial: Vec::new(),
    }
}

/// The diagnosis as reported: the candidate table with the accepted causes' final numbers, the
/// extended material, the feature table and the held-out gains, overall and per feature.
fn assemble(
    c: &Campaign,
    judge: &Judge,
    base: Baseline,
    mut evals: Vec<CandidateEval>,
    acc: &Accepted,
    pairs: Vec<PairResult>,
    verdict: Verdict,
) -> Diagnosis {
    for cause in &acc.causes {
        if let Some(e) = evals.iter_mut().find(|e| e.k == cause.k) {
            e.estimate = cause.estimate;
            e.interval = cause.interval;
            if cause.how == Acceptance::Audit {
                e.from_audit = true;
            }
        }
    }
    let (g_all, g_all_ci) = gain(&base.cost, &acc.after, &judge.boots);
    let extended = extended_material(judge.base, acc);
    let features = feature_rows(judge, &base.models, &judge.models(&acc.pert));
    let feature_gains = feature_gains(judge, &base.models, acc);
    evals.sort_by(|a, b| b.gain.total_cmp(&a.gain));
    let candidates = evals.iter().map(|e| candidate_result(e, acc, &verdict)).collect();
    Diagnosis {
        material: c.material.clone(),
        tests: judge.n(),
        left_out: cases::left_out(c),
        conditions: judge.n_cond,
        step_s: judge.dt,
        feature_names: features::NAMES.to_vec(),
        static_feature_names: slowtest::STATIC_NAMES.to_vec(),
        creep_feature_names: slowtest::CREEP_NAMES.to_vec(),
        audit: base.audit,
        features,
        misfit_ratio: base.misfit,
        residual_misfit_ratio: None,
        misses: Vec::new(),
        audit_summary: base.summaries,
        candidates,
        pairs,
        verdict,
        heldout_error_before: base.cost.iter().sum(),
        heldout_error_after: acc.after.iter().sum(),
        heldout_gain_pct: 100.0 * g_all,
        heldout_gain_interval_pct: (100.0 * g_all_ci.0, 100.0 * g_all_ci.1),
        feature_gains,
        extended_material: (!acc.pert.material.is_empty()).then_some(extended),
    }
}

/// The baseline material with the accepted material causes applied, each annotated with its
/// interval and held-out gain.
fn extended_material(base: &Material, acc: &Accepted) -> Material {
    let mut extended = base.clone();
    for (k, v) in &acc.pert.material {
        k.apply_to_material(&mut extended, *v);
        if let Some(c) = acc.causes.iter().find(|c| c.k == *k) {
            k.annotate(
                &mut extended,
                crate::core::extensions::Fitted {
                    intervals: vec![c.interval],
                    gain_pct: 100.0 * c.gain.0,
                    gain_interval_pct: (100.0 * c.gain.1.0, 100.0 * c.gain.1.1),
                },
            );
        }
    }
    extended
}

/// Per test, the features of the data, the baseline and the extended model.
fn feature_rows(judge: &Judge, base_models: &[Features], ext_models: &[Features]) -> Vec<FeatureRow> {
    judge
        .cs
        .iter()
        .zip(base_models)
        .zip(ext_models)
        .map(|((case, b), e)| FeatureRow {
            id: case.id.clone(),
            kind: case.data.kind,
            condition: case.condition.clone(),
            data: case.data.values.clone(),
            baseline: b.values.clone(),
            extended: e.values.clone(),
        })
        .collect()
}

/// Every test simulated with the accepted causes at the values fitted without its condition.
fn held_out_models(judge: &Judge, base_models: &[Features], acc: &Accepted) -> Vec<Features> {
    let causes: Vec<(Candidate, &Vec<f64>, f64)> = acc.causes.iter().map(|c| (c.k, &c.loco, c.estimate)).collect();
    held_out_with(judge, base_models, &causes)
}

/// Every test simulated with `causes`, each at the value fitted without the test's condition
/// (its `loco` value for that condition), or at its full estimate where the others give none
/// (a rupture seen in one condition only).
fn held_out_with(judge: &Judge, base_models: &[Features], causes: &[(Candidate, &Vec<f64>, f64)]) -> Vec<Features> {
    if causes.is_empty() {
        return base_models.to_vec();
    }
    judge
        .cs
        .par_iter()
        .enumerate()
        .map(|(i, case)| {
            let mut p = Perturbation::default();
            for (k, loco, estimate) in causes {
                let v = loco
                    .get(judge.cond[i])
                    .copied()
                    .filter(|v| v.is_finite() && *v != k.info().neutral)
                    .unwrap_or(*estimate);
                if v.is_finite() {
                    p.add(*k, v);
                }
            }
            model_features(judge.base, case, &p)
        })
        .collect()
}

/// The held-out gain per feature: every test simulated with the accepted causes at the values
/// fitted without its condition, against the baseline, feature by feature.
fn feature_gains(judge: &Judge, base_models: &[Features], acc: &Accepted) -> Vec<FeatureGain> {
    let held = held_out_models(judge, base_models, acc);
    let res = |models: &[Features]| -> Vec<Vec<Option<f64>>> {
        judge
            .cs
            .iter()
            .zip(models)
            .map(|(case, m)| heldout::residuals(&case.data, m))
            .collect()
    };
    let (rb, ra) = (res(base_models), res(&held));
    let mut out = Vec::new();
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        for (k, name) in kind.names().iter().enumerate() {
            out.extend(feature_gain(judge, kind, k, name, &rb, &ra));
        }
    }
    out
}

/// The held-out gain of slot `k` of the tests of `kind`, from the residuals before (`rb`) and
/// after (`ra`); None if no test has the slot in both.
fn feature_gain(
    judge: &Judge,
    kind: FeatureKind,
    k: usize,
    name: &'static str,
    rb: &[Vec<Option<f64>>],
    ra: &[Vec<Option<f64>>],
) -> Option<FeatureGain> {
    let pick = |r: &[Vec<Option<f64>>], i: usize| {
        if judge.cs[i].data.kind != kind {
            return None;
        }
        r[i][k]
    };
    let both: Vec<usize> = (0..judge.n())
        .filter(|&i| pick(rb, i).is_some() && pick(ra, i).is_some())
        .collect();
    if both.is_empty() {
        return None;
    }
    let sq = |r: &[Vec<Option<f64>>]| -> Vec<f64> {
        (0..judge.n())
            .map(|i| {
                if both.contains(&i) {
                    pick(r, i).map_or(0.0, |e| e * e)
                } else {
                    0.0
                }
            })
            .collect()
    };
    let (before, after) = (sq(rb), sq(ra));
    let (g, ci) = gain(&before, &after, &judge.boots);
    Some(FeatureGain {
        kind,
        feature: name,
        tests: both.len(),
        before: before.iter().sum(),
        after: after.iter().sum(),
        gain_pct: 100.0 * g,
        gain_interval_pct: (100.0 * ci.0, 100.0 * ci.1),
    })
}

fn candidate_result(e: &CandidateEval, acc: &Accepted, verdict: &Verdict) -> CandidateResult {
    let info = e.k.info();
    let accepted = acc.causes.iter().find(|c| c.k == e.k);
    let (decision, why) = if let Some(c) = accepted {
        let how = match c.how {
            Acceptance::Audit => {
                "a calibration error systematic in the audit, with a held-out gain above zero".to_string()
            }
            Acceptance::Single => format!(
                "held-out gain above {:.0} % with its interval above zero, clear of the runner-up",
                100.0 * MIN_GAIN
            ),
            Acceptance::Second => "judged on what the first cause leaves".to_string(),
            Acceptance::Pair => {
                "fitted jointly with the other member of its pair; each cuts what the other leaves".to_string()
            }
        };
        (Decision::Accepted, how)
    } else if verdict.status == Status::Unexplained && verdict.partial.iter().any(|p| p.id == info.id) {
        (
            Decision::Partial,
            "explains part of the misfit; what it leaves is still systematic".to_string(),
        )
    } else if verdict.status == Status::Ambiguous && verdict.causes.contains(&info.id) {
        (
            Decision::Ambiguous,
            "passes, but not clearly better than the other named candidate".to_string(),
        )
    } else if !e.identifiable {
        (
            Decision::NotIdentifiable,
            format!(
                "its signature is below the feature scatter over its whole range in these tests; {}",
                info.reveals
            ),
        )
    } else if at_edge(e.k, e.estimate) {
        (
            Decision::Rejected,
            "estimate at the edge of its plausible range".to_string(),
        )
    } else if e.gain_ci.0 <= 0.0 {
        (Decision::Rejected, "held-out gain interval includes zero".to_string())
    } else if e.gain < MIN_GAIN {
        (
            Decision::Rejected,
            format!("held-out gain below {:.0} %", 100.0 * MIN_GAIN),
        )
    } else {
        (
            Decision::Rejected,
            "passes alone but explains less than the accepted cause".to_string(),
        )
    };
    CandidateResult {
        id: info.id,
        domain: info.domain,
        parameter: info.parameter,
        neutral: info.neutral,
        estimate: e.estimate,
        interval: e.interval,
        heldout_gain_pct: 100.0 * e.gain,
        gain_interval_pct: (100.0 * e.gain_ci.0, 100.0 * e.gain_ci.1),
        identifiable: e.identifiable,
        decision,
        reason: why,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn json(v: impl Serialize) -> String {
        serde_json::to_string(&v).unwrap()
    }

    /// `madlot diagnose` prints these with `{}` and writes them to JSON: the two must agree.
    #[test]
    fn verdicts_and_decisions_display_as_they_serialize() {
        for s in [
            Status::Found,
            Status::None,
            Status::Ambiguous,
            Status::NotIdentifiable,
            Status::TooFewConditions,
            Status::Unexplained,
        ] {
            assert_eq!(json(s), format!("\"{s}\""));
        }
        for d in [
            Decision::Accepted,
            Decision::Ambiguous,
            Decision::NotIdentifiable,
            Decision::Rejected,
            Decision::Partial,
        ] {
            assert_eq!(json(d), format!("\"{d}\""));
        }
        for d in [PairDecision::Accepted, PairDecision::NotClear, PairDecision::Rejected] {
            assert_eq!(json(d), format!("\"{d}\""));
        }
        assert_eq!(format!("{:<9}|", Status::None), "none     |");
    }
}
