//! FMU states: get/set and serialize/deserialize reproduce the continuation bit for bit,
//! fmi2Reset equals a fresh instance, and 28 instances on threads equal one at a time.

use crate::support::*;
use madlot::fmi::ffi::*;
use madlot::fmi::variables::vr;

fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter().map(|r| r.iter().map(|x| x.to_bits()).collect()).collect()
}

/// Continues the triangle motion from step `from` for `n` steps.
fn continue_from(s: &Slave, from: usize, n: usize, h: f64) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    for i in from..from + n {
        let t = i as f64 * h;
        let (l, v) = triangle(t, 1.0, 0.15, 1.5);
        assert_eq!(s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, v]), fmi2OK);
        assert!(s.step(t, h) <= fmi2Warning);
        out.push(s.outputs());
    }
    out
}

#[test]
fn get_set_state_reproduces_the_continuation_bit_for_bit() {
    let s = Slave::new("a");
    s.init();
    drive(&s, 130, 1e-3, 0.15, 1.5);
    let (st, state) = s.get_state();
    assert_eq!(st, fmi2OK);
    let first = continue_from(&s, 130, 200, 1e-3);
    assert_eq!(s.set_state(state), fmi2OK);
    let again = continue_from(&s, 130, 200, 1e-3);
    assert_eq!(bits(&first), bits(&again));
    // reusing the same state handle: fmi2GetFMUstate with *state != NULL overwrites it
    let mut reuse = state;
    assert_eq!(s.update_state(&mut reuse), fmi2OK);
    assert_eq!(reuse, state);
    assert_eq!(s.free_state(state), fmi2OK);
}

#[test]
fn serialized_state_restores_in_another_instance_bit_for_bit() {
    let a = Slave::new("a");
    assert_eq!(a.set_string(&[vr::MATERIAL], &["warp"]), fmi2OK);
    assert_eq!(a.set_real(&[vr::WIDTH, vr::KCR], &[0.05, 1.3]), fmi2OK);
    a.init();
    drive(&a, 170, 1e-3, 0.15, 1.5);
    let bytes = a.snapshot();
    let expect = continue_from(&a, 170, 150, 1e-3);

    let b = Slave::new("b"); // still Instantiated, default parameters
    let (st, state) = b.deserialize(&bytes);
    assert_eq!(st, fmi2OK);
    assert_eq!(b.set_state(state), fmi2OK);
    assert_eq!(b.free_state(state), fmi2OK);
    assert_eq!(b.get_string(vr::MATERIAL).1, "warp");
    assert_eq!(b.snapshot(), bytes, "re-serializing gives the same bytes");
    let got = continue_from(&b, 170, 150, 1e-3);
    assert_eq!(bits(&expect), bits(&got));
}

#[test]
fn reset_gives_the_same_run_as_a_fresh_instance() {
    let used = Slave::new("used");
    assert_eq!(used.set_string(&[vr::MATERIAL], &["fill"]), fmi2OK);
    assert_eq!(used.set_real(&[vr::UNSTRETCHED_LENGTH], &[2.0]), fmi2OK);
    used.init();
    drive(&used, 300, 1e-3, 0.2, 2.0);
    assert_eq!(used.reset(), fmi2OK);
    used.init();
    let fresh = Slave::new("fresh");
    fresh.init();
    assert_eq!(used.snapshot(), fresh.snapshot());
    assert_eq!(
        bits(&drive(&used, 400, 1e-3, 0.15, 1.5)),
        bits(&drive(&fresh, 400, 1e-3, 0.15, 1.5))
    );
}

fn scenario(k: usize) -> Vec<Vec<f64>> {
    let s = Slave::new(&format!("line{k}"));
    let material = ["cord", "warp", "fill"][k % 3];
    assert_eq!(s.set_string(&[vr::MATERIAL], &[material]), fmi2OK);
    assert_eq!(s.set_real(&[vr::UNSTRETCHED_LENGTH], &[1.0 + 0.05 * k as f64]), fmi2OK);
    s.init();
    drive(&s, 250, 1e-3, 0.12 + 0.002 * k as f64, 1.0 + 0.1 * k as f64)
}

#[test]
fn twenty_eight_instances_on_threads_equal_one_at_a_time() {
    let serial: Vec<_> = (0..28).map(|k| bits(&scenario(k))).collect();
    let handles: Vec<_> = (0..28)
        .map(|k| std::thread::spawn(move || bits(&scenario(k))))
        .collect();
    let threaded: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(serial, threaded);
    assert!(
        serial.iter().all(|run| run.iter().any(|r| f64::from_bits(r[0]) > 0.0)),
        "every line carried load"
    );
}
