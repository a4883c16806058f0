//! Table 2 of the report: the drop tests with their measured peaks, and the model run on each.

use crate::droptest::{self, DropTest, RunConfig};
use crate::material::Material;
use crate::model::{Model, Options, Sample};
use serde::{Deserialize, Serialize};

/// Table 2 (with Table 3's calibration errors) as shipped in `src/data/table2.json`.
pub const TABLE2_JSON: &str = include_str!("data/table2.json");

/// One row of Table 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestRecord {
    pub id: String,
    pub material: String,
    pub sample_length_ft: f64,
    /// None for the static tests and the bungee test 11-1.
    pub drop_height_ft: Option<f64>,
    pub drop_mass_slug: Option<f64>,
    /// EDOT, 1/s.
    pub initial_strain_rate: f64,
    /// lbf for cord, lbf/in for fabric.
    pub peak_load: f64,
    pub peak_strain: f64,
    pub ruptured: bool,
    pub bungee: bool,
    #[serde(rename = "static")]
    pub is_static: bool,
    #[serde(default)]
    pub load_cal_error_pct: Option<f64>,
    #[serde(default)]
    pub displacement_cal_error_pct: Option<f64>,
}

impl TestRecord {
    /// A drop test the simulation can run (every dynamic row).
    pub fn is_dynamic(&self) -> bool {
        !self.is_static
    }

    /// Inside the report's accuracy claim as a test asserts it: dynamic, no rupture, no bungee.
    pub fn in_acceptance_band(&self) -> bool {
        self.is_dynamic() && !self.ruptured && !self.bungee
    }

    /// Sled state at load rise: `sqrt(2 g h)`, or for the bungee test `EDOT * LO`.
    pub fn drop_test(&self) -> Option<DropTest> {
        let mass = self.drop_mass_slug?;
        Some(match self.drop_height_ft {
            Some(h) => DropTest::free_drop(mass, h),
            None => DropTest::from_strain_rate(mass, self.initial_strain_rate, self.sample_length_ft),
        })
    }
}

#[derive(Debug, Clone, Deserialize)]
struct Table2File {
    tests: Vec<TestRecord>,
}

/// All rows of Table 2.
pub fn records() -> Vec<TestRecord> {
    let f: Table2File = serde_json::from_str(TABLE2_JSON).expect("the shipped table2.json is valid (checked by a test)");
    f.tests
}

/// Model against measurement for one dynamic test.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub id: String,
    pub material: String,
    pub measured_peak_load: f64,
    pub model_peak_load: f64,
    pub load_error_pct: f64,
    pub measured_peak_strain: f64,
    pub model_peak_strain: f64,
    pub strain_error_pct: f64,
    pub in_band: bool,
    pub note: String,
}

/// Run one dynamic test; loads per inch for fabric, as Table 2 gives them.
pub fn compare(rec: &TestRecord, material: &Material, width_in: f64, cfg: &RunConfig) -> Option<Comparison> {
    let test = rec.drop_test()?;
    let width = if material.is_fabric() { width_in } else { 1.0 };
    let model = Model::new(material.clone(), Sample { length: rec.sample_length_ft, width }, Options::default());
    let run = droptest::run(&model, &test, cfg);
    let load = run.peak_load_lbf / width;
    let pct = |m: f64, d: f64| 100.0 * (m - d) / d;
    let mut note = Vec::new();
    if rec.ruptured {
        note.push("ruptured in the test; the model has no rupture".to_string());
    }
    if rec.bungee {
        note.push("bungee-assisted: v0 = EDOT*LO, bungee force not given, so omitted".to_string());
    }
    if run.warnings.elo_out_of_range > 0 {
        note.push("strain beyond the loading spline".to_string());
    }
    Some(Comparison {
        id: rec.id.clone(),
        material: rec.material.clone(),
        measured_peak_load: rec.peak_load,
        model_peak_load: load,
        load_error_pct: pct(load, rec.peak_load),
        measured_peak_strain: rec.peak_strain,
        model_peak_strain: run.peak_strain,
        strain_error_pct: pct(run.peak_strain, rec.peak_strain),
        in_band: rec.in_acceptance_band(),
        note: note.join("; "),
    })
}
