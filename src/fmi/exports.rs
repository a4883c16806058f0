//! The FMI 2.0 C ABI: every `fmi2*` function of `fmi2Functions.h` (common and Co-Simulation).
//!
//! One library, two units: `fmi2Instantiate` makes a `NylonLine` or a `Parachute` instance by
//! the GUID it is given (FMI 2.0 names the binary after the model identifier, so each FMU
//! carries this library under its own name). Each export only turns C pointers into Rust
//! values, calls the instance ([`Slave`]) inside `catch_unwind`, logs the reason of a
//! rejection, and returns the status. A panic never
//! crosses the boundary: it makes the instance `Fatal` (only `fmi2FreeInstance` is accepted
//! afterwards) and returns `fmi2Fatal`; `fmi2Instantiate` returns NULL.
//!
//! # Safety
//! All functions are `unsafe extern "C"`: the importer must pass what the FMI 2.0 standard
//! specifies (a component from `fmi2Instantiate` of this library, arrays of at least `nvr`
//! elements, NUL-terminated strings). NULL pointers are detected and rejected.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use super::description;
use super::ffi::*;
use super::logging::{Category, Logger};
use super::nylon_line;
use super::slave::{CallResult, SavedState, Slave, mask, resource_path};
use super::{parachute, parachute_variables};
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr::null_mut;

/// The units of this library.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Unit {
    NylonLine,
    /// A Parachute with this many lines.
    Parachute(usize),
}

impl Unit {
    /// The unit whose `modelDescription.xml` has GUID `g`.
    fn of_guid(g: &str) -> Option<Unit> {
        if g == description::guid() {
            return Some(Unit::NylonLine);
        }
        parachute_variables::lines_of_guid(g).map(Unit::Parachute)
    }
}

/// What an `fmi2Component` of this library points to: an instance of one of its units.
struct Component {
    magic: u64,
    slave: Box<dyn Slave>,
}

const COMPONENT_MAGIC: u64 = 0x4e79_6c6f_6e4c_696e; // "NylonLin"

/// What an `fmi2FMUstate` of this library points to.
struct Snapshot {
    magic: u64,
    state: Box<dyn SavedState>,
}

const SNAPSHOT_MAGIC: u64 = 0x4e79_6c6f_6e53_7461; // "NylonSta"

/// A live instance of this library behind `c`, or `None`.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut dyn Slave> {
    if c.is_null() {
        return None;
    }
    // SAFETY: `c` came from fmi2Instantiate (importer contract); the magic guards mistakes.
    let comp = unsafe { &mut *(c as *mut Component) };
    (comp.magic == COMPONENT_MAGIC).then_some(comp.slave.as_mut())
}

/// Runs `f` on the instance after the one check of the call sequence (`function` is allowed in
/// the instance's state when its phase is in `mask`): rejection -> log + fmi2Error, panic -> Fatal.
fn call(c: fmi2Component, function: &str, mask: u8, f: impl FnOnce(&mut dyn Slave) -> CallResult) -> fmi2Status {
    let Some(inst) = (unsafe { instance(c) }) else {
        return fmi2Error;
    };
    let p: *mut dyn Slave = inst;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `p` is the live instance; no other reference to it is used meanwhile.
        let inst = unsafe { &mut *p };
        match inst.allowed(function, mask).and_then(|()| f(inst)) {
            Ok(s) => s,
            Err(msg) => {
                inst.log_error(&msg);
                fmi2Error
            }
        }
    }));
    match r {
        Ok(s) => s,
        Err(_) => {
            // SAFETY: as above; the closure that held the reference has ended.
            let inst = unsafe { &mut *p };
            inst.make_fatal();
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.logger().log(
                    fmi2Fatal,
                    Category::StatusError,
                    "internal error (a panic was caught); this instance can only be freed",
                )
            }));
            fmi2Fatal
        }
    }
}

unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL"))
    } else {
        // SAFETY: importer contract: `p` points to `n` elements.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL"))
    } else {
        // SAFETY: importer contract: `p` points to `n` writable elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

unsafe fn text<'a>(p: fmi2String, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: importer contract: a NUL-terminated string.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    fmi2Version.as_ptr()
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", mask::SET_DEBUG_LOGGING, |inst| {
        let ptrs = unsafe { slice(categories, nCategories, "fmi2SetDebugLogging: categories") }?;
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            names.push(unsafe { text(p, "fmi2SetDebugLogging: a category") }?);
        }
        inst.set_debug_logging(loggingOn != fmi2False, &names)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return null_mut();
        }
        // SAFETY: importer contract; the struct is copied, never kept.
        let f = unsafe { *functions };
        let name = unsafe { text(instanceName, "instanceName") };
        let logger = Logger::new(
            f.logger,
            f.componentEnvironment,
            name.as_deref().unwrap_or(""),
            loggingOn != fmi2False,
        );
        let fail = |msg: &str| {
            logger.log(fmi2Error, Category::StatusError, msg);
            null_mut()
        };
        match name {
            Err(e) => return fail(&format!("fmi2Instantiate: {e}")),
            Ok("") => return fail("fmi2Instantiate: instanceName must be a non-empty string"),
            Ok(_) => {}
        }
        if fmuType != fmi2CoSimulation {
            return fail(
                "fmi2Instantiate: NylonLine and Parachute support Co-Simulation only (fmuType must be fmi2CoSimulation)",
            );
        }
        let unit = match unsafe { text(fmuGUID, "fmuGUID") } {
            Ok(g) => match Unit::of_guid(g) {
                Some(u) => u,
                None => {
                    return fail(&format!(
                        "fmi2Instantiate: Wrong GUID {g}, expected NylonLine's {} or a Parachute's (see its modelDescription.xml)",
                        description::guid()
                    ));
                }
            },
            Err(e) => return fail(&format!("fmi2Instantiate: {e}")),
        };
        let resources = if fmuResourceLocation.is_null() {
            None
        } else {
            match unsafe { text(fmuResourceLocation, "fmuResourceLocation") } {
                Ok(uri) => {
                    let p = resource_path(uri);
                    if p.is_none() {
                        logger.log(
                            fmi2Warning,
                            Category::StatusWarning,
                            &format!("fmi2Instantiate: resource location \"{uri}\" is not a file: URI; relative material paths are taken from the working directory"),
                        );
                    }
                    p
                }
                Err(_) => None,
            }
        };
        let slave: Box<dyn Slave> = match unit {
            Unit::NylonLine => Box::new(nylon_line::Instance::new(logger, resources)),
            Unit::Parachute(n) => match parachute_variables::parachute(n) {
                Some((interface, _)) => Box::new(parachute::Instance::new(logger, interface, n)),
                None => return null_mut(),
            },
        };
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            slave,
        })) as fmi2Component
    }));
    r.unwrap_or(null_mut())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if unsafe { instance(c) }.is_some() {
            // SAFETY: created by Box::into_raw in fmi2Instantiate; the importer frees it once.
            drop(unsafe { Box::from_raw(c as *mut Component) });
        }
    }));
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", mask::SETUP_EXPERIMENT, |inst| {
        inst.setup_experiment(startTime, (stopTimeDefined != fmi2False).then_some(stopTime))
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(
        c,
        "fmi2EnterInitializationMode",
        mask::ENTER_INITIALIZATION_MODE,
        |inst| inst.enter_initialization_mode(),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(
        c,
        "fmi2ExitInitializationMode",
        mask::EXIT_INITIALIZATION_MODE,
        |inst| inst.exit_initialization_mode(),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", mask::TERMINATE, |inst| inst.terminate())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", mask::RESET, |inst| inst.reset())
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetReal", mask::GET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2GetReal: vr") }?;
        let out = unsafe { slice_mut(value, nvr, "fmi2GetReal: value") }?;
        inst.get_real(vrs, out)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetInteger", mask::GET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2GetInteger: vr") }?;
        let out = unsafe { slice_mut(value, nvr, "fmi2GetInteger: value") }?;
        inst.get_integer(vrs, out)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBoolean", mask::GET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2GetBoolean: vr") }?;
        let out = unsafe { slice_mut(value, nvr, "fmi2GetBoolean: value") }?;
        inst.get_boolean(vrs, out)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetString", mask::GET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2GetString: vr") }?;
        let out = unsafe { slice_mut(value, nvr, "fmi2GetString: value") }?;
        let ptrs = inst.get_string(vrs)?;
        out.copy_from_slice(&ptrs);
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetReal", mask::SET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2SetReal: vr") }?;
        let vals = unsafe { slice(value, nvr, "fmi2SetReal: value") }?;
        inst.set_real(vrs, vals)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2SetInteger", mask::SET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2SetInteger: vr") }?;
        let vals = unsafe { slice(value, nvr, "fmi2SetInteger: value") }?;
        inst.set_integer(vrs, vals)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2SetBoolean", mask::SET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2SetBoolean: vr") }?;
        let vals = unsafe { slice(value, nvr, "fmi2SetBoolean: value") }?;
        inst.set_boolean(vrs, vals)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetString", mask::SET, |inst| {
        let vrs = unsafe { slice(vr, nvr, "fmi2SetString: vr") }?;
        let ptrs = unsafe { slice(value, nvr, "fmi2SetString: value") }?;
        let mut vals = Vec::with_capacity(nvr);
        for &p in ptrs {
            vals.push(unsafe { text(p, "fmi2SetString: a value") }?);
        }
        inst.set_string(vrs, &vals)
    })
}

