//! The result files the commands write (CSV, JSON), with one message for a file that cannot be
//! written.

use super::CliResult;
use serde::Serialize;
use std::path::Path;

/// One CSV row per item, the header from the first one's field names.
pub(crate) fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> CliResult {
    let mut wr = csv::Writer::from_path(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    for row in rows {
        wr.serialize(row)?;
    }
    wr.flush()?;
    Ok(())
}

/// `value` as pretty-printed JSON.
pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> CliResult {
    std::fs::write(path, serde_json::to_string_pretty(value)?)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}
