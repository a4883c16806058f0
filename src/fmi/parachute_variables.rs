//! The `Parachute` unit's variables for `n` lines, made from one table of its parameters
//! ([`PARAMETERS`], each with its field of [`ParachuteParams`]) plus its outputs and one port
//! of three variables per line in FMI's structured naming (`line[1].tension` input,
//! `line[1].length` and `line[1].relativeVelocity` outputs).
//!
//! The number of lines is fixed when the FMU is packaged (`./fmu-build --lines N`): FMI 2.0 has
//! no structural parameters, the variables of a model description are a fixed list. Each `n`
//! is its own model description with its own GUID; the one library serves them all.

use super::variables::{Bound, Causality, Interface, Start, Unit, Variability, Variable, real_out, with_unit};
use crate::sim::parachute::ParachuteParams;
use std::borrow::Cow;
use std::sync::Mutex;

/// The most lines a Parachute may have.
pub const MAX_LINES: usize = 64;

/// Standard gravity, for the display unit g.
pub const STANDARD_GRAVITY: f64 = 9.80665;

pub const UNITS: [Unit; 9] = [
    Unit::si("m", [0, 1, 0, 0], &[("ft", 1.0 / crate::core::units::M_PER_FT)]),
    Unit::si("m/s", [0, 1, -1, 0], &[("ft/s", 1.0 / crate::core::units::M_PER_FT)]),
    Unit::si("m/s2", [0, 1, -2, 0], &[("g", 1.0 / STANDARD_GRAVITY)]),
    Unit::si("N", [1, 1, -2, 0], &[("lbf", 1.0 / crate::core::units::N_PER_LBF)]),
    Unit::si("kg", [1, 0, 0, 0], &[("slug", 1.0 / crate::core::units::KG_PER_SLUG)]),
    Unit::si(
        "m2",
        [0, 2, 0, 0],
        &[(
            "ft2",
            1.0 / (crate::core::units::M_PER_FT * crate::core::units::M_PER_FT),
        )],
    ),
    Unit::si("kg/m3", [1, -3, 0, 0], &[]),
    Unit::si("Pa", [1, -1, -2, 0], &[]),
    Unit::si("rad", [0, 0, 0, 1], &[("deg", 180.0 / std::f64::consts::PI)]),
];

/// Value references: parameters from 1, outputs from 100, line `i` (1-based) from
/// `LINE_BASE + LINE_STRIDE * (i - 1)`.
pub mod vr {
    pub const CANOPY_POSITION: u32 = 100;
    pub const CANOPY_VELOCITY: u32 = 101;
    pub const PAYLOAD_POSITION: u32 = 102;
    pub const PAYLOAD_VELOCITY: u32 = 103;
    pub const AXIAL_FORCE: u32 = 104;
    pub const CANOPY_DRAG_AREA: u32 = 105;
    pub const PAYLOAD_DECELERATION: u32 = 106;
    pub const DYNAMIC_PRESSURE: u32 = 107;
    pub const LINE_BASE: u32 = 1000;
    pub const LINE_STRIDE: u32 = 10;
    /// Offsets within a line's port.
    pub const TENSION: u32 = 0;
    pub const LENGTH: u32 = 1;
    pub const RELATIVE_VELOCITY: u32 = 2;
}

/// A line's port variable: which line (0-based) and which offset, if `r` is one for `n` lines.
pub fn line_port(r: u32, n: usize) -> Option<(usize, u32)> {
    let k = r.checked_sub(vr::LINE_BASE)?;
    let (i, off) = ((k / vr::LINE_STRIDE) as usize, k % vr::LINE_STRIDE);
    (i < n && off <= vr::RELATIVE_VELOCITY).then_some((i, off))
}

/// A parameter and the field of [`ParachuteParams`] it sets.
pub struct Parameter {
    pub name: &'static str,
    /// The field's name in [`ParachuteParams`], as its validation names it.
    pub field_name: &'static str,
    pub vr: u32,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub bound: Bound,
    pub description: &'static str,
    pub field: Field,
}

