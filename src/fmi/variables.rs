//! The one table of the unit's variables: names, value references, causality, variability,
//! units and start values. `modelDescription.xml` is generated from it ([`super::description`])
//! and the get/set dispatch of [`super::instance`] reads it.

/// Value references (unique across all types, for readability).
pub mod vr {
    pub const RELATIVE_VELOCITY: u32 = 1;
    pub const LENGTH: u32 = 2;
    pub const TENSION: u32 = 3;
    pub const STRAIN: u32 = 4;
    pub const CREEP_STRAIN: u32 = 5;
    pub const RESIDUAL_STRAIN: u32 = 6;
    pub const MAX_STRAIN: u32 = 7;
    pub const UNSTRETCHED_LENGTH: u32 = 8;
    pub const WIDTH: u32 = 9;
    pub const KRL: u32 = 10;
    pub const KCR: u32 = 11;
    pub const KDP: u32 = 12;
    pub const RUPTURE_STRAIN: u32 = 13;
    pub const RUPTURE: u32 = 14;
    pub const MATERIAL: u32 = 15;
    pub const VELOCITY_FROM_LENGTH: u32 = 16;
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// The type and start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// A Real; `None` for calculated outputs.
    Real(Option<f64>),
    Boolean(bool),
    String(&'static str),
}

impl Start {
    pub fn type_name(&self) -> &'static str {
        match self {
            Start::Real(_) => "Real",
            Start::Boolean(_) => "Boolean",
            Start::String(_) => "String",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Borrowed in the static tables; owned where names are made per port (`line[3].tension`).
    pub name: Cow<'static, str>,
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// SI unit, one of [`UNITS`]; `None` for dimensionless.
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    /// The values a variable admits: its `min` in `modelDescription.xml`, and what `fmi2SetReal`
    /// checks.
    pub bound: Bound,
    pub description: &'static str,
    /// Outputs: the inputs they depend on directly (ModelStructure/Outputs).
    pub depends_on: &'static [&'static str],
    /// Outputs: inputs and parameters their initial value depends on (InitialUnknowns).
    pub initial_depends_on: &'static [&'static str],
}

/// A lower bound of a Real variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    None,
    /// `x >= m`.
    AtLeast(f64),
    /// `x > m` (written as `min = m`: the description has no exclusive bound).
    Above(f64),
}

impl Bound {
    /// The `min` attribute of the description.
    pub fn min(self) -> Option<f64> {
        match self {
            Bound::None => None,
            Bound::AtLeast(m) | Bound::Above(m) => Some(m),
        }
    }

    pub fn admits(self, x: f64) -> bool {
        match self {
            Bound::None => true,
            Bound::AtLeast(m) => x >= m,
            Bound::Above(m) => x > m,
        }
    }

    /// What an inadmissible value was told, e.g. "must be positive".
    pub fn requirement(self) -> String {
        match self {
            Bound::None => String::new(),
            Bound::AtLeast(0.0) => "must not be negative".to_string(),
            Bound::Above(0.0) => "must be positive".to_string(),
            Bound::AtLeast(m) => format!("must be at least {m}"),
            Bound::Above(m) => format!("must be above {m}"),
        }
    }
}

/// A unit with its SI base-unit exponents and its display units (name, factor), where
/// `value_display = factor * value_unit`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub display: &'static [(&'static str, f64)],
}

impl Unit {
    /// A unit with exponents `[kg, m, s, rad]`.
    pub const fn si(name: &'static str, e: [i32; 4], display: &'static [(&'static str, f64)]) -> Unit {
        Unit {
            name,
            kg: e[0],
            m: e[1],
            s: e[2],
            rad: e[3],
            display,
        }
    }
}

use crate::core::units::{DEFAULT_FABRIC_WIDTH_IN, M_PER_FT, M_PER_IN, N_PER_LBF};
use std::borrow::Cow;

/// NylonLine's units.
pub const UNITS: [Unit; 3] = [
    Unit::si("m", [0, 1, 0, 0], &[("ft", 1.0 / M_PER_FT), ("in", 1.0 / M_PER_IN)]),
    Unit::si("m/s", [0, 1, -1, 0], &[("ft/s", 1.0 / M_PER_FT)]),
    Unit::si("N", [1, 1, -2, 0], &[("lbf", 1.0 / N_PER_LBF)]),
];

/// A calculated Real output, dimensionless until [`with_unit`] gives it a unit.
pub const fn real_out(
    name: &'static str,
    vr: u32,
    description: &'static str,
    depends_on: &'static [&'static str],
    initial_depends_on: &'static [&'static str],
) -> Variable {
    Variable {
        name: Cow::Borrowed(name),
        vr,
        causality: Causality::Output,
        variability: Variability::Continuous,
        start: Start::Real(None),
        unit: None,
        display_unit: None,
        bound: Bound::None,
        description,
        depends_on,
        initial_depends_on,
    }
}

