//! Random FMI call sequences on a NylonLine or a Parachute instance, through the C ABI, with
//! the invariants of issue 13. The sequence is decoded from raw bytes (`arbitrary`), so the
//! same harness serves the coverage-guided fuzz targets (`fuzz/fuzz_targets/fmi_calls.rs` and
//! `parachute_calls.rs`, which include this file) and the property tests below (random bytes
//! from proptest, on stable, in CI).
//!
//! Invariants, checked after every call:
//! - no panic reaches the caller, and no call returns fmi2Fatal (that is a caught panic);
//! - a call that the FMI 2.0 call table does not allow in the instance's state returns
//!   fmi2Error (the harness keeps its own copy of the table and of the state);
//! - a call that returns fmi2Error leaves the instance's serialized state unchanged;
//! - after an accepted step the outputs are finite.
#![allow(dead_code)]

use crate::support::*;
use arbitrary::{Arbitrary, Unstructured};
use madlot::fmi::exports::*;
use madlot::fmi::ffi::*;
use madlot::fmi::parachute_variables;
use madlot::fmi::variables::{Causality, vr};
use std::ffi::{CString, c_char};
use std::ptr::{null, null_mut};
use std::sync::LazyLock;

/// The unit a sequence runs on: both are served by the one library, picked by GUID.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    NylonLine,
    /// A Parachute of [`PARACHUTE_LINES`] lines.
    Parachute,
}

/// The lines of the fuzzed Parachute: enough that line ports are not all at one end.
pub const PARACHUTE_LINES: usize = 4;

/// The fuzzed Parachute's value references and its outputs, from its variable table.
static PARACHUTE: LazyLock<(Vec<u32>, Vec<u32>)> = LazyLock::new(|| {
    let vars = &parachute_variables::parachute(PARACHUTE_LINES)
        .expect("a Parachute")
        .0
        .variables;
    let outputs = vars.iter().filter(|v| v.causality == Causality::Output).map(|v| v.vr);
    (vars.iter().map(|v| v.vr).collect(), outputs.collect())
});

/// A Parachute line's tension input (line `i`, 0-based).
fn tension_vr(i: usize) -> u32 {
    parachute_variables::vr::LINE_BASE + parachute_variables::vr::LINE_STRIDE * i as u32
}

impl Target {
    fn instantiate(self) -> Slave {
        match self {
            Target::NylonLine => Slave::new("fuzzed"),
            Target::Parachute => Slave::parachute("fuzzed", PARACHUTE_LINES),
        }
    }

    /// The outputs that must be finite after an accepted step.
    fn outputs(self) -> &'static [u32] {
        match self {
            Target::NylonLine => &OUTPUTS,
            Target::Parachute => &PARACHUTE.1,
        }
    }

    /// Moves a fresh, initialized instance through `n` steps of ordinary inputs.
    fn move_on(self, s: &Slave, n: usize) {
        match self {
            Target::NylonLine => {
                drive(s, n, 2e-4, 0.05, 1.5);
            }
            Target::Parachute => {
                let vrs: Vec<u32> = (0..PARACHUTE_LINES).map(tension_vr).collect();
                for i in 0..n {
                    assert_eq!(s.set_real(&vrs, &[300.0; PARACHUTE_LINES]), fmi2OK);
                    let st = s.step(i as f64 * 2e-4, 2e-4);
                    assert!(st == fmi2OK || st == fmi2Warning, "{st}: {:?}", s.errors());
                }
            }
        }
    }
}

/// A real argument: ordinary values near a typical size, and the edges.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Real {
    /// `typical * (1 + x / 2^15 * 0.3)`: within 30 % of the typical value.
    Near(i16),
    /// `x / 256 * typical`.
    Scaled(i8),
    Zero,
    NegativeZero,
    Nan,
    Infinity,
    NegativeInfinity,
    Huge,
    Tiny,
    Bits(u64),
}

