//! The parachute's equations of motion, SI: canopy and payload as two bodies on one axis, joined
//! by N suspension lines whose tensions come from outside (in the system, one NylonLine FMU per
//! line). No FMI code lives here; this is the physics of `Parachute.fmu`.
//!
//! **Axis and state.** The axis runs along the flight path, positive in the direction of travel
//! (gravity acts along +axis in a vertical descent). The state is the time since line stretch
//! and the canopy's and the payload's positions and velocities; the payload is ahead of the
//! canopy by the axial separation `d = x_p - x_c`.
//!
//! **Geometry: a fixed skirt radius.** The lines run from the canopy's skirt, a circle of radius
//! `R = L sin(theta)` (`L` the lines' length at line stretch, `theta` the cone half-angle then),
//! to the confluence point on the payload: each line is `l = sqrt(d^2 + R^2)` long, lengthens at
//! `w = (d/l)(v_p - v_c)` and pulls the bodies together with the axial force
//! `F = (d/l) sum(T_i)`. At line stretch `l = L` and `d/l = cos(theta)`; for `theta = 0`,
//! `l = d` and `F = sum(T_i)`. A fixed *angle* instead (`l = d/cos(theta)`,
//! `w = (v_p - v_c)/cos(theta)`, with `F = cos(theta) sum(T_i)`) would let the lines take up the
//! power `sum(T_i) w = sum(T_i) (v_p - v_c)/cos(theta)` while the bodies give up only
//! `F (v_p - v_c) = cos(theta) sum(T_i) (v_p - v_c)`: energy from nowhere for `theta > 0`, and an
//! axial stiffness `N k` instead of the `N k cos^2(theta)` of a spring at an angle. With the fixed
//! radius `sum(T_i) w = F (v_p - v_c)` exactly.
//!
//! **Forces.** `m_c a_c = m_c g - D_c + F`, `m_p a_p = m_p g - D_p - F`, each through
//! [`hanging_acceleration`], the drop test's law. The canopy's drag
//! `D_c = rho/2 (C_D S)(t) v_c |v_c|` grows from the drag area at line stretch to `C_D0 S0` over
//! Knacke's filling time `t_f = n D0 / V0` ([`ParachuteParams::drag_area`]); the payload's is
//! `rho/2 (C_D S)_p v_p |v_p|`. Added (apparent) air mass is left out: `m_c` is the canopy's
//! material mass only, so the opening shock of a real canopy, whose enclosed and entrained air
//! adds mass that grows with inflation, is underestimated.
//!
//! **Rig mode.** The canopy is held still at 0 and the drags are off: the payload hanging on N
//! lines from a fixed point is MADLOT's sled, the same equation ([`crate::sim::droptest`]).
//!
//! **Stepping.** [`Parachute::do_step`] extends each line's tension along the straight line
//! through the last step's value and this one's (`extrapolate_tensions`, the default; clamped at
//! zero; the first step holds), or holds the given tensions over the step. A
//! communication step is cut into `ceil(h / MAX_SUBSTEP)` equal classical RK4 sub-steps
//! ([`Line::substeps`], the line's own rule, [`MAX_SUBSTEP`](crate::sim::line::MAX_SUBSTEP)).
//! The hold delays the tensions by half a step on average, which feeds energy into the
//! oscillation of the lines; the extrapolation is second order. Measured in
//! tests/model/parachute.rs against ideal springs and against the drop test: at a 0.1 ms step
//! the held rig parts from MADLOT by 1.7 % of the peak load, the extrapolated one by 0.009 %
//! (allowing the model's jump where the sled turns to move by one step: the line's tension,
//! evaluated at the end of its step with the velocity of the step's start, shows the unloading
//! decrement one point late).
//!
//! **State bytes** ([`Parachute::to_bytes`]): magic `MDLTPARA`, version 1, the parameters, the
//! state, the last step's tensions and size, in the little-endian layout of the line's
//! [`Writer`], with its checksum.

