//! One FMU instance in safe Rust: the FMI 2.0 Co-Simulation state machine, the per-variable
//! get/set rules, logging, and the FMU state. The C ABI wrappers are in [`super::exports`];
//! the physics is in [`crate::sim::line`].
//!
//! Every rejected call returns `Err(reason)` before it changes anything, so an instance that
//! answered `fmi2Error` is exactly as it was before the call.

use super::ffi::*;
use super::logging::{Category, Logger};
use super::variables::{Causality, Start, Variable, lookup, vr};
use crate::core::material::{Factors, Material, MaterialError, Source};
use crate::core::model::Warnings;
use crate::sim::line::{Line, LineParams, Reader, StateError, Writer};
use std::ffi::CString;
use std::path::{Path, PathBuf};

/// What a call returns when it is not rejected.
pub type CallResult = Result<fmi2Status, String>;

/// The CS states of the FMI 2.0 state machine that this unit can be in, as bits for masks.
/// (`stepInProgress`, `stepFailed` and `stepCanceled` need an asynchronous `fmi2DoStep`;
/// this unit completes every step synchronously, so it is never in them.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Phase {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    Terminated = 8,
    /// After a panic was caught: only `fmi2FreeInstance` is accepted.
    Fatal = 16,
}

impl Phase {
    fn from_u8(b: u8) -> Option<Phase> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::Terminated,
        ]
        .into_iter()
        .find(|p| *p as u8 == b)
    }
}

const I: u8 = Phase::Instantiated as u8;
const IM: u8 = Phase::InitializationMode as u8;
const SC: u8 = Phase::StepComplete as u8;
const T: u8 = Phase::Terminated as u8;

