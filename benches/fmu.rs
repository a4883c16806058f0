//! Nanoseconds per `fmi2DoStep` of 1 ms of `NylonLine.fmu`, against the library doing the same work.
//! `cargo bench --bench fmu`; the numbers go into docs/performance.md (section "FMU").
//!
//! The FMU side is the shipped binary: the bench packages the FMU (`./fmu-build --output
//! <target>/bench-fmu/NylonLine.fmu`), extracts `binaries/linux64/NylonLine.so` from the zip and
//! loads it with `dlopen` (libloading), reading the GUID from the packaged modelDescription.xml.
//! A step is what a master does per communication step: `fmi2SetReal` (length, relativeVelocity),
//! `fmi2DoStep`, `fmi2GetReal` (tension). The library side is `Line::do_step` + `Line::outputs`
//! on `madlot::sim::line` with the same material (cord), parameters (unstretchedLength 1 m) and motion.
//!
//! The motion is a stretch-and-release cycle: the ends move apart at 1.5 m/s for 100 ms (15 %
//! strain), together for 100 ms, twice; after 400 steps both sides go back to the state at t = 0
//! (`fmi2SetFMUstate` / a clone of the initial line), so both measure the same 400 steps
//! whatever the number of iterations criterion picks. The restore is included in the timing
//! (one per 400 steps).
//!
//! Besides h = 1 ms (100 internal RK4 sub-steps), h = 10 us (one sub-step) shows the fixed cost
//! of the FMI layer per call. After the runs the ratio FMU / library of criterion's estimates
//! (the slopes it prints as `time`) is printed, then a paired measurement: both sides
//! alternating in rounds of 400 ms of motion, the median of the per-round ratios, which a
//! background load on the machine disturbs much less than two runs one after the other.

use criterion::{Criterion, black_box};
use libloading::Library;
use madlot::core::material::Source;
use madlot::fmi::ffi::*;
use madlot::sim::line::{Line, LineParams};
use std::ffi::{CString, c_char};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant, SystemTime};

const SPEED: f64 = 1.5;
const CYCLE_TIME: f64 = 0.4;
const RAMP_TIME: f64 = 0.1;
const STEP_SIZES: [(&str, f64); 2] = [("doStep_1ms", 1e-3), ("doStep_10us", 1e-5)];
const PAIRED_ROUNDS: usize = 101;

// Value references of NylonLine (docs/fmu.md), checked against the packaged XML below.
const VR_VELOCITY: u32 = 1;
const VR_LENGTH: u32 = 2;
const VR_TENSION: u32 = 3;
const VR_UNSTRETCHED_LENGTH: u32 = 8;
const VR_MATERIAL: u32 = 15;

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"))
}

fn criterion_dir() -> PathBuf {
    std::env::var_os("CRITERION_HOME")
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join("criterion"))
}

/// Length at time `t` of a step and the velocity held over it.
fn motion(t: f64) -> (f64, f64) {
    let k = (t / RAMP_TIME + 1e-9).floor();
    let tau = t - k * RAMP_TIME;
    if (k as i64) % 2 == 0 {
        (1.0 + SPEED * tau, SPEED)
    } else {
        (1.0 + SPEED * RAMP_TIME - SPEED * tau, -SPEED)
    }
}

