//! MADLOT: the drop-weight test of Section II, a sled of mass M hanging from the sample.
//!
//! The equations of motion are written once, in [`DropTest::derivatives`]: `P(1) = g - FTR/M`
//! (the one-body law [`body::hanging_acceleration`] that the parachute's payload shares),
//! `P(2) = Y(1)`, `P(3)` from the model. They are integrated with the classical fourth-order
//! Runge-Kutta rule at a fixed step, the report's choice.

use crate::core::material::Material;
use crate::core::model::{Evaluation, History, HistoryPolicy, Inputs, Model, Sample, TurnTest};
use crate::core::units::G;
use crate::sim::{body, rk4};
use serde::Serialize;

/// One drop: the sled and the state at load rise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DropTest {
    /// M, slug.
    pub mass: f64,
    /// Sled velocity at load rise, ft/s: `sqrt(2 g h)` for a free drop from height h.
    pub initial_velocity: f64,
    /// Coulomb friction of the sled on its rails, as a fraction of its weight (the report
    /// assumed none; 0 keeps the report's equation of motion to the bit).
    pub rail_friction: f64,
}

impl DropTest {
    /// A free drop from `height` ft: load rises at `sqrt(2 g h)`, length LO, creep strain 0.
    pub fn free_drop(mass: f64, height: f64) -> DropTest {
        DropTest {
            mass,
            initial_velocity: (2.0 * G * height).sqrt(),
            rail_friction: 0.0,
        }
    }

    /// A bungee-assisted drop known by its initial strain rate EDOT (1/s): `v0 = EDOT * LO`.
    pub fn from_strain_rate(mass: f64, edot: f64, sample_length: f64) -> DropTest {
        DropTest {
            mass,
            initial_velocity: edot * sample_length,
            rail_friction: 0.0,
        }
    }

    /// `P(1..3)` for state `y = (VX, X, EC)`, and the model's evaluation at that point.
    #[inline(always)]
    pub fn derivatives(
        &self,
        model: &Model,
        t: f64,
        y: [f64; 3],
        hist: &History,
        turn: TurnChoice,
    ) -> ([f64; 3], Evaluation, History) {
        let inputs = state_inputs(t, y);
        let test = match turn {
            TurnChoice::Acceleration => TurnTest::RelativeAcceleration(self.mass * G - hist.ftr),
            TurnChoice::StrainRate => TurnTest::StrainRateHistory,
        };
        let (e, next) = model.evaluate(hist, &inputs, test);
        let mut accel = body::hanging_acceleration(G, e.ftr, self.mass);
        if self.rail_friction != 0.0 {
            // kinetic friction opposes the motion; at rest it is not modelled (the sled never rests)
            accel -= self.rail_friction * G * y[0].signum() * (y[0] != 0.0) as u8 as f64;
        }
        ([accel, y[0], e.creep_rate], e, next)
    }
}

/// What the model reads from the drop's state `y = (VX, X, EC)` at time `t`.
#[inline]
fn state_inputs(t: f64, y: [f64; 3]) -> Inputs {
    Inputs {
        t,
        velocity: y[0],
        length: y[1],
        creep_strain: y[2],
    }
}

/// Which form of the continuous-loading test to use (they are shown equivalent in docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurnChoice {
    /// The listing's `M*32.155 - FTR` with the FTR of the previous call.
    Acceleration,
    /// From the strain-rate history alone (what the FMU must use: it knows no mass).
    StrainRate,
}

/// How to integrate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunConfig {
    /// Simulated time, s.
    pub duration: f64,
    /// Fixed RK4 step, s.
    pub dt: f64,
    pub policy: HistoryPolicy,
    pub turn: TurnChoice,
    /// Keep every N-th step in the time series (peaks and cycles use every step).
    pub every: usize,
}

impl Default for RunConfig {
    fn default() -> Self {
        RunConfig {
            duration: 3.0,
            dt: 1e-5,
            policy: HistoryPolicy::PerStep,
            turn: TurnChoice::StrainRate,
            every: 1,
        }
    }
}

/// One row of the time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    pub time_s: f64,
    pub strain: f64,
    pub load_lbf: f64,
    pub velocity_ftps: f64,
    pub creep_strain: f64,
    pub residual_strain: f64,
    /// Sled displacement from the zero-strain point, X - LO, ft (negative above it; not in the CSV).
    #[serde(skip)]
    pub displacement_ft: f64,
}

