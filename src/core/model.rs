//! The force law of Appendix B, subroutine `F(T,Y,P)`, as a pure function of an explicit state.
//!
//! The FORTRAN keeps its history (ELM, ELM1, RMAXD2, DELOMAX, TF, TT and the last FTR) in
//! COMMON and statics and rewrites it on every call. Here `evaluate` takes that history as a
//! value and returns the updated one; the caller decides when to keep it (see [`HistoryPolicy`]).
//! The statement order and every arithmetic operation follow the listing, in IEEE double without
//! fused multiply-add, so that another transcription of the listing agrees to the last bit.

use crate::core::fortran::{fsw, rlim, tbl2};
use crate::core::material::{Material, cubic_through_origin};
use serde::{Deserialize, Serialize};

/// When the history returned by [`Model::evaluate`] is kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum HistoryPolicy {
    /// Once per accepted integration step, at the step's end point (default; what the FMU does).
    #[default]
    PerStep,
    /// After every evaluation, Runge-Kutta stages included, as the FORTRAN COMMON block does.
    Faithful,
}

/// How the continuous-loading term decides that the negative strain rate is shrinking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurnTest {
    /// The listing's `FSW(M*32.155-FTR, FD2, FD2, ratio*FD2)`, given `M*g - FTR_previous`
    /// (only a drop test knows the mass).
    RelativeAcceleration(f64),
    /// The same decision from the strain-rate history alone: `ratio*FD2` always, where
    /// `ratio = (DELO/RMAXD2)^p` is exactly 1 while DELO is still at its running minimum.
    StrainRateHistory,
}

/// The state the FORTRAN carries between calls. Units: strain in/in, rates 1/s, times s, lbf.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// ELM: largest strain ELO of the whole history.
    pub elm: f64,
    /// ELM1: largest strain of the current unloading cycle.
    pub elm1: f64,
    /// RMAXD2: most negative strain rate of the current unloading (a small positive floor else).
    pub rmaxd2: f64,
    /// DELOMAX: largest strain rate of the history.
    pub delomax: f64,
    /// TF: cumulative time under non-zero load.
    pub tf: f64,
    /// TT: time of the last evaluation.
    pub tt: f64,
    /// FTR of the last evaluation (the listing's acceleration test reads it).
    pub ftr: f64,
    /// Rupture has happened (only with the opt-in rupture strain).
    pub ruptured: bool,
    /// The load has returned to zero since the largest strain was set (extensions only).
    #[serde(default)]
    pub slack_since_peak: bool,
    /// Loading cycles begun so far (extensions only).
    #[serde(default)]
    pub loading_cycle: u32,
}

impl History {
    /// The presets of Section IV.2 (`RMAXD2 = 1.E-6`, all else zero) at time `t0`.
    pub fn initial(t0: f64) -> History {
        History {
            elm: 0.0,
            elm1: 0.0,
            rmaxd2: 1.0e-6,
            delomax: 0.0,
            tf: 0.0,
            tt: t0,
            ftr: 0.0,
            ruptured: false,
            slack_since_peak: false,
            loading_cycle: 0,
        }
    }
}

/// The sample the material is cut to.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// LO: original unstressed length, ft.
    pub length: f64,
    /// WIDTH: in for fabrics; 1 for cords.
    pub width: f64,
}

/// What the listing reads from `T` and `Y`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// T, s, counted from the start of the history (TS = T - TF relies on it).
    pub t: f64,
    /// Y(1) = VX: relative velocity of the ends, ft/s, positive when they move apart.
    pub velocity: f64,
    /// Y(2) = X: current length, ft.
    pub length: f64,
    /// Y(3) = EC: creep strain.
    pub creep_strain: f64,
}

/// Conditions the FORTRAN STOPs or PRINTs on; here they are reported and the model goes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Warnings {
    /// DELO above the material's strain-rate limit (the listing STOPs).
    pub strain_rate_exceeded: bool,
    /// ELO outside the loading spline (`ELO EXCEEDS MODEL RANGE`).
    pub elo_out_of_range: bool,
    /// ELOT outside the loading spline (`ELOT EXCEEDS MODEL RANGE`).
    pub elot_out_of_range: bool,
    /// The opt-in rupture strain was reached in this evaluation.
    pub ruptured: bool,
}

