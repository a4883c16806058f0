//! One entry of `tests`: its id and kind, the fields every kind shares, and then the parser of its
//! kind for the rest.

use super::{creep, drop, peaks, rules, static_pull};
use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::file::TestEntry;
use crate::campaign::loaded::{Kind, Test};
use crate::campaign::locate::JsonCtx;
use crate::campaign::units::UnitSet;
use std::path::{Path, PathBuf};

/// One entry of `tests` under check: its fields, where errors about it point, and how they name it.
pub(super) struct Entry<'a> {
    /// The campaign folder, which trace paths are relative to.
    pub(super) dir: &'a Path,
    /// Its position in `tests`, for the field paths of errors (`tests[3].drop_height`).
    pub(super) index: usize,
    pub(super) fields: &'a TestEntry,
    pub(super) units: &'a UnitSet,
    pub(super) ctx: &'a JsonCtx<'a>,
    /// `test "ID" (kind K)`: how every error about it begins.
    pub(super) who: String,
}

impl Entry<'_> {
    /// An error at one of this entry's fields.
    pub(super) fn err(&self, field: &str, kind: ErrorKind, reason: impl Into<String>) -> CampaignError {
        self.ctx.err(&field_path(self.index, field), kind, reason)
    }

    fn bad(&self, field: &str, v: f64, why: &str) -> CampaignError {
        self.err(
            field,
            ErrorKind::BadValue,
            format!("{}: `{field}` = {v} {why}", self.who),
        )
    }

    pub(super) fn positive(&self, field: &str, v: f64) -> Result<f64, CampaignError> {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be positive"))
        }
    }

    pub(super) fn nonneg(&self, field: &str, v: f64) -> Result<f64, CampaignError> {
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must not be negative"))
        }
    }

    /// NaN (an absent field read as NaN) fails here too.
    pub(super) fn finite(&self, field: &str, v: f64) -> Result<f64, CampaignError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(field, v, "must be finite"))
        }
    }

    /// The trace file named, which must exist: (the name as written, its path).
    pub(super) fn trace_file(&self) -> Result<(String, PathBuf), CampaignError> {
        let name = self.fields.trace.clone().unwrap_or_default();
        let path = self.dir.join(&name);
        if name.is_empty() || !path.is_file() {
            return Err(self.err(
                "trace",
                ErrorKind::MissingTraceFile,
                format!("{}: trace file {} does not exist", self.who, path.display()),
            ));
        }
        Ok((name, path))
    }
}

fn field_path(index: usize, field: &str) -> String {
    format!("tests[{index}].{field}")
}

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