/// Where a parameter lives in [`ParachuteParams`].
#[derive(Clone, Copy)]
pub enum Field {
    Real(fn(&mut ParachuteParams) -> &mut f64),
    Boolean(fn(&mut ParachuteParams) -> &mut bool),
}

macro_rules! real {
    ($name:literal, $vr:literal, $unit:expr, $display:expr, $bound:expr, $field:ident, $desc:literal) => {
        Parameter {
            name: $name,
            field_name: stringify!($field),
            vr: $vr,
            unit: $unit,
            display_unit: $display,
            bound: $bound,
            description: $desc,
            field: Field::Real(|p| &mut p.$field),
        }
    };
}

macro_rules! boolean {
    ($name:literal, $vr:literal, $field:ident, $desc:literal) => {
        Parameter {
            name: $name,
            field_name: stringify!($field),
            vr: $vr,
            unit: None,
            display_unit: None,
            bound: Bound::None,
            description: $desc,
            field: Field::Boolean(|p| &mut p.$field),
        }
    };
}

/// The parameters, in the order of `ModelVariables`. Start values are `ParachuteParams::default()`.
pub static PARAMETERS: [Parameter; 16] = [
    real!(
        "canopyMass",
        1,
        Some("kg"),
        None,
        Bound::Above(0.0),
        canopy_mass,
        "Mass of the canopy (and what moves with it)"
    ),
    real!(
        "payloadMass",
        2,
        Some("kg"),
        None,
        Bound::Above(0.0),
        payload_mass,
        "Mass of the payload"
    ),
    real!(
        "nominalDiameter",
        3,
        Some("m"),
        Some("ft"),
        Bound::Above(0.0),
        nominal_diameter,
        "Nominal diameter D0 of the canopy (S0 = pi D0^2 / 4)"
    ),
    real!(
        "dragCoefficient",
        4,
        None,
        None,
        Bound::AtLeast(0.0),
        drag_coefficient,
        "Drag coefficient CD0 of the open canopy on S0"
    ),
    real!(
        "snatchDragArea",
        5,
        Some("m2"),
        Some("ft2"),
        Bound::AtLeast(0.0),
        snatch_drag_area,
        "Drag area of the canopy at line stretch, before it fills"
    ),
    real!(
        "fillingConstant",
        6,
        None,
        None,
        Bound::Above(0.0),
        filling_constant,
        "Filling constant n of the filling time tf = n D0 / V0 (Knacke; flat circular about 8)"
    ),
    real!(
        "fillingExponent",
        7,
        None,
        None,
        Bound::Above(0.0),
        filling_exponent,
        "Exponent j of the drag area's rise, CdS(t) = CdS_s + (CD0 S0 - CdS_s) (t/tf)^j"
    ),
    real!(
        "payloadDragArea",
        8,
        Some("m2"),
        Some("ft2"),
        Bound::AtLeast(0.0),
        payload_drag_area,
        "Drag area of the payload"
    ),
    real!(
        "coneAngle",
        9,
        Some("rad"),
        Some("deg"),
        Bound::AtLeast(0.0),
        cone_angle,
        "Half angle between each line and the axis (length and axial force follow from it)"
    ),
    real!(
        "lineLength",
        10,
        Some("m"),
        Some("ft"),
        Bound::Above(0.0),
        line_length,
        "Length of the lines at line stretch (straight, from the payload to the skirt)"
    ),
    real!(
        "initialVelocity",
        11,
        Some("m/s"),
        Some("ft/s"),
        Bound::None,
        initial_velocity,
        "Payload velocity along the axis at line stretch, V0"
    ),
    real!(
        "snatchVelocity",
        12,
        Some("m/s"),
        Some("ft/s"),
        Bound::None,
        snatch_velocity,
        "Payload velocity less canopy velocity at line stretch"
    ),
    real!(
        "airDensity",
        13,
        Some("kg/m3"),
        None,
        Bound::AtLeast(0.0),
        air_density,
        "Air density"
    ),
    real!(
        "gravity",
        14,
        Some("m/s2"),
        None,
        Bound::None,
        gravity,
        "Component of gravity along the axis (the direction of travel)"
    ),
    boolean!(
        "rig",
        15,
        rig,
        "Rig mode: the canopy held still and all drag off, so the payload hangs on the lines as the drop-test sled does"
    ),
    boolean!(
        "extrapolateTensions",
        16,
        extrapolate_tensions,
        "Extrapolate each line's tension linearly from the last two communication points over a step (instead of holding it)"
    ),
];