impl Real {
    fn at(self, typical: f64) -> f64 {
        match self {
            Real::Near(x) => typical * (1.0 + x as f64 / 32768.0 * 0.3),
            Real::Scaled(x) => typical * x as f64 / 256.0,
            Real::Zero => 0.0,
            Real::NegativeZero => -0.0,
            Real::Nan => f64::NAN,
            Real::Infinity => f64::INFINITY,
            Real::NegativeInfinity => f64::NEG_INFINITY,
            Real::Huge => 1e300,
            Real::Tiny => 5e-324,
            Real::Bits(b) => f64::from_bits(b),
        }
    }
}

/// A value reference: mostly the unit's own, sometimes none of them.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Vr {
    Known(u8),
    Unknown(u32),
}

impl Vr {
    fn get(self, target: Target) -> u32 {
        match (self, target) {
            (Vr::Known(k), Target::NylonLine) => 1 + k as u32 % 16,
            (Vr::Known(k), Target::Parachute) => PARACHUTE.0[k as usize % PARACHUTE.0.len()],
            (Vr::Unknown(v), _) => v,
        }
    }
}

/// A string argument.
#[derive(Debug, Clone, Arbitrary)]
pub enum Text {
    Material(u8),
    Long(u16),
    Bytes(Vec<u8>),
    Null,
}

impl Text {
    /// The C string (None: a NULL pointer). NULs inside are dropped (C cannot carry them).
    fn c(&self) -> Option<CString> {
        let bytes: Vec<u8> = match self {
            Text::Material(k) => ["cord", "warp", "fill", "nylon", "", "/", "../cord.json"][*k as usize % 7].into(),
            Text::Long(n) => vec![b'm'; *n as usize],
            Text::Bytes(b) => b.iter().copied().filter(|&c| c != 0).collect(),
            Text::Null => return None,
        };
        Some(CString::new(bytes).expect("no NUL"))
    }
}

/// A communication step size: mostly ordinary (10 to 320 us: a few internal steps, so that a
/// fuzzer runs many sequences), sometimes an edge.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum StepSize {
    Typical(u8),
    Edge(Real),
}

impl StepSize {
    fn get(self) -> f64 {
        match self {
            StepSize::Typical(k) => 1e-5 * (1.0 + (k % 32) as f64),
            StepSize::Edge(r) => r.at(1e-3),
        }
    }
}

/// The communication point of a step: mostly the instance's time, sometimes off it.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Clock {
    Now,
    AlsoNow,
    Off(Real),
}

/// Which pointer an array argument gets.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Pointer {
    Valid,
    Null,
}

/// Where an FMU state argument comes from.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum StateRef {
    Held(u8),
    Null,
    Foreign,
}

/// How to change a serialized state before deserializing it.
#[derive(Debug, Clone, Arbitrary)]
pub enum Edit {
    None,
    Flip {
        at: u16,
        mask: u8,
    },
    Truncate(u16),
    Extend(Vec<u8>),
    /// The head of this blob and the tail of another held one, cut at the same place.
    Splice {
        other: u8,
        at: u16,
    },
}

