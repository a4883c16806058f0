//! The units a campaign may be written in, and their factors to the core's units (from
//! [`crate::core::units`], the one table of conversions).

use super::error::{CampaignError, ErrorKind};
use super::file::Units;
use super::locate::JsonCtx;
use crate::core::units::{KG_PER_SLUG, M_PER_FT, M_PER_IN, N_PER_LBF, System};

/// One accepted unit and its factor to the core unit.
#[derive(Debug, Clone, Copy)]
pub(super) struct UnitDef {
    name: &'static str,
    /// core value = value * scale + offset
    scale: f64,
    offset: f64,
}

const fn u(name: &'static str, scale: f64, offset: f64) -> UnitDef {
    UnitDef { name, scale, offset }
}

const TIME_UNITS: &[UnitDef] = &[u("s", 1.0, 0.0)];
const LOAD_UNITS: &[UnitDef] = &[u("lbf", 1.0, 0.0), u("N", 1.0 / N_PER_LBF, 0.0)];
// in -> ft as the ratio of the exact metre values: the same f64 as 1/12, bit for bit.
const LENGTH_UNITS: &[UnitDef] = &[
    u("ft", 1.0, 0.0),
    u("m", 1.0 / M_PER_FT, 0.0),
    u("in", M_PER_IN / M_PER_FT, 0.0),
];
const MASS_UNITS: &[UnitDef] = &[u("slug", 1.0, 0.0), u("kg", 1.0 / KG_PER_SLUG, 0.0)];
const WIDTH_UNITS: &[UnitDef] = &[u("in", 1.0, 0.0), u("m", 1.0 / M_PER_IN, 0.0)];
const TEMPERATURE_UNITS: &[UnitDef] = &[u("degF", 1.0, 0.0), u("degC", 1.8, 32.0)];

impl UnitDef {
    /// From the core unit (the inverse of [`UnitDef::to_core`]; the identity for the core's own).
    pub(super) fn of_core(self, v: f64) -> f64 {
        if self.scale == 1.0 && self.offset == 0.0 {
            v
        } else {
            (v - self.offset) / self.scale
        }
    }

    /// To the core unit. The core units themselves are the identity, bit for bit.
    pub(super) fn to_core(self, v: f64) -> f64 {
        if self.scale == 1.0 && self.offset == 0.0 {
            v
        } else {
            v * self.scale + self.offset
        }
    }
}

/// The checked units of a campaign.
#[derive(Debug, Clone, Copy)]
pub(super) struct UnitSet {
    pub(super) time: UnitDef,
    pub(super) load: UnitDef,
    pub(super) displacement: UnitDef,
    pub(super) length: UnitDef,
    pub(super) mass: UnitDef,
    pub(super) width: UnitDef,
    pub(super) temperature: UnitDef,
}

impl UnitSet {
    /// The units block checked, quantity by quantity in the order of the block.
    pub(super) fn check(units: &Units, ctx: &JsonCtx) -> Result<UnitSet, CampaignError> {
        Ok(UnitSet {
            time: pick_unit(ctx, "time", &units.time, TIME_UNITS)?,
            load: pick_unit(ctx, "load", &units.load, LOAD_UNITS)?,
            displacement: pick_unit(ctx, "displacement", &units.displacement, LENGTH_UNITS)?,
            length: pick_unit(ctx, "length", &units.length, LENGTH_UNITS)?,
            mass: pick_unit(ctx, "mass", &units.mass, MASS_UNITS)?,
            width: pick_unit(ctx, "width", &units.width, WIDTH_UNITS)?,
            temperature: pick_unit(ctx, "temperature", &units.temperature, TEMPERATURE_UNITS)?,
        })
    }

    /// The units a campaign is written in for a [`System`]: the core's (lbf, ft, slug, in, degF)
    /// or SI (N, m, kg, m, degC).
    pub(super) fn of(system: System) -> UnitSet {
        let (load, length, mass, width, temperature) = match system {
            System::British => (0, 0, 0, 0, 0),
            System::Si => (1, 1, 1, 1, 1),
        };
        UnitSet {
            time: TIME_UNITS[0],
            load: LOAD_UNITS[load],
            displacement: LENGTH_UNITS[length],
            length: LENGTH_UNITS[length],
            mass: MASS_UNITS[mass],
            width: WIDTH_UNITS[width],
            temperature: TEMPERATURE_UNITS[temperature],
        }
    }

    /// The `units` block that names these units.
    pub(super) fn to_file(self) -> Units {
        Units {
            time: self.time.name.into(),
            load: self.load.name.into(),
            displacement: self.displacement.name.into(),
            length: self.length.name.into(),
            mass: self.mass.name.into(),
            width: self.width.name.into(),
            temperature: self.temperature.name.into(),
        }
    }

    /// A per-width load in lbf/in in these units (the inverse of [`UnitSet::per_width_to_core`]).
    pub(super) fn per_width_from_core(&self, v: f64) -> f64 {
        if self.load.scale == 1.0 && self.width.scale == 1.0 {
            v
        } else {
            v * self.width.scale / self.load.scale
        }
    }

    /// Factor of a per-width load (`units.load` per `units.width`) to lbf/in.
    pub(super) fn per_width_to_core(&self, v: f64) -> f64 {
        if self.load.scale == 1.0 && self.width.scale == 1.0 {
            v
        } else {
            v * self.load.scale / self.width.scale
        }
    }
}

fn pick_unit(ctx: &JsonCtx, field: &str, found: &str, allowed: &[UnitDef]) -> Result<UnitDef, CampaignError> {
    allowed.iter().copied().find(|d| d.name == found).ok_or_else(|| {
        let names: Vec<String> = allowed.iter().map(|d| format!("\"{}\"", d.name)).collect();
        ctx.err(
            &format!("units.{field}"),
            ErrorKind::UnknownUnit,
            format!("unknown unit \"{found}\" (accepted: {})", names.join(", ")),
        )
    })
}