const fn param(
    name: &'static str,
    vr: u32,
    start: Start,
    unit: Option<&'static str>,
    display_unit: Option<&'static str>,
    bound: Bound,
    description: &'static str,
) -> Variable {
    Variable {
        name: Cow::Borrowed(name),
        vr,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start,
        unit,
        display_unit,
        bound,
        description,
        depends_on: &[],
        initial_depends_on: &[],
    }
}

/// `v` with its SI unit and display unit.
pub const fn with_unit(mut v: Variable, unit: &'static str, display_unit: Option<&'static str>) -> Variable {
    v.unit = Some(unit);
    v.display_unit = display_unit;
    v
}

/// Start values, SI.
pub const START_LENGTH: f64 = 1.0;
pub const START_RUPTURE_STRAIN: f64 = 0.25;

/// All variables, in the order of `ModelVariables` (the 1-based index is the position + 1).
pub static VARIABLES: [Variable; 16] = [
    Variable {
        name: Cow::Borrowed("relativeVelocity"),
        vr: vr::RELATIVE_VELOCITY,
        causality: Causality::Input,
        variability: Variability::Continuous,
        start: Start::Real(Some(0.0)),
        unit: Some("m/s"),
        display_unit: Some("ft/s"),
        bound: Bound::None,
        description: "Relative velocity of the line's ends, positive when they move apart (held over a step: length moves as length + relativeVelocity*tau)",
        depends_on: &[],
        initial_depends_on: &[],
    },
    Variable {
        name: Cow::Borrowed("length"),
        vr: vr::LENGTH,
        causality: Causality::Input,
        variability: Variability::Continuous,
        start: Start::Real(Some(START_LENGTH)),
        unit: Some("m"),
        display_unit: Some("ft"),
        bound: Bound::AtLeast(0.0),
        description: "Current length of the line at the start of the step",
        depends_on: &[],
        initial_depends_on: &[],
    },
    with_unit(
        real_out(
            "tension",
            vr::TENSION,
            "Total tension (for fabric: stress times width)",
            &["relativeVelocity", "length"],
            &[
                "relativeVelocity",
                "length",
                "unstretchedLength",
                "width",
                "KRL",
                "KDP",
                "ruptureStrain",
                "rupture",
                "material",
            ],
        ),
        "N",
        Some("lbf"),
    ),
    real_out(
        "strain",
        vr::STRAIN,
        "Engineering strain on the unstretched length (EL); 0 while the line is slack (shorter than unstretchedLength)",
        &["length"],
        &["length", "unstretchedLength"],
    ),
    real_out(
        "creepStrain",
        vr::CREEP_STRAIN,
        "Creep strain (EC), integrated by the unit",
        &[],
        &[],
    ),
    real_out(
        "residualStrain",
        vr::RESIDUAL_STRAIN,
        "Residual strain (ELR)",
        &["length"],
        &["length", "unstretchedLength", "KRL", "material"],
    ),
    real_out(
        "maxStrain",
        vr::MAX_STRAIN,
        "Largest loading strain of the history (ELM: strain less creep strain), so below strain while the line has crept",
        &["length"],
        &["length", "unstretchedLength"],
    ),
    param(
        "unstretchedLength",
        vr::UNSTRETCHED_LENGTH,
        Start::Real(Some(START_LENGTH)),
        Some("m"),
        Some("ft"),
        Bound::Above(0.0),
        "Original unstressed length LO",
    ),
    param(
        "width",
        vr::WIDTH,
        Start::Real(Some(DEFAULT_FABRIC_WIDTH_IN * M_PER_IN)),
        Some("m"),
        Some("in"),
        Bound::Above(0.0),
        "Sample width (fabrics only; ignored for a cord); by default the width of the report's fabric samples, estimated from Table 2",
    ),
    param(
        "KRL",
        vr::KRL,
        Start::Real(Some(1.0)),
        None,
        None,
        Bound::AtLeast(0.0),
        "Residual strain factor (1 in the published model)",
    ),
    param(
        "KCR",
        vr::KCR,
        Start::Real(Some(1.0)),
        None,
        None,
        Bound::AtLeast(0.0),
        "Creep rate factor (1 in the published model)",
    ),
    param(
        "KDP",
        vr::KDP,
        Start::Real(Some(1.0)),
        None,
        None,
        Bound::AtLeast(0.0),
        "Unloading decrement factor (1 in the published model)",
    ),
    param(
        "ruptureStrain",
        vr::RUPTURE_STRAIN,
        Start::Real(Some(START_RUPTURE_STRAIN)),
        None,
        None,
        Bound::Above(0.0),
        "Strain at which the line ruptures, if rupture is on",
    ),
    param(
        "rupture",
        vr::RUPTURE,
        Start::Boolean(false),
        None,
        None,
        Bound::None,
        "Opt-in rupture: the tension is zero for good once strain reaches ruptureStrain",
    ),
    param(
        "velocityFromLength",
        vr::VELOCITY_FROM_LENGTH,
        Start::Boolean(false),
        None,
        None,
        Bound::None,
        "For masters that cannot give relativeVelocity: the unit derives it from the change of length over the last step (zero on the first) and ignores the relativeVelocity input",
    ),
    param(
        "material",
        vr::MATERIAL,
        Start::String("cord"),
        None,
        None,
        Bound::None,
        "cord, warp, fill, or a material file: absolute, or relative to the FMU's resources/ first, then to the working directory",
    ),
];