/// A snapshot of this library behind an `fmi2FMUstate`, or `None`.
unsafe fn snapshot<'a>(s: fmi2FMUstate) -> Option<&'a mut Snapshot> {
    if s.is_null() {
        return None;
    }
    // SAFETY: importer contract: `s` came from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
    let snap = unsafe { &mut *(s as *mut Snapshot) };
    (snap.magic == SNAPSHOT_MAGIC).then_some(snap)
}

/// Stores `saved` in `*state`, reusing the snapshot already there.
unsafe fn store(state: *mut fmi2FMUstate, saved: Box<dyn SavedState>) {
    // SAFETY: the caller checked `state` is not NULL.
    let slot = unsafe { &mut *state };
    match unsafe { snapshot(*slot) } {
        Some(existing) => existing.state = saved,
        None => {
            *slot = Box::into_raw(Box::new(Snapshot {
                magic: SNAPSHOT_MAGIC,
                state: saved,
            })) as fmi2FMUstate
        }
    }
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2GetFMUstate", mask::FMU_STATE, |inst| {
        if FMUstate.is_null() {
            return Err("fmi2GetFMUstate: FMUstate is NULL".into());
        }
        let saved = inst.get_fmu_state();
        unsafe { store(FMUstate, saved) };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", mask::FMU_STATE, |inst| {
        let snap =
            unsafe { snapshot(FMUstate) }.ok_or("fmi2SetFMUstate: not an FMU state of this unit (NULL or foreign)")?;
        inst.set_fmu_state(snap.state.as_ref())?;
        inst.log_event(&format!("state restored: t = {} s", inst.time()));
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", mask::FMU_STATE, |_| {
        if FMUstate.is_null() || unsafe { *FMUstate }.is_null() {
            return Ok(fmi2OK);
        }
        if unsafe { snapshot(*FMUstate) }.is_none() {
            return Err("fmi2FreeFMUstate: not an FMU state of this unit".into());
        }
        // SAFETY: created by Box::into_raw in `store`.
        drop(unsafe { Box::from_raw(*FMUstate as *mut Snapshot) });
        unsafe { *FMUstate = null_mut() };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", mask::FMU_STATE, |_| {
        let snap = unsafe { snapshot(FMUstate) }.ok_or("fmi2SerializedFMUstateSize: not an FMU state of this unit")?;
        if size.is_null() {
            return Err("fmi2SerializedFMUstateSize: size is NULL".into());
        }
        unsafe { *size = snap.state.to_bytes().len() };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", mask::FMU_STATE, |_| {
        let snap = unsafe { snapshot(FMUstate) }.ok_or("fmi2SerializeFMUstate: not an FMU state of this unit")?;
        let bytes = snap.state.to_bytes();
        if size < bytes.len() {
            return Err(format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes, the state needs {}",
                bytes.len()
            ));
        }
        let out = unsafe {
            slice_mut(
                serializedState as *mut u8,
                bytes.len(),
                "fmi2SerializeFMUstate: serializedState",
            )
        }?;
        out.copy_from_slice(&bytes);
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", mask::FMU_STATE, |inst| {
        if FMUstate.is_null() {
            return Err("fmi2DeSerializeFMUstate: FMUstate is NULL".into());
        }
        let bytes = unsafe {
            slice(
                serializedState as *const u8,
                size,
                "fmi2DeSerializeFMUstate: serializedState",
            )
        }?;
        let saved = inst
            .state_from_bytes(bytes)
            .map_err(|e| format!("fmi2DeSerializeFMUstate: {e}"))?;
        unsafe { store(FMUstate, saved) };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2GetDirectionalDerivative",
        mask::GET_DIRECTIONAL_DERIVATIVE,
        |_| Err("fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative=false)".into()),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2SetRealInputDerivatives",
        mask::SET_REAL_INPUT_DERIVATIVES,
        |_| Err("fmi2SetRealInputDerivatives: this unit cannot interpolate inputs (canInterpolateInputs=false)".into()),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(
        c,
        "fmi2GetRealOutputDerivatives",
        mask::GET_REAL_OUTPUT_DERIVATIVES,
        |_| Err("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder=0)".into()),
    )
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", mask::DO_STEP, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", mask::CANCEL_STEP, |_| Ok(fmi2OK))
}

