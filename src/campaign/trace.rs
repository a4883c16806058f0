//! Trace files: the CSV columns of a test, checked.

use super::error::{CampaignError, ErrorKind};
use super::loaded::{LoadTrace, StrainTrace};
use super::units::UnitSet;
use std::path::Path;

/// The `time,load,displacement` trace of a drop or static test, in the core's units.
pub(super) fn load_trace(path: &Path, file: String, units: &UnitSet) -> Result<LoadTrace, CampaignError> {
    let cols = read_trace(path, &["time", "load", "displacement"])?;
    let [time, load, disp]: [Vec<f64>; 3] = cols.try_into().expect("three columns asked for");
    Ok(LoadTrace {
        file,
        time_s: time.into_iter().map(|v| units.time.to_core(v)).collect(),
        load_lbf: load.into_iter().map(|v| units.load.to_core(v)).collect(),
        displacement_ft: disp.into_iter().map(|v| units.displacement.to_core(v)).collect(),
    })
}

/// The `time,strain` trace of a creep test, in the core's units (strain has none).
pub(super) fn strain_trace(path: &Path, file: String, units: &UnitSet) -> Result<StrainTrace, CampaignError> {
    let cols = read_trace(path, &["time", "strain"])?;
    let [time, strain]: [Vec<f64>; 2] = cols.try_into().expect("two columns asked for");
    Ok(StrainTrace {
        file,
        time_s: time.into_iter().map(|v| units.time.to_core(v)).collect(),
        strain,
    })
}

/// Read the named columns of a trace CSV (header line first; other columns are ignored), every
/// value a finite number, `time` (the first column asked for) strictly increasing, two rows or more.
fn read_trace(path: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>, CampaignError> {
    let err = |line: usize, field: &str, kind: ErrorKind, reason: String| CampaignError::Invalid {
        file: path.to_path_buf(),
        line,
        field: field.to_string(),
        kind,
        reason,
    };
    let bytes = std::fs::read(path).map_err(|source| CampaignError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .has_headers(true)
        .from_reader(bytes.as_slice());
    let csv_err = |e: &csv::Error, field: &str| {
        let line = e.position().map_or(1, |p| p.line() as usize);
        err(line, field, ErrorKind::BadValue, format!("not readable as CSV: {e}"))
    };
    let headers = rdr.headers().map_err(|e| csv_err(&e, "(header)"))?.clone();
    let mut idx = Vec::with_capacity(columns.len());
    for c in columns {
        let at = headers.iter().position(|h| h == *c).ok_or_else(|| {
            let have: Vec<&str> = headers.iter().collect();
            err(
                1,
                c,
                ErrorKind::MissingColumn,
                format!(
                    "missing column `{c}` (header has: {}; expected {})",
                    have.join(","),
                    columns.join(",")
                ),
            )
        })?;
        idx.push(at);
    }
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut last_line = 1;
    for rec in rdr.records() {
        let rec = rec.map_err(|e| csv_err(&e, "(row)"))?;
        let line = rec.position().map_or(last_line + 1, |p| p.line() as usize);
        last_line = line;
        for (k, (&at, c)) in idx.iter().zip(columns).enumerate() {
            let s = rec.get(at).unwrap_or("");
            let v: f64 = s
                .parse()
                .map_err(|_| err(line, c, ErrorKind::BadValue, format!("\"{s}\" is not a number")))?;
            if !v.is_finite() {
                return Err(err(
                    line,
                    c,
                    ErrorKind::BadValue,
                    format!("\"{s}\" is not a finite number"),
                ));
            }
            let prev = if k == 0 { out[0].last().copied() } else { None };
            if let Some(prev) = prev.filter(|&p| v <= p) {
                return Err(err(
                    line,
                    c,
                    ErrorKind::TimeNotIncreasing,
                    format!("time not increasing: {v} after {prev}"),
                ));
            }
            out[k].push(v);
        }
    }
    if out[0].len() < 2 {
        return Err(err(
            last_line,
            columns[0],
            ErrorKind::TooFewRows,
            format!("a trace needs at least two rows, found {}", out[0].len()),
        ));
    }
    Ok(out)
}