#[derive(Debug, Clone, Arbitrary)]
pub enum Op {
    Setup {
        tolerance: Option<Real>,
        start: Real,
        stop: Option<Real>,
    },
    EnterInitialization,
    ExitInitialization,
    Terminate,
    Reset,
    SetReal {
        vrs: Vec<Vr>,
        values: Vec<Real>,
        pointer: Pointer,
    },
    GetReal {
        vrs: Vec<Vr>,
        pointer: Pointer,
    },
    SetInteger {
        vrs: Vec<Vr>,
        values: Vec<i32>,
    },
    GetInteger {
        vrs: Vec<Vr>,
    },
    SetBoolean {
        vrs: Vec<Vr>,
        values: Vec<i32>,
    },
    GetBoolean {
        vrs: Vec<Vr>,
    },
    SetString {
        vr: Vr,
        text: Text,
    },
    GetString {
        vrs: Vec<Vr>,
    },
    /// A step at the instance's time (or off it) of size `h`.
    DoStep {
        at: Clock,
        h: StepSize,
    },
    /// A call on NULL or on memory that is no component of this library (zeroed, large
    /// enough to read a header): it must return fmi2Error, and fmi2FreeInstance must ignore it.
    NotAnInstance {
        foreign: bool,
        function: u8,
    },
    /// The inputs of a step that moves the unit, near the typical ones: a line's length and
    /// velocity; a Parachute's tensions of its first and last lines.
    Drive {
        first: Real,
        second: Real,
    },
    GetState,
    SetState(StateRef),
    FreeState(StateRef),
    RoundTrip {
        from: u8,
        edit: Edit,
    },
    Debug {
        on: bool,
        categories: Vec<Text>,
    },
    Status {
        kind: u8,
        which: u8,
    },
    OutputDerivatives {
        vrs: Vec<Vr>,
        orders: Vec<i32>,
    },
    InputDerivatives {
        vrs: Vec<Vr>,
        orders: Vec<i32>,
        values: Vec<Real>,
    },
    CancelStep,
}

/// The FMI 2.0 Co-Simulation states the harness tracks (the standard's, not the unit's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
}

use Phase::*;

/// The states in which the FMI 2.0 call table allows each call (section 4.2.4, the
/// Co-Simulation state machine; a unit that never enters stepInProgress or stepFailed).
fn allowed(op: &Op) -> &'static [Phase] {
    const ANY: &[Phase] = &[Instantiated, Initialization, StepComplete, Terminated];
    match op {
        Op::Setup { .. } | Op::EnterInitialization => &[Instantiated],
        Op::ExitInitialization => &[Initialization],
        Op::Terminate | Op::DoStep { .. } => &[StepComplete],
        Op::Reset | Op::Debug { .. } | Op::GetState | Op::SetState(_) | Op::FreeState(_) | Op::RoundTrip { .. } => ANY,
        Op::GetReal { .. } | Op::GetInteger { .. } | Op::GetBoolean { .. } | Op::GetString { .. } => {
            &[Initialization, StepComplete, Terminated]
        }
        Op::SetReal { .. }
        | Op::SetInteger { .. }
        | Op::SetBoolean { .. }
        | Op::SetString { .. }
        | Op::Drive { .. }
        | Op::InputDerivatives { .. } => &[Instantiated, Initialization, StepComplete],
        Op::Status { .. } | Op::OutputDerivatives { .. } => &[StepComplete, Terminated],
        Op::CancelStep | Op::NotAnInstance { .. } => &[],
    }
}

/// A zeroed block standing for memory that is not this library's.
static FOREIGN: [u64; 64] = [0; 64];

fn foreign() -> *mut std::ffi::c_void {
    FOREIGN.as_ptr() as *mut std::ffi::c_void
}

/// Why a sequence broke an invariant.
pub type Broken = String;

/// Where a sequence starts: random calls rarely walk a fresh instance through initialization,
/// so most start from an initialized line, some from one that has moved.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Start {
    Instantiated,
    Initialized,
    Moved(u8),
}

/// What a sequence did, for the property test's check that the harness reaches deep states.
#[derive(Debug, Default, Clone, Copy)]
pub struct Reached {
    pub calls: usize,
    pub accepted_steps: usize,
    pub restores: usize,
}

/// Runs the sequence decoded from `data` on a fresh instance of `target`; `Err` names the
/// broken invariant.
pub fn run_bytes(target: Target, data: &[u8]) -> Result<Reached, Broken> {
    let mut u = Unstructured::new(data);
    let Ok(start) = Start::arbitrary(&mut u) else {
        return Ok(Reached::default());
    };
    // one call after another while the bytes last (a length prefix would make most short)
    let mut ops = Vec::new();
    while ops.len() < MAX_CALLS && !u.is_empty() {
        match Op::arbitrary(&mut u) {
            Ok(op) => ops.push(op),
            Err(_) => break,
        }
    }
    run(target, start, &ops)
}

