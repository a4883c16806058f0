//! FMI 2.0 CS state machine and every rejection: each returns fmi2Error, logs a reason through
//! the logger, and leaves the instance exactly as it was (compared through its serialized state).

use crate::support::*;
use madlot::fmi::description;
use madlot::fmi::exports::*;
use madlot::fmi::ffi::*;
use madlot::fmi::variables::vr;

/// An initialized cord line that has moved a bit.
fn running() -> Slave {
    let s = Slave::new("line");
    s.init();
    drive(&s, 20, 1e-3, 0.15, 1.5);
    s
}

/// `f` must be rejected with a logged error containing `needle`, and change nothing.
fn rejected(s: &Slave, needle: &str, f: impl FnOnce(&Slave) -> fmi2Status) {
    let outs = s.get_real(&OUTPUTS).1; // first: in initialization mode this builds the line
    let before = s.snapshot();
    s.clear_log();
    assert_eq!(f(s), fmi2Error);
    let errs = s.errors();
    assert!(
        errs.iter().any(|m| m.contains(needle)),
        "expected an error containing {needle:?}, got {errs:?}"
    );
    assert_eq!(s.snapshot(), before, "a rejected call changed the instance");
    let after = s.get_real(&OUTPUTS).1;
    for (a, b) in outs.iter().zip(&after) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn wrong_guid_type_or_name_gives_null_and_a_message() {
    let uri = resource_uri();
    let (s, msgs) = Slave::try_new(
        "x",
        "{00000000-0000-0000-0000-000000000000}",
        fmi2CoSimulation,
        Some(&uri),
        false,
    );
    assert!(s.is_none());
    assert!(
        msgs.iter().any(|m| m.0 == fmi2Error && m.2.contains("Wrong GUID")),
        "{msgs:?}"
    );
    let (s, msgs) = Slave::try_new("x", &description::guid(), fmi2ModelExchange, Some(&uri), false);
    assert!(s.is_none());
    assert!(msgs.iter().any(|m| m.2.contains("Co-Simulation only")), "{msgs:?}");
    let (s, msgs) = Slave::try_new("", &description::guid(), fmi2CoSimulation, Some(&uri), false);
    assert!(s.is_none());
    assert!(msgs.iter().any(|m| m.2.contains("instanceName")), "{msgs:?}");
    // a name that is not UTF-8 is refused as such, not as an empty one
    let log = Box::new(Log::default());
    let cb = callbacks(&log);
    let (bad, guid) = (c"\xff\xfe", std::ffi::CString::new(description::guid()).unwrap());
    let c = unsafe {
        fmi2Instantiate(
            bad.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let msgs = log.0.lock().unwrap().clone();
    assert!(
        msgs.iter().any(|m| m.2.contains("instanceName is not valid UTF-8")),
        "{msgs:?}"
    );
    let c = unsafe {
        fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            c"g".as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn calls_in_the_wrong_state_are_illegal_call_sequences() {
    let s = Slave::new("line");
    let ill = "Illegal call sequence";
    // Instantiated
    rejected(&s, ill, |s| s.step(0.0, 1e-3));
    rejected(&s, ill, |s| s.exit());
    rejected(&s, ill, |s| s.terminate());
    rejected(&s, ill, |s| s.get_real(&[vr::TENSION]).0);
    rejected(&s, ill, |s| unsafe { fmi2CancelStep(s.c) });
    assert_eq!(s.setup(0.0, Some(1.0)), fmi2OK);
    assert_eq!(s.enter(), fmi2OK);
    // InitializationMode
    rejected(&s, ill, |s| s.enter());
    rejected(&s, ill, |s| s.setup(0.0, None));
    rejected(&s, ill, |s| s.step(0.0, 1e-3));
    assert_eq!(s.exit(), fmi2OK);
    // StepComplete
    rejected(&s, ill, |s| s.exit());
    rejected(&s, ill, |s| s.enter());
    rejected(&s, ill, |s| s.setup(0.0, None));
    assert_eq!(s.step(0.0, 1e-3), fmi2OK);
    assert_eq!(s.terminate(), fmi2OK);
    // Terminated
    rejected(&s, ill, |s| s.step(1e-3, 1e-3));
    rejected(&s, ill, |s| s.terminate());
    rejected(&s, ill, |s| s.set_real(&[vr::LENGTH], &[1.0]));
    assert_eq!(
        s.get_real(&[vr::TENSION]).0,
        fmi2OK,
        "outputs stay readable after terminate"
    );
    assert_eq!(s.reset(), fmi2OK);
    s.init();
    assert_eq!(s.step(0.0, 1e-3), fmi2OK);
}

#[test]
fn bad_step_sizes_and_communication_points_are_rejected() {
    let s = running();
    let t = 20e-3;
    rejected(&s, "communicationStepSize", |s| s.step(t, 0.0));
    rejected(&s, "communicationStepSize", |s| s.step(t, -1e-3));
    rejected(&s, "communicationStepSize", |s| s.step(t, f64::NAN));
    rejected(&s, "communicationStepSize", |s| s.step(t, f64::INFINITY));
    // a step of more than ten million internal steps would run for hours (1e300: for ever)
    rejected(&s, "longer than this unit takes", |s| s.step(t, 1e300));
    rejected(&s, "longer than this unit takes", |s| s.step(t, 101.0));
    rejected(&s, "currentCommunicationPoint", |s| s.step(t + 1e-3, 1e-3));
    rejected(&s, "currentCommunicationPoint", |s| s.step(f64::NAN, 1e-3));
    let (l, v) = triangle(t, 1.0, 0.15, 1.5);
    assert_eq!(s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, v]), fmi2OK);
    assert_eq!(s.step(t, 1e-3), fmi2OK);
}

#[test]
fn a_step_past_the_stop_time_is_rejected() {
    let s = Slave::new("line");
    assert_eq!(s.setup(0.0, Some(2e-3)), fmi2OK);
    assert_eq!(s.enter(), fmi2OK);
    assert_eq!(s.exit(), fmi2OK);
    assert_eq!(s.step(0.0, 1e-3), fmi2OK);
    rejected(&s, "stopTime", |s| s.step(1e-3, 5e-3));
    assert_eq!(s.step(1e-3, 1e-3), fmi2OK);
}

#[test]
fn unknown_value_references_are_rejected_for_every_type() {
    let s = running();
    rejected(&s, "unknown value reference 999", |s| {
        s.set_real(&[vr::LENGTH, 999], &[1.0, 2.0])
    });
    rejected(&s, "unknown value reference 999", |s| s.get_real(&[vr::TENSION, 999]).0);
    rejected(&s, "unknown value reference", |s| s.set_boolean(&[vr::TENSION], &[1]));
    rejected(&s, "unknown value reference", |s| s.get_string(vr::LENGTH).0);
    rejected(&s, "unknown value reference 7", |s| {
        let mut v = 0;
        unsafe { fmi2GetInteger(s.c, &7, 1, &mut v) }
    });
}

#[test]
fn non_finite_inputs_and_bad_parameters_are_rejected() {
    let s = running();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        rejected(&s, "must be finite", |s| s.set_real(&[vr::LENGTH], &[bad]));
        rejected(&s, "must be finite", |s| s.set_real(&[vr::RELATIVE_VELOCITY], &[bad]));
    }
    // the first value is good, the second bad: nothing is applied
    rejected(&s, "must be finite", |s| {
        s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[1.1, f64::NAN])
    });
    let fresh = Slave::new("p");
    rejected(&fresh, "must be positive", |s| {
        s.set_real(&[vr::UNSTRETCHED_LENGTH], &[0.0])
    });
    rejected(&fresh, "must be positive", |s| s.set_real(&[vr::WIDTH], &[-1.0]));
    rejected(&fresh, "must not be negative", |s| s.set_real(&[vr::KDP], &[-0.5]));
    rejected(&fresh, "must be finite", |s| s.set_real(&[vr::KRL], &[f64::NAN]));
    // every bound is the variable table's, the one behind modelDescription.xml's `min`
    rejected(&s, "must not be negative", |s| s.set_real(&[vr::LENGTH], &[-1.0]));
    for v in madlot::fmi::variables::VARIABLES
        .iter()
        .filter(|v| v.bound.min().is_some())
    {
        let below = v.bound.min().unwrap() - 1.0;
        let target = if v.causality == madlot::fmi::variables::Causality::Input {
            &s
        } else {
            &fresh
        };
        rejected(target, "must", |s| s.set_real(&[v.vr], &[below]));
    }
}

#[test]
fn fixed_parameters_and_outputs_cannot_be_set_after_initialization() {
    let s = running();
    rejected(&s, "fixed parameter", |s| s.set_real(&[vr::UNSTRETCHED_LENGTH], &[2.0]));
    rejected(&s, "fixed parameter", |s| s.set_real(&[vr::KCR], &[2.0]));
    rejected(&s, "fixed parameter", |s| s.set_boolean(&[vr::RUPTURE], &[1]));
    rejected(&s, "fixed parameter", |s| s.set_string(&[vr::MATERIAL], &["warp"]));
    rejected(&s, "is an output", |s| s.set_real(&[vr::TENSION], &[1.0]));
    // inputs are settable
    assert_eq!(s.set_real(&[vr::LENGTH], &[1.01]), fmi2OK);
}

#[test]
fn corrupt_or_foreign_serialized_states_are_rejected() {
    let s = running();
    let good = s.snapshot();
    let mut flipped = good.clone();
    flipped[30] ^= 0x10;
    let mut foreign = good.clone();
    foreign[..8].copy_from_slice(b"SOMEONES");
    let mut newer = good.clone();
    newer[8] = 99;
    for (bytes, needle) in [
        (flipped, "checksum"),
        (foreign, "bad magic"),
        (newer, "version 99"),
        (good[..good.len() - 3].to_vec(), "checksum"),
        (vec![1, 2, 3], "too short"),
        (Vec::new(), "too short"),
    ] {
        rejected(&s, needle, |s| s.deserialize(&bytes).0);
    }
    rejected(&s, "not an FMU state", |s| s.set_state(std::ptr::null_mut()));
    // and the good one still restores
    let (st, h) = s.deserialize(&good);
    assert_eq!(st, fmi2OK);
    assert_eq!(s.set_state(h), fmi2OK);
    assert_eq!(s.free_state(h), fmi2OK);
}

#[test]
fn materials_by_name_resource_path_and_bad_names() {
    let s = Slave::new("m");
    assert_eq!(
        s.set_string(&[vr::MATERIAL], &["warp.json"]),
        fmi2OK,
        "{:?}",
        s.errors()
    );
    assert_eq!(s.setup(0.0, None), fmi2OK);
    assert_eq!(s.enter(), fmi2OK);
    assert_eq!(s.get_string(vr::MATERIAL), (fmi2OK, "warp.json".to_string()));
    rejected(&s, "no%%such##file", |s| {
        s.set_string(&[vr::MATERIAL], &["no%such#file"])
    });
    assert_eq!(s.get_string(vr::MATERIAL).1, "warp.json");
    let abs = format!("{}/src/materials/fill.json", env!("CARGO_MANIFEST_DIR"));
    assert_eq!(s.set_string(&[vr::MATERIAL], &[&abs]), fmi2OK);
    assert_eq!(s.exit(), fmi2OK);
    assert!(
        s.messages()
            .iter()
            .any(|m| m.1 == "logEvents" && m.2.contains("fill.json"))
    );
}

#[test]
fn a_relative_material_path_is_found_in_resources_then_the_working_directory() {
    // a user's file next to the model (relative to the host's working directory, which cargo
    // sets to the package root), not in the FMU's resources/
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("user-materials");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("my-cord.json");
    std::fs::write(&file, madlot::core::material::BUILTIN[0].1).unwrap();
    let root = std::env::current_dir().unwrap();
    let relative = file
        .strip_prefix(&root)
        .expect("the target dir is below the working directory");
    let s = Slave::new("user");
    assert_eq!(
        s.set_string(&[vr::MATERIAL], &[relative.to_str().unwrap()]),
        fmi2OK,
        "{:?}",
        s.errors()
    );
    s.init();
    assert!(s.messages().iter().any(|m| m.2.contains("my-cord.json")));
    // resources first: `cord.json` is the FMU's own
    let r = Slave::new("res");
    assert_eq!(r.set_string(&[vr::MATERIAL], &["cord.json"]), fmi2OK);
    // nowhere: both places named
    let n = Slave::new("none");
    assert_eq!(n.set_string(&[vr::MATERIAL], &["nowhere/mine.json"]), fmi2Error);
    let e = n.errors().join("\n");
    assert!(
        e.contains("not found") && e.contains("src/materials/nowhere/mine.json"),
        "{e}"
    );
    assert!(e.contains(&format!("{}/nowhere/mine.json", root.display())), "{e}");
}

#[test]
fn resource_location_in_either_uri_form_or_null() {
    let dir = format!("{}/src/materials", env!("CARGO_MANIFEST_DIR"));
    for uri in [
        format!("file://{dir}"),
        format!("file:{dir}"),
        format!("file://localhost{dir}/"),
    ] {
        let (s, _) = Slave::try_new("r", &description::guid(), fmi2CoSimulation, Some(&uri), false);
        let s = s.unwrap();
        assert_eq!(
            s.set_string(&[vr::MATERIAL], &["cord.json"]),
            fmi2OK,
            "{uri}: {:?}",
            s.errors()
        );
    }
    let (s, _) = Slave::try_new("r", &description::guid(), fmi2CoSimulation, None, false);
    let s = s.unwrap();
    assert_eq!(s.set_string(&[vr::MATERIAL], &["fill"]), fmi2OK);
    s.init();
    assert_eq!(s.step(0.0, 1e-3), fmi2OK);
}

#[test]
fn unsupported_functions_log_and_fail() {
    let s = running();
    rejected(&s, "cannot interpolate inputs", |s| {
        let order = 1;
        let v = 0.0;
        unsafe { fmi2SetRealInputDerivatives(s.c, &vr::LENGTH, 1, &order, &v) }
    });
    rejected(&s, "maxOutputDerivativeOrder", |s| {
        let order = 1;
        let mut v = 0.0;
        unsafe { fmi2GetRealOutputDerivatives(s.c, &vr::TENSION, 1, &order, &mut v) }
    });
    let mut t = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(s.c, fmi2LastSuccessfulTime, &mut t) },
        fmi2OK
    );
    assert!((t - 20e-3).abs() < 1e-12);
}

