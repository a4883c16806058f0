//! The two slow test kinds of a campaign, simulated through the same material model as the drop tests:
//!
//! - a **static pull**: the sample's extension is prescribed, `EL = strain_rate * t`, as a
//!   screw machine does at constant crosshead speed; the record is `time, load, displacement`;
//! - a **creep test**: a constant total load applied fast (ramped over [`CREEP_RAMP_S`]) and held;
//!   the record is `time, strain`.
//!
//! The model is driven like [`crate::sim::line::Line::do_step`]: the only integrated state is the creep
//! strain `EC` (`dEC/dt = P(3)`, classical RK4), and the history is committed once per step at
//! the step's end point ([`crate::core::model::HistoryPolicy::PerStep`]). The measurement chain of a
//! slow test is only its calibration gains: the galvanometers (120 and 600 Hz) are transparent
//! at these time scales, and rail friction and channel lag do not apply.
//!
//! How creep shows in the model (read from `Model::evaluate`): the tension depends on
//! `ELO = EL - EC`, the total strain less the creep strain. Under a held load the loading strain
//! ELO therefore stays where the load puts it on the loading spline, and the total strain grows
//! exactly by the creep strain EC, whose rate the creep table gives against TF (the cumulative time
//! under non-zero load, in the history) and the load. For all three built-in materials the table
//! is flat above 20 % of the breaking strength (80 lbf cord, 8 lbf/in fabric) and linear in the
//! load below it, and it ends at TC(6) = 20 s, after which the creep rate is zero: the strain
//! rises steeply in the first 0.2 s (primary creep), then slowly (0.001919 1/s times the material's
//! factor, 1.8 for the cord) up to 20 s, then stays. On the cord at any load from 80 lbf up, the
//! creep strain reaches 0.116 at 20 s (0.064 on the fabrics, whose factor is 1); `tests` check
//! that the simulated strain follows this. The fast load application exceeds the listing's
//! strain-rate limit (about 25 1/s against 7): the model only flags it, as in a drop test. With `tertiary_creep` the rate is multiplied by `1 + (EC/onset)^3`, which
//! runs away once EC passes the onset: see [`RUNAWAY_STRAIN`].
//!
//! Step size: the creep table's shortest interval is 0.2 s and the creep load ramp lasts 10 ms, so
//! `dt = 1e-3` s is adequate for both kinds (the features move by less than a hundredth of their
//! scales between `dt = 1e-3` and `5e-4`, tested below); `dt <= 5e-4` for a faster ramp or to
//! follow a tertiary runaway closely. A 20 s test at `dt = 1e-3` takes about 10 ms (release).

use crate::core::model::{Evaluation, History, HistoryPolicy, Inputs, Model, TurnTest};
use crate::sim::rk4;

/// The creep load rises linearly from zero to its held value over this time, s.
pub const CREEP_RAMP_S: f64 = 0.01;

/// A creep record ends when the strain exceeds this (the sample is taken to have broken). Nylon
/// breaks near 20-40 % strain; the model has no rupture of its own (unless the opt-in rupture
/// term is on), and under `tertiary_creep` the creep strain runs away in finite time: on the cord
/// at 240 lbf with `tertiary_creep = 20` the strain passes 40 % at 3.38 s, 60 % at 3.85 s and
/// 100 % at 3.94 s, so the end time of the record depends little on this value.
pub const RUNAWAY_STRAIN: f64 = 1.0;

/// A static pull at constant strain rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSetup {
    pub sample_length_ft: f64,
    /// in (1 for cords).
    pub width_in: f64,
    pub temperature_degf: Option<f64>,
    /// 1/s.
    pub strain_rate: f64,
    /// s (the record ends earlier at rupture or at the end of the loading spline).
    pub duration_s: f64,
}