/// Packages the FMU and extracts its binary; returns (path of NylonLine.so, GUID).
fn packaged_binary() -> (PathBuf, String) {
    let dir = target_dir().join("bench-fmu");
    std::fs::create_dir_all(&dir).expect("create target/bench-fmu");
    let fmu = dir.join("NylonLine.fmu");
    let status = Command::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fmu-build"))
        .arg("--output")
        .arg(&fmu)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("run ./fmu-build");
    assert!(status.success(), "./fmu-build --output {} failed", fmu.display());
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open the FMU")).expect("read the FMU");
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .expect("modelDescription.xml")
        .read_to_string(&mut xml)
        .expect("read modelDescription.xml");
    let mut so = Vec::new();
    zip.by_name("binaries/linux64/NylonLine.so")
        .expect("binaries/linux64/NylonLine.so")
        .read_to_end(&mut so)
        .expect("read NylonLine.so");
    let path = dir.join("NylonLine.so");
    std::fs::write(&path, so).expect("write NylonLine.so");
    let attr = |start: &str, name: &str| -> String {
        let from = xml
            .find(start)
            .unwrap_or_else(|| panic!("{start} in modelDescription.xml"));
        let key = format!("{name}=\"");
        let i = from + xml[from..].find(&key).expect("attribute") + key.len();
        xml[i..i + xml[i..].find('"').expect("closing quote")].to_string()
    };
    for (name, vr) in [
        ("relativeVelocity", VR_VELOCITY),
        ("length", VR_LENGTH),
        ("tension", VR_TENSION),
        ("unstretchedLength", VR_UNSTRETCHED_LENGTH),
        ("material", VR_MATERIAL),
    ] {
        let found = attr(&format!("name=\"{name}\""), "valueReference");
        assert_eq!(found, vr.to_string(), "value reference of {name}");
    }
    (path, attr("<fmiModelDescription", "guid"))
}

unsafe extern "C" fn quiet_logger(
    _env: fmi2ComponentEnvironment,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _message: fmi2String,
) {
}

type PlainLogger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
type VariadicLogger =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// The FMI functions the bench calls, resolved from the loaded library.
struct Api {
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    setup_experiment: fmi2SetupExperimentTYPE,
    enter_init: fmi2EnterInitializationModeTYPE,
    exit_init: fmi2ExitInitializationModeTYPE,
    set_real: fmi2SetRealTYPE,
    get_real: fmi2GetRealTYPE,
    set_string: fmi2SetStringTYPE,
    do_step: fmi2DoStepTYPE,
    get_state: fmi2GetFMUstateTYPE,
    set_state: fmi2SetFMUstateTYPE,
    free_state: fmi2FreeFMUstateTYPE,
    _lib: Library,
}

impl Api {
    fn load(path: &Path) -> Api {
        // SAFETY: the library is our own FMU binary; its initializers have no preconditions.
        let lib = unsafe { Library::new(path) }.expect("dlopen NylonLine.so");
        macro_rules! sym {
            ($name:literal, $ty:ty) => {
                // SAFETY: the symbol's type is the FMI 2.0 typedef the library is checked against.
                *unsafe { lib.get::<$ty>($name.as_bytes()) }.expect($name)
            };
        }
        Api {
            instantiate: sym!("fmi2Instantiate", fmi2InstantiateTYPE),
            free_instance: sym!("fmi2FreeInstance", fmi2FreeInstanceTYPE),
            setup_experiment: sym!("fmi2SetupExperiment", fmi2SetupExperimentTYPE),
            enter_init: sym!("fmi2EnterInitializationMode", fmi2EnterInitializationModeTYPE),
            exit_init: sym!("fmi2ExitInitializationMode", fmi2ExitInitializationModeTYPE),
            set_real: sym!("fmi2SetReal", fmi2SetRealTYPE),
            get_real: sym!("fmi2GetReal", fmi2GetRealTYPE),
            set_string: sym!("fmi2SetString", fmi2SetStringTYPE),
            do_step: sym!("fmi2DoStep", fmi2DoStepTYPE),
            get_state: sym!("fmi2GetFMUstate", fmi2GetFMUstateTYPE),
            set_state: sym!("fmi2SetFMUstate", fmi2SetFMUstateTYPE),
            free_state: sym!("fmi2FreeFMUstate", fmi2FreeFMUstateTYPE),
            _lib: lib,
        }
    }
}

