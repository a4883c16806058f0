//! A small safe importer over the library's own `fmi2*` exports, for the FMU tests.
#![allow(dead_code)]

use madlot::fmi::description;
use madlot::fmi::exports::*;
use madlot::fmi::ffi::*;
use madlot::fmi::variables::vr;
use std::ffi::{CStr, CString, c_char};
use std::ptr::null_mut;
use std::sync::Mutex;

/// One logged message: status, category, text.
pub type Message = (fmi2Status, String, String);

#[derive(Default)]
pub struct Log(pub Mutex<Vec<Message>>);

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &*(env as *const Log) };
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    log.0.lock().unwrap().push((status, s(category), s(message)));
}

type PlainLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // The FMI logger is variadic; a non-variadic callee is what C importers (and fmpy) pass
    // too, and is ABI compatible on x86-64 when the FMU passes no variadic arguments.
    let logger: fmi2CallbackLogger =
        Some(unsafe { std::mem::transmute::<PlainLogger, VariadicLogger>(record as PlainLogger) });
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut _,
    }
}

/// `file:///.../src/materials`: the same JSON files the FMU ships in `resources/` (from the
/// repository root, or from `fuzz/`, whose targets include this file).
pub fn resource_uri() -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = [root.join("src/materials"), root.join("../src/materials")]
        .into_iter()
        .find(|d| d.is_dir())
        .expect("src/materials");
    format!("file://{}", dir.canonicalize().expect("src/materials").display())
}

pub struct Slave {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

pub const OUTPUTS: [u32; 5] = [
    vr::TENSION,
    vr::STRAIN,
    vr::CREEP_STRAIN,
    vr::RESIDUAL_STRAIN,
    vr::MAX_STRAIN,
];

impl Slave {
    pub fn try_new(
        name: &str,
        guid: &str,
        kind: fmi2Type,
        resources: Option<&str>,
        logging: bool,
    ) -> (Option<Slave>, Vec<Message>) {
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                kind,
                guid.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &cb,
                fmi2False,
                logging as i32,
            )
        };
        let msgs = log.0.lock().unwrap().clone();
        if c.is_null() {
            (None, msgs)
        } else {
            (Some(Slave { c, log }), msgs)
        }
    }

    pub fn new(name: &str) -> Slave {
        let uri = resource_uri();
        Slave::try_new(name, &description::guid(), fmi2CoSimulation, Some(&uri), true)
            .0
            .expect("instantiate")
    }

    /// A Parachute of `lines` lines (it needs no resources).
    pub fn parachute(name: &str, lines: usize) -> Slave {
        let guid = &madlot::fmi::parachute_variables::parachute(lines)
            .expect("a line count")
            .1;
        Slave::try_new(name, guid, fmi2CoSimulation, None, true)
            .0
            .expect("instantiate a Parachute")
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn clear_log(&self) {
        self.log.0.lock().unwrap().clear();
    }

    /// The messages logged with status fmi2Error.
    pub fn errors(&self) -> Vec<String> {
        self.messages()
            .into_iter()
            .filter(|m| m.0 == fmi2Error)
            .map(|m| m.2)
            .collect()
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            fmi2SetupExperiment(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit(&self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    /// setup(0), enter, exit; panics on failure.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0, None), fmi2OK);
        assert_eq!(self.enter(), fmi2OK);
        assert_eq!(self.exit(), fmi2OK);
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { fmi2Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { fmi2Reset(self.c) }
    }
    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn real(&self, r: u32) -> f64 {
        let (s, v) = self.get_real(&[r]);
        assert_eq!(s, fmi2OK);
        v[0]
    }
    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&OUTPUTS);
        assert!(s <= fmi2Warning);
        v
    }
    pub fn set_boolean(&self, vrs: &[u32], v: &[i32]) -> fmi2Status {
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    pub fn get_boolean(&self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        unsafe { fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }
    pub fn set_string(&self, vrs: &[u32], v: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = v.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ptrs: Vec<*const c_char> = cs.iter().map(|s| s.as_ptr()).collect();
        unsafe { fmi2SetString(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }
    pub fn get_string(&self, r: u32) -> (fmi2Status, String) {
        let mut p: fmi2String = std::ptr::null();
        let s = unsafe { fmi2GetString(self.c, &r, 1, &mut p) };
        let text = if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        (s, text)
    }
    pub fn debug_logging(&self, on: bool, cats: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = cats.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ptrs: Vec<*const c_char> = cs.iter().map(|s| s.as_ptr()).collect();
        unsafe { fmi2SetDebugLogging(self.c, on as i32, ptrs.len(), ptrs.as_ptr()) }
    }
    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        let st = unsafe { fmi2GetFMUstate(self.c, &mut s) };
        (st, s)
    }
    pub fn update_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2GetFMUstate(self.c, s) }
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, mut s: fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2FreeFMUstate(self.c, &mut s) }
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut n = 0usize;
        let st = unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut n) };
        if st != fmi2OK {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        (st, buf)
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        let st = unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s) };
        (st, s)
    }
    /// The whole instance state as bytes (get + serialize + free).
    pub fn snapshot(&self) -> Vec<u8> {
        let (st, s) = self.get_state();
        assert_eq!(st, fmi2OK);
        let (st, b) = self.serialize(s);
        assert_eq!(st, fmi2OK);
        assert_eq!(self.free_state(s), fmi2OK);
        b
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// The prescribed stretch-and-release motion: from `l0`, ramps at +-`v` between 0 and
/// `strain * l0` extension, with half-period `strain*l0/v`. Returns (length, velocity) at t for
/// the half-open interval [t, t+h) that starts at t.
pub fn triangle(t: f64, l0: f64, strain: f64, v: f64) -> (f64, f64) {
    let half = strain * l0 / v;
    let k = (t / half + 1e-9).floor();
    let tau = t - k * half;
    if (k as i64) % 2 == 0 {
        (l0 + v * tau, v)
    } else {
        (l0 + strain * l0 - v * tau, -v)
    }
}

/// Drives a slave through `n` steps of `h` with the triangle motion; returns outputs per step.
pub fn drive(s: &Slave, n: usize, h: f64, strain: f64, v: f64) -> Vec<Vec<f64>> {
    let l0 = s.real(vr::UNSTRETCHED_LENGTH);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * h;
        let (l, vel) = triangle(t, l0, strain, v);
        assert_eq!(s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, vel]), fmi2OK);
        let st = s.step(t, h);
        assert!(
            st == fmi2OK || st == fmi2Warning,
            "step at {t} returned {st}: {:?}",
            s.errors()
        );
        out.push(s.outputs());
    }
    out
}

/// The proptest twin of a fuzz target: `harness` on `cases` random byte strings of fewer than
/// `max_len` bytes. A failure's shrunk input goes to `target/tmp/FAILURE_FILE` (for
/// `fuzz/regressions/` and a replay with `cargo fuzz run`), and the test panics with it.
#[cfg(test)]
pub fn random_bytes_keep(
    cases: u32,
    max_len: usize,
    failure_file: &str,
    harness: impl Fn(&[u8]) -> Result<(), String>,
) {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestError, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases,
        ..Config::default()
    });
    let outcome = runner.run(&proptest::collection::vec(any::<u8>(), 0..max_len), |data| {
        harness(&data).map_err(TestCaseError::fail)
    });
    match outcome {
        Ok(()) => {}
        Err(TestError::Fail(why, data)) => {
            let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(failure_file);
            std::fs::write(&path, &data).unwrap();
            panic!("{why} (input written to {})", path.display());
        }
        Err(e) => panic!("{e}"),
    }
}