/// A creep test at constant total load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CreepSetup {
    pub sample_length_ft: f64,
    /// in (1 for cords).
    pub width_in: f64,
    pub temperature_degf: Option<f64>,
    /// Total load, lbf.
    pub load_lbf: f64,
    /// s (the creep table ends at 20 s; the record ends earlier if the sample breaks).
    pub duration_s: f64,
}

/// One integration step's end point, before the measurement chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    pub t: f64,
    /// EL, total strain on the original length.
    pub strain: f64,
    /// EC.
    pub creep_strain: f64,
    /// FTR, total lbf.
    pub load_lbf: f64,
    /// X - LO, ft.
    pub displacement_ft: f64,
}

fn eval(model: &Model, hist: &History, t: f64, x: f64, v: f64, ec: f64) -> (Evaluation, History) {
    let inputs = Inputs {
        t,
        velocity: v,
        length: x,
        creep_strain: ec,
    };
    model.evaluate(hist, &inputs, TurnTest::StrainRateHistory)
}

/// One RK4 step of the creep strain from `t0` over `dt`, every stage seeing the committed history
/// (as `Line::do_step`); `length(tau, ec)` is the length at `t0 + tau` for a stage's creep strain,
/// and `v` the relative velocity.
fn creep_step(
    model: &Model,
    hist: &History,
    t0: f64,
    length: impl Fn(f64, f64) -> f64,
    v: f64,
    ec: f64,
    dt: f64,
) -> f64 {
    let rate = |tau: f64, ec: f64| eval(model, hist, t0 + tau, length(tau, ec), v, ec).0.creep_rate;
    let stage = |tau: f64, [ec]: [f64; 1], h: &History| ([rate(tau, ec)], *h);
    let k1 = rate(0.0, ec);
    rk4::step([ec], [k1], dt, dt / 2.0, dt, hist, HistoryPolicy::PerStep, stage).0[0]
}

fn finite(e: &Evaluation, ec: f64) -> bool {
    e.ftr.is_finite() && e.el.is_finite() && e.elr.is_finite() && ec.is_finite()
}

/// The static pull at every step, up to the duration, rupture, the end of the loading spline or a
/// non-finite result (the last two steps are not kept).
pub fn run_static(model: &Model, s: &StaticSetup, dt: f64) -> Vec<Step> {
    let lo = model.sample().length;
    let v = s.strain_rate * lo;
    let steps = (s.duration_s / dt).round() as usize;
    let (e0, mut hist) = eval(model, &History::initial(0.0), 0.0, lo, v, 0.0);
    let mut ec = 0.0;
    let mut out = Vec::with_capacity(steps + 1);
    out.push(Step {
        t: 0.0,
        strain: e0.el,
        creep_strain: 0.0,
        load_lbf: e0.ftr,
        displacement_ft: 0.0,
    });
    for i in 1..=steps {
        let t0 = (i - 1) as f64 * dt;
        let t1 = i as f64 * dt;
        let ec1 = creep_step(model, &hist, t0, |tau, _| lo + v * (t0 + tau), v, ec, dt);
        let x1 = lo + v * t1;
        let (e, h) = eval(model, &hist, t1, x1, v, ec1);
        if !finite(&e, ec1) || e.warnings.ruptured || h.ruptured || e.warnings.elo_out_of_range {
            break;
        }
        hist = h;
        ec = ec1;
        out.push(Step {
            t: t1,
            strain: e.el,
            creep_strain: ec,
            load_lbf: e.ftr,
            displacement_ft: x1 - lo,
        });
    }
    out
}

/// The load the creep test holds at time t.
fn creep_target(s: &CreepSetup, t: f64) -> f64 {
    s.load_lbf * (t / CREEP_RAMP_S).min(1.0)
}

