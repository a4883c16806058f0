//! `static` tests: a pull at a constant strain rate, with a load and displacement trace.

use super::entry::Entry;
use crate::campaign::error::CampaignError;
use crate::campaign::loaded::TestData;
use crate::campaign::trace::load_trace;

pub(super) fn parse(entry: &Entry) -> Result<TestData, CampaignError> {
    let (name, path) = entry.trace_file()?;
    let trace = load_trace(&path, name, entry.units)?;
    let strain_rate = entry.positive("strain_rate", entry.fields.strain_rate.unwrap_or(f64::NAN))?;
    Ok(TestData::Static { strain_rate, trace })
}
