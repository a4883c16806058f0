//! Units and shared constants: the one table of conversions between the report's British units
//! (ft, lbf, slug, in) and SI, and the constants that more than one layer uses.

/// Metres per foot (exact).
pub const M_PER_FT: f64 = 0.3048;
/// Newtons per pound-force (exact: 0.45359237 kg times 9.80665 m/s^2).
pub const N_PER_LBF: f64 = 4.4482216152605;
/// Metres per inch (exact).
pub const M_PER_IN: f64 = 0.0254;
/// Kilograms per slug (1 lbf s^2/ft).
pub const KG_PER_SLUG: f64 = N_PER_LBF / M_PER_FT;

/// The listings' gravity, ft/s^2 (`32.155` in `P(1)=AX=32.155-FTR/M`).
pub const G: f64 = 32.155;

/// Fabric sample width of the report's tests, in: the width estimated from the Table 2 fabric
/// tests (`madlot width`, docs/table2.md); the report does not print it.
pub const DEFAULT_FABRIC_WIDTH_IN: f64 = 2.17;
