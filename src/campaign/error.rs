//! The errors of a campaign: each names the file, the line and the field.

use std::path::PathBuf;

/// What went wrong, for callers that match on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Not valid JSON, or a value of the wrong JSON type, or an unknown field.
    Syntax,
    /// `format` is not `madlot-campaign/1`.
    Format,
    UnknownUnit,
    UnknownMaterial,
    /// The material file exists but is not a valid material.
    InvalidMaterial,
    UnknownKind,
    /// A field the kind requires is absent.
    MissingField,
    /// A field that does not apply to the kind is present.
    FieldNotForKind,
    DuplicateId,
    /// A kind that needs a trace names no file.
    NoTrace,
    /// The trace file named does not exist or cannot be read.
    MissingTraceFile,
    MissingColumn,
    /// Not a number, NaN, infinite, or out of its range (e.g. a negative mass).
    BadValue,
    TimeNotIncreasing,
    /// A trace with fewer than two samples.
    TooFewRows,
}

/// An error of a campaign: the file, the line (1-based; 0 when the file could not be read at all)
/// and the field it concerns, and why.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{}:{line}: field `{field}`: {reason}", file.display())]
    Invalid {
        file: PathBuf,
        line: usize,
        field: String,
        kind: ErrorKind,
        reason: String,
    },
    #[error("{}: {source}", file.display())]
    Io { file: PathBuf, source: std::io::Error },
}

impl CampaignError {
    pub fn kind(&self) -> Option<ErrorKind> {
        match self {
            CampaignError::Invalid { kind, .. } => Some(*kind),
            CampaignError::Io { .. } => None,
        }
    }
}