#[test]
fn debug_logging_categories_are_honoured() {
    let s = Slave::new("log");
    assert_eq!(s.debug_logging(true, &["logStatusError", "logBogus"]), fmi2Error);
    assert!(s.errors().iter().any(|m| m.contains("unknown log category")));
    // errors only among the debug categories: events (the init message) stay silent, but the
    // model's range warnings are no debug messages and still reach the host
    assert_eq!(s.debug_logging(true, &["logStatusError"]), fmi2OK);
    s.clear_log();
    s.init();
    drive(&s, 400, 1e-3, 0.30, 1.5); // beyond the cord's loading spline: range warnings
    let m = s.messages();
    assert!(!m.is_empty() && m.iter().all(|m| m.1 == "logStatusWarning"), "{m:?}");
    s.clear_log();
    assert_eq!(s.step(0.0, 1e-3), fmi2Error);
    assert_eq!(s.messages().len(), 1);
    // all off: the debug category only; errors still reach the host
    assert_eq!(s.debug_logging(false, &[]), fmi2OK);
    s.clear_log();
    assert_eq!(s.step(0.0, 1e-3), fmi2Error);
    assert_eq!(s.errors().len(), 1);
    // named off: silent
    assert_eq!(s.debug_logging(false, &["logStatusError", "logStatusWarning"]), fmi2OK);
    s.clear_log();
    assert_eq!(s.step(0.0, 1e-3), fmi2Error);
    assert!(s.messages().is_empty());
}