impl Warnings {
    pub fn any(&self) -> bool {
        self.strain_rate_exceeded || self.elo_out_of_range || self.elot_out_of_range || self.ruptured
    }

    /// The evaluation left the model: the strain-rate limit or the loading spline's range
    /// (rupture is an outcome, not a range).
    pub fn outside_model(&self) -> bool {
        self.strain_rate_exceeded || self.elo_out_of_range || self.elot_out_of_range
    }
}

/// What one call computes, for its callers (ELS, which only the unloading decrement reads, is
/// computed there and only where it is needed). Loads are in the material's unit except `ftr`
/// (total, lbf).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub el: f64,
    pub elo: f64,
    pub elr: f64,
    pub elot: f64,
    pub delo: f64,
    pub fs: f64,
    pub fd: f64,
    pub ft: f64,
    /// FTR = FT*WIDTH, lbf.
    pub ftr: f64,
    /// P(3): creep strain rate, 1/s.
    pub creep_rate: f64,
    pub warnings: Warnings,
}

/// Options beyond the report's model; all off by default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Options {
    /// Opt-in rupture: once EL reaches this strain the tension is zero for good.
    pub rupture_strain: Option<f64>,
    /// Test temperature, degF (used only by the temperature extension).
    #[serde(default)]
    pub temperature_degf: Option<f64>,
}

/// A material cut to a sample: what the subroutine needs besides its history.
#[derive(Debug, Clone)]
pub struct Model {
    material: Material,
    sample: Sample,
    options: Options,
    /// CSR laid out as the FORTRAN DATA statement fills it: column by column, one per load.
    csr: Vec<f64>,
    /// What the material and options fix for the model's life, resolved once here rather than
    /// on every call (the fields above are private, so they cannot change under it or `csr`).
    fixed: Fixed,
}

/// The factors and switches of [`Model::evaluate`] that depend on the material and the options
/// only: the same values the call would compute from them, computed once.
#[derive(Debug, Clone, Copy)]
struct Fixed {
    /// KRL, times `residual_strain_scale` when that extension is on.
    krl: f64,
    /// KCR, times `creep_scale` when on.
    kcr: f64,
    /// The relaxation time of the residual strain, s (the extension's or the material's).
    tau: f64,
    /// The rupture strain: the options' or the `rupture` extension's.
    rupture: Option<f64>,
    /// A reload extension is on (`reload_stiffening` or `hump_not_repeated`).
    reload: bool,
    /// An extension scales the loading stiffness.
    scales_stiffness: bool,
    /// TC(NY): the creep table's last time, s.
    creep_last_time: f64,
    /// TC(NY-1), where primary creep ends, s.
    primary_creep_end: f64,
}

impl Fixed {
    fn of(m: &Material, options: &Options) -> Fixed {
        let ext = &m.extensions;
        let k = &m.factors;
        let times = &m.creep.times;
        Fixed {
            // residual_strain_scale is KRL as a fitted term
            krl: ext.residual_strain_scale.as_ref().map_or(k.krl, |r| k.krl * r.factor),
            // creep_scale is KCR as a fitted term: it multiplies the factor, not the product
            kcr: ext.creep_scale.as_ref().map_or(k.kcr, |s| k.kcr * s.factor),
            tau: ext
                .relaxation_time
                .as_ref()
                .map_or(m.residual_strain.relaxation_time, |r| r.seconds),
            rupture: options.rupture_strain.or(ext.rupture.as_ref().map(|r| r.strain)),
            reload: ext.reload_stiffening.is_some() || ext.hump_not_repeated.is_some(),
            scales_stiffness: ext.scales_stiffness(),
            // (a validated table has both; NaN, never passed, for one that has not)
            creep_last_time: times.last().copied().unwrap_or(f64::NAN),
            primary_creep_end: times.get(times.len().saturating_sub(2)).copied().unwrap_or(f64::NAN),
        }
    }
}

