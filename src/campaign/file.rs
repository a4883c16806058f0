//! The file shape: `campaign.json` as serde reads and writes it, before any check.

use serde::{Deserialize, Serialize};

/// `campaign.json` exactly as written. Units and kinds are kept as strings here;
/// [`Campaign::load`](super::Campaign::load) checks them and reports unknown ones with the line
/// they are on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    pub format: String,
    /// A built-in material name (`cord`, `warp`, `fill`) or the path of a material file, relative
    /// to the campaign folder.
    pub material: String,
    pub units: Units,
    pub tests: Vec<TestEntry>,
}

/// The units block: the unit of every quantity of `campaign.json` and of the traces.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// `s`.
    pub time: String,
    /// `lbf` or `N`: trace `load`, creep `load`, `peak_load`.
    pub load: String,
    /// `ft`, `m` or `in`: trace `displacement`.
    pub displacement: String,
    /// `ft`, `m` or `in`: `sample_length`, `drop_height`.
    pub length: String,
    /// `slug` or `kg`: `drop_mass`.
    pub mass: String,
    /// `in` or `m`: `width`.
    pub width: String,
    /// `degF` or `degC`: `temperature`.
    pub temperature: String,
}

impl Units {
    /// The core's units, the ones [`Campaign::write`](super::Campaign::write) uses.
    pub fn british() -> Units {
        Units {
            time: "s".into(),
            load: "lbf".into(),
            displacement: "ft".into(),
            length: "ft".into(),
            mass: "slug".into(),
            width: "in".into(),
            temperature: "degF".into(),
        }
    }
}

/// One entry of `tests`. Which fields a kind requires, allows and forbids is checked on load
/// (see `docs/campaign-format.md`); all are optional here so that the error can say which.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestEntry {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// `drop`, `static`, `creep` or `peaks`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    /// CSV file, relative to the campaign folder (drop, static, creep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trace: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_length: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_mass: Option<f64>,
    /// Strain rate at load rise, 1/s (Table 2's EDOT); gives the sled velocity when there is no
    /// `drop_height` (bungee-assisted drops).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_strain_rate: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bungee: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature: Option<f64>,
    /// Static pull rate, 1/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain_rate: Option<f64>,
    /// Creep load (total), in `units.load`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_load: Option<f64>,
    /// `true`: `peak_load` is per unit of width (`units.load` per `units.width`, Table 2's lbf/in
    /// for fabric) and `width` is required; `false` or absent: it is the total load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_load_per_width: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_strain: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ruptured: Option<bool>,
    /// Calibration errors the laboratory found (Table 3), percent; for reference only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_cal_error_pct: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displacement_cal_error_pct: Option<f64>,
}
