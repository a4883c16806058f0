//! `creep` tests: a constant load, with a strain trace.

use super::entry::Entry;
use crate::campaign::error::CampaignError;
use crate::campaign::loaded::TestData;
use crate::campaign::trace::strain_trace;

pub(super) fn parse(entry: &Entry) -> Result<TestData, CampaignError> {
    let load = entry.fields.load.unwrap_or(f64::NAN);
    let load_lbf = entry.finite("load", entry.units.load.to_core(load))?;
    let (name, path) = entry.trace_file()?;
    let trace = strain_trace(&path, name, entry.units)?;
    Ok(TestData::Creep { load_lbf, trace })
}