use crate::core::units::M_PER_FT;
use crate::sim::body::hanging_acceleration;
use crate::sim::line::{Line, Reader, StateError, Writer};
use crate::sim::rk4;
use std::f64::consts::{FRAC_PI_2, PI};

/// Magic at the start of a serialized parachute.
pub const PARACHUTE_MAGIC: &[u8; 8] = b"MDLTPARA";
/// Version of the serialized layout.
pub const PARACHUTE_VERSION: u16 = 1;

/// Parameters of the parachute, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParachuteParams {
    /// Number of suspension lines N (>= 1), each a separate tension input.
    pub lines: usize,
    /// Canopy mass m_c, kg (> 0).
    pub canopy_mass: f64,
    /// Payload mass m_p, kg (> 0).
    pub payload_mass: f64,
    /// Nominal diameter D0, m (> 0): `S0 = pi D0^2 / 4`.
    pub nominal_diameter: f64,
    /// Drag coefficient C_D0 on S0 of the open canopy (>= 0).
    pub drag_coefficient: f64,
    /// Drag area (C_D S)_s of the canopy at line stretch, m^2 (>= 0).
    pub snatch_drag_area: f64,
    /// Knacke's filling constant n (> 0): `t_f = n D0 / V0`.
    pub filling_constant: f64,
    /// Filling exponent j (> 0) of the drag area's growth `(t/t_f)^j`.
    pub filling_exponent: f64,
    /// Payload drag area (C_D S)_p, m^2 (>= 0).
    pub payload_drag_area: f64,
    /// Cone half-angle theta of the lines at line stretch, rad (0 <= theta < pi/2).
    pub cone_angle: f64,
    /// Geometric length L of the lines at line stretch, m (> 0).
    pub line_length: f64,
    /// Payload velocity V0 at line stretch, m/s (finite; > 0 unless `rig`, since t_f needs it).
    pub initial_velocity: f64,
    /// How much faster the payload moves than the canopy at line stretch, m/s (finite).
    pub snatch_velocity: f64,
    /// Air density rho, kg/m^3 (>= 0).
    pub air_density: f64,
    /// Gravity along the axis, m/s^2 (finite).
    pub gravity: f64,
    /// Canopy held still, drags off: the drop-test rig.
    pub rig: bool,
    /// Extrapolate each line's tension linearly over a step from the last step's value.
    pub extrapolate_tensions: bool,
}