/// One loading-unloading cycle, from one rebound (velocity turning upward-to-downward) to the next.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    /// 1 for the first loading.
    pub index: usize,
    pub start_s: f64,
    pub peak_load_lbf: f64,
    pub peak_load_time_s: f64,
    pub peak_strain: f64,
    pub peak_strain_time_s: f64,
    /// Time from this cycle's peak strain to the next one's, s (none for the last cycle).
    pub period_s: Option<f64>,
    /// ELR + EC when the unloading of this cycle ends (the total plastic strain then).
    pub plastic_strain: f64,
    /// Whether the load went to zero during this cycle (the sled bounced).
    pub load_returned_to_zero: bool,
}

/// How often each warning fired at the accepted points, when first, and how far the run went:
/// what a user needs to judge whether the run stayed inside the model.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct WarningLog {
    pub strain_rate_exceeded: usize,
    pub elo_out_of_range: usize,
    pub elot_out_of_range: usize,
    pub ruptured: usize,
    pub first_time_s: Option<f64>,
    /// When the strain rate first exceeded the material's limit, s.
    pub strain_rate_first_s: Option<f64>,
    /// When ELO or ELOT first left the loading spline, s.
    pub spline_first_s: Option<f64>,
    /// The largest strain rate DELO of the run, 1/s.
    pub max_strain_rate: f64,
    /// The largest loading strain ELO of the run.
    pub max_elo: f64,
}

impl WarningLog {
    fn add(&mut self, e: &Evaluation, t: f64) {
        let w = &e.warnings;
        if w.any() && self.first_time_s.is_none() {
            self.first_time_s = Some(t);
        }
        if w.strain_rate_exceeded && self.strain_rate_first_s.is_none() {
            self.strain_rate_first_s = Some(t);
        }
        if (w.elo_out_of_range || w.elot_out_of_range) && self.spline_first_s.is_none() {
            self.spline_first_s = Some(t);
        }
        self.max_strain_rate = self.max_strain_rate.max(e.delo);
        self.max_elo = self.max_elo.max(e.elo);
        self.strain_rate_exceeded += w.strain_rate_exceeded as usize;
        self.elo_out_of_range += w.elo_out_of_range as usize;
        self.elot_out_of_range += w.elot_out_of_range as usize;
        self.ruptured += w.ruptured as usize;
    }

    /// Whether the run left the model: some point's `Warnings::outside_model` (the loading
    /// spline's range or the strain-rate limit).
    pub fn outside_model(&self) -> bool {
        self.strain_rate_first_s.is_some() || self.spline_first_s.is_some()
    }
}

/// Result of one drop-test run.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    pub series: Vec<Point>,
    pub cycles: Vec<Cycle>,
    /// Largest FTR over the run, lbf.
    pub peak_load_lbf: f64,
    /// Largest EL over the run.
    pub peak_strain: f64,
    pub warnings: WarningLog,
}

/// Steps the first loading must at least take for the step to resolve the motion.
pub const MIN_STEPS_TO_PEAK: f64 = 100.0;

/// The time to the first peak, s, estimated without running: a quarter period of the sled on
/// the line's secant stiffness (the loading spline's end load over its end strain). The stiffer
/// start of the spline makes the real loading somewhat shorter.
pub fn time_to_peak(material: &Material, sample: &Sample, mass: f64) -> f64 {
    let ex = &material.loading;
    let n = ex.coefficients.len();
    let end_strain = ex.knots[n];
    let end_load = (ex.right_end(n - 1)[0] - ex.values[0]) * sample.width;
    let stiffness = end_load / (end_strain * sample.length); // lbf/ft
    std::f64::consts::FRAC_PI_2 * (mass / stiffness).sqrt()
}

/// The largest step that resolves the drop: [`MIN_STEPS_TO_PEAK`] steps to the first peak.
/// (`dt = 1e-5`, the default, is converged: docs/model.md.)
pub fn max_step(material: &Material, sample: &Sample, mass: f64) -> f64 {
    time_to_peak(material, sample, mass) / MIN_STEPS_TO_PEAK
}

