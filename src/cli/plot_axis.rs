//! The load axis of a drop-test plot, in the units Table 2 gives.

use madlot::Material;

/// The divisor of the loads and the axis label: lbf per inch of width for a fabric, lbf for a
/// cord.
pub(crate) fn load_axis(material: &Material, width: f64) -> (f64, &'static str) {
    if material.is_fabric() {
        (width, "load FT (lbf/in)")
    } else {
        (1.0, "load FTR (lbf)")
    }
}