/// One unit's interface: what its `modelDescription.xml` says ([`super::description`]) and what
/// its get/set dispatch reads.
#[derive(Debug, Clone)]
pub struct Interface {
    pub model_identifier: &'static str,
    /// The model's one-line description.
    pub description: &'static str,
    /// In the order of `ModelVariables` (the 1-based index is the position + 1).
    pub variables: Cow<'static, [Variable]>,
    pub units: &'static [Unit],
    pub default_stop: f64,
    pub default_step: f64,
}

impl Interface {
    /// The variable with value reference `vr` and the given type name ("Real", "Boolean", ...).
    pub fn lookup(&self, vr: u32, type_name: &str) -> Option<&Variable> {
        self.variables
            .iter()
            .find(|v| v.vr == vr && v.start.type_name() == type_name)
    }

    /// The 1-based `ModelVariables` index of a variable name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name).map(|i| i + 1)
    }

    /// The variable called `name`.
    pub fn named(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Names and value references unique, dependencies and units resolved: the checks every
    /// table must pass (run by the tests on each unit's table).
    pub fn check(&self) -> Result<(), String> {
        let vars = &self.variables;
        for (i, a) in vars.iter().enumerate() {
            for b in &vars[i + 1..] {
                if a.name == b.name || a.vr == b.vr {
                    return Err(format!("{} and {} share a name or value reference", a.name, b.name));
                }
            }
            for d in a.depends_on.iter().chain(a.initial_depends_on) {
                if self.index_of(d).is_none() {
                    return Err(format!("{} depends on unknown {d}", a.name));
                }
            }
            if let Some(u) = a.unit {
                let unit = self
                    .units
                    .iter()
                    .find(|x| x.name == u)
                    .ok_or_else(|| format!("{}: unit {u} not defined", a.name))?;
                if let Some(d) = a.display_unit {
                    if !unit.display.iter().any(|(n, _)| *n == d) {
                        return Err(format!("{}: display unit {d} not defined for {u}", a.name));
                    }
                }
            }
        }
        Ok(())
    }
}

/// NylonLine's interface.
pub static NYLON_LINE: Interface = Interface {
    model_identifier: "NylonLine",
    description: "McCarty (AFFDL 1978) empirical dynamic model of a nylon parachute material, one line",
    variables: Cow::Borrowed(&VARIABLES),
    units: &UNITS,
    default_stop: 1.0,
    default_step: 1e-3,
};

/// The NylonLine variable with value reference `vr` and the given type name.
pub fn lookup(vr: u32, type_name: &str) -> Option<&'static Variable> {
    VARIABLES
        .iter()
        .find(|v| v.vr == vr && v.start.type_name() == type_name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_value_references_are_unique_and_dependencies_resolve() {
        NYLON_LINE.check().unwrap();
    }
}