#[test]
fn every_step_outside_the_model_warns_and_each_excursion_is_logged_once() {
    // logging off: the model's range warnings are logged all the same
    let s = Slave::try_new(
        "w",
        &description::guid(),
        fmi2CoSimulation,
        Some(&resource_uri()),
        false,
    )
    .0
    .unwrap();
    s.init();
    let mut statuses = Vec::new();
    let mut strains = Vec::new();
    let l0 = 1.0;
    for i in 0..600 {
        let t = i as f64 * 1e-3;
        let (l, v) = triangle(t, l0, 0.30, 1.5);
        s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, v]);
        statuses.push(s.step(t, 1e-3));
        // the loading strain ELO = EL - EC is what the loading spline is read at
        strains.push(s.real(vr::STRAIN) - s.real(vr::CREEP_STRAIN));
    }
    let warnings: Vec<String> = s
        .messages()
        .into_iter()
        .filter(|m| m.1 == "logStatusWarning")
        .map(|m| m.2)
        .collect();
    // a step whose end is beyond the cord's loading spline (ELO 0.2375) is outside the model
    let end = madlot::Material::builtin("cord").unwrap().valid_strain().1;
    for (k, (&st, &e)) in statuses.iter().zip(&strains).enumerate() {
        if e > end + 1e-3 {
            assert_eq!(st, fmi2Warning, "step {k} at strain {e}");
        }
        if e < end - 0.05 {
            assert_eq!(st, fmi2OK, "step {k} at strain {e}");
        }
    }
    // the triangle goes beyond the spline twice: two excursions, each logged once
    let runs = statuses
        .windows(2)
        .filter(|w| w[0] == fmi2OK && w[1] == fmi2Warning)
        .count();
    let elo = warnings.iter().filter(|m| m.contains("ELO left")).count();
    assert_eq!(runs, 2, "{statuses:?}");
    assert_eq!(elo, runs, "{warnings:?}");

    let r = Slave::new("rupture");
    assert_eq!(r.set_boolean(&[vr::RUPTURE], &[1]), fmi2OK);
    assert_eq!(r.set_real(&[vr::RUPTURE_STRAIN], &[0.1]), fmi2OK);
    r.init();
    let out = drive(&r, 300, 1e-3, 0.15, 1.5);
    let events: Vec<String> = r
        .messages()
        .into_iter()
        .filter(|m| m.2.contains("ruptured"))
        .map(|m| m.2)
        .collect();
    assert_eq!(events.len(), 1, "{events:?}");
    let first = out.iter().position(|o| o[1] >= 0.1).unwrap();
    assert!(out[first - 1][0] > 0.0);
    assert!(out[first..].iter().all(|o| o[0] == 0.0));
}

