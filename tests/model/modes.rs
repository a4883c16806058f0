//! The bit-for-bit check against the listing runs the listing's mode (every evaluation's history
//! kept, the acceleration turn test); Table 2, diagnose and the FMU run the per-step history with
//! the strain-rate turn test. docs/model.md ties the two: under 0.04 % on every cycle peak of
//! every dynamic Table 2 test (`madlot study history`). This holds it.

use madlot::campaign::table2::records;
use madlot::lab::study::fortran_against_per_step;

/// The bound docs/model.md states, %.
const BOUND_PERCENT: f64 = 0.04;

#[test]
fn the_listings_mode_and_the_per_step_mode_agree_on_every_table2_peak() {
    let rows = fortran_against_per_step();
    let dynamic = records().into_iter().filter(|r| r.is_dynamic()).count();
    assert_eq!(rows.len(), dynamic, "every dynamic Table 2 test is compared");
    for (id, first, later, cycles) in &rows {
        assert!(*cycles >= 2, "{id}: only {cycles} cycles to compare");
        assert!(
            *first < BOUND_PERCENT && *later < BOUND_PERCENT,
            "{id}: the two modes differ by {first:.3e} % (cycle 1) and {later:.3e} % (cycles 2-3)"
        );
    }
}