/// What the ELONGATION section leaves for the rest of the call.
#[derive(Debug, Clone, Copy)]
struct Strains {
    el: f64,
    elo: f64,
    elm: f64,
    elm1: f64,
    elr: f64,
    elot: f64,
    /// L: the length at the residual strain, ft.
    l: f64,
    delo: f64,
    delomax: f64,
    rmaxd2: f64,
}

/// What the SPRING FORCE section leaves.
#[derive(Debug, Clone, Copy)]
struct Spring {
    fs: f64,
    slack_since_peak: bool,
    loading_cycle: u32,
}

impl Model {
    pub fn new(material: Material, sample: Sample, options: Options) -> Model {
        let csr = material.creep.rates.concat();
        let fixed = Fixed::of(&material, &options);
        Model {
            material,
            sample,
            options,
            csr,
            fixed,
        }
    }

    /// The material the model was made with (fixed for its life: [`Fixed`] is resolved from it).
    pub fn material(&self) -> &Material {
        &self.material
    }

    /// The sample the material is cut to.
    pub fn sample(&self) -> &Sample {
        &self.sample
    }

    /// The options the model was made with.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// One call of `SUBROUTINE F(T,Y,P)`: the outputs, and the history as the FORTRAN leaves it.
    /// The listing's sections, in its order: elongation, spring force, damping (the unloading
    /// decrement), total force, creep strain rate.
    pub fn evaluate(&self, h: &History, y: &Inputs, turn: TurnTest) -> (Evaluation, History) {
        let mut warnings = Warnings::default();
        let s = self.elongation(h, y, &mut warnings);
        let spring = self.spring_force(h, &s, &mut warnings);
        let fd = self.damping_force(&s, spring.fs, y, turn);

        // TOTAL FORCE
        let mut ft = spring.fs - fd;
        let mut ruptured = h.ruptured;
        if let Some(limit) = self.fixed.rupture {
            if !ruptured && s.el >= limit {
                ruptured = true;
                warnings.ruptured = true;
            }
        }
        if ruptured {
            ft = 0.0;
        }
        let ftr = ft * self.sample.width;

        let (p3, tf, tt) = self.creep_strain_rate(h, y, ft, ftr);
        let eval = Evaluation {
            el: s.el,
            elo: s.elo,
            elr: s.elr,
            elot: s.elot,
            delo: s.delo,
            fs: spring.fs,
            fd,
            ft,
            ftr,
            creep_rate: p3,
            warnings,
        };
        let next = History {
            elm: s.elm,
            elm1: s.elm1,
            rmaxd2: s.rmaxd2,
            delomax: s.delomax,
            tf,
            tt,
            ftr,
            ruptured,
            slack_since_peak: spring.slack_since_peak,
            loading_cycle: spring.loading_cycle,
        };
        (eval, next)
    }

    /// The creep rate `evaluate(after, y, StrainRateHistory)` gives, where that second call gives
    /// the tension `evaluate(before, y, StrainRateHistory)` gave as `first`, `after` being the
    /// history that first call left at `y.t`; `None` where the tension could differ. The
    /// per-step integrators call the model twice at each accepted point, to commit its history
    /// and for the next step's first stage; where this is `Some`, they keep the first call's
    /// tension with this creep rate instead of the second call. Every history term is unchanged
    /// by its own update applied again (the running maxima and minima, the slack and cycle
    /// flags) except the two that read the loaded time TF: the time off load TS = T - TF, which
    /// the committing call moved by the step if the line was loaded (TS acts only through the
    /// relaxed fraction TSS, which stays 1 once TS has reached the relaxation time; where TSS
    /// differs, so can the tension), and TF itself, which the second call sets to `TF + T - TT`
    /// with TT = T, TF again unless the sum rounds, and which reaches only the creep rate: that
    /// is then evaluated again from the first call's load. Exact: the second call's bits.
    #[inline]
    pub fn repeated_creep_rate(
        &self,
        before: &History,
        first: &Evaluation,
        after: &History,
        y: &Inputs,
    ) -> Option<f64> {
        let t = y.t;
        // a negative guard would let the cycle count rise on the second call
        let cycle_idempotent = self.material.guards.rmaxd2 >= 0.0;
        let repeats = t.is_finite()
            && cycle_idempotent
            && self.relaxed_fraction(t - before.tf).to_bits() == self.relaxed_fraction(t - after.tf).to_bits();
        if !repeats {
            return None;
        }
        // the second call's TF, in the statement order of `creep_strain_rate`
        let tf_again = fsw(first.ftr, after.tf, after.tf, after.tf + t - after.tt);
        if tf_again.to_bits() == after.tf.to_bits() {
            Some(first.creep_rate)
        } else {
            Some(self.creep_strain_rate(after, y, first.ft, first.ftr).0)
        }
    }