fn unsupported_status(function: &str, inst: &dyn Slave, kind: fmi2StatusKind) -> CallResult {
    inst.log_warning(&format!(
        "{function}: status kind {kind} is not provided (fmi2DoStep never returns fmi2Pending)"
    ));
    Ok(fmi2Discard)
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, _value: *mut fmi2Status) -> fmi2Status {
    call(c, "fmi2GetStatus", mask::GET_STATUS, |inst| {
        unsupported_status("fmi2GetStatus", inst, s)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    call(c, "fmi2GetRealStatus", mask::GET_STATUS, |inst| {
        if s != fmi2LastSuccessfulTime {
            return unsupported_status("fmi2GetRealStatus", inst, s);
        }
        if value.is_null() {
            return Err("fmi2GetRealStatus: value is NULL".into());
        }
        unsafe { *value = inst.time() };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", mask::GET_STATUS, |inst| {
        unsupported_status("fmi2GetIntegerStatus", inst, s)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", mask::GET_STATUS, |inst| {
        if s != fmi2Terminated {
            return unsupported_status("fmi2GetBooleanStatus", inst, s);
        }
        if value.is_null() {
            return Err("fmi2GetBooleanStatus: value is NULL".into());
        }
        unsafe { *value = fmi2False };
        Ok(fmi2OK)
    })
}

#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetStringStatus", mask::GET_STATUS, |inst| {
        unsupported_status("fmi2GetStringStatus", inst, s)
    })
}

// Compile-time signature checks: each export against its header typedef.
mod checks {
    use super::*;
    const _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
    const _: fmi2GetVersionTYPE = fmi2GetVersion;
    const _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
    const _: fmi2InstantiateTYPE = fmi2Instantiate;
    const _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
    const _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
    const _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
    const _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
    const _: fmi2TerminateTYPE = fmi2Terminate;
    const _: fmi2ResetTYPE = fmi2Reset;
    const _: fmi2GetRealTYPE = fmi2GetReal;
    const _: fmi2GetIntegerTYPE = fmi2GetInteger;
    const _: fmi2GetBooleanTYPE = fmi2GetBoolean;
    const _: fmi2GetStringTYPE = fmi2GetString;
    const _: fmi2SetRealTYPE = fmi2SetReal;
    const _: fmi2SetIntegerTYPE = fmi2SetInteger;
    const _: fmi2SetBooleanTYPE = fmi2SetBoolean;
    const _: fmi2SetStringTYPE = fmi2SetString;
    const _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
    const _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
    const _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
    const _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
    const _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
    const _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
    const _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
    const _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
    const _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
    const _: fmi2DoStepTYPE = fmi2DoStep;
    const _: fmi2CancelStepTYPE = fmi2CancelStep;
    const _: fmi2GetStatusTYPE = fmi2GetStatus;
    const _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
    const _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
    const _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
    const _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
}
