//! `modelDescription.xml` of a unit, generated from its interface ([`super::variables`]).
//!
//! The GUID is a hash of the rest of the document, so it changes whenever the interface does,
//! and the library computes the same one from the same table when it checks `fmi2Instantiate`.

use super::logging::LOG_CATEGORIES;
use super::variables::{Causality, Interface, NYLON_LINE, Start, Variability, Variable};
use crate::sim::line::fnv1a64;
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A Real in XML: Rust's shortest round-trip form.
fn num(v: f64) -> String {
    format!("{v:?}")
}

fn variable_xml(out: &mut String, v: &Variable) {
    let initial = match v.causality {
        Causality::Output => " initial=\"calculated\"",
        Causality::Parameter => " initial=\"exact\"",
        Causality::Input => "",
    };
    let _ = writeln!(
        out,
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{}>",
        esc(&v.name),
        v.vr,
        esc(v.description),
        v.causality.as_str(),
        v.variability.as_str(),
        initial
    );
    let mut attrs = String::new();
    if let Some(u) = v.unit {
        let _ = write!(attrs, " unit=\"{}\"", esc(u));
    }
    if let Some(d) = v.display_unit {
        let _ = write!(attrs, " displayUnit=\"{}\"", esc(d));
    }
    if let Some(m) = v.bound.min() {
        let _ = write!(attrs, " min=\"{}\"", num(m));
    }
    match v.start {
        Start::Real(s) => {
            if let Some(s) = s {
                let _ = write!(attrs, " start=\"{}\"", num(s));
            }
            let _ = writeln!(out, "      <Real{attrs}/>");
        }
        Start::Boolean(b) => {
            let _ = writeln!(out, "      <Boolean start=\"{b}\"/>");
        }
        Start::String(s) => {
            let _ = writeln!(out, "      <String start=\"{}\"/>", esc(s));
        }
    }
    let _ = writeln!(out, "    </ScalarVariable>");
}

fn deps(unit: &Interface, names: &[&str]) -> String {
    let mut idx: Vec<usize> = names.iter().filter_map(|n| unit.index_of(n)).collect();
    idx.sort_unstable();
    idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
}

/// The document of `unit` with `guid` as the guid.
fn document(unit: &Interface, guid: &str) -> String {
    let id = unit.model_identifier;
    // Structured names (`line[1].tension`) where a unit has arrays of ports.
    let naming = if unit.variables.iter().any(|v| v.name.contains('[')) {
        "structured"
    } else {
        "flat"
    };
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        o,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{guid}\"\n  description=\"{}\"\n  version=\"{}\" generationTool=\"madlot fmu-build\" license=\"MIT OR Apache-2.0\"\n  variableNamingConvention=\"{naming}\" numberOfEventIndicators=\"0\">",
        esc(unit.description),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        o,
        "  <CoSimulation modelIdentifier=\"{id}\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\"/>"
    );
    o.push_str("  <UnitDefinitions>\n");
    for u in unit.units {
        let _ = writeln!(o, "    <Unit name=\"{}\">", esc(u.name));
        let mut base = String::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(base, " {k}=\"{e}\"");
            }
        }
        let _ = writeln!(o, "      <BaseUnit{base}/>");
        for (d, f) in u.display {
            let _ = writeln!(o, "      <DisplayUnit name=\"{}\" factor=\"{}\"/>", esc(d), num(*f));
        }
        o.push_str("    </Unit>\n");
    }
    o.push_str("  </UnitDefinitions>\n");
    o.push_str("  <LogCategories>\n");
    for c in &LOG_CATEGORIES {
        let _ = writeln!(
            o,
            "    <Category name=\"{}\" description=\"{}\"/>",
            c.name(),
            esc(c.description)
        );
    }
    o.push_str("  </LogCategories>\n");
    let _ = writeln!(
        o,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        num(unit.default_stop),
        num(unit.default_step)
    );
    o.push_str("  <ModelVariables>\n");
    for (i, v) in unit.variables.iter().enumerate() {
        let _ = writeln!(o, "    <!-- index {} -->", i + 1);
        variable_xml(&mut o, v);
    }
    o.push_str("  </ModelVariables>\n");
    o.push_str("  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<(usize, &Variable)> = unit
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    for (i, v) in &outputs {
        let _ = writeln!(
            o,
            "      <Unknown index=\"{i}\" dependencies=\"{}\"/>",
            deps(unit, v.depends_on)
        );
    }
    o.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (i, v) in &outputs {
        let _ = writeln!(
            o,
            "      <Unknown index=\"{i}\" dependencies=\"{}\"/>",
            deps(unit, v.initial_depends_on)
        );
    }
    o.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    debug_assert!(
        unit.variables
            .iter()
            .all(|v| v.variability != Variability::Continuous || matches!(v.start, Start::Real(_)))
    );
    o
}

/// The GUID of `unit`: FNV-1a hashes of its document written with a placeholder guid.
pub fn guid_of(unit: &Interface) -> String {
    guid_text(guid_hashes(unit))
}

/// The two hashes behind `unit`'s GUID (a pair a static can hold without heap memory).
pub fn guid_hashes(unit: &Interface) -> (u64, u64) {
    let body = document(unit, "{GUID}");
    let a = fnv1a64(body.as_bytes());
    let b = fnv1a64(format!("{}/{body}", unit.model_identifier).as_bytes());
    (a, b)
}

/// The GUID written from its two hashes.
pub fn guid_text((a, b): (u64, u64)) -> String {
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (a >> 32) as u32,
        (a >> 16) as u16,
        a as u16,
        (b >> 48) as u16,
        b & 0xffff_ffff_ffff
    )
}

/// The `modelDescription.xml` of `unit`.
pub fn model_description_of(unit: &Interface) -> String {
    document(unit, &guid_of(unit))
}

/// NylonLine's GUID (its description written and hashed once: every fmi2Instantiate asks).
/// The static keeps the hashes, not the text: no heap memory, which a host that unloads the
/// library (dlclose) would lose (tests/memcheck/run.sh counts it).
pub fn guid() -> String {
    static HASHES: std::sync::OnceLock<(u64, u64)> = std::sync::OnceLock::new();
    guid_text(*HASHES.get_or_init(|| guid_hashes(&NYLON_LINE)))
}

/// NylonLine's `modelDescription.xml`.
pub fn model_description() -> String {
    model_description_of(&NYLON_LINE)
}
