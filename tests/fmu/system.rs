//! The system file and its SSD: names and values checked against the units' tables with the
//! field named, line overrides, material files packed, and the SSD's connections and parameter
//! sets as libcosim reads them.

use madlot::system::{System, Value, ssd};
use std::path::Path;

const BASE: &str = r#"{
  "format": "madlot-system/1", "name": "t", "step_size_s": 1e-4, "stop_time_s": 0.1, "lines": 3,
  "parachute": { "payloadMass": 80.0, "rig": true },
  "line": { "material": "cord", "unstretchedLength": 2.0 },
  "line_overrides": { "2": { "unstretchedLength": 1.9, "KRL": 1.1 } }
}"#;

fn err(text: &str) -> String {
    System::from_json(text, "t.json").unwrap_err().to_string()
}

#[test]
fn a_system_resolves_every_line_with_its_overrides() {
    let s = System::from_json(BASE, "t.json").unwrap();
    assert_eq!(s.components.len(), 4);
    assert_eq!(s.components[0].name, "parachute");
    assert_eq!(s.components[0].unit.model_identifier, "Parachute");
    let length = |i: usize| {
        s.components[i]
            .parameters
            .iter()
            .find(|(n, _)| n == "unstretchedLength")
            .map(|(_, v)| v.clone())
    };
    assert_eq!(length(1), Some(Value::Real(2.0)));
    assert_eq!(length(2), Some(Value::Real(1.9)));
    assert_eq!(length(3), Some(Value::Real(2.0)));
    assert!(
        s.components[2]
            .parameters
            .contains(&("KRL".to_string(), Value::Real(1.1)))
    );
    assert!(!s.components[1].parameters.iter().any(|(n, _)| n == "KRL"));
    assert!(
        s.components[0]
            .parameters
            .contains(&("rig".to_string(), Value::Boolean(true)))
    );
}

#[test]
fn errors_name_the_field() {
    let e = err(&BASE.replace("\"payloadMass\": 80.0", "\"payloadMass\": -1.0"));
    assert!(
        e.contains("parachute.payloadMass") && e.contains("must be positive"),
        "{e}"
    );
    let e = err(&BASE.replace("\"payloadMass\"", "\"payloadMas\""));
    assert!(
        e.contains("parachute.payloadMas") && e.contains("has no parameter"),
        "{e}"
    );
    let e = err(&BASE.replace("\"rig\": true", "\"rig\": 1"));
    assert!(e.contains("parachute.rig") && e.contains("must be a Boolean"), "{e}");
    let e = err(&BASE.replace("\"KRL\": 1.1", "\"KRL\": -0.5"));
    assert!(
        e.contains("line_overrides.2.KRL") && e.contains("must not be negative"),
        "{e}"
    );
    let e = err(&BASE.replace("\"2\": {", "\"4\": {"));
    assert!(e.contains("line_overrides.4") && e.contains("from 1 to 3"), "{e}");
    let e = err(&BASE.replace("\"lines\": 3", "\"lines\": 0"));
    assert!(e.contains("lines") && e.contains("1 to 64"), "{e}");
    // outputs and inputs are not parameters
    let e = err(&BASE.replace("\"rig\": true", "\"axialForce\": 1.0"));
    assert!(e.contains("has no parameter axialForce"), "{e}");
    let e = err(&BASE.replace("madlot-system/1", "madlot-system/2"));
    assert!(e.contains("format"), "{e}");
    let e = err(&BASE.replace("\"name\": \"t\",", "\"name\": \"t\", \"extra\": 1,"));
    assert!(e.contains("unknown field `extra`"), "{e}");
}

#[test]
fn the_ssd_wires_each_line_both_ways_and_carries_the_parameters() {
    let s = System::from_json(
        &BASE.replace("\"lines\": 3", "\"lines\": 3, \"worker_threads\": 0"),
        "t.json",
    )
    .unwrap();
    let x = ssd::ssd(&s);
    assert_eq!(x.matches("<ssd:Connection ").count(), 9);
    for i in 1..=3 {
        for (sc, ee, ec) in [
            (format!("line[{i}].length"), format!("line{i}"), "length".to_string()),
            (
                format!("line[{i}].relativeVelocity"),
                format!("line{i}"),
                "relativeVelocity".to_string(),
            ),
        ] {
            let tag =
                format!("startElement=\"parachute\" startConnector=\"{sc}\" endElement=\"{ee}\" endConnector=\"{ec}\"");
            assert!(x.contains(&tag), "{tag}");
        }
        let back = format!(
            "startElement=\"line{i}\" startConnector=\"tension\" endElement=\"parachute\" endConnector=\"line[{i}].tension\""
        );
        assert!(x.contains(&back), "{back}");
    }
    assert!(x.contains("<ssv:Parameter name=\"unstretchedLength\"><ssv:Real value=\"1.9\"/></ssv:Parameter>"));
    assert!(x.contains("<ssv:Parameter name=\"material\"><ssv:String value=\"cord\"/></ssv:Parameter>"));
    assert!(x.contains("baseStepSize=\"0.0001\" numWorkerThreads=\"0\""));
    assert!(!ssd::ssd(&System::from_json(BASE, "t.json").unwrap()).contains("numWorkerThreads"));
}

#[test]
fn material_files_are_packed_under_their_file_name() {
    let systems = Path::new(env!("CARGO_MANIFEST_DIR")).join("systems");
    let text = BASE.replace(
        "\"material\": \"cord\"",
        "\"material\": \"materials/linear-elastic.json\"",
    );
    let mut s = System::from_json(&text, "t.json").unwrap();
    let files = s.bundle_materials(&systems).unwrap();
    assert_eq!(files.len(), 1);
    assert_eq!(files[0].0, "linear-elastic.json");
    for c in &s.components[1..] {
        assert!(
            c.parameters
                .contains(&("material".to_string(), Value::String("linear-elastic.json".into())))
        );
    }
    // a built-in name stays as it is; a missing file is an error naming the line
    let mut s = System::from_json(BASE, "t.json").unwrap();
    assert!(s.bundle_materials(&systems).unwrap().is_empty());
    let mut s = System::from_json(&BASE.replace("\"cord\"", "\"nothere.json\""), "t.json").unwrap();
    let e = s.bundle_materials(&systems).unwrap_err().to_string();
    assert!(e.contains("line1.material") && e.contains("nothere.json"), "{e}");
}

#[test]
fn the_shipped_systems_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("systems");
    for name in ["parachute-8", "parachute-28", "rig-8-2", "snatch-linear"] {
        let mut s = System::load(&dir.join(format!("{name}.json"))).unwrap();
        s.bundle_materials(&dir).unwrap();
        assert_eq!(s.components.len(), s.lines + 1, "{name}");
    }
}
