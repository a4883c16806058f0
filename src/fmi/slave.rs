//! What every unit of this library is to the C ABI ([`super::exports`]): the FMI 2.0
//! Co-Simulation state machine, the calls on an instance ([`Slave`]), its FMU states
//! ([`SavedState`]), and the rules of the standard that every unit applies the same way.
//!
//! The units (`NylonLine` in [`super::nylon_line`], `Parachute` in [`super::parachute`])
//! implement [`Slave`]; `fmi2Instantiate` picks one by the GUID.

use super::ffi::*;
use super::logging::{Category, Logger};
use super::variables::{Causality, Interface, Variable};
use crate::sim::line::{Reader, StateError, Writer};
use std::any::Any;
use std::path::PathBuf;

/// What a call returns when it is not rejected.
pub type CallResult = Result<fmi2Status, String>;

/// The CS states of the FMI 2.0 state machine that a unit can be in, as bits for masks.
/// (`stepInProgress`, `stepFailed` and `stepCanceled` need an asynchronous `fmi2DoStep`;
/// these units complete every step synchronously, so they are never in them.)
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
    /// The phase stored as `b` in a serialized state (never `Fatal`).
    pub fn from_u8(b: u8) -> Option<Phase> {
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
    /// Only in stepInProgress, which these units never enter.
    pub const CANCEL_STEP: u8 = 0;
    pub const GET_STATUS: u8 = SC | T;
}

/// The state machine's phase and the experiment's clock, the same in every unit (and the first
/// fields of every unit's FMU state).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Machine {
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The current communication point.
    pub time: f64,
}

