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

/// Millimetres per inch (exact).
pub const MM_PER_IN: f64 = 25.4;
/// Centimetres per inch (exact).
const CM_PER_IN: f64 = 2.54;

/// The quantities the command line reads and prints, each in the units of a [`System`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Sample length, drop height, displacement: ft or m.
    Length,
    /// ft/s or m/s.
    Velocity,
    /// slug or kg.
    Mass,
    /// Load: lbf or N.
    Force,
    /// Fabric sample width: in or mm.
    Width,
    /// Fabric load per width: lbf/in or N/cm (the unit of fabric strength in EN ISO 13934).
    ForcePerWidth,
    /// A coefficient per degree of temperature: 1/degF or 1/degC.
    PerDegree,
}

/// The units a user reads and writes: the report's British ones (the core's own, so conversion
/// is the identity, bit for bit) or SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum System {
    #[default]
    British,
    Si,
}

impl System {
    /// `british` or `si`, as in `--units`.
    pub fn id(self) -> &'static str {
        match self {
            System::British => "british",
            System::Si => "si",
        }
    }

    /// The unit's symbol, as printed beside a number.
    pub fn unit(self, q: Quantity) -> &'static str {
        use Quantity::*;
        match (self, q) {
            (System::British, Length) => "ft",
            (System::British, Velocity) => "ft/s",
            (System::British, Mass) => "slug",
            (System::British, Force) => "lbf",
            (System::British, Width) => "in",
            (System::British, ForcePerWidth) => "lbf/in",
            (System::British, PerDegree) => "1/degF",
            (System::Si, Length) => "m",
            (System::Si, Velocity) => "m/s",
            (System::Si, Mass) => "kg",
            (System::Si, Force) => "N",
            (System::Si, Width) => "mm",
            (System::Si, ForcePerWidth) => "N/cm",
            (System::Si, PerDegree) => "1/degC",
        }
    }

    /// The unit as a column or field name's suffix (`load_lbf`, `velocity_mps`).
    pub fn suffix(self, q: Quantity) -> &'static str {
        match (self, q) {
            (System::British, Quantity::Velocity) => "ftps",
            (System::Si, Quantity::Velocity) => "mps",
            (System::British, Quantity::ForcePerWidth) => "lbf_per_in",
            (System::Si, Quantity::ForcePerWidth) => "N_per_cm",
            (System::British, Quantity::PerDegree) => "per_degF",
            (System::Si, Quantity::PerDegree) => "per_degC",
            (s, q) => s.unit(q),
        }
    }

    /// The factor from the core's (British) unit to this system's.
    fn factor(self, q: Quantity) -> f64 {
        match self {
            System::British => 1.0,
            System::Si => match q {
                Quantity::Length | Quantity::Velocity => M_PER_FT,
                Quantity::Mass => KG_PER_SLUG,
                Quantity::Force => N_PER_LBF,
                Quantity::Width => MM_PER_IN,
                Quantity::ForcePerWidth => N_PER_LBF / CM_PER_IN,
                // a degree Celsius is 1.8 degrees Fahrenheit
                Quantity::PerDegree => 1.8,
            },
        }
    }

    /// A core (British) value in this system.
    pub fn of_core(self, q: Quantity, v: f64) -> f64 {
        match self {
            System::British => v,
            System::Si => v * self.factor(q),
        }
    }

    /// A value in this system in the core's (British) unit.
    pub fn to_core(self, q: Quantity, v: f64) -> f64 {
        match self {
            System::British => v,
            System::Si => v / self.factor(q),
        }
    }
}

/// A converted value for reading: six significant digits, trailing zeros dropped
/// (`0.999744`, not `0.9997440000000001`; `55`, not `55.0000`).
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (5 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn british_is_the_identity_and_si_round_trips() {
        let all = [
            Quantity::Length,
            Quantity::Velocity,
            Quantity::Mass,
            Quantity::Force,
            Quantity::Width,
            Quantity::ForcePerWidth,
            Quantity::PerDegree,
        ];
        for q in all {
            let v = 0.1 + 1.0 / 3.0;
            assert_eq!(System::British.of_core(q, v).to_bits(), v.to_bits());
            assert_eq!(System::British.to_core(q, v).to_bits(), v.to_bits());
            let back = System::Si.to_core(q, System::Si.of_core(q, v));
            assert!((back / v - 1.0).abs() < 1e-15, "{q:?}: {back} vs {v}");
        }
        // the conversions themselves, from independent figures
        assert!((System::Si.of_core(Quantity::Force, 1.0) - 4.448_221_615).abs() < 1e-9);
        assert!((System::Si.of_core(Quantity::Mass, 1.0) - 14.593_902_94).abs() < 1e-7);
        assert!((System::Si.of_core(Quantity::ForcePerWidth, 1.0) - 1.751_268_36).abs() < 1e-8);
        assert_eq!(System::Si.of_core(Quantity::Length, 10.0), 3.048);
        assert_eq!(System::Si.unit(Quantity::ForcePerWidth), "N/cm");
        assert_eq!(short(0.9997440000000001), "0.999744");
        assert_eq!(short(55.0), "55");
        assert_eq!(short(3.998733), "3.99873");
        assert_eq!(System::British.suffix(Quantity::Velocity), "ftps");
    }
}
