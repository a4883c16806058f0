//! The fields of each kind: which a kind requires, which it allows, and that it has no others.

use super::entry::Entry;
use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::file::TestEntry;
use crate::campaign::loaded::Kind;

/// Which per-kind fields a kind requires (R), allows (A); absent ones are forbidden.
fn field_rule(kind: Kind, field: &str) -> Option<bool> {
    use Kind::*;
    let required = match (kind, field) {
        (Drop | Static | Creep, "trace") => true,
        (Drop | Peaks, "drop_mass") => true,
        (Drop | Peaks, "drop_height" | "initial_strain_rate" | "bungee") => false,
        (Static, "strain_rate") => true,
        (Creep, "load") => true,
        (Peaks, "peak_load" | "peak_strain") => true,
        (Peaks, "peak_load_per_width") => false,
        _ => return None,
    };
    Some(required)
}

const KIND_FIELDS: [&str; 10] = [
    "trace",
    "drop_height",
    "drop_mass",
    "initial_strain_rate",
    "bungee",
    "strain_rate",
    "load",
    "peak_load",
    "peak_load_per_width",
    "peak_strain",
];

fn entry_has(e: &TestEntry, field: &str) -> bool {
    match field {
        "trace" => e.trace.is_some(),
        "drop_height" => e.drop_height.is_some(),
        "drop_mass" => e.drop_mass.is_some(),
        "initial_strain_rate" => e.initial_strain_rate.is_some(),
        "bungee" => e.bungee.is_some(),
        "strain_rate" => e.strain_rate.is_some(),
        "load" => e.load.is_some(),
        "peak_load" => e.peak_load.is_some(),
        "peak_load_per_width" => e.peak_load_per_width.is_some(),
        "peak_strain" => e.peak_strain.is_some(),
        _ => false,
    }
}

/// The first per-kind field that `kind` forbids but the entry has, or requires but it lacks.
pub(super) fn check(entry: &Entry, kind: Kind) -> Result<(), CampaignError> {
    let who = &entry.who;
    for field in KIND_FIELDS {
        let has = entry_has(entry.fields, field);
        match field_rule(kind, field) {
            None if has => {
                let reason = if field == "trace" {
                    format!("{who}: a peaks test has no trace")
                } else {
                    format!("{who}: `{field}` does not apply to kind {kind}")
                };
                return Err(entry.err(field, ErrorKind::FieldNotForKind, reason));
            }
            Some(true) if !has => {
                let (k, reason) = if field == "trace" {
                    (
                        ErrorKind::NoTrace,
                        format!("{who}: names no trace file (CSV) but its kind needs one"),
                    )
                } else {
                    (
                        ErrorKind::MissingField,
                        format!("{who}: `{field}` is required for kind {kind}"),
                    )
                };
                return Err(entry.err(field, k, reason));
            }
            _ => {}
        }
    }
    Ok(())
}
