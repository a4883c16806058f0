//! Every built-in curve is a piecewise cubic whose pieces must join at the interior knots:
//! in value, and (both are fitted cubic splines) in slope and curvature. A misread digit in a
//! knot, an ordinate or a coefficient breaks a join by far more than the printed rounding does.

use madlot::Material;
use madlot::core::spline::PiecewiseCubic;

/// Relative to the curve's scale (max |ordinate|, max |c1|, max |2 c2|). The printed numbers
/// carry 4 to 6 significant digits; their rounding leaves at most 1.4e-4 (warp loading,
/// curvature at knot 2); every misread found in the OCR text breaks a join by 3e-4 or more.
const TOLERANCE: [f64; 3] = [2.0e-4, 2.0e-4, 2.0e-4];

fn assert_joins(name: &str, curve: &PiecewiseCubic) {
    let m = curve.join_mismatch();
    for (k, what) in ["value", "slope", "curvature"].iter().enumerate() {
        assert!(
            m[k] <= TOLERANCE[k],
            "{name}: {what} mismatch {:.3e} above {:.1e} at an interior knot",
            m[k],
            TOLERANCE[k]
        );
    }
}

#[test]
fn every_builtin_curve_joins_at_its_knots() {
    for name in ["cord", "warp", "fill"] {
        let m = Material::builtin(name).unwrap();
        assert_joins(&format!("{name} loading"), &m.loading);
        assert_joins(&format!("{name} unloading"), &m.unloading);
    }
}

/// The check has teeth: the OCR's own readings of the resolved garbles fail it.
#[test]
fn the_ocr_readings_fail_the_join_check() {
    let cases: [(&str, bool, usize, usize, f64); 7] = [
        // (material, loading?, which array: 0 knots 1 values 2.. coefficient (piece, k), index, OCR value)
        ("cord", true, 0, 3, 0.179888),
        ("cord", true, 2, 4 * 3 + 2, -148210.0),
        ("cord", false, 2, 4 * 3, -71.035),
        ("warp", false, 2, 0, 98.799),
        ("fill", false, 1, 3, 9.9254),
        ("fill", false, 2, 2 * 3 + 1, -19.591),
        ("warp", true, 0, 3, 0.12893), // a made-up misread of a knot, for good measure
    ];
    for (name, loading, array, index, ocr) in cases {
        let m = Material::builtin(name).unwrap();
        let mut c = if loading {
            m.loading.clone()
        } else {
            m.unloading.clone()
        };
        match array {
            0 => c.knots[index] = ocr,
            1 => c.values[index] = ocr,
            _ => c.coefficients[index / 3][index % 3] = ocr,
        }
        let worst = c.join_mismatch().iter().cloned().fold(0.0, f64::max);
        // the last coefficient of the last piece only shows at the curve's end, not at a join
        let end_miss = if index == 4 * 3 + 2 && array == 2 {
            let r = c.right_end(4)[0];
            (r - c.values[5]).abs() / c.values.iter().fold(0.0f64, |a, v| a.max(v.abs()))
        } else {
            0.0
        };
        assert!(
            worst > 2.0e-4 || end_miss > 1e-2,
            "{name}: OCR value {ocr} passes the check (worst {worst:.2e})"
        );
    }
}