/// The length at `t1` whose tension is `target`, moving from `x0` over `dt` with creep strain `ec`
/// (history `hist` committed at `t1 - dt`), starting from the estimate `guess`: a bracket grown
/// geometrically around the estimate (within zero loading strain and the end of the loading
/// spline), then regula falsi with the Illinois halving, to a load within 1e-7 of the target or a
/// bracket of 1e-12 of the sample length. The tension is monotone in the length but not continuous
/// (the unloading decrement switches on below `x0`, and under a held load the root sits where ELO
/// meets ELM, where the transformed reload strain ELOT lies a guard below ELO: a step of about
/// 1e-4 of the load), so the result is the evaluated length whose load is nearest the target.
/// `None` if the sample cannot carry the load (broken, or beyond the loading spline).
#[allow(clippy::too_many_arguments)]
fn solve_length(
    model: &Model,
    hist: &History,
    t1: f64,
    x0: f64,
    ec: f64,
    dt: f64,
    target: f64,
    guess: f64,
) -> Option<(f64, Evaluation, History)> {
    let lo = model.sample().length;
    let at = |x: f64| {
        let (e, h) = eval(model, hist, t1, x, (x - x0) / dt, ec);
        (x, e, h)
    };
    let top = *model
        .material()
        .loading
        .knots
        .last()
        .expect("a loading spline has knots");
    let (x_min, x_max) = (lo * (1.0 + ec), lo * (1.0 + ec + top));
    if target <= 0.0 {
        return Some(at(x0.clamp(x_min, x_max)));
    }
    let mut probe = Probe {
        at,
        target,
        ftol: 1e-7 * target,
        best: None,
    };
    let g = if guess.is_finite() {
        guess.clamp(x_min, x_max)
    } else {
        x_min
    };
    let (fg, broke, done) = probe.probe(g);
    if broke {
        return None;
    }
    if done {
        return probe.best;
    }
    match bracket(&mut probe, g, fg, lo, x_min, x_max) {
        Bracket::Fail => None,
        Bracket::Done => probe.best,
        Bracket::Found(a, fa, b, fb) => {
            illinois(&mut probe, (a, fa), (b, fb), 1e-12 * lo);
            probe.best
        }
    }
}

/// Evaluates lengths for [`solve_length`] and remembers the one whose load is nearest the target.
struct Probe<F> {
    at: F,
    target: f64,
    ftol: f64,
    best: Option<(f64, Evaluation, History)>,
}

impl<F: Fn(f64) -> (f64, Evaluation, History)> Probe<F> {
    /// The miss of the load at `x`, whether the sample broke there, and whether it is close enough.
    fn probe(&mut self, x: f64) -> (f64, bool, bool) {
        let p = (self.at)(x);
        let f = p.1.ftr - self.target;
        let broke = p.1.warnings.ruptured;
        if self
            .best
            .as_ref()
            .is_none_or(|b| f.abs() < (b.1.ftr - self.target).abs())
        {
            self.best = Some(p);
        }
        (f, broke, f.abs() <= self.ftol)
    }
}

enum Bracket {
    /// A probe was close enough.
    Done,
    /// The sample cannot carry the load.
    Fail,
    /// `(a, f(a) < 0, b, f(b) >= 0)`.
    Found(f64, f64, f64, f64),
}

/// Grows a bracket geometrically from the guess `g` (miss `fg`) towards the root.
fn bracket<F: Fn(f64) -> (f64, Evaluation, History)>(
    probe: &mut Probe<F>,
    g: f64,
    fg: f64,
    lo: f64,
    x_min: f64,
    x_max: f64,
) -> Bracket {
    let (mut a, mut fa, mut b, mut fb);
    // from a few ulps: under a held load the guess misses ELO = ELM by a rounding error only
    let mut step = 4.0 * f64::EPSILON * g.abs().max(lo);
    if fg < 0.0 {
        (a, fa) = (g, fg);
        loop {
            let x = (g + step).min(x_max);
            let (fx, broke, done) = probe.probe(x);
            if broke || (x >= x_max && (fx.is_nan() || fx < 0.0)) {
                return Bracket::Fail;
            }
            if done {
                return Bracket::Done;
            }
            if fx >= 0.0 {
                (b, fb) = (x, fx);
                break;
            }
            (a, fa) = (x, fx);
            step *= 8.0;
        }
    } else {
        (b, fb) = (g, fg);
        loop {
            let x = (g - step).max(x_min);
            let (fx, _, done) = probe.probe(x);
            if done {
                return Bracket::Done;
            }
            if fx < 0.0 {
                (a, fa) = (x, fx);
                break;
            }
            if x <= x_min {
                return Bracket::Done; // carries the load at zero loading strain: nothing to solve
            }
            (b, fb) = (x, fx);
            step *= 8.0;
        }
    }
    Bracket::Found(a, fa, b, fb)
}