/// Calls per sequence at most.
pub const MAX_CALLS: usize = 64;

/// The FMU states the sequence holds, each with the standard's state it was taken in (None:
/// unknown), the blobs serialized so far (for splices), and the state the last restore gave.
#[derive(Default)]
struct Held {
    states: Vec<(fmi2FMUstate, Option<Phase>)>,
    blobs: Vec<Vec<u8>>,
    restored: Option<Phase>,
}

pub fn run(target: Target, start: Start, ops: &[Op]) -> Result<Reached, Broken> {
    let s = target.instantiate();
    // the standard's state; None after an edited blob was accepted (its state is its own)
    let mut phase = Some(Instantiated);
    if !matches!(start, Start::Instantiated) {
        s.init();
        phase = Some(StepComplete);
    }
    if let Start::Moved(n) = start {
        target.move_on(&s, 1 + n as usize % 10);
    }
    let mut held = Held::default();
    let mut reached = Reached::default();
    let mut result = Ok(());
    for (i, op) in ops.iter().take(MAX_CALLS).enumerate() {
        reached.calls += 1;
        let before = s.snapshot();
        let (status, on_instance) = unsafe { call(target, &s, op, &mut held, phase) };
        let was = phase;
        let fail = |why: String| Err(format!("call {i} {op:?} in {was:?}: {why}"));
        if status == fmi2Fatal {
            result = fail("fmi2Fatal (a panic was caught, or an unchanged blob did not restore)".into());
            break;
        }
        if !on_instance {
            if status != fmi2Error {
                result = fail(format!("a call on no instance of this library returned {status}"));
                break;
            }
            continue;
        }
        if phase.is_some_and(|p| !allowed(op).contains(&p)) && status != fmi2Error {
            result = fail(format!(
                "not allowed in this state by the standard, but returned {status}"
            ));
            break;
        }
        if status == fmi2Error && s.snapshot() != before {
            result = fail("rejected (fmi2Error), but the serialized state changed".into());
            break;
        }
        if status == fmi2OK || status == fmi2Warning {
            phase = match op {
                Op::EnterInitialization => Some(Initialization),
                Op::ExitInitialization => Some(StepComplete),
                Op::Terminate => Some(Terminated),
                Op::Reset => Some(Instantiated),
                Op::SetState(_) | Op::RoundTrip { .. } => held.restored,
                _ => phase,
            };
            reached.restores += matches!(op, Op::SetState(_) | Op::RoundTrip { .. }) as usize;
            if matches!(op, Op::DoStep { .. }) {
                reached.accepted_steps += 1;
                let (st, out) = s.get_real(target.outputs());
                if st != fmi2OK || out.iter().any(|v| !v.is_finite()) {
                    result = fail(format!("after an accepted step the outputs are {st} {out:?}"));
                    break;
                }
            }
        }
    }
    for (mut st, _) in held.states.drain(..) {
        unsafe { fmi2FreeFMUstate(s.c, &mut st) };
    }
    result.map(|()| reached)
}

fn state_of(r: StateRef, held: &Held) -> (fmi2FMUstate, Option<Phase>) {
    match r {
        StateRef::Held(k) if !held.states.is_empty() => held.states[k as usize % held.states.len()],
        StateRef::Held(_) | StateRef::Null => (null_mut(), None),
        StateRef::Foreign => (foreign(), None),
    }
}

