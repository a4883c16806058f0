//! `peaks` tests: a launch and the measured peaks, no trace (Table 2's rows).

use super::entry::Entry;
use super::launch;
use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::loaded::{Peaks, TestData};

/// `width_in` is the entry's checked width: a per-width peak load needs one.
pub(super) fn parse(entry: &Entry, width_in: Option<f64>) -> Result<TestData, CampaignError> {
    let (e, units) = (entry.fields, entry.units);
    let launch = launch::parse(entry)?;
    let per_width = e.peak_load_per_width.unwrap_or(false);
    let raw = e.peak_load.unwrap_or(f64::NAN);
    let peak_load = if per_width {
        if width_in.is_none() {
            return Err(entry.err(
                "width",
                ErrorKind::MissingField,
                format!("{}: `width` is required when `peak_load_per_width` is true", entry.who),
            ));
        }
        units.per_width_to_core(raw)
    } else {
        units.load.to_core(raw)
    };
    let peak_load = entry.finite("peak_load", peak_load)?;
    let peak_strain = entry.finite("peak_strain", e.peak_strain.unwrap_or(f64::NAN))?;
    Ok(TestData::Peaks {
        launch,
        peaks: Peaks {
            peak_load,
            per_width,
            peak_strain,
        },
    })
}