fn output(
    name: &'static str,
    vr: u32,
    unit: &'static str,
    display_unit: Option<&'static str>,
    description: &'static str,
) -> Variable {
    with_unit(real_out(name, vr, description, &[], &[]), unit, display_unit)
}

/// What every initial output depends on: the state at line stretch.
const INITIAL: &[&str] = &["lineLength", "coneAngle", "initialVelocity", "snatchVelocity", "rig"];

fn interface(n: usize) -> Interface {
    let defaults = ParachuteParams::default();
    let mut vars: Vec<Variable> = PARAMETERS
        .iter()
        .map(|p| {
            let mut d = defaults;
            let start = match p.field {
                Field::Real(f) => Start::Real(Some(*f(&mut d))),
                Field::Boolean(f) => Start::Boolean(*f(&mut d)),
            };
            Variable {
                name: Cow::Borrowed(p.name),
                vr: p.vr,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                start,
                unit: p.unit,
                display_unit: p.display_unit,
                bound: p.bound,
                description: p.description,
                depends_on: &[],
                initial_depends_on: &[],
            }
        })
        .collect();
    let outputs = [
        output(
            "canopyPosition",
            vr::CANOPY_POSITION,
            "m",
            Some("ft"),
            "Canopy position along the axis (0 at line stretch)",
        ),
        output(
            "canopyVelocity",
            vr::CANOPY_VELOCITY,
            "m/s",
            Some("ft/s"),
            "Canopy velocity along the axis",
        ),
        output(
            "payloadPosition",
            vr::PAYLOAD_POSITION,
            "m",
            Some("ft"),
            "Payload position along the axis",
        ),
        output(
            "payloadVelocity",
            vr::PAYLOAD_VELOCITY,
            "m/s",
            Some("ft/s"),
            "Payload velocity along the axis",
        ),
        output(
            "axialForce",
            vr::AXIAL_FORCE,
            "N",
            Some("lbf"),
            "Total axial force of the lines, from the tensions of the last step",
        ),
        output(
            "canopyDragArea",
            vr::CANOPY_DRAG_AREA,
            "m2",
            Some("ft2"),
            "Canopy drag area CdS now",
        ),
        output(
            "payloadDeceleration",
            vr::PAYLOAD_DECELERATION,
            "m/s2",
            Some("g"),
            "Payload deceleration (positive when slowing down)",
        ),
        output(
            "dynamicPressure",
            vr::DYNAMIC_PRESSURE,
            "Pa",
            None,
            "Dynamic pressure on the payload, rho V^2 / 2",
        ),
    ];
    for mut o in outputs {
        o.initial_depends_on = INITIAL;
        vars.push(o);
    }
    for i in 1..=n {
        let base = vr::LINE_BASE + vr::LINE_STRIDE * (i as u32 - 1);
        vars.push(Variable {
            name: Cow::Owned(format!("line[{i}].tension")),
            vr: base + vr::TENSION,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Start::Real(Some(0.0)),
            unit: Some("N"),
            display_unit: Some("lbf"),
            bound: Bound::AtLeast(0.0),
            description: "Tension of this line (from its NylonLine's tension)",
            depends_on: &[],
            initial_depends_on: &[],
        });
        let mut length = output(
            "",
            base + vr::LENGTH,
            "m",
            Some("ft"),
            "Length of this line (to its NylonLine's length)",
        );
        length.name = Cow::Owned(format!("line[{i}].length"));
        length.initial_depends_on = &["lineLength"];
        vars.push(length);
        let mut rate = output(
            "",
            base + vr::RELATIVE_VELOCITY,
            "m/s",
            Some("ft/s"),
            "Rate of lengthening of this line (to its NylonLine's relativeVelocity)",
        );
        rate.name = Cow::Owned(format!("line[{i}].relativeVelocity"));
        rate.initial_depends_on = INITIAL;
        vars.push(rate);
    }
    Interface {
        model_identifier: "Parachute",
        description: "Canopy and payload on one axis, moved by gravity, drag and N suspension lines (each a NylonLine), for McCarty's (AFFDL 1978) line model",
        variables: Cow::Owned(vars),
        units: &UNITS,
        default_stop: 2.0,
        default_step: 1e-4,
    }
}