/// Integrate one drop test, holding every `cfg.every`-th point in `series`.
pub fn run(model: &Model, test: &DropTest, cfg: &RunConfig) -> Run {
    let steps = (cfg.duration / cfg.dt).round() as usize;
    let mut series = Vec::with_capacity(steps / cfg.every.max(1) + 2);
    let mut run = run_with(model, test, cfg, |p| series.push(*p));
    run.series = series;
    run
}

/// Integrate one drop test, handing every `cfg.every`-th point to `keep` as it comes instead of
/// holding them (`series` stays empty): a long run costs no memory.
pub fn run_with(model: &Model, test: &DropTest, cfg: &RunConfig, mut keep: impl FnMut(&Point)) -> Run {
    let lo = model.sample().length;
    let every = cfg.every.max(1);
    let mut warnings = WarningLog::default();
    let mut tracker = CycleTracker::default();
    integrate(model, test, cfg, |i, t, y, e| {
        warnings.add(e, t);
        let p = Point {
            time_s: t,
            strain: e.el,
            load_lbf: e.ftr,
            velocity_ftps: y[0],
            creep_strain: y[2],
            residual_strain: e.elr,
            displacement_ft: y[1] - lo,
        };
        tracker.push(&p);
        if i % every == 0 {
            keep(&p);
        }
    });
    let (cycles, peak_load_lbf, peak_strain) = tracker.finish();
    Run {
        series: Vec::new(),
        cycles,
        peak_load_lbf,
        peak_strain,
        warnings,
    }
}

/// The stepping of [`run_with`] alone: each accepted point (its index, time, state `(VX, X, EC)`
/// and the model's evaluation there) goes to `at` as it comes, without the cycles and the
/// warning log, for callers that need only the trace (the diagnosis's recordings).
pub fn integrate(
    model: &Model,
    test: &DropTest,
    cfg: &RunConfig,
    mut at: impl FnMut(usize, f64, &[f64; 3], &Evaluation),
) {
    integrate_while(model, test, cfg, |i, t, y, e| {
        at(i, t, y, e);
        true
    });
}

/// [`integrate`] until `at` returns false (or the duration ends): for a caller that knows when
/// it has seen enough (the diagnosis's recordings stop at their features' horizon).
pub fn integrate_while(
    model: &Model,
    test: &DropTest,
    cfg: &RunConfig,
    mut at: impl FnMut(usize, f64, &[f64; 3], &Evaluation) -> bool,
) {
    let mut y = [test.initial_velocity, model.sample().length, 0.0];
    let mut t = 0.0f64;
    let dt = cfg.dt;
    let steps = (cfg.duration / dt).round() as usize;

    // The call at load rise: the first call in either policy, and its history is kept.
    let (mut k1, e0, mut hist) = test.derivatives(model, t, y, &History::initial(0.0), cfg.turn);
    if !at(0, t, &y, &e0) {
        return;
    }
    let faithful = cfg.policy == HistoryPolicy::Faithful;
    // Per step, the first stage is the call at the accepted point with the committed history;
    // where that repeats the committing call's load bit for bit, its derivative is kept with the
    // second call's creep rate (exact: `Model::repeated_creep_rate`).
    let first_stage = |k: [f64; 3], e: &Evaluation, t: f64, y: [f64; 3], before: &History, after: &History| {
        let repeated = if cfg.turn == TurnChoice::StrainRate {
            model.repeated_creep_rate(before, e, after, &state_inputs(t, y))
        } else {
            None
        };
        match repeated {
            // P(1) and P(2) read only the load and the velocity
            Some(creep_rate) => [k[0], k[1], creep_rate],
            None => test.derivatives(model, t, y, after, cfg.turn).0,
        }
    };
    if !faithful {
        k1 = first_stage(k1, &e0, t, y, &History::initial(0.0), &hist);
    }
    let stage = |t: f64, y: [f64; 3], h: &History| {
        let (k, _, after) = test.derivatives(model, t, y, h, cfg.turn);
        (k, after)
    };

    for i in 1..=steps {
        let h4;
        (y, h4) = rk4::step(y, k1, dt, t + dt / 2.0, t + dt, &hist, cfg.policy, stage);
        t = i as f64 * dt;
        // The call at the accepted point. Faithful: it is also the next step's first stage.
        // Per step: it commits this step's history, and the next step starts from that.
        let (k, e, h_out) = test.derivatives(model, t, y, &h4, cfg.turn);
        k1 = if faithful {
            k
        } else {
            first_stage(k, &e, t, y, &h4, &h_out)
        };
        hist = h_out;
        if !at(i, t, &y, &e) {
            return;
        }
    }
}