/// Makes the call; returns its status and whether it was made on the instance. A restore
/// leaves the standard's state it gives in `held.restored`.
unsafe fn call(target: Target, s: &Slave, op: &Op, held: &mut Held, phase: Option<Phase>) -> (fmi2Status, bool) {
    let c = s.c;
    let ids = |v: &[Vr]| -> Vec<u32> { v.iter().take(20).map(|x| x.get(target)).collect() };
    unsafe {
        match op {
            Op::Setup { tolerance, start, stop } => {
                let st = fmi2SetupExperiment(
                    c,
                    tolerance.is_some() as i32,
                    tolerance.map_or(0.0, |t| t.at(1e-6)),
                    start.at(1.0),
                    stop.is_some() as i32,
                    stop.map_or(0.0, |t| t.at(10.0)),
                );
                (st, true)
            }
            Op::EnterInitialization => (fmi2EnterInitializationMode(c), true),
            Op::ExitInitialization => (fmi2ExitInitializationMode(c), true),
            Op::Terminate => (fmi2Terminate(c), true),
            Op::Reset => (fmi2Reset(c), true),
            Op::SetReal { vrs, values, pointer } => {
                let v = ids(vrs);
                let x: Vec<f64> = (0..v.len()).map(|k| values.get(k).map_or(1.0, |r| r.at(1.0))).collect();
                let p = if matches!(pointer, Pointer::Null) {
                    null()
                } else {
                    x.as_ptr()
                };
                (fmi2SetReal(c, v.as_ptr(), v.len(), p), true)
            }
            Op::GetReal { vrs, pointer } => {
                let v = ids(vrs);
                let mut x = vec![0.0; v.len()];
                let p = if matches!(pointer, Pointer::Null) {
                    null_mut()
                } else {
                    x.as_mut_ptr()
                };
                (fmi2GetReal(c, v.as_ptr(), v.len(), p), true)
            }
            Op::SetInteger { vrs, values } => {
                let v = ids(vrs);
                let x: Vec<i32> = (0..v.len()).map(|k| values.get(k).copied().unwrap_or(0)).collect();
                (fmi2SetInteger(c, v.as_ptr(), v.len(), x.as_ptr()), true)
            }
            Op::GetInteger { vrs } => {
                let v = ids(vrs);
                let mut x = vec![0; v.len()];
                (fmi2GetInteger(c, v.as_ptr(), v.len(), x.as_mut_ptr()), true)
            }
            Op::SetBoolean { vrs, values } => {
                let v = ids(vrs);
                let x: Vec<i32> = (0..v.len()).map(|k| values.get(k).copied().unwrap_or(0)).collect();
                (fmi2SetBoolean(c, v.as_ptr(), v.len(), x.as_ptr()), true)
            }
            Op::GetBoolean { vrs } => {
                let v = ids(vrs);
                let mut x = vec![0; v.len()];
                (fmi2GetBoolean(c, v.as_ptr(), v.len(), x.as_mut_ptr()), true)
            }
            Op::SetString { vr, text } => {
                let t = text.c();
                let p: *const c_char = t.as_ref().map_or(null(), |t| t.as_ptr());
                let v = [vr.get(target)];
                (fmi2SetString(c, v.as_ptr(), 1, &p), true)
            }
            Op::GetString { vrs } => {
                let v = ids(vrs);
                let mut x: Vec<*const c_char> = vec![null(); v.len()];
                (fmi2GetString(c, v.as_ptr(), v.len(), x.as_mut_ptr()), true)
            }
            Op::NotAnInstance { foreign: f, function } => {
                let comp = if *f { foreign() } else { null_mut() };
                let (v, mut x, mut st) = ([vr::TENSION], [0.0], null_mut());
                let status = match function % 7 {
                    0 => fmi2DoStep(comp, 0.0, 1e-3, fmi2True),
                    1 => fmi2GetReal(comp, v.as_ptr(), 1, x.as_mut_ptr()),
                    2 => fmi2SetReal(comp, v.as_ptr(), 1, x.as_ptr()),
                    3 => fmi2Terminate(comp),
                    4 => fmi2Reset(comp),
                    5 => fmi2GetFMUstate(comp, &mut st),
                    _ => {
                        fmi2FreeInstance(comp);
                        fmi2Error
                    }
                };
                (status, false)
            }
            Op::DoStep { at, h } => {
                // at the instance's time, as fmi2LastSuccessfulTime says where it answers
                let mut t = 0.0;
                fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t);
                s.clear_log();
                let t = t + if let Clock::Off(k) = at { k.at(1e-3) } else { 0.0 };
                (fmi2DoStep(c, t, h.get(), fmi2True), true)
            }
            Op::Drive { first, second } => {
                let (v, x) = match target {
                    Target::NylonLine => ([vr::LENGTH, vr::RELATIVE_VELOCITY], [first.at(1.05), second.at(0.5)]),
                    Target::Parachute => (
                        [tension_vr(0), tension_vr(PARACHUTE_LINES - 1)],
                        [first.at(300.0), second.at(300.0)],
                    ),
                };
                (fmi2SetReal(c, v.as_ptr(), 2, x.as_ptr()), true)
            }
            Op::GetState => {
                let mut st: fmi2FMUstate = null_mut();
                let r = fmi2GetFMUstate(c, &mut st);
                if r == fmi2OK && !st.is_null() && held.states.len() < 8 {
                    held.states.push((st, phase));
                } else if !st.is_null() {
                    fmi2FreeFMUstate(c, &mut st);
                }
                (r, true)
            }
            Op::SetState(r) => {
                let (st, p) = state_of(*r, held);
                held.restored = p;
                (fmi2SetFMUstate(c, st), true)
            }
            Op::FreeState(r) => {
                let (mut st, _) = state_of(*r, held);
                let status = fmi2FreeFMUstate(c, &mut st);
                // a freed held state is forgotten: its pointer dangles now
                if let (StateRef::Held(k), true) = (r, status == fmi2OK && !held.states.is_empty()) {
                    let n = held.states.len();
                    held.states.remove(*k as usize % n);
                }
                (status, true)
            }
            Op::RoundTrip { from, edit } => {
                if held.states.is_empty() {
                    return (fmi2DeSerializeFMUstate(c, null(), 0, &mut null_mut()), true);
                }
                let (st, p) = held.states[*from as usize % held.states.len()];
                let (r, bytes) = s.serialize(st);
                if r != fmi2OK {
                    return (r, true);
                }
                let mut b = bytes.clone();
                match edit {
                    Edit::None => {}
                    Edit::Flip { at, mask } => {
                        if !b.is_empty() {
                            let k = *at as usize % b.len();
                            b[k] ^= (*mask).max(1);
                        }
                    }
                    Edit::Truncate(n) => b.truncate(*n as usize % (b.len() + 1)),
                    Edit::Extend(x) => b.extend_from_slice(x),
                    Edit::Splice { other, at } => {
                        if !held.blobs.is_empty() {
                            let o = &held.blobs[*other as usize % held.blobs.len()];
                            let k = (*at as usize).min(b.len()).min(o.len());
                            b.truncate(k);
                            b.extend_from_slice(&o[k..]);
                        }
                    }
                }
                if held.blobs.len() < 8 {
                    held.blobs.push(bytes.clone());
                }
                let mut out: fmi2FMUstate = null_mut();
                let r = fmi2DeSerializeFMUstate(c, b.as_ptr() as *const fmi2Byte, b.len(), &mut out);
                if r != fmi2OK || out.is_null() {
                    return (r, true);
                }
                // an accepted blob must give a state the instance takes; an unchanged one must
                held.restored = if b == bytes { p } else { None };
                let set = fmi2SetFMUstate(c, out);
                fmi2FreeFMUstate(c, &mut out);
                if b == bytes && set != fmi2OK {
                    return (fmi2Fatal, true);
                }
                (set, true)
            }
            Op::Debug { on, categories } => {
                let cs: Vec<Option<CString>> = categories.iter().take(8).map(|t| t.c()).collect();
                let ptrs: Vec<*const c_char> = cs.iter().map(|c| c.as_ref().map_or(null(), |c| c.as_ptr())).collect();
                (fmi2SetDebugLogging(c, *on as i32, ptrs.len(), ptrs.as_ptr()), true)
            }
            Op::Status { kind, which } => {
                let kind = *kind as i32 % 5;
                let (mut st, mut r, mut i, mut b, mut t) = (fmi2OK, 0.0, 0, 0, null());
                let status = match which % 5 {
                    0 => fmi2GetStatus(c, kind, &mut st),
                    1 => fmi2GetRealStatus(c, kind, &mut r),
                    2 => fmi2GetIntegerStatus(c, kind, &mut i),
                    3 => fmi2GetBooleanStatus(c, kind, &mut b),
                    _ => fmi2GetStringStatus(c, kind, &mut t),
                };
                (status, true)
            }
            Op::OutputDerivatives { vrs, orders } => {
                let v = ids(vrs);
                let o: Vec<i32> = (0..v.len()).map(|k| orders.get(k).copied().unwrap_or(1)).collect();
                let mut x = vec![0.0; v.len()];
                (
                    fmi2GetRealOutputDerivatives(c, v.as_ptr(), v.len(), o.as_ptr(), x.as_mut_ptr()),
                    true,
                )
            }
            Op::InputDerivatives { vrs, orders, values } => {
                let v = ids(vrs);
                let o: Vec<i32> = (0..v.len()).map(|k| orders.get(k).copied().unwrap_or(1)).collect();
                let x: Vec<f64> = (0..v.len()).map(|k| values.get(k).map_or(0.0, |r| r.at(1.0))).collect();
                (
                    fmi2SetRealInputDerivatives(c, v.as_ptr(), v.len(), o.as_ptr(), x.as_ptr()),
                    true,
                )
            }
            Op::CancelStep => (fmi2CancelStep(c), true),
        }
    }
}

