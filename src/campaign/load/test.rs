//! One entry of `tests`: its id and kind, the fields every kind shares, and then the parser of its
//! kind for the rest.

use super::entry::{Entry, field_path};
use super::{creep, drop, peaks, rules, static_pull};
use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::file::TestEntry;
use crate::campaign::loaded::{Kind, Test};
use crate::campaign::locate::JsonCtx;
use crate::campaign::units::UnitSet;
use std::path::Path;

/// The id and the kind, which every later error names.
fn id_and_kind(index: usize, e: &TestEntry, ctx: &JsonCtx) -> Result<(String, Kind), CampaignError> {
    let f = |field: &str| field_path(index, field);
    let id =
        e.id.clone()
            .ok_or_else(|| ctx.err(&f("id"), ErrorKind::MissingField, "every test needs an `id`"))?;
    let who = format!("test \"{id}\"");
    let kind_s = e.kind.as_deref().ok_or_else(|| {
        ctx.err(
            &f("kind"),
            ErrorKind::MissingField,
            format!("{who}: `kind` is required"),
        )
    })?;
    let kind = Kind::parse(kind_s).ok_or_else(|| {
        ctx.err(
            &f("kind"),
            ErrorKind::UnknownKind,
            format!("{who}: unknown kind \"{kind_s}\" (accepted: drop, static, creep, peaks)"),
        )
    })?;
    Ok((id, kind))
}

/// Entry `index` of `tests`, checked and in the core's units: first what every kind has, then
/// what its kind has. The checks run in a fixed order, so a bad entry always reports the same
/// (first) error.
pub(super) fn parse_test(
    dir: &Path,
    index: usize,
    e: &TestEntry,
    units: &UnitSet,
    ctx: &JsonCtx,
) -> Result<Test, CampaignError> {
    let (id, kind) = id_and_kind(index, e, ctx)?;
    let entry = Entry {
        dir,
        index,
        fields: e,
        units,
        ctx,
        who: format!("test \"{id}\" (kind {kind})"),
    };
    rules::check(&entry, kind)?;
    let who = &entry.who;
    let condition = e.condition.clone().ok_or_else(|| {
        entry.err(
            "condition",
            ErrorKind::MissingField,
            format!("{who}: `condition` is required"),
        )
    })?;
    let sample_length = e.sample_length.ok_or_else(|| {
        entry.err(
            "sample_length",
            ErrorKind::MissingField,
            format!("{who}: `sample_length` is required"),
        )
    })?;
    let sample_length_ft = entry.positive("sample_length", units.length.to_core(sample_length))?;
    let width_in = e
        .width
        .map(|w| entry.positive("width", units.width.to_core(w)))
        .transpose()?;
    let temperature_degf = e
        .temperature
        .map(|t| entry.finite("temperature", units.temperature.to_core(t)))
        .transpose()?;
    let load_cal_error_pct = e
        .load_cal_error_pct
        .map(|v| entry.finite("load_cal_error_pct", v))
        .transpose()?;
    let displacement_cal_error_pct = e
        .displacement_cal_error_pct
        .map(|v| entry.finite("displacement_cal_error_pct", v))
        .transpose()?;
    let data = match kind {
        Kind::Drop => drop::parse(&entry)?,
        Kind::Static => static_pull::parse(&entry)?,
        Kind::Creep => creep::parse(&entry)?,
        Kind::Peaks => peaks::parse(&entry, width_in)?,
    };
    Ok(Test {
        id,
        condition,
        sample_length_ft,
        width_in,
        temperature_degf,
        ruptured: e.ruptured.unwrap_or(false),
        load_cal_error_pct,
        displacement_cal_error_pct,
        data,
    })
}
