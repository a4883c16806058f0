//! Table 2 of the report as shipped in `src/data/table2.json`: the measured drop and static
//! tests with their peaks and Table 3's calibration errors. The campaign layer holds them so that
//! the Table 2 campaigns and the synthetic test matrix need nothing from the lab.

use crate::sim::droptest::DropTest;
use serde::{Deserialize, Serialize};

/// Table 2 (with Table 3's calibration errors) as shipped in `src/data/table2.json`.
pub const TABLE2_JSON: &str = include_str!("../data/table2.json");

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
    let f: Table2File =
        serde_json::from_str(TABLE2_JSON).expect("the shipped table2.json is valid (checked by a test)");
    f.tests
}