#[cfg(test)]
mod property {
    use super::{Reached, Target};
    use std::cell::Cell;

    /// A few hundred random sequences per commit (the fuzz targets run the same harness for
    /// millions); they must keep the invariants, and between them reach accepted steps and
    /// restored states, or the harness would be testing only the front door.
    fn random_sequences_keep_the_invariants(target: Target, failure_file: &str) {
        let total = Cell::new(Reached::default());
        crate::support::random_bytes_keep(256, 4096, failure_file, |data| {
            let r = super::run_bytes(target, data)?;
            let t = total.get();
            total.set(Reached {
                calls: t.calls + r.calls,
                accepted_steps: t.accepted_steps + r.accepted_steps,
                restores: t.restores + r.restores,
            });
            Ok(())
        });
        let t = total.get();
        eprintln!("random call sequences on {target:?}: {t:?}");
        assert!(t.calls > 1000 && t.accepted_steps > 10 && t.restores > 5, "{t:?}");
    }

    #[test]
    fn random_call_sequences_keep_the_invariants() {
        random_sequences_keep_the_invariants(Target::NylonLine, "fmi-calls-failure.bin");
    }

    #[test]
    fn random_parachute_call_sequences_keep_the_invariants() {
        random_sequences_keep_the_invariants(Target::Parachute, "parachute-calls-failure.bin");
    }
}

#[cfg(test)]
#[path = "../support/regressions.rs"]
mod regressions;

/// Replays every input in `fuzz/regressions/DIR/` on `target`; returns how many there were.
#[cfg(test)]
fn replay(target: Target, dir: &str) -> usize {
    regressions::replay(dir, |data| {
        run_bytes(target, data).map_err(|why| format!("on {target:?}: {why}"))
    })
}

/// Every input that once broke an invariant, replayed: the fuzz targets start from them too.
/// NylonLine's are sequences of calls like any other, so the Parachute runs them as well.
#[test]
fn inputs_that_found_bugs_keep_the_invariants() {
    assert!(
        replay(Target::NylonLine, "fmi_calls") > 0,
        "no regression inputs in fuzz/regressions/fmi_calls"
    );
    for dir in ["fmi_calls", "parachute_calls"] {
        replay(Target::Parachute, dir);
    }
}
