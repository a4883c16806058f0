//! `SystemStructure.ssd` (SSP 1.0) of a [`System`]: a flat system of `ssd:Component`s with
//! their FMUs under `resources/`, connectors for the line ports, one inline parameter set per
//! component, the connections, and the OSP annotation that gives libcosim its fixed step.
//!
//! Written for what libcosim reads: the literal `ssd:`, `ssc:`, `ssv:` prefixes, a flat system,
//! Real connectors only, inline `ssd:ParameterValues` (libcosim takes each component's first
//! binding), `osp:FixedStepAlgorithm`.

use super::description::{System, Value, line_name};
use crate::fmi::variables::{Causality, Interface};
use std::fmt::Write;

/// Where the FMUs are inside the SSP.
pub const NYLON_LINE_SOURCE: &str = "resources/NylonLine.fmu";
pub const PARACHUTE_SOURCE: &str = "resources/Parachute.fmu";

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The connections: for line `i`, the Parachute's `line[i].length` and
/// `line[i].relativeVelocity` to the line, its `tension` back. As
/// (start element, start connector, end element, end connector).
pub fn connections(lines: usize) -> Vec<(String, String, String, String)> {
    let mut c = Vec::with_capacity(3 * lines);
    for i in 1..=lines {
        let line = line_name(i);
        for port in ["length", "relativeVelocity"] {
            c.push((
                "parachute".into(),
                format!("line[{i}].{port}"),
                line.clone(),
                port.into(),
            ));
        }
        c.push((line, "tension".into(), "parachute".into(), format!("line[{i}].tension")));
    }
    c
}

/// The connectors of a component: the connected inputs and outputs of its unit.
fn connectors(o: &mut String, unit: &Interface, connected: &[&str]) {
    o.push_str("        <ssd:Connectors>\n");
    for v in unit.variables.iter().filter(|v| connected.contains(&v.name.as_ref())) {
        let kind = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
        };
        let _ = writeln!(
            o,
            "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>",
            esc(&v.name)
        );
    }
    o.push_str("        </ssd:Connectors>\n");
}

fn parameter_set(o: &mut String, name: &str, params: &[(String, Value)]) {
    o.push_str(
        "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n",
    );
    let _ = writeln!(
        o,
        "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">",
        esc(name)
    );
    o.push_str("                <ssv:Parameters>\n");
    for (n, v) in params {
        let value = match v {
            // Rust's shortest round-trip form: the value the file describes, bit for bit
            Value::Real(x) => format!("<ssv:Real value=\"{x:?}\"/>"),
            Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
            Value::String(s) => format!("<ssv:String value=\"{}\"/>", esc(s)),
        };
        let _ = writeln!(
            o,
            "                  <ssv:Parameter name=\"{}\">{value}</ssv:Parameter>",
            esc(n)
        );
    }
    o.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n");
    o.push_str(
        "            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n",
    );
}

/// The document.
pub fn ssd(sys: &System) -> String {
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        o,
        "<ssd:SystemStructureDescription name=\"{}\" version=\"1.0\" generationTool=\"madlot fmu-build\"\n    xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n    xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">",
        esc(&sys.name)
    );
    let _ = writeln!(
        o,
        "  <ssd:System name=\"{}\" description=\"{}\">\n    <ssd:Elements>",
        esc(&sys.name),
        esc(&sys.description)
    );
    let conns = connections(sys.lines);
    for c in &sys.components {
        let source = if c.name == "parachute" {
            PARACHUTE_SOURCE
        } else {
            NYLON_LINE_SOURCE
        };
        let _ = writeln!(o, "      <ssd:Component name=\"{}\" source=\"{source}\">", esc(&c.name));
        let connected: Vec<&str> = conns
            .iter()
            .flat_map(|(se, sc, ee, ec)| [(se, sc), (ee, ec)])
            .filter(|(e, _)| **e == c.name)
            .map(|(_, p)| p.as_str())
            .collect();
        connectors(&mut o, c.unit, &connected);
        if !c.parameters.is_empty() {
            parameter_set(&mut o, &format!("{}-parameters", c.name), &c.parameters);
        }
        o.push_str("      </ssd:Component>\n");
    }
    o.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (se, sc, ee, ec) in &conns {
        let _ = writeln!(
            o,
            "      <ssd:Connection startElement=\"{se}\" startConnector=\"{}\" endElement=\"{ee}\" endConnector=\"{}\"/>",
            esc(sc),
            esc(ec)
        );
    }
    o.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    let threads = sys
        .worker_threads
        .map_or(String::new(), |n| format!(" numWorkerThreads=\"{n}\""));
    let _ = writeln!(
        o,
        "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{:?}\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          <osp:FixedStepAlgorithm baseStepSize=\"{:?}\"{threads}/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>",
        sys.stop_time, sys.step_size
    );
    o.push_str("</ssd:SystemStructureDescription>\n");
    o
}