/// One mask per function: the states in which it may be called.
pub mod mask {
    use super::*;
    pub const SET_DEBUG_LOGGING: u8 = I | IM | SC | T;
    pub const SETUP_EXPERIMENT: u8 = I;
    pub const ENTER_INITIALIZATION_MODE: u8 = I;
    pub const EXIT_INITIALIZATION_MODE: u8 = IM;
    pub const TERMINATE: u8 = SC;
    pub const RESET: u8 = I | IM | SC | T;
    pub const GET: u8 = IM | SC | T;
    pub const SET: u8 = I | IM | SC;
    pub const FMU_STATE: u8 = I | IM | SC | T;
    pub const SET_REAL_INPUT_DERIVATIVES: u8 = I | IM | SC;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u8 = SC | T;
    pub const GET_DIRECTIONAL_DERIVATIVE: u8 = IM | SC | T;
    pub const DO_STEP: u8 = SC;
    /// Only in stepInProgress, which this unit never enters.
    pub const CANCEL_STEP: u8 = 0;
    pub const GET_STATUS: u8 = SC | T;
}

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
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The current communication point.
    pub time: f64,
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
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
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
        w.u8(self.phase as u8);
        w.f64(self.start_time);
        w.u8(self.stop_time.is_some() as u8);
        w.f64(self.stop_time.unwrap_or(0.0));
        w.f64(self.time);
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
        let pb = r.u8()?;
        let phase = Phase::from_u8(pb).ok_or_else(|| StateError::Malformed(format!("unknown phase {pb}")))?;
        let start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        let time = r.f64()?;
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
        if matches!(phase, Phase::StepComplete | Phase::Terminated) && line.is_none() {
            return Err(StateError::Malformed(
                "a state after initialization without a line".into(),
            ));
        }
        Ok(SimState {
            phase,
            start_time,
            stop_time: has_stop.then_some(stop),
            time,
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

/// A heap FMU state handed to the importer as `fmi2FMUstate`.
#[derive(Debug)]
pub struct Snapshot {
    magic: u64,
    pub sim: SimState,
}

pub const SNAPSHOT_MAGIC: u64 = 0x4e79_6c6f_6e53_7461; // "NylonSta"

impl Snapshot {
    pub fn new(sim: SimState) -> Snapshot {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            sim,
        }
    }
    pub fn is_valid(&self) -> bool {
        self.magic == SNAPSHOT_MAGIC
    }
}

pub const INSTANCE_MAGIC: u64 = 0x4e79_6c6f_6e4c_696e; // "NylonLin"

/// One instance.
#[derive(Debug)]
pub struct Instance {
    magic: u64,
    pub logger: Logger,
    pub resource_dir: Option<PathBuf>,
    pub sim: SimState,
    /// Keeps the strings handed out by fmi2GetString alive until the next call.
    strings: Vec<CString>,
}

/// `file:` URI (`file:///p`, `file://localhost/p`, `file:/p`) to a path; percent-decoded.
pub fn resource_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // authority: empty or localhost
        let slash = r.find('/')?;
        let (auth, p) = r.split_at(slash);
        if !(auth.is_empty() || auth.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let s = String::from_utf8(out).ok()?;
    Some(PathBuf::from(s))
}

fn describe(v: &Variable) -> String {
    format!("{} (valueReference {})", v.name, v.vr)
}

impl Instance {
    pub fn new(logger: Logger, resource_dir: Option<PathBuf>) -> Instance {
        Instance {
            magic: INSTANCE_MAGIC,
            logger,
            resource_dir,
            sim: SimState::new(),
            strings: Vec::new(),
        }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn log_error(&self, msg: &str) {
        self.logger.log(fmi2Error, Category::StatusError, msg);
    }

    pub fn log_warning(&self, msg: &str) {
        self.logger.log(fmi2Warning, Category::StatusWarning, msg);
    }

    pub fn log_event(&self, msg: &str) {
        self.logger.log(fmi2OK, Category::Events, msg);
    }

    /// The state check: `function` is allowed when the phase is in `mask` (made once per call by
    /// the C ABI wrapper).
    pub fn allowed(&self, function: &str, mask: u8) -> Result<(), String> {
        if self.sim.phase as u8 & mask != 0 {
            Ok(())
        } else {
            Err(format!(
                "{function}: Illegal call sequence (called in state {:?})",
                self.sim.phase
            ))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.logger
            .set(on, categories)
            .map_err(|e| format!("fmi2SetDebugLogging: {e}"))?;
        Ok(fmi2OK)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> CallResult {
        if !start.is_finite() {
            return Err(format!("fmi2SetupExperiment: startTime must be finite, found {start}"));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return Err(format!(
                    "fmi2SetupExperiment: stopTime must be finite and not before startTime {start}, found {s}"
                ));
            }
        }
        self.sim.start_time = start;
        self.sim.time = start;
        self.sim.stop_time = stop;
        Ok(fmi2OK)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.sim.phase = Phase::InitializationMode;
        self.sim.dirty = true;
        Ok(fmi2OK)
    }

    fn build_line(&self) -> Result<Line, String> {
        let p = &self.sim.params;
        let (text, origin) = self.material_text(&p.material).map_err(|e| e.to_string())?;
        Line::new(&text, &origin, p.line_params(), self.sim.length, self.sim.velocity).map_err(|e| e.to_string())
    }

    /// In initialization mode: (re)build the line from the current parameters and inputs.
    fn ensure_line(&mut self, function: &str) -> Result<(), String> {
        if self.sim.phase == Phase::InitializationMode && (self.sim.dirty || self.sim.line.is_none()) {
            let line = self.build_line().map_err(|e| format!("{function}: {e}"))?;
            self.sim.line = Some(line);
            self.sim.dirty = false;
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.ensure_line("fmi2ExitInitializationMode")?;
        self.sim.phase = Phase::StepComplete;
        self.sim.time = self.sim.start_time;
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

    pub fn terminate(&mut self) -> CallResult {
        self.sim.phase = Phase::Terminated;
        Ok(fmi2OK)
    }

    pub fn reset(&mut self) -> CallResult {
        self.sim = SimState::new();
        self.strings.clear();
        self.log_event("reset: back to the state after fmi2Instantiate");
        Ok(fmi2OK)
    }

    /// Looks up every value reference first; `Err` names the first unknown one.
    fn vars(&self, function: &str, vrs: &[u32], type_name: &str) -> Result<Vec<&'static Variable>, String> {
        vrs.iter()
            .map(|&r| {
                lookup(r, type_name)
                    .ok_or_else(|| format!("{function}: unknown value reference {r} for type {type_name}"))
            })
            .collect()
    }

    fn check_settable(&self, function: &str, v: &Variable) -> Result<(), String> {
        match v.causality {
            Causality::Output => Err(format!("{function}: {} is an output and cannot be set", describe(v))),
            Causality::Parameter if self.sim.phase == Phase::StepComplete => Err(format!(
                "{function}: {} is a fixed parameter and cannot be set after initialization",
                describe(v)
            )),
            _ => Ok(()),
        }
    }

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

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        let vars = self.vars("fmi2GetReal", vrs, "Real")?;
        if vars.iter().any(|v| v.causality == Causality::Output) {
            self.ensure_line("fmi2GetReal")?;
        }
        let values: Vec<f64> = vars.iter().map(|v| self.real_value(v)).collect();
        out.copy_from_slice(&values);
        Ok(fmi2OK)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let vars = self.vars("fmi2SetReal", vrs, "Real")?;
        for (v, &x) in vars.iter().zip(values) {
            self.check_settable("fmi2SetReal", v)?;
            if !x.is_finite() {
                return Err(format!("fmi2SetReal: {} must be finite, found {x}", describe(v)));
            }
            if !v.bound.admits(x) {
                return Err(format!(
                    "fmi2SetReal: {} {}, found {x}",
                    describe(v),
                    v.bound.requirement()
                ));
            }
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

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult {
        let vars = self.vars("fmi2GetBoolean", vrs, "Boolean")?;
        for (o, v) in out.iter_mut().zip(vars) {
            let b = self.boolean(v.vr);
            *o = if b { fmi2True } else { fmi2False };
        }
        Ok(fmi2OK)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> CallResult {
        let vars = self.vars("fmi2SetBoolean", vrs, "Boolean")?;
        for v in &vars {
            self.check_settable("fmi2SetBoolean", v)?;
        }
        for (v, &b) in vars.iter().zip(values) {
            *self.boolean_mut(v.vr) = b != fmi2False;
            self.sim.dirty = true;
        }
        Ok(fmi2OK)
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

    pub fn get_integer(&mut self, vrs: &[u32], _out: &mut [fmi2Integer]) -> CallResult {
        self.vars("fmi2GetInteger", vrs, "Integer")?;
        Ok(fmi2OK)
    }

    pub fn set_integer(&mut self, vrs: &[u32], _values: &[fmi2Integer]) -> CallResult {
        self.vars("fmi2SetInteger", vrs, "Integer")?;
        Ok(fmi2OK)
    }

    /// The strings stay valid until the next fmi2GetString or fmi2Reset on this instance.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<*const std::ffi::c_char>, String> {
        let vars = self.vars("fmi2GetString", vrs, "String")?;
        self.strings = vars
            .iter()
            .map(|_| CString::new(self.sim.params.material.replace('\0', " ")).unwrap_or_default())
            .collect();
        Ok(self.strings.iter().map(|s| s.as_ptr()).collect())
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        let vars = self.vars("fmi2SetString", vrs, "String")?;
        for (v, s) in vars.iter().zip(values) {
            self.check_settable("fmi2SetString", v)?;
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

    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "fmi2DoStep: communicationStepSize must be a positive finite number, found {h}"
            ));
        }
        let expected = self.sim.time;
        let tol = 1e-9 * expected.abs().max(1.0);
        if !t.is_finite() || (t - expected).abs() > tol {
            return Err(format!(
                "fmi2DoStep: expected currentCommunicationPoint = {expected}, found {t}"
            ));
        }
        if let Some(stop) = self.sim.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return Err(format!("fmi2DoStep: step to {} ends after stopTime = {stop}", t + h));
            }
        }
        let length = self.sim.length;
        let (velocity, inputs) = if self.sim.params.velocity_from_length {
            (self.velocity_from_length(length), fmi2OK)
        } else {
            let v = self.sim.velocity;
            (v, self.check_inputs(t, length, v))
        };
        let Some(line) = self.sim.line.as_mut() else {
            return Err("fmi2DoStep: no line (not initialized)".into());
        };
        let warnings = line.do_step(length, velocity, h).map_err(|_| {
            format!("fmi2DoStep: the step from t = {t} s by {h} s gave a non-finite result (length {length} m, relativeVelocity {velocity} m/s); nothing was changed")
        })?;
        let outputs = line.outputs();
        self.sim.time = t + h;
        self.sim.previous = Some([length, velocity, h]);
        Ok(self.report(&warnings, t + h, outputs.strain).max(inputs))
    }

    /// The change of length over the last step, m/s (backward difference; zero on the first step).
    fn velocity_from_length(&self, length: f64) -> f64 {
        match self.sim.previous {
            Some([l_prev, _, h_prev]) => (length - l_prev) / h_prev,
            None => 0.0,
        }
    }

    /// `fmi2Warning` when the length's change since the last step and the velocities disagree
    /// ([`inputs_disagree`]), logged once per run.
    fn check_inputs(&mut self, t: f64, length: f64, velocity: f64) -> fmi2Status {
        let Some([l_prev, v_prev, h_prev]) = self.sim.previous else {
            return fmi2OK;
        };
        let implied = (length - l_prev) / h_prev;
        if !inputs_disagree(implied, v_prev, velocity) {
            return fmi2OK;
        }
        if !self.sim.inputs_disagreed {
            self.sim.inputs_disagreed = true;
            self.log_warning(&format!(
                "t = {t} s: length changed at {implied:.6} m/s over the last step, but relativeVelocity was {v_prev} m/s and is {velocity} m/s: the unit moves the line by relativeVelocity (length + relativeVelocity*tau over a step), so set both consistently. Logged once; every such step returns fmi2Warning."
            ));
        }
        fmi2Warning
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

    pub fn get_fmu_state(&self) -> Result<SimState, String> {
        Ok(self.sim.clone())
    }

    pub fn set_fmu_state(&mut self, s: &Snapshot) -> CallResult {
        if !s.is_valid() {
            return Err("fmi2SetFMUstate: not an FMU state of this unit".into());
        }
        self.sim = s.sim.clone();
        Ok(fmi2OK)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_path("file:///tmp/a%20b/resources"),
            Some(PathBuf::from("/tmp/a b/resources"))
        );
        assert_eq!(resource_path("file:/tmp/x"), Some(PathBuf::from("/tmp/x")));
        assert_eq!(resource_path("file://localhost/tmp/x/"), Some(PathBuf::from("/tmp/x/")));
        assert_eq!(resource_path("http://host/x"), None);
        assert_eq!(resource_path("file://elsewhere/x"), None);
        assert_eq!(resource_path("file:relative"), None);
    }
}