    /// TSS: how far the residual strain has relaxed toward its lower bound after a time `ts`
    /// off load, `ts / tau` up to 1.
    #[inline]
    fn relaxed_fraction(&self, ts: f64) -> f64 {
        let tau = self.fixed.tau;
        fsw(ts / tau - 1.0, ts / tau, 1.0, 1.0)
    }

    /// ELONGATION: the strains, the residual strain and the strain rates.
    #[inline]
    fn elongation(&self, h: &History, y: &Inputs, warnings: &mut Warnings) -> Strains {
        let m = &self.material;
        let g = &m.guards;
        let lo = self.sample.length;
        let t = y.t;
        let vx = y.velocity;
        let x = y.length;
        let ec = y.creep_strain;

        let el = fsw(x / lo - 1.0, 0.0, 0.0, x / lo - 1.0);
        let elo = fsw(el - ec, 0.0, 0.0, el - ec);
        let elm = elo.max_f(h.elm);
        let elm1 = fsw(vx, elo.max_f(h.elm1), elo, elo);
        let rs = &m.residual_strain;
        let elrl = add_offset(cubic_through_origin(&rs.upper, elm), rs.offset);
        let elrr = add_offset(cubic_through_origin(&rs.lower, elm), rs.offset);
        let ts = t - h.tf;
        let tss = self.relaxed_fraction(ts);
        let elr = elrl - tss * (elrl - elrr).abs();
        let krl = self.fixed.krl;
        let elr = rlim(krl * elr, 0.0, krl * elr);
        let elot = (elo - elr) * elm / (elm - elr + g.elot);
        let l = lo * (1.0 + elr);
        let elot = rlim(elot, 0.0, elo);
        let delo = vx / lo;
        if delo > m.strain_rate_limit {
            warnings.strain_rate_exceeded = true;
        }
        let delomax = delo.max_f(h.delomax);
        let rmaxd1 = fsw(delo, delo, g.rmaxd1, g.rmaxd1);
        let rmaxd2 = fsw(delo, rmaxd1.min_f(h.rmaxd2), g.rmaxd2, g.rmaxd2);
        Strains {
            el,
            elo,
            elm,
            elm1,
            elr,
            elot,
            l,
            delo,
            delomax,
            rmaxd2,
        }
    }

    /// SPRING FORCE: the loading spline at ELO, or at ELOT on reloading.
    #[inline]
    fn spring_force(&self, h: &History, s: &Strains, warnings: &mut Warnings) -> Spring {
        let ext = &self.material.extensions;
        let (elo, elot, elm, elr) = (s.elo, s.elot, s.elm, s.elr);
        let ex = &self.material.loading;
        let at = ex.locate(elo);
        warnings.elo_out_of_range = !at.in_range;
        let fso = ex.eval_piece(at.piece, elo) - ex.values[0];
        let at = ex.locate(elot);
        warnings.elot_out_of_range = !at.in_range;
        let mut fsr = ex.eval_piece(at.piece, elot) - ex.values[0];
        // Extensions of repeated loading (the listing's model when both are absent).
        let slack_since_peak = if elo >= elm {
            false
        } else {
            h.slack_since_peak || (elo <= elr && elm > 0.0)
        };
        if self.fixed.reload {
            fsr = self.reload_extension(elot, elm, slack_since_peak, fsr);
        }
        let fsol = rlim(fso, 0.0, fso);
        let fsrl = rlim(fsr, 0.0, fsr);
        let fs2 = fsw(elo - elm, fsrl, fsol, fsol);
        let fs1 = fsw(elo - elr, 0.0, 0.0, fs2);
        let new_cycle = s.delo > 0.0 && (h.rmaxd2 < 0.0 || h.loading_cycle == 0);
        let loading_cycle = h.loading_cycle + new_cycle as u32;
        let fs = if self.fixed.scales_stiffness {
            fs1 * ext.stiffness_factor(s.delomax, self.options.temperature_degf, loading_cycle)
        } else {
            fs1
        };
        Spring {
            fs,
            slack_since_peak,
            loading_cycle,
        }
    }

