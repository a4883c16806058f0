//! `drop` tests: a sled dropped on the sample, with a load and displacement trace.

use super::entry::Entry;
use super::launch;
use crate::campaign::error::CampaignError;
use crate::campaign::loaded::TestData;
use crate::campaign::trace::load_trace;

pub(super) fn parse(entry: &Entry) -> Result<TestData, CampaignError> {
    let (name, path) = entry.trace_file()?;
    // The trace is read before the launch is checked: with both bad, the trace is reported.
    let trace = load_trace(&path, name, entry.units)?;
    Ok(TestData::Drop {
        launch: launch::parse(entry)?,
        trace,
    })
}
