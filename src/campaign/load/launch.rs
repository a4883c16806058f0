//! The sled at load rise, of a drop and of a peaks test.

use super::entry::Entry;
use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::loaded::Launch;

/// The launch: a drop mass, and a drop height or (bungee-assisted) an initial strain rate.
pub(super) fn parse(entry: &Entry) -> Result<Launch, CampaignError> {
    let (e, units, who) = (entry.fields, entry.units, &entry.who);
    let drop_mass_slug = entry.positive("drop_mass", units.mass.to_core(e.drop_mass.unwrap_or(f64::NAN)))?;
    let drop_height_ft = e
        .drop_height
        .map(|h| entry.nonneg("drop_height", units.length.to_core(h)))
        .transpose()?;
    let initial_strain_rate = e
        .initial_strain_rate
        .map(|r| entry.positive("initial_strain_rate", r))
        .transpose()?;
    let bungee = e.bungee.unwrap_or(false);
    if drop_height_ft.is_none() && initial_strain_rate.is_none() {
        return Err(entry.err(
            "drop_height",
            ErrorKind::MissingField,
            format!("{who}: `drop_height` is required (or `initial_strain_rate` for a bungee-assisted drop)"),
        ));
    }
    if bungee && initial_strain_rate.is_none() {
        return Err(entry.err(
            "initial_strain_rate",
            ErrorKind::MissingField,
            format!("{who}: a bungee-assisted drop needs `initial_strain_rate`"),
        ));
    }
    Ok(Launch {
        drop_mass_slug,
        drop_height_ft,
        initial_strain_rate,
        bungee,
    })
}
