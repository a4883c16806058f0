//! The committed `modelDescription/modelDescription.xml` is the one generated from the table,
//! and the table and the XML agree both ways.

use madlot::fmi::description;
use madlot::fmi::variables::VARIABLES;

#[test]
fn committed_model_description_equals_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/modelDescription.xml");
    let committed = std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml");
    assert!(
        committed == description::model_description(),
        "{path} is stale: run `./fmu-build --write-model-description`"
    );
}

#[test]
fn every_variable_of_the_table_is_in_the_xml_once_and_nothing_else() {
    let xml = description::model_description();
    let declared = xml.matches("<ScalarVariable ").count();
    assert_eq!(declared, VARIABLES.len());
    for v in &VARIABLES {
        let tag = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert_eq!(xml.matches(&tag).count(), 1, "{}", v.name);
    }
    assert!(xml.contains(&format!("guid=\"{}\"", description::guid())));
}

/// The FMU's defaults are the command line's: the fabric width is the one of `core::units`.
#[test]
fn the_default_width_is_the_command_lines() {
    use madlot::core::units::{DEFAULT_FABRIC_WIDTH_IN, M_PER_IN};
    use madlot::fmi::variables::Start;
    let w = VARIABLES.iter().find(|v| v.name == "width").unwrap();
    assert_eq!(w.start, Start::Real(Some(DEFAULT_FABRIC_WIDTH_IN * M_PER_IN)));
    assert_eq!(
        madlot::sim::line::LineParams::default().width,
        DEFAULT_FABRIC_WIDTH_IN * M_PER_IN
    );
}

/// What `strain` and `maxStrain` hold is said where an integrator reads it.
#[test]
fn strain_outputs_say_what_they_hold() {
    let d = |n: &str| VARIABLES.iter().find(|v| v.name == n).unwrap().description;
    assert!(d("strain").contains("0 while the line is slack"));
    assert!(d("maxStrain").contains("strain less creep strain"));
}