/// Regula falsi with the Illinois halving inside the bracket, to a close-enough probe or a
/// bracket of `xtol`.
fn illinois<F: Fn(f64) -> (f64, Evaluation, History)>(
    probe: &mut Probe<F>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    xtol: f64,
) {
    let mut side = 0i8;
    for _ in 0..200 {
        if b - a <= xtol {
            break;
        }
        let mut x = b - fb * (b - a) / (fb - fa);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let (fx, _, done) = probe.probe(x);
        if done {
            break;
        }
        if fx < 0.0 {
            (a, fa) = (x, fx);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (x, fx);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
}

/// The creep test at every step, up to the duration, or until the sample breaks (it cannot carry
/// the load, or its strain passes [`RUNAWAY_STRAIN`]) or a result is not finite.
pub fn run_creep(model: &Model, s: &CreepSetup, dt: f64) -> Vec<Step> {
    let lo = model.sample().length;
    let steps = (s.duration_s / dt).round() as usize;
    let (e0, mut hist) = eval(model, &History::initial(0.0), 0.0, lo, 0.0, 0.0);
    let (mut x, mut v, mut ec) = (lo, 0.0, 0.0);
    let mut out = Vec::with_capacity(steps + 1);
    out.push(Step {
        t: 0.0,
        strain: e0.el,
        creep_strain: 0.0,
        load_lbf: e0.ftr,
        displacement_ft: 0.0,
    });
    for i in 1..=steps {
        let t0 = (i - 1) as f64 * dt;
        let t1 = i as f64 * dt;
        // Stage lengths: under the held load the sample stretches by the creep strain alone (ELO
        // stays put), so a stage's length follows its own creep strain; during the ramp it is
        // solved for the stage's load (the creep rate is proportional to the load below FC(2)).
        let ramp = t0 < CREEP_RAMP_S;
        let stage_length = |tau: f64, ecs: f64| {
            let held = x + (ecs - ec) * lo;
            if !ramp || tau <= 0.0 {
                return held;
            }
            let target = creep_target(s, t0 + tau);
            solve_length(model, &hist, t0 + tau, x, ecs, tau, target, held + v * tau).map_or(held + v * tau, |r| r.0)
        };
        let ec1 = creep_step(model, &hist, t0, stage_length, v, ec, dt);
        if !ec1.is_finite() {
            break;
        }
        // the length that keeps the loading strain ELO = EL - EC of the last step, plus the ramp
        let guess = x + (ec1 - ec) * lo + if t1 <= CREEP_RAMP_S + dt { v * dt } else { 0.0 };
        let Some((x1, e, h)) = solve_length(model, &hist, t1, x, ec1, dt, creep_target(s, t1), guess) else {
            break;
        };
        if !finite(&e, ec1) || h.ruptured || e.el > RUNAWAY_STRAIN {
            break;
        }
        hist = h;
        v = (x1 - x) / dt;
        x = x1;
        ec = ec1;
        out.push(Step {
            t: t1,
            strain: e.el,
            creep_strain: ec,
            load_lbf: e.ftr,
            displacement_ft: x1 - lo,
        });
    }
    out
}
