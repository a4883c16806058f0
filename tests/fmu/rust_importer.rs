//! `NylonLine.fmu` in a second, independent importer: the rust-fmi `fmi` crate (0.8.0, FMI 2.0 only).
//!
//! The crate unzips the packaged FMU, parses its `modelDescription.xml` with its own schema
//! (fmi-schema), `dlopen`s `binaries/linux64/NylonLine.so` and drives it through the bindgen
//! bindings of the official headers (fmi-sys). Nothing of this library's FMI code is used on the
//! importer side: value references are looked up by name in the FMU's own model description.
//!
//! The FMU is packaged fresh for the test (`./fmu-build --output <CARGO_TARGET_TMPDIR>/...`),
//! so it is never stale: `fmu-build` runs `cargo build --release` first, a no-op when the
//! library is up to date. The run is compared with the library's own [`madlot::sim::line::Line`]
//! driven by the same inputs.
//!
//! Building the `fmi` crate needs libclang (`apt-get install libclang-dev`; `tests/run` does it).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use madlot::core::material::Source;
use madlot::sim::line::{Line, LineParams};
use std::ffi::CString;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

/// Communication step, s.
const H: f64 = 1e-3;
/// Steps: stretch, release, stretch again, release again (100 ms each).
const STEPS: usize = 400;
/// Relative velocity of the ends during a ramp, m/s: 15 % strain of 1 m in 100 ms.
const SPEED: f64 = 1.5;
const RAMP_STEPS: usize = 100;
/// Agreement of the FMU (through the importer) with the library: |dT| <= TOL * max(|T|, 1 N).
/// Both run the same code with the same inputs, so the difference is expected to be 0; the
/// bound leaves room only for a different floating-point code generation of the two builds.
const TOL: f64 = 1e-9;

/// The freshly packaged FMU (built once per test binary).
fn fmu() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu_rust_importer");
        std::fs::create_dir_all(&dir).expect("create the FMU directory");
        let path = dir.join("NylonLine.fmu");
        let out = Command::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fmu-build"))
            .arg("--output")
            .arg(&path)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run ./fmu-build");
        assert!(
            out.status.success(),
            "./fmu-build --output {} failed: {}\n{}",
            path.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(path.is_file(), "./fmu-build did not write {}", path.display());
        path
    })
}

/// The value reference of `name` in the FMU's own model description.
fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name} in the FMU's modelDescription.xml"))
        .value_reference
}

/// Length at the start of step `i` and the relative velocity held over it.
fn motion(i: usize) -> (f64, f64) {
    let ramp = i / RAMP_STEPS;
    let k = (i % RAMP_STEPS) as f64 * H;
    let top = 1.0 + SPEED * RAMP_STEPS as f64 * H;
    if ramp % 2 == 0 {
        (1.0 + SPEED * k, SPEED)
    } else {
        (top - SPEED * k, -SPEED)
    }
}

struct Vrs {
    length: u32,
    velocity: u32,
    tension: u32,
    strain: u32,
}

/// An initialized Co-Simulation instance: material cord, unstretchedLength 1 m, at rest.
fn instance(import: &Fmi2Import, name: &str) -> (InstanceCS, Vrs) {
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "NylonLine");
    let cs = md.co_simulation.as_ref().expect("a CoSimulation interface");
    assert_eq!(cs.model_identifier, "NylonLine");
    let vrs = Vrs {
        length: vr(import, "length"),
        velocity: vr(import, "relativeVelocity"),
        tension: vr(import, "tension"),
        strain: vr(import, "strain"),
    };
    let mut inst = import.instantiate_cs(name, false, true).expect("fmi2Instantiate");
    assert_eq!(Common::get_version(&inst), "2.0");
    Common::setup_experiment(&mut inst, None, 0.0, None).expect("fmi2SetupExperiment");
    Common::enter_initialization_mode(&mut inst).expect("fmi2EnterInitializationMode");
    inst.set_string(&[vr(import, "material")], &[CString::new("cord").unwrap()])
        .expect("set material");
    inst.set_real(&[vr(import, "unstretchedLength")], &[1.0])
        .expect("set unstretchedLength");
    inst.set_real(&[vrs.length, vrs.velocity], &[1.0, 0.0])
        .expect("set the inputs");
    Common::exit_initialization_mode(&mut inst).expect("fmi2ExitInitializationMode");
    let mut m = [CString::default()];
    inst.get_string(&[vr(import, "material")], &mut m)
        .expect("get material");
    assert_eq!(m[0].to_str().unwrap(), "cord");
    (inst, vrs)
}

/// Tension after each step, N, from the instance.
fn run_fmu(inst: &mut InstanceCS, vrs: &Vrs, steps: std::ops::Range<usize>) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(steps.len());
    for i in steps {
        let (l, v) = motion(i);
        inst.set_real(&[vrs.length, vrs.velocity], &[l, v])
            .expect("set the inputs");
        inst.do_step(i as f64 * H, H, true)
            .unwrap_or_else(|e| panic!("fmi2DoStep at step {i}: {e:?}"));
        let mut y = [f64::NAN; 2];
        inst.get_real(&[vrs.tension, vrs.strain], &mut y)
            .expect("get the outputs");
        out.push((y[0], y[1]));
    }
    out
}

