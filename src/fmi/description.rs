//! `modelDescription.xml`, generated from the variable table ([`super::variables`]).
//!
//! The GUID is a hash of the rest of the document, so it changes whenever the interface does,
//! and the library computes the same one from the same table when it checks `fmi2Instantiate`.

use super::logging::LOG_CATEGORIES;
use super::variables::{Causality, Start, UNITS, VARIABLES, Variability, Variable, index_of};
use crate::sim::line::fnv1a64;
use std::fmt::Write;

pub const MODEL_IDENTIFIER: &str = "NylonLine";
pub const MODEL_NAME: &str = "NylonLine";
pub const DEFAULT_STEP: f64 = 1e-3;
pub const DEFAULT_STOP: f64 = 1.0;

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
        esc(v.name),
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

fn deps(names: &[&str]) -> String {
    let mut idx: Vec<usize> = names.iter().filter_map(|n| index_of(n)).collect();
    idx.sort_unstable();
    idx.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
}

/// The document with `GUID` as the guid.
fn document(guid: &str) -> String {
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        o,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{MODEL_NAME}\" guid=\"{guid}\"\n  description=\"McCarty (AFFDL 1978) empirical dynamic model of a nylon parachute material, one line\"\n  version=\"{}\" generationTool=\"madlot fmu-build\" license=\"MIT OR Apache-2.0\"\n  variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        o,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\"/>"
    );
    o.push_str("  <UnitDefinitions>\n");
    for u in &UNITS {
        let _ = writeln!(o, "    <Unit name=\"{}\">", esc(u.name));
        let mut base = String::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s)] {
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
        num(DEFAULT_STOP),
        num(DEFAULT_STEP)
    );
    o.push_str("  <ModelVariables>\n");
    for (i, v) in VARIABLES.iter().enumerate() {
        let _ = writeln!(o, "    <!-- index {} -->", i + 1);
        variable_xml(&mut o, v);
    }
    o.push_str("  </ModelVariables>\n");
    o.push_str("  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<(usize, &Variable)> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, v))
        .collect();
    for (i, v) in &outputs {
        let _ = writeln!(
            o,
            "      <Unknown index=\"{i}\" dependencies=\"{}\"/>",
            deps(v.depends_on)
        );
    }
    o.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (i, v) in &outputs {
        let _ = writeln!(
            o,
            "      <Unknown index=\"{i}\" dependencies=\"{}\"/>",
            deps(v.initial_depends_on)
        );
    }
    o.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    debug_assert!(
        VARIABLES
            .iter()
            .all(|v| v.variability != Variability::Continuous || matches!(v.start, Start::Real(_)))
    );
    o
}

/// The GUID: FNV-1a hashes of the document written with a placeholder guid.
pub fn guid() -> String {
    let body = document("{GUID}");
    let a = fnv1a64(body.as_bytes());
    let b = fnv1a64(format!("NylonLine/{body}").as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (a >> 32) as u32,
        (a >> 16) as u16,
        a as u16,
        (b >> 48) as u16,
        b & 0xffff_ffff_ffff
    )
}

/// `modelDescription.xml`.
pub fn model_description() -> String {
    document(&guid())
}
