//! A `NylonLine` instance in safe Rust: its parameters and inputs, the per-variable get/set
//! rules, warnings, and its FMU state. The state machine and the rules shared by the units are
//! in [`super::slave`], the C ABI in [`super::exports`], the physics in [`crate::sim::line`].
//!
//! Every rejected call returns `Err(reason)` before it changes anything, so an instance that
//! answered `fmi2Error` is exactly as it was before the call.

use super::ffi::*;
use super::logging::Logger;
use super::slave::{CallResult, Machine, Phase, SavedState, Slave, check_real, check_settable, describe, variables};
use super::variables::{Causality, Interface, NYLON_LINE, Start, Variable, lookup, vr};
use crate::core::material::{Factors, Material, MaterialError, Source};
use crate::core::model::Warnings;
use crate::sim::line::{Line, LineParams, Reader, StateError, Writer};
use std::ffi::CString;
use std::path::{Path, PathBuf};

/// The parameter values, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub material: String,
    pub unstretched_length: f64,
    pub width: f64,
    pub krl: f64,
    pub kcr: f64,
    pub kdp: f64,
    pub rupture_strain: f64,
    pub rupture: bool,
    /// The velocity is the change of length over the last step, not the input.
    pub velocity_from_length: bool,
}

fn start_real(vr: u32) -> f64 {
    match lookup(vr, "Real").map(|v| v.start) {
        Some(Start::Real(Some(s))) => s,
        _ => f64::NAN,
    }
}

impl Params {
    /// The start values of the table.
    pub fn start() -> Params {
        let material = match lookup(vr::MATERIAL, "String").map(|v| v.start) {
            Some(Start::String(s)) => s.to_string(),
            _ => String::new(),
        };
        let start_bool = |r| matches!(lookup(r, "Boolean").map(|v| v.start), Some(Start::Boolean(true)));
        Params {
            material,
            unstretched_length: start_real(vr::UNSTRETCHED_LENGTH),
            width: start_real(vr::WIDTH),
            krl: start_real(vr::KRL),
            kcr: start_real(vr::KCR),
            kdp: start_real(vr::KDP),
            rupture_strain: start_real(vr::RUPTURE_STRAIN),
            rupture: start_bool(vr::RUPTURE),
            velocity_from_length: start_bool(vr::VELOCITY_FROM_LENGTH),
        }
    }

    fn line_params(&self) -> LineParams {
        LineParams {
            unstretched_length: self.unstretched_length,
            width: self.width,
            factors: Factors {
                krl: self.krl,
                kcr: self.kcr,
                kdp: self.kdp,
            },
            rupture_strain: self.rupture.then_some(self.rupture_strain),
        }
    }
}

/// Everything an FMU state holds: the state machine, the experiment, parameters, inputs and
/// the line. The logger and the resource location belong to the instance, not to a state.
#[derive(Debug, Clone)]
pub struct SimState {
    pub machine: Machine,
    pub params: Params,
    pub velocity: f64,
    pub length: f64,
    /// Built in initialization mode (for the initial outputs) and at its exit.
    pub line: Option<Line>,
    /// Parameters or inputs changed since `line` was built (initialization mode only).
    pub dirty: bool,
    /// Inside an excursion outside the model, per kind (strain rate, ELO, ELOT); rupture logged.
    pub logged: [bool; 4],
    /// The inputs of the last step (length m, relativeVelocity m/s, step s), to compare the
    /// velocity with the change of length.
    pub previous: Option<[f64; 3]>,
    /// The two inputs disagreed once already (logged once per run).
    pub inputs_disagreed: bool,
}