    /// The unloading decrement FD: the unloading spline at ELS, scaled by the ratio, the damping
    /// law and the strain-rate history; applied only while the line shortens.
    #[inline]
    fn damping_force(&self, s: &Strains, fs: f64, y: &Inputs, turn: TurnTest) -> f64 {
        let m = &self.material;
        let g = &m.guards;
        let k = &m.factors;
        let ext = &m.extensions;
        // FD1 and FD2 (below) are zero unless the line shortens (VX < 0) while longer than L, and
        // FD is then FD2 under either turn test: the decrement is not evaluated there (exact)
        if !(y.velocity < 0.0 && s.l - y.length < 0.0) {
            return 0.0;
        }
        let (elm, elm1, elr, delomax) = (s.elm, s.elm1, s.elr, s.delomax);
        // ELS, the normalized strain of the unloading curve, belongs to the ELONGATION section
        // of the listing but only this decrement reads it
        let els = (elm1 - s.elo) / (elm1 - elr + g.els);
        let els = fsw(els - 1.0, els, els, 1.0);
        let els = fsw(els, 0.0, 0.0, els);
        let rc = &m.ratio;
        let ratio = cubic_through_origin(rc, elm1);
        let dp = &m.unloading;
        let fd4 = dp.eval_piece(dp.locate(els).piece, els);
        let vsfd = m.damping.vsfd(elm, delomax);
        let mut fd3 = fd4 * ratio * k.kdp * vsfd * (elm1 - elr) / (elm - elr + g.fd3);
        if let Some(d) = &ext.damping_scale {
            fd3 *= d.factor;
        }
        let fd3 = fsw(fd3, 0.0, 0.0, fd3);
        let fd3 = fsw(fd3 - fs, fd3, fd3, fs);
        // FD1 = FSW(VX, FD3, 0, 0) and FD2 = FSW(L-X, FD1, 0, 0) are FD3 past the guard above
        let fd2 = fd3;
        let rate_ratio = s.delo / s.rmaxd2;
        // FD2 is zero unless the line shortens below L; the rate ratio is finite and not negative
        // there, so the product is FD2 itself (its sign of zero included) and the power is skipped
        let shrinking = if fd2 == 0.0 {
            fd2
        } else if m.unloading_rate_exponent == 1.0 {
            rate_ratio * fd2 // the fill listing has no power at all
        } else {
            rate_ratio.powf(m.unloading_rate_exponent) * fd2
        };
        match turn {
            TurnTest::RelativeAcceleration(a) => fsw(a, fd2, fd2, shrinking),
            TurnTest::StrainRateHistory => shrinking,
        }
    }