/// The same run with the library's own line.
fn run_library() -> Vec<(f64, f64)> {
    let (src, origin) = Source::resolve("cord", &[]).unwrap().read().unwrap();
    let params = LineParams {
        unstretched_length: 1.0,
        ..LineParams::default()
    };
    let mut line = Line::new(&src, &origin, params, 1.0, 0.0).unwrap();
    (0..STEPS)
        .map(|i| {
            let (l, v) = motion(i);
            line.do_step(l, v, H).expect("library step");
            let o = line.outputs();
            (o.tension, o.strain)
        })
        .collect()
}

#[test]
fn stretch_and_release_through_the_fmi_crate_agrees_with_the_library() {
    let import: Fmi2Import = fmi::import::from_path(fmu()).expect("import NylonLine.fmu");
    let (mut inst, vrs) = instance(&import, "line1");
    let fmu = run_fmu(&mut inst, &vrs, 0..STEPS);
    Common::terminate(&mut inst).expect("fmi2Terminate");
    let lib = run_library();

    let tension: Vec<f64> = fmu.iter().map(|p| p.0).collect();
    for (i, &t) in tension.iter().enumerate() {
        assert!(t.is_finite() && t >= 0.0, "tension {t} N after step {i}");
    }
    // Strain follows the prescribed length: 15 % at the end of each stretch.
    assert!(
        (fmu[RAMP_STEPS - 1].1 - 0.15).abs() < 1e-9,
        "strain {}",
        fmu[RAMP_STEPS - 1].1
    );
    let peak = tension.iter().cloned().fold(0.0, f64::max);
    assert!(peak > 100.0, "peak tension {peak} N");
    // Each ramp: tension rises over the stretches and falls over the releases. Once slack in a
    // release (tension 0 below the residual strain) the model can report a single-step blip
    // of a fraction of a newton (0.29 N at strain 0.018 in this run, the library does the
    // same), so the falls are checked to 0.5 % of the peak; the rises exactly.
    let slack_blip = 5e-3 * peak;
    for r in 0..STEPS / RAMP_STEPS {
        let seg = &tension[r * RAMP_STEPS..(r + 1) * RAMP_STEPS];
        let (first, last) = (seg[0], seg[RAMP_STEPS - 1]);
        if r % 2 == 0 {
            assert!(last > first + 100.0, "stretch {r}: tension {first} -> {last} N");
            for w in seg.windows(2) {
                assert!(w[1] >= w[0], "stretch {r}: tension fell from {} to {} N", w[0], w[1]);
            }
        } else {
            assert!(last < first - 100.0, "release {r}: tension {first} -> {last} N");
            for w in seg.windows(2) {
                assert!(
                    w[1] <= w[0] + slack_blip,
                    "release {r}: tension rose from {} to {} N",
                    w[0],
                    w[1]
                );
            }
        }
    }

    // Same inputs through the library's own API.
    let mut worst = 0.0f64;
    for (i, (f, l)) in fmu.iter().zip(&lib).enumerate() {
        let d = (f.0 - l.0).abs() / l.0.abs().max(1.0);
        worst = worst.max(d);
        assert!(d <= TOL, "step {i}: FMU tension {} N, library {} N", f.0, l.0);
        assert!(
            (f.1 - l.1).abs() <= TOL,
            "step {i}: FMU strain {}, library {}",
            f.1,
            l.1
        );
    }
    eprintln!(
        "fmi crate vs madlot::sim::line over {STEPS} steps: peak {peak:.3} N, worst relative difference {worst:e}"
    );
}

#[test]
fn fmu_state_through_the_fmi_crate_replays_the_continuation() {
    let import: Fmi2Import = fmi::import::from_path(fmu()).expect("import NylonLine.fmu");
    let (mut inst, vrs) = instance(&import, "line2");
    run_fmu(&mut inst, &vrs, 0..150);
    let state = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst.serialize_fmu_state(&state).expect("fmi2SerializeFMUstate");
    let first = run_fmu(&mut inst, &vrs, 150..250);

    inst.set_fmu_state(&state).ok().expect("fmi2SetFMUstate");
    let again = run_fmu(&mut inst, &vrs, 150..250);
    assert_eq!(first, again, "continuation after fmi2SetFMUstate");

    // A second instance restored from the serialized bytes continues the same way.
    let (mut other, _) = instance(&import, "line3");
    let restored = other.deserialize_fmu_state(&bytes).expect("fmi2DeSerializeFMUstate");
    other
        .set_fmu_state(&restored)
        .ok()
        .expect("fmi2SetFMUstate (deserialized)");
    let copy = run_fmu(&mut other, &vrs, 150..250);
    assert_eq!(
        first, copy,
        "continuation in another instance from the serialized state"
    );
    // The continuation is not trivial: it releases to slack and stretches again.
    assert!(first.iter().all(|p| p.0.is_finite() && p.0 >= 0.0));
    assert!(first.iter().any(|p| p.0 == 0.0) && first.iter().any(|p| p.0 > 100.0));
}