/// Whether the length's change over the last step, `implied` m/s, lies outside the velocities
/// given at the step's two ends (`v_prev`, held over it, and `v`), by more than
/// [`INPUT_TOLERANCE`] of the largest: a velocity left at zero or of the wrong sign, or a length
/// not updated. A master whose velocity changes over a step, or turns within it, stays inside.
pub fn inputs_disagree(implied: f64, v_prev: f64, v: f64) -> bool {
    let (lo, hi) = (v_prev.min(v), v_prev.max(v));
    let miss = if implied < lo {
        lo - implied
    } else if implied > hi {
        implied - hi
    } else {
        0.0
    };
    let scale = implied.abs().max(v_prev.abs()).max(v.abs());
    miss > INPUT_TOLERANCE * scale + 1e-6
}

/// How far the velocity implied by the length may be from the velocities given, of the larger.
pub const INPUT_TOLERANCE: f64 = 0.25;

/// Magic of a serialized FMU state.
pub const STATE_MAGIC: &[u8; 8] = b"MDLTFMU2";
pub const STATE_VERSION: u16 = 3;

impl SimState {
    pub fn new() -> SimState {
        SimState {
            machine: Machine::new(),
            params: Params::start(),
            velocity: start_real(vr::RELATIVE_VELOCITY),
            length: start_real(vr::LENGTH),
            line: None,
            dirty: true,
            logged: [false; 4],
            previous: None,
            inputs_disagreed: false,
        }
    }

    /// The versioned, pointer-free byte layout (see [`crate::sim::line`] for the conventions).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(STATE_MAGIC, STATE_VERSION);
        self.machine.write(&mut w);
        let p = &self.params;
        w.bytes(p.material.as_bytes());
        for v in [p.unstretched_length, p.width, p.krl, p.kcr, p.kdp, p.rupture_strain] {
            w.f64(v);
        }
        w.u8(p.rupture as u8);
        w.u8(p.velocity_from_length as u8);
        w.f64(self.velocity);
        w.f64(self.length);
        w.u8(self.dirty as u8);
        for b in self.logged {
            w.u8(b as u8);
        }
        w.u8(self.previous.is_some() as u8);
        for v in self.previous.unwrap_or_default() {
            w.f64(v);
        }
        w.u8(self.inputs_disagreed as u8);
        match &self.line {
            Some(l) => {
                w.u8(1);
                w.bytes(&l.to_bytes());
            }
            None => w.u8(0),
        }
        w.finish()
    }

    pub fn from_bytes(data: &[u8]) -> Result<SimState, StateError> {
        let mut r = Reader::new(data, STATE_MAGIC, STATE_VERSION)?;
        let machine = Machine::read(&mut r)?;
        let material = String::from_utf8(r.bytes()?.to_vec())
            .map_err(|_| StateError::Malformed("material is not UTF-8".into()))?;
        let params = Params {
            material,
            unstretched_length: r.f64()?,
            width: r.f64()?,
            krl: r.f64()?,
            kcr: r.f64()?,
            kdp: r.f64()?,
            rupture_strain: r.f64()?,
            rupture: r.bool()?,
            velocity_from_length: r.bool()?,
        };
        let velocity = r.f64()?;
        let length = r.f64()?;
        let dirty = r.bool()?;
        let mut logged = [false; 4];
        for b in &mut logged {
            *b = r.bool()?;
        }
        let has_previous = r.bool()?;
        let previous = [r.f64()?, r.f64()?, r.f64()?];
        let inputs_disagreed = r.bool()?;
        let line = if r.bool()? {
            Some(Line::from_bytes(r.bytes()?)?)
        } else {
            None
        };
        r.end()?;
        if matches!(machine.phase, Phase::StepComplete | Phase::Terminated) && line.is_none() {
            return Err(StateError::Malformed(
                "a state after initialization without a line".into(),
            ));
        }
        Ok(SimState {
            machine,
            params,
            velocity,
            length,
            line,
            dirty,
            logged,
            previous: has_previous.then_some(previous),
            inputs_disagreed,
        })
    }
}