/// The interface and GUID of the Parachute with `n` lines (1 to [`MAX_LINES`]), made once per
/// `n` that is used.
pub fn parachute(n: usize) -> Option<&'static (Interface, String)> {
    if !(1..=MAX_LINES).contains(&n) {
        return None;
    }
    let mut made = MADE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = made.iter().find(|(k, _)| *k == n) {
        return Some(p);
    }
    let p = Box::leak(Box::new(make(n)));
    made.push((n, p));
    Some(p)
}

/// The number of lines of the Parachute whose GUID is `guid`: a line count already made, else
/// found among every count's GUID ([`GUIDS`]).
pub fn lines_of_guid(guid: &str) -> Option<usize> {
    {
        let made = MADE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((n, _)) = made.iter().find(|(_, (_, g))| g == guid) {
            return Some(*n);
        }
    }
    let hashes = GUIDS.get_or_init(|| std::array::from_fn(|i| super::description::guid_hashes(&interface(i + 1))));
    let n = 1 + hashes.iter().position(|&h| super::description::guid_text(h) == guid)?;
    parachute(n).map(|_| n)
}

/// Every line count's GUID hashes, made at the first GUID that is not one of the units made so
/// far: 64 descriptions once, so that each wrong GUID after costs 64 comparisons, not 64
/// descriptions. Hashes, not strings: the static holds no heap memory, which a host that
/// unloads the library (dlclose) would lose.
static GUIDS: std::sync::OnceLock<[(u64, u64); MAX_LINES]> = std::sync::OnceLock::new();

/// The interfaces made so far. Kept for the life of the library: a host that unloads it
/// (dlclose) leaves them behind, so only the line counts used are made, not all of them (a
/// sweep that loads the library for every run leaks a few kilobytes a run, not megabytes).
static MADE: Mutex<Vec<(usize, &'static (Interface, String))>> = Mutex::new(Vec::new());

fn make(n: usize) -> (Interface, String) {
    let i = interface(n);
    let g = super::description::guid_of(&i);
    (i, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_checks_and_guids_differ() {
        for n in [1, 2, 8, 28, MAX_LINES] {
            let (i, g) = parachute(n).unwrap();
            i.check().unwrap();
            assert_eq!(lines_of_guid(g), Some(n));
        }
        assert!(parachute(0).is_none() && parachute(MAX_LINES + 1).is_none());
        assert_ne!(parachute(8).unwrap().1, parachute(9).unwrap().1);
        assert_eq!(line_port(1000 + 10 * 7 + 2, 8), Some((7, vr::RELATIVE_VELOCITY)));
        assert_eq!(line_port(1000 + 10 * 8, 8), None);
        assert_eq!(line_port(1003, 8), None);
    }

    /// Each Real parameter's field name is the one the physics' validation reports, so errors
    /// can be told in the FMU's names.
    #[test]
    fn field_names_are_the_validations() {
        for p in &PARAMETERS {
            if let Field::Real(f) = p.field {
                let mut params = ParachuteParams::default();
                *f(&mut params) = f64::NAN;
                match params.validate() {
                    Err(crate::sim::parachute::ParachuteError::Parameter { name, .. }) => {
                        assert_eq!(name, p.field_name, "{}", p.name)
                    }
                    other => panic!("{}: NaN accepted or another error: {other:?}", p.name),
                }
            }
        }
    }
}
