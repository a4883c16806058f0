//! A `Parachute` instance in safe Rust: its parameters and line tensions, the get/set rules and
//! its FMU state. The state machine and the rules shared with NylonLine are in
//! [`super::slave`], the variables in [`super::parachute_variables`], the physics in
//! [`crate::sim::parachute`].

use super::ffi::*;
use super::logging::Logger;
use super::parachute_variables::{Field, PARAMETERS, line_port, vr};
use super::slave::{CallResult, Machine, Phase, SavedState, Slave, check_real, check_settable, variables};
use super::variables::{Causality, Interface, Variable};
use crate::sim::line::{Reader, StateError, Writer};
use crate::sim::parachute::{Parachute, ParachuteError, ParachuteParams};

/// Magic of a serialized Parachute FMU state.
pub const STATE_MAGIC: &[u8; 8] = b"MDLTPCHU";
pub const STATE_VERSION: u16 = 1;

/// Everything an FMU state holds.
#[derive(Debug, Clone)]
pub struct SimState {
    pub machine: Machine,
    pub params: ParachuteParams,
    /// The line tensions (inputs), N.
    pub tensions: Vec<f64>,
    /// Built in initialization mode (for the initial outputs) and at its exit.
    pub system: Option<Parachute>,
    /// Parameters changed since `system` was built (initialization mode only).
    pub dirty: bool,
    /// The canopy reached the payload (lines folded), logged once.
    pub folded: bool,
}

impl SimState {
    pub fn new(lines: usize) -> SimState {
        SimState {
            machine: Machine::new(),
            params: ParachuteParams {
                lines,
                ..ParachuteParams::default()
            },
            tensions: vec![0.0; lines],
            system: None,
            dirty: true,
            folded: false,
        }
    }

    /// The versioned, pointer-free byte layout (the conventions of [`crate::sim::line`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(STATE_MAGIC, STATE_VERSION);
        self.machine.write(&mut w);
        w.f64(self.tensions.len() as f64);
        let mut p = self.params;
        for q in &PARAMETERS {
            match q.field {
                Field::Real(f) => w.f64(*f(&mut p)),
                Field::Boolean(f) => w.u8(*f(&mut p) as u8),
            }
        }
        for &t in &self.tensions {
            w.f64(t);
        }
        w.u8(self.dirty as u8);
        w.u8(self.folded as u8);
        match &self.system {
            Some(s) => {
                w.u8(1);
                w.bytes(&s.to_bytes());
            }
            None => w.u8(0),
        }
        w.finish()
    }

    /// A state of a Parachute with `lines` lines.
    pub fn from_bytes(data: &[u8], lines: usize) -> Result<SimState, StateError> {
        let mut r = Reader::new(data, STATE_MAGIC, STATE_VERSION)?;
        let machine = Machine::read(&mut r)?;
        let n = r.f64()?;
        if n != lines as f64 {
            return Err(StateError::Malformed(format!(
                "a state of a Parachute with {n} lines, this one has {lines}"
            )));
        }
        let mut params = ParachuteParams {
            lines,
            ..ParachuteParams::default()
        };
        for q in &PARAMETERS {
            match q.field {
                Field::Real(f) => *f(&mut params) = r.f64()?,
                Field::Boolean(f) => *f(&mut params) = r.bool()?,
            }
        }
        let mut tensions = Vec::with_capacity(lines);
        for _ in 0..lines {
            tensions.push(r.f64()?);
        }
        let dirty = r.bool()?;
        let folded = r.bool()?;
        let system = if r.bool()? {
            Some(Parachute::from_bytes(r.bytes()?)?)
        } else {
            None
        };
        r.end()?;
        if matches!(machine.phase, Phase::StepComplete | Phase::Terminated) && system.is_none() {
            return Err(StateError::Malformed(
                "a state after initialization without a system".into(),
            ));
        }
        if let Some(s) = &system {
            if s.params().lines != lines {
                return Err(StateError::Malformed("the system's line count differs".into()));
            }
        }
        Ok(SimState {
            machine,
            params,
            tensions,
            system,
            dirty,
            folded,
        })
    }
}

