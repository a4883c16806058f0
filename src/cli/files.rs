//! The result files the commands write (JSON), with one message for a file that cannot be
//! written.

use super::CliResult;
use serde::Serialize;
use std::path::Path;

/// `value` as pretty-printed JSON.
pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> CliResult {
    std::fs::write(path, serde_json::to_string_pretty(value)?)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}