impl Machine {
    pub fn new() -> Machine {
        Machine {
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        check_experiment(start, stop)?;
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`, once the unit is built: stepping starts at the start time.
    pub fn exit_initialization(&mut self) {
        self.phase = Phase::StepComplete;
        self.time = self.start_time;
    }

    /// A communication step from `t` by `h` may be taken now.
    pub fn check_step(&self, t: f64, h: f64) -> Result<(), String> {
        check_step(self.time, self.stop_time, t, h)
    }

    /// Phase, start time, stop time (flag and value), time.
    pub fn write(&self, w: &mut Writer) {
        w.u8(self.phase as u8);
        w.f64(self.start_time);
        w.u8(self.stop_time.is_some() as u8);
        w.f64(self.stop_time.unwrap_or(0.0));
        w.f64(self.time);
    }

    pub fn read(r: &mut Reader) -> Result<Machine, StateError> {
        let pb = r.u8()?;
        let phase = Phase::from_u8(pb).ok_or_else(|| StateError::Malformed(format!("unknown phase {pb}")))?;
        let start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        let time = r.f64()?;
        Ok(Machine {
            phase,
            start_time,
            stop_time: has_stop.then_some(stop),
            time,
        })
    }
}

impl Default for Machine {
    fn default() -> Self {
        Machine::new()
    }
}

/// An FMU state of one unit, as `fmi2GetFMUstate` took it.
pub trait SavedState {
    /// The versioned, pointer-free byte form (`fmi2SerializeFMUstate`).
    fn to_bytes(&self) -> Vec<u8>;
    /// For the unit to recognize its own states.
    fn as_any(&self) -> &dyn Any;
}

/// An instance of a unit, as the C ABI calls it. Every rejected call returns `Err(reason)`
/// before it changes anything, so an instance that answered `fmi2Error` is as it was.
pub trait Slave {
    fn logger(&self) -> &Logger;
    fn logger_mut(&mut self) -> &mut Logger;
    fn machine(&self) -> &Machine;
    fn machine_mut(&mut self) -> &mut Machine;
    /// The unit's variables.
    fn interface(&self) -> &'static Interface;

    fn enter_initialization_mode(&mut self) -> CallResult;
    fn exit_initialization_mode(&mut self) -> CallResult;
    fn reset(&mut self) -> CallResult;

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult;
    /// The units have no Integer variables: every value reference is unknown (none is fine).
    fn get_integer(&mut self, vrs: &[u32], _out: &mut [fmi2Integer]) -> CallResult {
        variables(self.interface(), "fmi2GetInteger", vrs, "Integer")?;
        Ok(fmi2OK)
    }

    fn set_integer(&mut self, vrs: &[u32], _values: &[fmi2Integer]) -> CallResult {
        variables(self.interface(), "fmi2SetInteger", vrs, "Integer")?;
        Ok(fmi2OK)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult;
    fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> CallResult;
    /// The strings stay valid until the next fmi2GetString or fmi2Reset on this instance.
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<*const std::ffi::c_char>, String>;
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult;

    fn do_step(&mut self, t: f64, h: f64) -> CallResult;

    fn get_fmu_state(&self) -> Box<dyn SavedState>;
    /// Restores `s`, or `Err` if it is not a state of this unit.
    fn set_fmu_state(&mut self, s: &dyn SavedState) -> CallResult;
    /// A state of this unit from its serialized bytes.
    fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn SavedState>, String>;

    fn phase(&self) -> Phase {
        self.machine().phase
    }

    /// After a caught panic: only `fmi2FreeInstance` is accepted from now on.
    fn make_fatal(&mut self) {
        self.machine_mut().phase = Phase::Fatal;
    }

    /// The current communication point, s.
    fn time(&self) -> f64 {
        self.machine().time
    }

    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> CallResult {
        self.machine_mut().setup(start, stop)?;
        Ok(fmi2OK)
    }

    fn terminate(&mut self) -> CallResult {
        self.machine_mut().phase = Phase::Terminated;
        Ok(fmi2OK)
    }

    /// The state check: `function` is allowed when the phase is in `mask`.
    fn allowed(&self, function: &str, mask: u8) -> Result<(), String> {
        if self.phase() as u8 & mask != 0 {
            Ok(())
        } else {
            Err(format!(
                "{function}: Illegal call sequence (called in state {:?})",
                self.phase()
            ))
        }
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.logger_mut()
            .set(on, categories)
            .map_err(|e| format!("fmi2SetDebugLogging: {e}"))?;
        Ok(fmi2OK)
    }

    fn log_error(&self, msg: &str) {
        self.logger().log(fmi2Error, Category::StatusError, msg);
    }

    fn log_warning(&self, msg: &str) {
        self.logger().log(fmi2Warning, Category::StatusWarning, msg);
    }

    fn log_event(&self, msg: &str) {
        self.logger().log(fmi2OK, Category::Events, msg);
    }
}

/// The experiment's bounds as `fmi2SetupExperiment` may set them.
pub fn check_experiment(start: f64, stop: Option<f64>) -> Result<(), String> {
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
    Ok(())
}

/// A communication step from `t` by `h` of a unit at `time` whose experiment stops at `stop`.
pub fn check_step(time: f64, stop: Option<f64>, t: f64, h: f64) -> Result<(), String> {
    if !(h.is_finite() && h > 0.0) {
        return Err(format!(
            "fmi2DoStep: communicationStepSize must be a positive finite number, found {h}"
        ));
    }
    if h > crate::sim::line::MAX_COMMUNICATION_STEP {
        return Err(format!(
            "fmi2DoStep: communicationStepSize {h} s is longer than this unit takes in one step ({} s, ten million \
             internal steps of {} s): split it",
            crate::sim::line::MAX_COMMUNICATION_STEP,
            crate::sim::line::MAX_SUBSTEP
        ));
    }
    let tol = 1e-9 * time.abs().max(1.0);
    if !t.is_finite() || (t - time).abs() > tol {
        return Err(format!(
            "fmi2DoStep: expected currentCommunicationPoint = {time}, found {t}"
        ));
    }
    if let Some(stop) = stop {
        if t + h > stop + 1e-9 * stop.abs().max(1.0) {
            return Err(format!("fmi2DoStep: step to {} ends after stopTime = {stop}", t + h));
        }
    }
    Ok(())
}

/// "name (valueReference N)", how messages name a variable.
pub fn describe(v: &Variable) -> String {
    format!("{} (valueReference {})", v.name, v.vr)
}

/// Every value reference of `vrs` in `unit`, of the given type; `Err` names the first unknown.
pub fn variables<'a>(
    unit: &'a Interface,
    function: &str,
    vrs: &[u32],
    type_name: &str,
) -> Result<Vec<&'a Variable>, String> {
    vrs.iter()
        .map(|&r| {
            unit.lookup(r, type_name)
                .ok_or_else(|| format!("{function}: unknown value reference {r} for type {type_name}"))
        })
        .collect()
}

/// Whether `v` may be set in `phase`: inputs always, parameters before initialization ends.
pub fn check_settable(function: &str, phase: Phase, v: &Variable) -> Result<(), String> {
    match v.causality {
        Causality::Output => Err(format!("{function}: {} is an output and cannot be set", describe(v))),
        Causality::Parameter if phase == Phase::StepComplete => Err(format!(
            "{function}: {} is a fixed parameter and cannot be set after initialization",
            describe(v)
        )),
        _ => Ok(()),
    }
}

/// A Real `x` for `v`: settable now, finite, and within the variable's bound.
pub fn check_real(phase: Phase, v: &Variable, x: f64) -> Result<(), String> {
    check_settable("fmi2SetReal", phase, v)?;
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
    Ok(())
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