impl SavedState for SimState {
    fn to_bytes(&self) -> Vec<u8> {
        SimState::to_bytes(self)
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// A parameter error in the FMU's names (`coneAngle`, not the field `cone_angle`).
fn fmi_names(e: &ParachuteError) -> String {
    match e {
        ParachuteError::Parameter { name, rule, value } => match PARAMETERS.iter().find(|p| p.field_name == *name) {
            Some(p) => format!(
                "parameter {} (valueReference {}) must be {rule}, found {value}",
                p.name, p.vr
            ),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}

/// One instance of the Parachute with `lines` lines.
#[derive(Debug)]
pub struct Instance {
    logger: Logger,
    interface: &'static Interface,
    lines: usize,
    sim: SimState,
}

impl Instance {
    pub fn new(logger: Logger, interface: &'static Interface, lines: usize) -> Instance {
        Instance {
            logger,
            interface,
            lines,
            sim: SimState::new(lines),
        }
    }

    fn vars(&self, function: &str, vrs: &[u32], type_name: &str) -> Result<Vec<&'static Variable>, String> {
        variables(self.interface(), function, vrs, type_name)
    }

    /// In initialization mode: (re)build the system from the current parameters.
    fn ensure_system(&mut self, function: &str) -> Result<(), String> {
        if self.sim.machine.phase == Phase::InitializationMode && (self.sim.dirty || self.sim.system.is_none()) {
            let s = Parachute::new(self.sim.params).map_err(|e| format!("{function}: {}", fmi_names(&e)))?;
            self.sim.system = Some(s);
            self.sim.dirty = false;
        }
        Ok(())
    }

    fn parameter(r: u32) -> Option<&'static super::parachute_variables::Parameter> {
        PARAMETERS.iter().find(|p| p.vr == r)
    }

    fn real_value(&mut self, r: u32) -> f64 {
        if let Some(Field::Real(f)) = Instance::parameter(r).map(|p| p.field) {
            return *f(&mut self.sim.params);
        }
        if let Some((i, vr::TENSION)) = line_port(r, self.lines) {
            return self.sim.tensions[i];
        }
        let Some(o) = self.sim.system.as_ref().map(|s| s.outputs()) else {
            return f64::NAN;
        };
        match r {
            vr::CANOPY_POSITION => o.canopy_position,
            vr::CANOPY_VELOCITY => o.canopy_velocity,
            vr::PAYLOAD_POSITION => o.payload_position,
            vr::PAYLOAD_VELOCITY => o.payload_velocity,
            vr::AXIAL_FORCE => o.axial_force,
            vr::CANOPY_DRAG_AREA => o.canopy_drag_area,
            vr::PAYLOAD_DECELERATION => o.payload_deceleration,
            vr::DYNAMIC_PRESSURE => o.dynamic_pressure,
            _ => match line_port(r, self.lines) {
                Some((_, vr::LENGTH)) => o.line_length,
                Some((_, vr::RELATIVE_VELOCITY)) => o.line_velocity,
                _ => f64::NAN,
            },
        }
    }
}

impl Slave for Instance {
    fn logger(&self) -> &Logger {
        &self.logger
    }

    fn logger_mut(&mut self) -> &mut Logger {
        &mut self.logger
    }

    fn machine(&self) -> &Machine {
        &self.sim.machine
    }

    fn machine_mut(&mut self) -> &mut Machine {
        &mut self.sim.machine
    }

    fn interface(&self) -> &'static Interface {
        self.interface
    }

    fn enter_initialization_mode(&mut self) -> CallResult {
        self.sim.machine.phase = Phase::InitializationMode;
        self.sim.dirty = true;
        Ok(fmi2OK)
    }

    fn exit_initialization_mode(&mut self) -> CallResult {
        self.ensure_system("fmi2ExitInitializationMode")?;
        self.sim.machine.exit_initialization();
        let p = &self.sim.params;
        self.log_event(&format!(
            "initialized: {} lines, canopy {} kg, payload {} kg, D0 {} m, V0 {} m/s, rig {}",
            p.lines, p.canopy_mass, p.payload_mass, p.nominal_diameter, p.initial_velocity, p.rig
        ));
        Ok(fmi2OK)
    }

    fn reset(&mut self) -> CallResult {
        self.sim = SimState::new(self.lines);
        self.log_event("reset: back to the state after fmi2Instantiate");
        Ok(fmi2OK)
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        let vars = self.vars("fmi2GetReal", vrs, "Real")?;
        if vars.iter().any(|v| v.causality == Causality::Output) {
            self.ensure_system("fmi2GetReal")?;
        }
        for (o, v) in out.iter_mut().zip(&vars) {
            *o = self.real_value(v.vr);
        }
        Ok(fmi2OK)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let vars = self.vars("fmi2SetReal", vrs, "Real")?;
        for (v, &x) in vars.iter().zip(values) {
            check_real(self.sim.machine.phase, v, x)?;
        }
        for (v, &x) in vars.iter().zip(values) {
            if let Some(Field::Real(f)) = Instance::parameter(v.vr).map(|p| p.field) {
                *f(&mut self.sim.params) = x;
                self.sim.dirty = true;
            } else if let Some((i, vr::TENSION)) = line_port(v.vr, self.lines) {
                self.sim.tensions[i] = x;
            }
        }
        Ok(fmi2OK)
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult {
        let vars = self.vars("fmi2GetBoolean", vrs, "Boolean")?;
        for (o, v) in out.iter_mut().zip(&vars) {
            let b = match Instance::parameter(v.vr).map(|p| p.field) {
                Some(Field::Boolean(f)) => *f(&mut self.sim.params),
                _ => false,
            };
            *o = if b { fmi2True } else { fmi2False };
        }
        Ok(fmi2OK)
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> CallResult {
        let vars = self.vars("fmi2SetBoolean", vrs, "Boolean")?;
        for v in &vars {
            check_settable("fmi2SetBoolean", self.sim.machine.phase, v)?;
        }
        for (v, &b) in vars.iter().zip(values) {
            if let Some(Field::Boolean(f)) = Instance::parameter(v.vr).map(|p| p.field) {
                *f(&mut self.sim.params) = b != fmi2False;
                self.sim.dirty = true;
            }
        }
        Ok(fmi2OK)
    }

    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<*const std::ffi::c_char>, String> {
        self.vars("fmi2GetString", vrs, "String")?;
        Ok(Vec::new())
    }

    fn set_string(&mut self, vrs: &[u32], _values: &[&str]) -> CallResult {
        self.vars("fmi2SetString", vrs, "String")?;
        Ok(fmi2OK)
    }

    fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        self.sim.machine.check_step(t, h)?;
        let Some(system) = self.sim.system.as_mut() else {
            return Err("fmi2DoStep: no system (not initialized)".into());
        };
        system
            .do_step(&self.sim.tensions, h)
            .map_err(|e| format!("fmi2DoStep: the step from t = {t} s by {h} s failed: {e}; nothing was changed"))?;
        let length = system.outputs().line_length;
        self.sim.machine.time = t + h;
        if length <= 0.0 && !self.sim.folded {
            self.sim.folded = true;
            self.log_warning(&format!(
                "t = {} s: the canopy reached the payload (line length {length} m); the lines are folded and this model no longer holds",
                t + h
            ));
        }
        Ok(if length <= 0.0 { fmi2Warning } else { fmi2OK })
    }

    fn get_fmu_state(&self) -> Box<dyn SavedState> {
        Box::new(self.sim.clone())
    }

    fn set_fmu_state(&mut self, s: &dyn SavedState) -> CallResult {
        match s.as_any().downcast_ref::<SimState>() {
            Some(sim) if sim.tensions.len() == self.lines => {
                self.sim = sim.clone();
                Ok(fmi2OK)
            }
            _ => Err(format!(
                "fmi2SetFMUstate: not an FMU state of this {}-line Parachute",
                self.lines
            )),
        }
    }

    fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn SavedState>, String> {
        Ok(Box::new(
            SimState::from_bytes(bytes, self.lines).map_err(|e| e.to_string())?,
        ))
    }
}