impl Default for ParachuteParams {
    /// A 28 ft flat circular canopy with a 100 kg payload opening at 60 m/s near sea level:
    /// - `C_D0 = 0.75`: Knacke, *Parachute Recovery Systems Design Manual* (1992), table of
    ///   canopy types, flat circular 0.75 to 0.80;
    /// - `n = 8`: of the order Knacke gives for solid flat circular canopies (the brief's value,
    ///   not checked here against his table); `j = 2`: an assumption (drag area growing with the
    ///   square of time, a common choice for solid canopies);
    /// - canopy 12 kg (of the order of a 28 ft personnel canopy), lines 22 ft (6.71 m) at a cone
    ///   half-angle of 20 deg: assumptions of that size class;
    /// - 8 lines, although such a canopy has 28: fewer line instances in a co-simulation; each
    ///   model line then stands for 3.5 real ones, which its material's stiffness must reflect;
    /// - drag areas: 0.5 m^2 for the payload (a person or a small store) and 0.5 m^2 for the
    ///   canopy at line stretch (still in its bag or just out of it); snatch velocity 5 m/s:
    ///   assumptions, the relative velocity a deployment leaves is not known here.
    fn default() -> Self {
        ParachuteParams {
            lines: 8,
            canopy_mass: 12.0,
            payload_mass: 100.0,
            nominal_diameter: 28.0 * M_PER_FT,
            drag_coefficient: 0.75,
            snatch_drag_area: 0.5,
            filling_constant: 8.0,
            filling_exponent: 2.0,
            payload_drag_area: 0.5,
            cone_angle: 20f64.to_radians(),
            line_length: 22.0 * M_PER_FT,
            initial_velocity: 60.0,
            snatch_velocity: 5.0,
            air_density: 1.225,
            gravity: 9.80665,
            rig: false,
            extrapolate_tensions: true,
        }
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ParachuteError {
    #[error("parameter {name} must be {rule}, found {value}")]
    Parameter {
        name: &'static str,
        rule: &'static str,
        value: f64,
    },
    #[error("expected {expected} tensions (one per line), found {found}")]
    TensionCount { expected: usize, found: usize },
    #[error("tension of line {index} must be a finite, non-negative force in N, found {value}")]
    Tension { index: usize, value: f64 },
    #[error("step size must be a positive finite number of seconds, found {0}")]
    StepSize(f64),
    #[error("the step of {h} s from t = {t} s gave a non-finite state or output; the state is unchanged")]
    NotFinite { t: f64, h: f64 },
}

fn require(ok: bool, name: &'static str, rule: &'static str, value: f64) -> Result<(), ParachuteError> {
    if ok {
        Ok(())
    } else {
        Err(ParachuteError::Parameter { name, rule, value })
    }
}

impl ParachuteParams {
    /// Every parameter's rule; the error names the first parameter that breaks its rule.
    pub fn validate(&self) -> Result<(), ParachuteError> {
        let positive = "a positive finite number";
        let non_negative = "a finite number >= 0";
        require(self.lines >= 1, "lines", "at least 1", self.lines as f64)?;
        for (name, v) in [
            ("canopy_mass", self.canopy_mass),
            ("payload_mass", self.payload_mass),
            ("nominal_diameter", self.nominal_diameter),
            ("filling_constant", self.filling_constant),
            ("filling_exponent", self.filling_exponent),
            ("line_length", self.line_length),
        ] {
            require(v.is_finite() && v > 0.0, name, positive, v)?;
        }
        for (name, v) in [
            ("drag_coefficient", self.drag_coefficient),
            ("snatch_drag_area", self.snatch_drag_area),
            ("payload_drag_area", self.payload_drag_area),
            ("air_density", self.air_density),
        ] {
            require(v.is_finite() && v >= 0.0, name, non_negative, v)?;
        }
        let theta = self.cone_angle;
        require(
            theta.is_finite() && (0.0..FRAC_PI_2).contains(&theta),
            "cone_angle",
            "in [0, pi/2) rad",
            theta,
        )?;
        let v0 = self.initial_velocity;
        if self.rig {
            require(v0.is_finite(), "initial_velocity", "finite", v0)?;
        } else {
            // the filling time n D0 / V0 needs a positive V0
            require(v0.is_finite() && v0 > 0.0, "initial_velocity", positive, v0)?;
        }
        require(
            self.snatch_velocity.is_finite(),
            "snatch_velocity",
            "finite",
            self.snatch_velocity,
        )?;
        require(self.gravity.is_finite(), "gravity", "finite", self.gravity)
    }

    /// Knacke's filling time `t_f = n D0 / V0`, s.
    pub fn filling_time(&self) -> f64 {
        self.filling_constant * self.nominal_diameter / self.initial_velocity
    }

    /// The canopy's drag area at `t` s after line stretch, m^2:
    /// `CdS_s + (C_D0 S0 - CdS_s) min(1, t/t_f)^j`, exactly `C_D0 S0` from `t_f` on.
    pub fn drag_area(&self, t: f64) -> f64 {
        let s0 = PI * self.nominal_diameter * self.nominal_diameter / 4.0;
        let open = self.drag_coefficient * s0;
        // clamped below too: in the rig V0 may be 0 or negative (t_f infinite or negative)
        let fraction = (t / self.filling_time()).clamp(0.0, 1.0);
        if fraction >= 1.0 {
            return open;
        }
        self.snatch_drag_area + (open - self.snatch_drag_area) * fraction.powf(self.filling_exponent)
    }

    /// The skirt radius `R = L sin(theta)`, m, fixed for the whole opening.
    pub fn skirt_radius(&self) -> f64 {
        self.line_length * self.cone_angle.sin()
    }

    /// The line length `l` and the cosine `d/l` of the lines' angle to the axis at separation `d`.
    pub fn geometry(&self, d: f64) -> (f64, f64) {
        let r = self.skirt_radius();
        let l = (d * d + r * r).sqrt();
        // both ends at one point: no direction; the line is slack there anyway
        let cos = if l > 0.0 { d / l } else { 1.0 };
        (l, cos)
    }

    /// `[dx_c, dv_c, dx_p, dv_p]/dt` at time `t` since line stretch, for the lines' tension sum.
    fn derivatives(&self, t: f64, [xc, vc, xp, vp]: [f64; 4], tension_sum: f64) -> [f64; 4] {
        let f = self.geometry(xp - xc).1 * tension_sum;
        if self.rig {
            return [0.0, 0.0, vp, hanging_acceleration(self.gravity, f, self.payload_mass)];
        }
        let q = 0.5 * self.air_density;
        let canopy_drag = q * self.drag_area(t) * vc * vc.abs();
        let payload_drag = q * self.payload_drag_area * vp * vp.abs();
        [
            vc,
            hanging_acceleration(self.gravity, canopy_drag - f, self.canopy_mass),
            vp,
            hanging_acceleration(self.gravity, payload_drag + f, self.payload_mass),
        ]
    }
}

/// The dynamic state (plain data), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParachuteState {
    /// Time since line stretch, s.
    pub t: f64,
    pub canopy_position: f64,
    pub canopy_velocity: f64,
    pub payload_position: f64,
    pub payload_velocity: f64,
}

impl ParachuteState {
    fn vector(&self) -> [f64; 4] {
        [
            self.canopy_position,
            self.canopy_velocity,
            self.payload_position,
            self.payload_velocity,
        ]
    }
}

/// What the parachute reports, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Length of each line, m (the lines' `length` input).
    pub line_length: f64,
    /// Rate of lengthening of each line, m/s (the lines' `relativeVelocity` input).
    pub line_velocity: f64,
    pub canopy_position: f64,
    pub canopy_velocity: f64,
    pub payload_position: f64,
    pub payload_velocity: f64,
    /// Axial force of the lines from the tensions of the last step, N.
    pub axial_force: f64,
    /// The canopy's drag area at the current time, m^2 (the formula; the rig applies no drag).
    pub canopy_drag_area: f64,
    /// The payload's deceleration with the last tensions, m/s^2 (positive when slowing down).
    pub payload_deceleration: f64,
    /// `rho/2 v_p^2`, Pa.
    pub dynamic_pressure: f64,
}