/// A rebound ends a cycle only if the cycle's load rose above the loads at both its ends by this
/// fraction of the first cycle's peak load: a real load excursion, not the chatter of a sled at
/// rest (whose load is its weight); a last cycle without one is the sled at rest, not a cycle.
pub const MIN_CYCLE_EXCURSION: f64 = 1e-4;

/// Splits the run into cycles at rebounds (velocity crossing from negative to positive) that
/// end a real load excursion ([`MIN_CYCLE_EXCURSION`]).
#[derive(Debug, Default)]
struct CycleTracker {
    cycles: Vec<Cycle>,
    current: Option<Cycle>,
    /// The load where the current cycle began, lbf.
    start_load: f64,
    last_velocity: f64,
    /// The load at the last point, lbf.
    last_load: f64,
    peak_load: f64,
    peak_strain: f64,
}

impl CycleTracker {
    fn push(&mut self, p: &Point) {
        self.peak_load = self.peak_load.max(p.load_lbf);
        self.peak_strain = self.peak_strain.max(p.strain);
        let rebound = self.last_velocity < 0.0 && p.velocity_ftps >= 0.0;
        if rebound && self.excursion_is_real(p.load_lbf) {
            if let Some(mut c) = self.current.take() {
                c.plastic_strain = p.residual_strain + p.creep_strain;
                self.cycles.push(c);
            }
        }
        if self.current.is_none() {
            self.start_load = p.load_lbf;
        }
        self.last_load = p.load_lbf;
        // numbered from 1, as printed and as in cycles.csv
        let index = self.cycles.len() + 1;
        let c = self.current.get_or_insert(Cycle {
            index,
            start_s: p.time_s,
            peak_load_lbf: f64::NEG_INFINITY,
            peak_load_time_s: p.time_s,
            peak_strain: f64::NEG_INFINITY,
            peak_strain_time_s: p.time_s,
            period_s: None,
            plastic_strain: f64::NAN,
            load_returned_to_zero: false,
        });
        if p.load_lbf > c.peak_load_lbf {
            c.peak_load_lbf = p.load_lbf;
            c.peak_load_time_s = p.time_s;
        }
        if p.strain > c.peak_strain {
            c.peak_strain = p.strain;
            c.peak_strain_time_s = p.time_s;
        }
        if p.load_lbf <= 0.0 && p.time_s > c.peak_load_time_s {
            c.load_returned_to_zero = true;
        }
        self.last_velocity = p.velocity_ftps;
        if p.velocity_ftps < 0.0 {
            // still unloading: the plastic strain so far
            c.plastic_strain = p.residual_strain + p.creep_strain;
        }
    }

    /// Whether the current cycle, ending at load `end`, rose far enough above its two ends.
    fn excursion_is_real(&self, end: f64) -> bool {
        let Some(c) = &self.current else { return true };
        let first = self.cycles.first().map_or(c.peak_load_lbf, |f| f.peak_load_lbf);
        c.peak_load_lbf - self.start_load.max(end) >= MIN_CYCLE_EXCURSION * first
    }

    fn finish(mut self) -> (Vec<Cycle>, f64, f64) {
        let at_rest = !self.excursion_is_real(self.last_load);
        if let Some(c) = self.current.take() {
            // A last cycle that never reached its peak strain (still loading) is dropped, and so
            // is the sled at rest.
            if c.plastic_strain.is_finite() && (!at_rest || self.cycles.is_empty()) {
                self.cycles.push(c);
            }
        }
        let n = self.cycles.len();
        for i in 0..n.saturating_sub(1) {
            self.cycles[i].period_s = Some(self.cycles[i + 1].peak_strain_time_s - self.cycles[i].peak_strain_time_s);
        }
        (self.cycles, self.peak_load, self.peak_strain)
    }
}