impl Default for SimState {
    fn default() -> Self {
        SimState::new()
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

/// One instance.
#[derive(Debug)]
pub struct Instance {
    pub logger: Logger,
    pub resource_dir: Option<PathBuf>,
    pub sim: SimState,
    /// Keeps the strings handed out by fmi2GetString alive until the next call.
    strings: Vec<CString>,
}

impl Instance {
    pub fn new(logger: Logger, resource_dir: Option<PathBuf>) -> Instance {
        Instance {
            logger,
            resource_dir,
            sim: SimState::new(),
            strings: Vec::new(),
        }
    }

    /// Every value reference of `vrs` of the given type; `Err` names the first unknown one.
    fn vars(&self, function: &str, vrs: &[u32], type_name: &str) -> Result<Vec<&'static Variable>, String> {
        variables(self.interface(), function, vrs, type_name)
    }

    fn build_line(&self) -> Result<Line, String> {
        let p = &self.sim.params;
        let (text, origin) = self.material_text(&p.material).map_err(|e| e.to_string())?;
        Line::new(&text, &origin, p.line_params(), self.sim.length, self.sim.velocity).map_err(|e| e.to_string())
    }

    /// In initialization mode: (re)build the line from the current parameters and inputs.
    fn ensure_line(&mut self, function: &str) -> Result<(), String> {
        if self.sim.machine.phase == Phase::InitializationMode && (self.sim.dirty || self.sim.line.is_none()) {
            let line = self.build_line().map_err(|e| format!("{function}: {e}"))?;
            self.sim.line = Some(line);
            self.sim.dirty = false;
        }
        Ok(())
    }

    /// Looks up every value reference first; `Err` names the first unknown one.
    fn real_value(&mut self, v: &Variable) -> f64 {
        let p = &self.sim.params;
        let out = self.sim.line.as_ref().map(|l| l.outputs());
        match v.vr {
            vr::RELATIVE_VELOCITY => self.sim.velocity,
            vr::LENGTH => self.sim.length,
            vr::UNSTRETCHED_LENGTH => p.unstretched_length,
            vr::WIDTH => p.width,
            vr::KRL => p.krl,
            vr::KCR => p.kcr,
            vr::KDP => p.kdp,
            vr::RUPTURE_STRAIN => p.rupture_strain,
            r => match out {
                Some(o) => match r {
                    vr::TENSION => o.tension,
                    vr::STRAIN => o.strain,
                    vr::CREEP_STRAIN => o.creep_strain,
                    vr::RESIDUAL_STRAIN => o.residual_strain,
                    vr::MAX_STRAIN => o.max_strain,
                    _ => f64::NAN,
                },
                None => f64::NAN,
            },
        }
    }

    /// The Boolean parameter with value reference `r` (one of the table's Booleans).
    fn boolean(&mut self, r: u32) -> bool {
        *self.boolean_mut(r)
    }

    fn boolean_mut(&mut self, r: u32) -> &mut bool {
        let p = &mut self.sim.params;
        match r {
            vr::VELOCITY_FROM_LENGTH => &mut p.velocity_from_length,
            _ => &mut p.rupture,
        }
    }

    /// The strings stay valid until the next fmi2GetString or fmi2Reset on this instance.
    /// The change of length over the last step, m/s (backward difference; zero on the first step).
    fn velocity_from_length(&self, length: f64) -> f64 {
        match self.sim.previous {
            Some([l_prev, _, h_prev]) => (length - l_prev) / h_prev,
            None => 0.0,
        }
    }

    /// The length's rate of change since the last step and the last velocity, if they and
    /// the velocity disagree ([`inputs_disagree`]). Reads only: the step that accepts the inputs
    /// logs it (once per run) and returns `fmi2Warning`, so that a refused step changes nothing.
    fn disagreement(&self, length: f64, velocity: f64) -> Option<(f64, f64)> {
        let [l_prev, v_prev, h_prev] = self.sim.previous?;
        let implied = (length - l_prev) / h_prev;
        inputs_disagree(implied, v_prev, velocity).then_some((implied, v_prev))
    }

    /// Every step outside the model returns `fmi2Warning`; each excursion is logged once.
    fn report(&mut self, w: &Warnings, t: f64, strain: f64) -> fmi2Status {
        let mut status = fmi2OK;
        let kinds = [
            (
                w.strain_rate_exceeded,
                "the strain rate exceeded the material's limit of validity",
            ),
            (
                w.elo_out_of_range,
                "the strain ELO left the loading curve's range (extrapolated)",
            ),
            (
                w.elot_out_of_range,
                "the reloading strain ELOT left the loading curve's range (extrapolated)",
            ),
        ];
        // Every step outside the model returns fmi2Warning; the log says so once per excursion
        // (`logged[i]`: inside an excursion of kind i), and when the line is back inside.
        for (i, (hit, what)) in kinds.iter().enumerate() {
            if *hit {
                status = fmi2Warning;
                if !self.sim.logged[i] {
                    self.sim.logged[i] = true;
                    self.log_warning(&format!(
                        "t = {t} s: {what}; strain {strain:.6}. The result is outside the model; every step until it is back inside returns fmi2Warning."
                    ));
                }
            } else if self.sim.logged[i] {
                self.sim.logged[i] = false;
                self.log_event(&format!("t = {t} s: back inside the model ({what} until now)"));
            }
        }
        if w.ruptured && !self.sim.logged[3] {
            self.sim.logged[3] = true;
            self.log_event(&format!(
                "t = {t} s: the line ruptured at strain {strain:.6}; tension is zero from now on"
            ));
        }
        status
    }

    /// The JSON text and origin of a `material` value. A relative path is looked for in the
    /// FMU's `resources/` folder, then in the host process's working directory.
    fn material_text(&self, spec: &str) -> Result<(String, String), MaterialError> {
        let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
        let mut bases: Vec<&Path> = self.resource_dir.iter().map(|d| d.as_path()).collect();
        bases.push(&cwd);
        Source::resolve(spec, &bases)?.read()
    }

    pub fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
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
        &NYLON_LINE
    }

