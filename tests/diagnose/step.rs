//! The diagnosis's integration step: the studied one for drops like Table 2's, halved for a
//! faster drop until it has as many steps to its first peak as the rule asks.

use madlot::campaign::Campaign;
use madlot::diagnose::{STEP, STEPS_TO_PEAK, step_for};
use madlot::sim::droptest::MIN_STEPS_TO_PEAK;

fn table2_cord() -> Campaign {
    Campaign::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/src/data/campaigns/table2-cord"
    )))
    .unwrap()
}

/// Steps to the fastest drop's first peak at `dt`.
fn steps(c: &Campaign, dt: f64) -> f64 {
    c.max_drop_step().unwrap() * MIN_STEPS_TO_PEAK / dt
}

#[test]
fn table2_drops_get_the_studied_step() {
    let c = table2_cord();
    assert_eq!(step_for(&c), STEP);
    assert!(steps(&c, STEP) >= STEPS_TO_PEAK, "{}", steps(&c, STEP));
}

#[test]
fn a_faster_drop_gets_the_step_halved_until_it_is_resolved() {
    let mut c = table2_cord();
    // a ninth of the sample length: nine times as stiff, its first peak three times sooner
    c.tests[0].sample_length_ft /= 9.0;
    let dt = step_for(&c);
    assert_eq!(dt, STEP / 4.0, "{dt}");
    assert!(steps(&c, dt) >= STEPS_TO_PEAK && steps(&c, 2.0 * dt) < STEPS_TO_PEAK);
}