#[test]
fn a_length_that_moves_without_its_velocity_is_warned_about_once() {
    // the README's stretch driven by length alone: relativeVelocity left at 0
    let s = Slave::new("length-only");
    s.init();
    let mut statuses = Vec::new();
    for i in 0..100 {
        let t = i as f64 * 1e-3;
        assert_eq!(s.set_real(&[vr::LENGTH], &[1.0 + 1.5 * t]), fmi2OK);
        statuses.push(s.step(t, 1e-3));
    }
    assert_eq!(statuses[0], fmi2OK, "nothing to compare on the first step");
    assert!(statuses[1..].iter().all(|&st| st == fmi2Warning), "{statuses:?}");
    let said: Vec<String> = s
        .messages()
        .into_iter()
        .filter(|m| m.1 == "logStatusWarning" && m.2.contains("relativeVelocity"))
        .map(|m| m.2)
        .collect();
    assert_eq!(said.len(), 1, "{said:?}");
    assert!(
        said[0].contains("length changed at 1.5") && said[0].contains("was 0 m/s"),
        "{}",
        said[0]
    );

    // both inputs set, velocity reversing at the corners: no warning
    let ok = Slave::new("consistent");
    ok.init();
    for i in 0..400 {
        let t = i as f64 * 1e-3;
        let (l, v) = triangle(t, 1.0, 0.10, 1.5);
        ok.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, v]);
        assert_eq!(ok.step(t, 1e-3), fmi2OK, "step {i}");
    }
    // a velocity of the wrong sign
    let neg = Slave::new("sign");
    neg.init();
    for i in 0..5 {
        let t = i as f64 * 1e-3;
        neg.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[1.0 + 1.5 * t, -1.5]);
        let st = neg.step(t, 1e-3);
        assert_eq!(st, if i == 0 { fmi2OK } else { fmi2Warning });
    }
}