impl Outputs {
    pub fn all_finite(&self) -> bool {
        [
            self.line_length,
            self.line_velocity,
            self.canopy_position,
            self.canopy_velocity,
            self.payload_position,
            self.payload_velocity,
            self.axial_force,
            self.canopy_drag_area,
            self.payload_deceleration,
            self.dynamic_pressure,
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

/// The parachute: its parameters, its state and the tensions it was last stepped with.
#[derive(Debug, Clone, PartialEq)]
pub struct Parachute {
    params: ParachuteParams,
    state: ParachuteState,
    tensions: Vec<f64>,
    /// The size of the last step (none before the first): the extrapolation's slope is the
    /// change of the tensions from the last step's to this one's over it.
    last_step: Option<f64>,
}

impl Parachute {
    /// The parachute at line stretch, all lines slack (tensions 0): canopy at 0, payload at
    /// `L cos(theta)` moving at V0, canopy at `V0 - snatch_velocity` (held at rest in the rig).
    pub fn new(params: ParachuteParams) -> Result<Parachute, ParachuteError> {
        params.validate()?;
        let v0 = params.initial_velocity;
        let state = ParachuteState {
            t: 0.0,
            canopy_position: 0.0,
            canopy_velocity: if params.rig { 0.0 } else { v0 - params.snatch_velocity },
            payload_position: params.line_length * params.cone_angle.cos(),
            payload_velocity: v0,
        };
        Ok(Parachute {
            params,
            state,
            tensions: vec![0.0; params.lines],
            last_step: None,
        })
    }

    pub fn params(&self) -> &ParachuteParams {
        &self.params
    }

    pub fn state(&self) -> &ParachuteState {
        &self.state
    }

    /// The tensions of the last step, N (zeros before the first).
    pub fn tensions(&self) -> &[f64] {
        &self.tensions
    }

    /// Knacke's filling time, s.
    pub fn filling_time(&self) -> f64 {
        self.params.filling_time()
    }

    /// The canopy's drag area `t` s after line stretch, m^2.
    pub fn drag_area(&self, t: f64) -> f64 {
        self.params.drag_area(t)
    }

    /// `m_c v_c + m_p v_p`, kg m/s.
    pub fn momentum(&self) -> f64 {
        self.params.canopy_mass * self.state.canopy_velocity + self.params.payload_mass * self.state.payload_velocity
    }

    fn check_tensions(&self, tensions: &[f64]) -> Result<(), ParachuteError> {
        if tensions.len() != self.params.lines {
            return Err(ParachuteError::TensionCount {
                expected: self.params.lines,
                found: tensions.len(),
            });
        }
        match tensions.iter().position(|t| !(t.is_finite() && *t >= 0.0)) {
            Some(index) => Err(ParachuteError::Tension {
                index,
                value: tensions[index],
            }),
            None => Ok(()),
        }
    }

    /// Advance by `h` s with the lines' `tensions` (N, one per line) at the step's start. A step
    /// that is refused (tensions, `h`) or whose result is not finite leaves the parachute as it
    /// was and returns `Err`.
    pub fn do_step(&mut self, tensions: &[f64], h: f64) -> Result<(), ParachuteError> {
        self.check_tensions(tensions)?;
        if !(h.is_finite() && h > 0.0) {
            return Err(ParachuteError::StepSize(h));
        }
        // each line's tension slope from the last step's start to this one's, when extrapolating
        let slopes: Option<Vec<f64>> = match self.last_step {
            Some(last) if self.params.extrapolate_tensions => Some(
                tensions
                    .iter()
                    .zip(&self.tensions)
                    .map(|(&a, &b)| (a - b) / last)
                    .collect(),
            ),
            _ => None,
        };
        let held: f64 = tensions.iter().sum();
        let tension_sum = |tau: f64| match &slopes {
            None => held,
            Some(s) => tensions.iter().zip(s).map(|(&a, &k)| (a + k * tau).max(0.0)).sum(),
        };
        let n = Line::substeps(h);
        let dt = h / n as f64;
        let t0 = self.state.t;
        let p = &self.params;
        let mut y = self.state.vector();
        for i in 0..n {
            let tau = i as f64 * dt;
            let tau1 = if i + 1 == n { h } else { (i + 1) as f64 * dt };
            y = rk4::rk4(tau, y, tau1 - tau, |tau, y| {
                p.derivatives(t0 + tau, y, tension_sum(tau))
            });
        }
        if !y.iter().all(|v| v.is_finite()) {
            return Err(ParachuteError::NotFinite { t: t0, h });
        }
        let [canopy_position, canopy_velocity, payload_position, payload_velocity] = y;
        let next = ParachuteState {
            t: t0 + h,
            canopy_position,
            canopy_velocity,
            payload_position,
            payload_velocity,
        };
        // a finite state can still give outputs that overflow (found by fuzzing: a payload at
        // 1e261 m/s, whose drag and dynamic pressure are infinite): refused the same way
        if !self.outputs_of(&next, tensions).all_finite() {
            return Err(ParachuteError::NotFinite { t: t0, h });
        }
        self.state = next;
        self.tensions.copy_from_slice(tensions);
        self.last_step = Some(h);
        Ok(())
    }

    pub fn outputs(&self) -> Outputs {
        self.outputs_of(&self.state, &self.tensions)
    }

    /// The outputs at state `s` with the lines' `tensions`.
    fn outputs_of(&self, s: &ParachuteState, tensions: &[f64]) -> Outputs {
        let p = &self.params;
        let (l, cos) = p.geometry(s.payload_position - s.canopy_position);
        let sum: f64 = tensions.iter().sum();
        let a_p = p.derivatives(s.t, s.vector(), sum)[3];
        Outputs {
            line_length: l,
            line_velocity: cos * (s.payload_velocity - s.canopy_velocity),
            canopy_position: s.canopy_position,
            canopy_velocity: s.canopy_velocity,
            payload_position: s.payload_position,
            payload_velocity: s.payload_velocity,
            axial_force: cos * sum,
            canopy_drag_area: p.drag_area(s.t),
            payload_deceleration: -a_p,
            dynamic_pressure: 0.5 * p.air_density * s.payload_velocity * s.payload_velocity,
        }
    }

    /// The versioned, pointer-free byte form: parameters, state, last tensions and step.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(PARACHUTE_MAGIC, PARACHUTE_VERSION);
        let p = &self.params;
        w.bytes(&(p.lines as u64).to_le_bytes());
        for v in param_values(p) {
            w.f64(v);
        }
        w.u8(p.rig as u8);
        w.u8(p.extrapolate_tensions as u8);
        for v in [self.state.t].into_iter().chain(self.state.vector()) {
            w.f64(v);
        }
        for &t in &self.tensions {
            w.f64(t);
        }
        w.u8(self.last_step.is_some() as u8);
        w.f64(self.last_step.unwrap_or(0.0));
        w.finish()
    }

    /// Restore a parachute written by [`Parachute::to_bytes`].
    pub fn from_bytes(data: &[u8]) -> Result<Parachute, StateError> {
        let mut r = Reader::new(data, PARACHUTE_MAGIC, PARACHUTE_VERSION)?;
        let lines: [u8; 8] = r
            .bytes()?
            .try_into()
            .map_err(|_| StateError::Malformed("line count".into()))?;
        let lines = usize::try_from(u64::from_le_bytes(lines))
            .map_err(|_| StateError::Malformed("line count too large".into()))?;
        let mut v = [0.0; 14];
        for x in &mut v {
            *x = r.f64()?;
        }
        let params = params_from(lines, v, r.bool()?, r.bool()?);
        params.validate().map_err(|e| StateError::Malformed(e.to_string()))?;
        let state = ParachuteState {
            t: r.f64()?,
            canopy_position: r.f64()?,
            canopy_velocity: r.f64()?,
            payload_position: r.f64()?,
            payload_velocity: r.f64()?,
        };
        let tensions = read_f64s(&mut r, lines)?;
        let has_last = r.bool()?;
        let last_step = has_last.then_some(r.f64()?);
        if last_step.is_some_and(|h| !(h.is_finite() && h > 0.0)) {
            return Err(StateError::Malformed("last step size".into()));
        }
        if tensions.iter().any(|t| !(t.is_finite() && *t >= 0.0)) {
            return Err(StateError::Malformed("tensions".into()));
        }
        r.end()?;
        let p = Parachute {
            params,
            state,
            tensions,
            last_step,
        };
        // what a step refuses, a restored state may not bring in either
        if !(p.state.t.is_finite() && p.outputs().all_finite()) {
            return Err(StateError::Malformed("state or outputs not finite".into()));
        }
        Ok(p)
    }
}

fn read_f64s(r: &mut Reader, n: usize) -> Result<Vec<f64>, StateError> {
    (0..n).map(|_| r.f64()).collect()
}

/// The real-valued parameters in their serialized order.
fn param_values(p: &ParachuteParams) -> [f64; 14] {
    [
        p.canopy_mass,
        p.payload_mass,
        p.nominal_diameter,
        p.drag_coefficient,
        p.snatch_drag_area,
        p.filling_constant,
        p.filling_exponent,
        p.payload_drag_area,
        p.cone_angle,
        p.line_length,
        p.initial_velocity,
        p.snatch_velocity,
        p.air_density,
        p.gravity,
    ]
}

/// The inverse of [`param_values`].
fn params_from(lines: usize, v: [f64; 14], rig: bool, extrapolate_tensions: bool) -> ParachuteParams {
    ParachuteParams {
        lines,
        canopy_mass: v[0],
        payload_mass: v[1],
        nominal_diameter: v[2],
        drag_coefficient: v[3],
        snatch_drag_area: v[4],
        filling_constant: v[5],
        filling_exponent: v[6],
        payload_drag_area: v[7],
        cone_angle: v[8],
        line_length: v[9],
        initial_velocity: v[10],
        snatch_velocity: v[11],
        air_density: v[12],
        gravity: v[13],
        rig,
        extrapolate_tensions,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_at_line_stretch_is_the_cone() {
        let p = ParachuteParams::default();
        let (l, cos) = p.geometry(p.line_length * p.cone_angle.cos());
        assert!((l / p.line_length - 1.0).abs() < 1e-15);
        assert!((cos - p.cone_angle.cos()).abs() < 1e-15);
        // on the axis the length is the separation itself, to the bit
        let axial = ParachuteParams { cone_angle: 0.0, ..p };
        assert_eq!(axial.geometry(3.7), (3.7, 1.0));
    }

    #[test]
    fn the_lines_take_up_the_power_the_bodies_give_up() {
        // w = dl/dt: compare with a central difference of l along a separation moving at 1 m/s
        let p = ParachuteParams::default();
        let (d, e) = (6.5, 1e-6);
        let dl = (p.geometry(d + e).0 - p.geometry(d - e).0) / (2.0 * e);
        assert!((dl - p.geometry(d).1).abs() < 1e-8, "{dl}");
    }

    #[test]
    fn a_restored_state_must_be_finite_and_give_finite_outputs() {
        let c = Parachute::new(ParachuteParams::default()).unwrap();
        assert_eq!(Parachute::from_bytes(&c.to_bytes()).as_ref(), Ok(&c));
        for (what, v) in [("NaN", f64::NAN), ("overflowing", 1e200)] {
            let mut bad = c.clone();
            // 1e200 m/s is finite, its dynamic pressure is not
            bad.state.payload_velocity = v;
            assert!(
                matches!(Parachute::from_bytes(&bad.to_bytes()), Err(StateError::Malformed(_))),
                "{what} payload velocity restored"
            );
        }
    }

    #[test]
    fn refused_steps_leave_the_state() {
        let mut c = Parachute::new(ParachuteParams::default()).unwrap();
        let before = c.clone();
        let n = c.params().lines;
        assert_eq!(
            c.do_step(&vec![1.0; n - 1], 1e-3),
            Err(ParachuteError::TensionCount {
                expected: n,
                found: n - 1
            })
        );
        let mut bad = vec![1.0; n];
        bad[3] = -2.0;
        assert!(matches!(
            c.do_step(&bad, 1e-3),
            Err(ParachuteError::Tension { index: 3, .. })
        ));
        bad[3] = f64::NAN;
        assert!(matches!(
            c.do_step(&bad, 1e-3),
            Err(ParachuteError::Tension { index: 3, .. })
        ));
        assert_eq!(c.do_step(&vec![1.0; n], 0.0), Err(ParachuteError::StepSize(0.0)));
        assert_eq!(
            c.do_step(&[f64::MAX; 8], 1e-3),
            Err(ParachuteError::NotFinite { t: 0.0, h: 1e-3 })
        );
        assert_eq!(c, before);
    }
}
