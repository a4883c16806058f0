//! The Parachute unit through the library's C ABI: its committed description, its instantiation
//! by GUID beside NylonLine, get/set, stepping against the physics it wraps, states that only
//! it accepts, and a line wired to it in one process.

use super::support::Slave;
use madlot::fmi::description;
use madlot::fmi::ffi::*;
use madlot::fmi::parachute_variables::{self, vr};
use madlot::sim::parachute::{Parachute, ParachuteParams};

fn guid(n: usize) -> String {
    parachute_variables::parachute(n).unwrap().1.clone()
}

fn port(i: usize, off: u32) -> u32 {
    vr::LINE_BASE + vr::LINE_STRIDE * (i as u32 - 1) + off
}

fn parachute(n: usize) -> Slave {
    Slave::parachute("chute", n)
}

#[test]
fn committed_parachute_description_equals_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/Parachute.xml");
    let committed = std::fs::read_to_string(path).expect("modelDescription/Parachute.xml");
    let (unit, g) = parachute_variables::parachute(8).unwrap();
    let xml = description::model_description_of(unit);
    assert!(
        committed == xml,
        "{path} is stale: run `./fmu-build --write-model-description`"
    );
    assert_eq!(xml.matches("<ScalarVariable ").count(), unit.variables.len());
    for v in unit.variables.iter() {
        let tag = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert_eq!(xml.matches(&tag).count(), 1, "{}", v.name);
    }
    assert!(xml.contains(&format!("guid=\"{g}\"")) && xml.contains("variableNamingConvention=\"structured\""));
    assert!(xml.contains("name=\"line[8].relativeVelocity\"") && !xml.contains("line[9]"));
}

#[test]
fn each_guid_makes_its_own_unit_and_a_wrong_one_is_refused() {
    assert!(Slave::try_new("a", &guid(3), fmi2CoSimulation, None, false).0.is_some());
    assert!(
        Slave::try_new("b", &description::guid(), fmi2CoSimulation, None, false)
            .0
            .is_some()
    );
    let (s, msgs) = Slave::try_new(
        "c",
        "{00000000-0000-0000-0000-000000000000}",
        fmi2CoSimulation,
        None,
        false,
    );
    assert!(s.is_none());
    assert!(msgs.iter().any(|m| m.2.contains("Wrong GUID")), "{msgs:?}");
    // a 3-line Parachute has no line[4]
    let p = parachute(3);
    p.setup(0.0, None);
    p.enter();
    assert_eq!(p.set_real(&[port(4, vr::TENSION)], &[1.0]), fmi2Error);
    assert_eq!(p.set_real(&[port(3, vr::TENSION)], &[1.0]), fmi2OK);
}

#[test]
fn steps_as_the_physics_it_wraps() {
    let p = parachute(2);
    p.setup(0.0, None);
    p.enter();
    // payloadMass, snatchVelocity, a negative tension refused
    assert_eq!(p.set_real(&[2, 12], &[80.0, 3.0]), fmi2OK);
    assert_eq!(p.set_real(&[port(1, vr::TENSION)], &[-1.0]), fmi2Error);
    assert!(
        p.errors()
            .iter()
            .any(|e| e.contains("line[1].tension") && e.contains("must not be negative"))
    );
    assert_eq!(p.exit(), fmi2OK);
    let mut reference = Parachute::new(ParachuteParams {
        lines: 2,
        payload_mass: 80.0,
        snatch_velocity: 3.0,
        ..ParachuteParams::default()
    })
    .unwrap();
    let h = 1e-3;
    for i in 0..50 {
        let t = [100.0 * i as f64, 90.0 * i as f64];
        p.set_real(&[port(1, vr::TENSION), port(2, vr::TENSION)], &t);
        assert_eq!(p.step(i as f64 * h, h), fmi2OK);
        reference.do_step(&t, h).unwrap();
    }
    let o = reference.outputs();
    let got = p
        .get_real(&[
            vr::PAYLOAD_VELOCITY,
            vr::CANOPY_VELOCITY,
            port(2, vr::LENGTH),
            port(1, vr::RELATIVE_VELOCITY),
        ])
        .1;
    assert_eq!(
        got,
        vec![o.payload_velocity, o.canopy_velocity, o.line_length, o.line_velocity]
    );
    // parameters are fixed after initialization
    assert_eq!(p.set_real(&[2], &[90.0]), fmi2Error);
}

#[test]
fn states_round_trip_and_only_this_unit_takes_them() {
    let p = parachute(4);
    p.setup(0.0, None);
    p.init();
    for i in 0..10 {
        p.set_real(&[port(2, vr::TENSION)], &[50.0 * i as f64]);
        p.step(i as f64 * 1e-3, 1e-3);
    }
    let bytes = p.snapshot();
    let after = |s: &Slave, t0: usize| {
        for i in t0..t0 + 10 {
            s.set_real(&[port(2, vr::TENSION)], &[30.0]);
            s.step(i as f64 * 1e-3, 1e-3);
        }
        s.get_real(&[vr::PAYLOAD_POSITION, vr::CANOPY_VELOCITY]).1
    };
    let q = parachute(4);
    let (st, state) = q.deserialize(&bytes);
    assert_eq!(st, fmi2OK);
    assert_eq!(q.set_state(state), fmi2OK);
    assert_eq!(after(&q, 10), after(&p, 10));
    // another line count, and NylonLine, refuse it
    let five = parachute(5);
    assert_eq!(five.deserialize(&bytes).0, fmi2Error);
    assert!(
        five.errors().iter().any(|e| e.contains("4 lines")),
        "{:?}",
        five.errors()
    );
    let line = Slave::new("line");
    assert_eq!(line.deserialize(&bytes).0, fmi2Error);
    let (_, other) = line.get_state();
    assert_eq!(q.set_state(other), fmi2Error);
    assert!(
        q.errors()
            .iter()
            .any(|e| e.contains("not an FMU state of this 4-line Parachute"))
    );
}

#[test]
fn a_parameter_the_physics_refuses_is_named_as_the_fmu_names_it() {
    let p = parachute(2);
    p.setup(0.0, None);
    p.enter();
    // coneAngle 2 rad passes its bound (>= 0) but not the physics ([0, pi/2))
    assert_eq!(p.set_real(&[9], &[2.0]), fmi2OK);
    assert_eq!(p.exit(), fmi2Error);
    let e = p.errors();
    assert!(
        e.iter()
            .any(|m| m.contains("parameter coneAngle (valueReference 9)") && m.contains("pi/2")),
        "{e:?}"
    );
    // corrected, initialization completes
    assert_eq!(p.set_real(&[9], &[0.3]), fmi2OK);
    assert_eq!(p.exit(), fmi2OK);
}