/// One initialized instance (cord, unstretchedLength 1 m, at rest) and its state at t = 0.
struct Slave<'a> {
    api: &'a Api,
    c: fmi2Component,
    start: fmi2FMUstate,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl<'a> Slave<'a> {
    fn new(api: &'a Api, guid: &str) -> Slave<'a> {
        let logger: fmi2CallbackLogger =
            Some(unsafe { std::mem::transmute::<PlainLogger, VariadicLogger>(quiet_logger as PlainLogger) });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let name = CString::new("bench").unwrap();
        let guid = CString::new(guid).unwrap();
        let cord = CString::new("cord").unwrap();
        let ok = |s: fmi2Status, what: &str| assert_eq!(s, fmi2OK, "{what}");
        // SAFETY: FMI 2.0 calling sequence with valid pointers that outlive the calls.
        unsafe {
            let c = (api.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                fmi2False,
                fmi2False,
            );
            assert!(!c.is_null(), "fmi2Instantiate");
            ok((api.setup_experiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "setup");
            ok((api.enter_init)(c), "enter");
            let m: [*const c_char; 1] = [cord.as_ptr()];
            ok((api.set_string)(c, &VR_MATERIAL, 1, m.as_ptr()), "material");
            ok((api.set_real)(c, &VR_UNSTRETCHED_LENGTH, 1, &1.0), "unstretchedLength");
            ok(
                (api.set_real)(c, [VR_LENGTH, VR_VELOCITY].as_ptr(), 2, [1.0, 0.0].as_ptr()),
                "inputs",
            );
            ok((api.exit_init)(c), "exit");
            let mut start = std::ptr::null_mut();
            ok((api.get_state)(c, &mut start), "get state");
            Slave {
                api,
                c,
                start,
                _callbacks: callbacks,
            }
        }
    }

    /// One communication step as a master makes it; returns the tension.
    #[inline]
    fn step(&self, t: f64, h: f64) -> f64 {
        let (l, v) = motion(t);
        let vrs = [VR_LENGTH, VR_VELOCITY];
        let mut tension = 0.0;
        // SAFETY: as in `new`.
        unsafe {
            let s1 = (self.api.set_real)(self.c, vrs.as_ptr(), 2, [l, v].as_ptr());
            let s2 = (self.api.do_step)(self.c, t, h, fmi2True);
            let s3 = (self.api.get_real)(self.c, &VR_TENSION, 1, &mut tension);
            debug_assert!(s1 == fmi2OK && s2 <= fmi2Warning && s3 <= fmi2Warning);
            if s2 > fmi2Warning {
                panic!("fmi2DoStep({t}, {h}) returned {s2}");
            }
        }
        tension
    }

    fn restart(&self) {
        // SAFETY: as in `new`; `start` is a state of this instance.
        assert_eq!(unsafe { (self.api.set_state)(self.c, self.start) }, fmi2OK);
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: as in `new`.
        unsafe {
            (self.api.free_state)(self.c, &mut self.start);
            (self.api.free_instance)(self.c);
        }
    }
}

fn library_line() -> Line {
    let (src, origin) = Source::resolve("cord", &[]).unwrap().read().unwrap();
    let params = LineParams {
        unstretched_length: 1.0,
        ..LineParams::default()
    };
    Line::new(&src, &origin, params, 1.0, 0.0).unwrap()
}

fn benches(c: &mut Criterion, api: &Api, guid: &str) {
    for (group, h) in STEP_SIZES {
        let steps = (CYCLE_TIME / h).round() as usize;
        let mut g = c.benchmark_group(group);
        // A longer measurement than criterion's 5 s: the two sides differ by a few percent.
        g.measurement_time(Duration::from_secs(10));
        let slave = Slave::new(api, guid);
        // The same run both ways first: the comparison is between equal work.
        let fmu: Vec<f64> = (0..steps).map(|i| slave.step(i as f64 * h, h)).collect();
        let mut line = library_line();
        for (i, &f) in fmu.iter().enumerate() {
            let (l, v) = motion(i as f64 * h);
            line.do_step(l, v, h).unwrap();
            let d = (line.outputs().tension - f).abs();
            assert!(
                d <= 1e-9 * f.abs().max(1.0),
                "step {i}: FMU {f} N, library {} N",
                line.outputs().tension
            );
        }
        g.bench_function("fmu_dlopen", |b| {
            // criterion calls this closure more than once (warm-up, samples): start over each time.
            slave.restart();
            let mut i = 0usize;
            b.iter(|| {
                if i == steps {
                    slave.restart();
                    i = 0;
                }
                let t = black_box(slave.step(i as f64 * h, black_box(h)));
                i += 1;
                t
            })
        });
        let start = library_line();
        g.bench_function("library", |b| {
            let mut line = start.clone();
            let mut i = 0usize;
            b.iter(|| {
                if i == steps {
                    line = start.clone();
                    i = 0;
                }
                let (l, v) = motion(i as f64 * h);
                let _ = black_box(line.do_step(black_box(l), black_box(v), black_box(h)));
                i += 1;
                line.outputs().tension
            })
        });
        g.finish();
    }
}

/// Library and FMU alternating, 400 ms of motion each per round (the order swapped every
/// round), so that a background load hits both sides alike. Returns the medians over the
/// rounds of ns per step (FMU, library) and of the per-round ratio.
fn paired(api: &Api, guid: &str, h: f64, rounds: usize) -> (f64, f64, f64) {
    let steps = (CYCLE_TIME / h).round() as usize;
    let slave = Slave::new(api, guid);
    let start = library_line();
    let fmu_run = || {
        slave.restart();
        let t0 = Instant::now();
        for i in 0..steps {
            black_box(slave.step(i as f64 * h, black_box(h)));
        }
        t0.elapsed().as_secs_f64() * 1e9 / steps as f64
    };
    let library_run = || {
        let mut line = start.clone();
        let t0 = Instant::now();
        for i in 0..steps {
            let (l, v) = motion(i as f64 * h);
            let _ = black_box(line.do_step(black_box(l), black_box(v), black_box(h)));
            black_box(line.outputs().tension);
        }
        t0.elapsed().as_secs_f64() * 1e9 / steps as f64
    };
    let (mut f, mut l, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..rounds {
        let (a, b) = if k % 2 == 0 {
            let a = fmu_run();
            (a, library_run())
        } else {
            let b = library_run();
            (fmu_run(), b)
        };
        f.push(a);
        l.push(b);
        r.push(a / b);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (median(&mut f), median(&mut l), median(&mut r))
}

/// criterion's estimate in ns, if it was measured in this run.
fn mean_ns(group: &str, id: &str, since: SystemTime) -> Option<f64> {
    let path = criterion_dir().join(group).join(id).join("new").join("estimates.json");
    let modified = std::fs::metadata(&path).ok()?.modified().ok()?;
    if modified < since {
        return None;
    }
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    // The typical value criterion prints: the slope of the linear sampling, else the mean.
    v["slope"]["point_estimate"]
        .as_f64()
        .or_else(|| v["mean"]["point_estimate"].as_f64())
}

fn main() {
    let since = SystemTime::now();
    let (so, guid) = packaged_binary();
    let api = Api::load(&so);
    let mut c = Criterion::default()
        .output_directory(&criterion_dir())
        .configure_from_args();
    benches(&mut c, &api, &guid);
    c.final_summary();
    for (group, h) in STEP_SIZES {
        if let (Some(f), Some(l)) = (mean_ns(group, "fmu_dlopen", since), mean_ns(group, "library", since)) {
            println!(
                "{group}: criterion: fmi2DoStep through dlopen {f:.0} ns, library {l:.0} ns, ratio {:.4}",
                f / l
            );
            let (pf, pl, pr) = paired(&api, &guid, h, PAIRED_ROUNDS);
            println!(
                "{group}: paired ({PAIRED_ROUNDS} alternating rounds of {CYCLE_TIME} s, medians): \
                 fmi2DoStep through dlopen {pf:.0} ns, library {pl:.0} ns, ratio {pr:.4}"
            );
        }
    }
}