#[test]
fn velocity_from_length_lets_a_master_drive_with_length_alone() {
    // the README's stretch, once with both inputs and once with length alone and the velocity
    // derived by the unit
    let both = Slave::new("both");
    both.init();
    let derived = Slave::new("derived");
    assert_eq!(derived.set_boolean(&[vr::VELOCITY_FROM_LENGTH], &[1]), fmi2OK);
    derived.init();
    let mut out = [Vec::new(), Vec::new()];
    for i in 0..=120 {
        let t = i as f64 * 1e-3;
        let l = 1.0 + 1.5 * t;
        assert_eq!(both.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, 1.5]), fmi2OK);
        // relativeVelocity left at 0, and ignored
        assert_eq!(derived.set_real(&[vr::LENGTH], &[l]), fmi2OK);
        assert_eq!(both.step(t, 1e-3), fmi2OK);
        assert_eq!(derived.step(t, 1e-3), fmi2OK, "step {i}: no disagreement to warn about");
        out[0].push(both.outputs()[0]);
        out[1].push(derived.outputs()[0]);
    }
    // the first step has no previous length (velocity 0); from then on the derived velocity is
    // the true 1.5 m/s and the tension follows within a percent
    let (a, b) = (out[0][119], out[1][119]);
    assert!(
        a > 100.0 && (b / a - 1.0).abs() < 0.01,
        "tension at 0.12 s: {a} N with both inputs, {b} N derived"
    );
    assert!(derived.messages().iter().all(|m| m.1 != "logStatusWarning"));
    let mut flag = [0];
    assert_eq!(derived.get_boolean(&[vr::VELOCITY_FROM_LENGTH], &mut flag), fmi2OK);
    assert_eq!(flag[0], 1);
    // a fixed parameter: not after initialization
    assert_eq!(derived.set_boolean(&[vr::VELOCITY_FROM_LENGTH], &[0]), fmi2Error);
}

#[test]
fn inputs_that_change_over_a_step_are_not_a_disagreement() {
    use madlot::fmi::nylon_line::inputs_disagree;
    // a sled decelerating from 4 to 3 m/s over a step: the length moved at 3.5 m/s
    assert!(!inputs_disagree(3.5, 4.0, 3.0));
    // held velocity, reversed at the step's end (the README's corners) or within the step
    assert!(!inputs_disagree(1.5, 1.5, -1.5));
    assert!(!inputs_disagree(-1.5, 1.5, -1.5));
    assert!(!inputs_disagree(0.5, 1.5, -1.5));
    // at rest
    assert!(!inputs_disagree(0.0, 0.0, 0.0));
    // velocity left at zero, or negated, or a length not updated
    assert!(inputs_disagree(1.5, 0.0, 0.0));
    assert!(inputs_disagree(1.5, -1.5, -1.5));
    assert!(inputs_disagree(0.0, 1.5, 1.5));
}