    fn enter_initialization_mode(&mut self) -> CallResult {
        self.sim.machine.phase = Phase::InitializationMode;
        self.sim.dirty = true;
        Ok(fmi2OK)
    }

    fn exit_initialization_mode(&mut self) -> CallResult {
        self.ensure_line("fmi2ExitInitializationMode")?;
        self.sim.machine.exit_initialization();
        let p = &self.sim.params;
        self.log_event(&format!(
            "initialized: material {}, unstretchedLength {} m, width {} m, KRL {} KCR {} KDP {}, rupture {}",
            p.material,
            p.unstretched_length,
            p.width,
            p.krl,
            p.kcr,
            p.kdp,
            if p.rupture {
                format!("at strain {}", p.rupture_strain)
            } else {
                "off".into()
            }
        ));
        Ok(fmi2OK)
    }

    fn reset(&mut self) -> CallResult {
        self.sim = SimState::new();
        self.strings.clear();
        self.log_event("reset: back to the state after fmi2Instantiate");
        Ok(fmi2OK)
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        let vars = self.vars("fmi2GetReal", vrs, "Real")?;
        if vars.iter().any(|v| v.causality == Causality::Output) {
            self.ensure_line("fmi2GetReal")?;
        }
        let values: Vec<f64> = vars.iter().map(|v| self.real_value(v)).collect();
        out.copy_from_slice(&values);
        Ok(fmi2OK)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let vars = self.vars("fmi2SetReal", vrs, "Real")?;
        for (v, &x) in vars.iter().zip(values) {
            check_real(self.sim.machine.phase, v, x)?;
        }
        for (v, &x) in vars.iter().zip(values) {
            let p = &mut self.sim.params;
            match v.vr {
                vr::RELATIVE_VELOCITY => self.sim.velocity = x,
                vr::LENGTH => self.sim.length = x,
                vr::UNSTRETCHED_LENGTH => p.unstretched_length = x,
                vr::WIDTH => p.width = x,
                vr::KRL => p.krl = x,
                vr::KCR => p.kcr = x,
                vr::KDP => p.kdp = x,
                vr::RUPTURE_STRAIN => p.rupture_strain = x,
                _ => {}
            }
        }
        if !vars.is_empty() {
            self.sim.dirty = true;
        }
        Ok(fmi2OK)
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult {
        let vars = self.vars("fmi2GetBoolean", vrs, "Boolean")?;
        for (o, v) in out.iter_mut().zip(vars) {
            let b = self.boolean(v.vr);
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
            *self.boolean_mut(v.vr) = b != fmi2False;
            self.sim.dirty = true;
        }
        Ok(fmi2OK)
    }

    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<*const std::ffi::c_char>, String> {
        let vars = self.vars("fmi2GetString", vrs, "String")?;
        self.strings = vars
            .iter()
            .map(|_| CString::new(self.sim.params.material.replace('\0', " ")).unwrap_or_default())
            .collect();
        Ok(self.strings.iter().map(|s| s.as_ptr()).collect())
    }

    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        let vars = self.vars("fmi2SetString", vrs, "String")?;
        for (v, s) in vars.iter().zip(values) {
            check_settable("fmi2SetString", self.sim.machine.phase, v)?;
            let (text, origin) = self
                .material_text(s)
                .map_err(|e| format!("fmi2SetString: {}: {e}", describe(v)))?;
            Material::from_json(&text, &origin).map_err(|e| format!("fmi2SetString: {}: {e}", describe(v)))?;
        }
        for (_, s) in vars.iter().zip(values) {
            self.sim.params.material = s.to_string();
            self.sim.dirty = true;
        }
        Ok(fmi2OK)
    }

    fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        self.sim.machine.check_step(t, h)?;
        let length = self.sim.length;
        let (velocity, disagreement) = if self.sim.params.velocity_from_length {
            (self.velocity_from_length(length), None)
        } else {
            let v = self.sim.velocity;
            (v, self.disagreement(length, v))
        };
        let Some(line) = self.sim.line.as_mut() else {
            return Err("fmi2DoStep: no line (not initialized)".into());
        };
        let Ok(warnings) = line.do_step(length, velocity, h) else {
            return Err(format!(
                "fmi2DoStep: the step from t = {t} s by {h} s gave a non-finite result (length {length} m, relativeVelocity {velocity} m/s); nothing was changed"
            ));
        };
        let outputs = line.outputs();
        self.sim.machine.time = t + h;
        self.sim.previous = Some([length, velocity, h]);
        let inputs = match disagreement {
            None => fmi2OK,
            Some((implied, v_prev)) => {
                if !self.sim.inputs_disagreed {
                    self.sim.inputs_disagreed = true;
                    self.log_warning(&format!(
                        "t = {t} s: length changed at {implied:.6} m/s over the last step, but relativeVelocity was {v_prev} m/s and is {velocity} m/s: the unit moves the line by relativeVelocity (length + relativeVelocity*tau over a step), so set both consistently. Logged once; every such step returns fmi2Warning."
                    ));
                }
                fmi2Warning
            }
        };
        Ok(self.report(&warnings, t + h, outputs.strain).max(inputs))
    }

    fn get_fmu_state(&self) -> Box<dyn SavedState> {
        Box::new(self.sim.clone())
    }

    fn set_fmu_state(&mut self, s: &dyn SavedState) -> CallResult {
        let Some(sim) = s.as_any().downcast_ref::<SimState>() else {
            return Err("fmi2SetFMUstate: not an FMU state of NylonLine".into());
        };
        self.sim = sim.clone();
        Ok(fmi2OK)
    }

    fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn SavedState>, String> {
        Ok(Box::new(SimState::from_bytes(bytes).map_err(|e| e.to_string())?))
    }
}
