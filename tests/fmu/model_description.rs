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