    /// FIND CURRENT CREEP STRAIN RATE: `P(3)`, and the history's TF and TT.
    #[inline]
    fn creep_strain_rate(&self, h: &History, y: &Inputs, ft: f64, ftr: f64) -> (f64, f64, f64) {
        let m = &self.material;
        let ext = &m.extensions;
        let t = y.t;
        let tn = t;
        let tf = fsw(ftr, h.tf, h.tf, h.tf + tn - h.tt);
        let tt = t;
        let c = &m.creep;
        let last_time = self.fixed.creep_last_time;
        let mut dec = 0.0;
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        // the listing's `IF(TF.GT.TC(6)) GO TO 3`, NaN included
        // the table is not read where the next test zeroes it anyway (no load): exact, and a tenth
        // of a drop test's time
        if !(tf > last_time) && !(ft <= 0.0) {
            dec = self.creep_rate_table(tf, ft);
        }
        if ft <= 0.0 {
            dec = 0.0;
        }
        if tf > last_time {
            dec = 0.0;
        }
        let kcr = self.fixed.kcr;
        let mut p3 = if c.rate_factor == 1.0 {
            dec * kcr
        } else {
            dec * kcr * c.rate_factor
        };
        if let Some(p) = &ext.primary_creep_scale {
            // primary creep: until TC(5), where the report's table turns secondary (1.8 s)
            if tf < self.fixed.primary_creep_end {
                p3 *= p.factor;
            }
        }
        if let Some(tc) = &ext.tertiary_creep {
            p3 *= 1.0 + (y.creep_strain.max(0.0) / tc.onset_strain).powi(3);
        }
        (p3, tf, tt)
    }

    /// Repeated-loading load under the reload extensions, from the listing's `FSR`.
    fn reload_extension(&self, elot: f64, elm: f64, slack_since_peak: bool, fsr: f64) -> f64 {
        let ext = &self.material.extensions;
        let ex = &self.material.loading;
        if elm <= 0.0 {
            return fsr;
        }
        let mut fsr = fsr;
        if let (Some(r), true) = (&ext.reload_stiffening, slack_since_peak) {
            let e = elm * (elot / elm).clamp(0.0, 1.0).powf(r.exponent);
            fsr = ex.eval_piece(ex.locate(e).piece, e) - ex.values[0];
        }
        if let Some(hb) = &ext.hump_not_repeated {
            let at_vertex = ex.eval_piece(ex.locate(elm).piece, elm) - ex.values[0];
            fsr = (1.0 - hb.blend) * fsr + hb.blend * at_vertex * (elot / elm).clamp(0.0, 1.0);
        }
        fsr
    }

    /// `CALL TBL2(TC,FC,CSR,NY,NX,NDX,TF,FT,DEC,IER)`; a degenerate table cannot pass validation.
    fn creep_rate_table(&self, tf: f64, ft: f64) -> f64 {
        let c = &self.material.creep;
        tbl2(&c.times, &c.loads, &self.csr, c.times.len(), tf, ft)
            .0
            .unwrap_or(0.0)
    }
}

/// `+ .0018` in the cord listing; the fabric listings add nothing (so not even `+ 0.0`).
#[inline]
fn add_offset(v: f64, offset: f64) -> f64 {
    if offset == 0.0 { v } else { v + offset }
}

/// FORTRAN AMAX1/AMIN1 on the listing's argument order (not `f64::max`, which ignores NaN).
trait FortranMinMax {
    fn max_f(self, other: f64) -> f64;
    fn min_f(self, other: f64) -> f64;
}

