//! One entry of `tests` under check, and the checks of its fields that every kind's parser uses.

use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::file::TestEntry;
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

pub(super) fn field_path(index: usize, field: &str) -> String {
    format!("tests[{index}].{field}")
}