impl FortranMinMax for f64 {
    #[inline]
    fn max_f(self, other: f64) -> f64 {
        if self > other { self } else { other }
    }
    #[inline]
    fn min_f(self, other: f64) -> f64 {
        if self < other { self } else { other }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inputs at time t, velocity v (ft/s) and length x (ft), no creep strain.
    fn at(t: f64, v: f64, x: f64) -> Inputs {
        Inputs {
            t,
            velocity: v,
            length: x,
            creep_strain: 0.0,
        }
    }

    fn cord() -> Model {
        Model::new(
            Material::builtin("cord").unwrap(),
            Sample {
                length: 3.0,
                width: 1.0,
            },
            Options::default(),
        )
    }

    #[test]
    fn initial_loading_follows_the_loading_spline_at_its_knots() {
        let m = cord();
        let ex = m.material.loading.clone();
        for i in 1..5 {
            // Loading (VX > 0) to strain EXA(I) for the first time: FT = EXO(I) - EXO(1), FD = 0.
            let x = 3.0 * (1.0 + ex.knots[i]);
            let (e, _) = m.evaluate(&History::initial(0.0), &at(0.0, 1.0, x), TurnTest::StrainRateHistory);
            assert_eq!(e.fd, 0.0);
            // x/LO - 1 lands within rounding of the knot, on either side: within the join tolerance.
            assert!(
                (e.ft - (ex.values[i] - ex.values[0])).abs() < 2e-4 * ex.values[5],
                "knot {i}: {} vs {}",
                e.ft,
                ex.values[i]
            );
        }
    }

    #[test]
    fn slack_line_carries_no_load_and_creep_rate_follows_the_table() {
        let m = cord();
        // Shorter than its unstressed length: no strain, no load.
        let (e, _) = m.evaluate(&History::initial(0.0), &at(0.0, 1.0, 2.9), TurnTest::StrainRateHistory);
        assert_eq!((e.el, e.ft, e.creep_rate), (0.0, 0.0, 0.0));
        // Under load at TF = 0: CSR(1, load) interpolated linearly in load up to FC(2) = 80 lb,
        // times KCR*1.8 (cord). Find a strain where FS is about 40 lb: halfway up the table.
        let x = 3.0 * (1.0 + 0.05);
        let (e, h) = m.evaluate(&History::initial(0.0), &at(0.0, 1.0, x), TurnTest::StrainRateHistory);
        let expected = 0.06779 * e.ft / 80.0 * 1.8;
        assert!(
            (e.creep_rate - expected).abs() < 1e-12,
            "{} vs {}",
            e.creep_rate,
            expected
        );
        // TF grows only while loaded: 0.1 s later under load it has grown by 0.1 s.
        let (_, h2) = m.evaluate(&h, &at(0.1, 1.0, x), TurnTest::StrainRateHistory);
        assert!((h2.tf - 0.1).abs() < 1e-15);
        let (_, h3) = m.evaluate(&h2, &at(0.3, -1.0, 2.9), TurnTest::StrainRateHistory);
        assert_eq!(h3.tf, h2.tf, "no load, no time under load");
    }

    #[test]
    fn unloading_subtracts_fd_and_reloading_uses_elot() {
        let m = cord();
        let lo = 3.0;
        let load = |h: &History, t: f64, v: f64, strain: f64| {
            m.evaluate(
                h,
                &Inputs {
                    t,
                    velocity: v,
                    length: lo * (1.0 + strain),
                    creep_strain: 0.0,
                },
                TurnTest::StrainRateHistory,
            )
        };
        let (up, h) = load(&History::initial(0.0), 0.0, 5.0, 0.15);
        let (down, h) = load(&h, 0.01, -5.0, 0.14);
        assert!(down.fd > 0.0, "unloading decrement present");
        assert!(down.ft < down.fs && down.ft < up.ft);
        // Reloading below the previous maximum: FS from the transformed strain ELOT < ELO.
        let (re, _) = load(&h, 0.02, 5.0, 0.14);
        assert!(re.elot < re.elo && re.fd == 0.0);
        assert!(re.fs < up.fs);
    }

    #[test]
    fn rupture_is_opt_in_and_latches() {
        let m = cord();
        let x = 3.0 * 1.2;
        let i = at(0.0, 1.0, x);
        let (e, _) = m.evaluate(&History::initial(0.0), &i, TurnTest::StrainRateHistory);
        assert!(e.ft > 0.0 && !e.warnings.ruptured);
        let options = Options {
            rupture_strain: Some(0.19),
            ..Options::default()
        };
        let m = Model::new(m.material.clone(), m.sample, options);
        let (e, h) = m.evaluate(&History::initial(0.0), &i, TurnTest::StrainRateHistory);
        assert!(e.ft == 0.0 && e.warnings.ruptured && h.ruptured);
        let (e, _) = m.evaluate(
            &h,
            &Inputs {
                length: 3.0 * 1.1,
                t: 0.01,
                ..i
            },
            TurnTest::StrainRateHistory,
        );
        assert_eq!(e.ft, 0.0, "a broken line stays broken");
    }
}
