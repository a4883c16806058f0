//! The loaded campaign, in the core's units: what [`Campaign::load`] returns and
//! [`Campaign::write`] writes.

use crate::core::material::Material;
use crate::core::model::Sample;
use crate::core::units::DEFAULT_FABRIC_WIDTH_IN;
use crate::sim::droptest::{self, DropTest};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The kind of a test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Drop,
    Static,
    Creep,
    Peaks,
}

impl Kind {
    pub const ALL: [Kind; 4] = [Kind::Drop, Kind::Static, Kind::Creep, Kind::Peaks];

    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Drop => "drop",
            Kind::Static => "static",
            Kind::Creep => "creep",
            Kind::Peaks => "peaks",
        }
    }

    pub fn parse(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.as_str() == s)
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A loaded campaign. Every quantity is in the core's units: s, lbf, ft, slug, in, degF.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// As written in the file: a built-in name or a path relative to the campaign folder.
    pub material: String,
    /// That material, loaded and validated.
    pub material_model: Material,
    pub tests: Vec<Test>,
}

impl Campaign {
    /// The largest integration step that resolves every drop of the campaign
    /// ([`droptest::max_step`]); `None` without drops.
    pub fn max_drop_step(&self) -> Option<f64> {
        self.tests
            .iter()
            .filter_map(|t| t.max_step(&self.material_model))
            .reduce(f64::min)
    }
}

/// One test of a campaign, in the core's units.
#[derive(Debug, Clone, PartialEq)]
pub struct Test {
    pub id: String,
    /// Groups replicates of one test condition.
    pub condition: String,
    /// LO, ft.
    pub sample_length_ft: f64,
    /// Sample width, in (fabric); `None` if not given.
    pub width_in: Option<f64>,
    pub temperature_degf: Option<f64>,
    pub ruptured: bool,
    pub load_cal_error_pct: Option<f64>,
    pub displacement_cal_error_pct: Option<f64>,
    pub data: TestData,
}

/// What a test holds, by kind.
#[derive(Debug, Clone, PartialEq)]
pub enum TestData {
    Drop {
        launch: Launch,
        trace: LoadTrace,
    },
    Static {
        /// 1/s.
        strain_rate: f64,
        trace: LoadTrace,
    },
    Creep {
        /// The constant total load, lbf.
        load_lbf: f64,
        trace: StrainTrace,
    },
    Peaks {
        launch: Launch,
        peaks: Peaks,
    },
}

/// The sled of a drop (and of a peaks test) at load rise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Launch {
    /// Drop mass, slug.
    pub drop_mass_slug: f64,
    /// Free-fall height to load rise, ft; `None` for a bungee-assisted drop.
    pub drop_height_ft: Option<f64>,
    /// Strain rate at load rise (EDOT), 1/s; the sled velocity when there is no drop height.
    pub initial_strain_rate: Option<f64>,
    /// The sled was accelerated by bungee cords (force unknown, not modelled).
    pub bungee: bool,
}

impl Launch {
    /// The drop the simulation runs: `sqrt(2 g h)` from the height, else `EDOT * LO`.
    pub fn drop_test(&self, sample_length_ft: f64) -> DropTest {
        match (self.drop_height_ft, self.initial_strain_rate) {
            (Some(h), _) => DropTest::free_drop(self.drop_mass_slug, h),
            (None, Some(edot)) => DropTest::from_strain_rate(self.drop_mass_slug, edot, sample_length_ft),
            // Load rejects a launch with neither; a hand-built one starts at rest.
            (None, None) => DropTest::free_drop(self.drop_mass_slug, 0.0),
        }
    }
}

/// The measured peaks of a test without a trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peaks {
    /// As measured: total lbf, or lbf per inch of width if `per_width`.
    pub peak_load: f64,
    pub per_width: bool,
    pub peak_strain: f64,
}

/// A `time,load,displacement` trace (drop and static tests).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadTrace {
    /// File name, relative to the campaign folder.
    pub file: String,
    /// s, strictly increasing; for a drop, from load rise.
    pub time_s: Vec<f64>,
    /// Total load on the sample, lbf.
    pub load_lbf: Vec<f64>,
    /// Sled displacement from the zero-strain point, ft.
    pub displacement_ft: Vec<f64>,
}

/// A `time,strain` trace (creep tests).
#[derive(Debug, Clone, PartialEq)]
pub struct StrainTrace {
    pub file: String,
    pub time_s: Vec<f64>,
    pub strain: Vec<f64>,
}

impl Test {
    pub fn kind(&self) -> Kind {
        match self.data {
            TestData::Drop { .. } => Kind::Drop,
            TestData::Static { .. } => Kind::Static,
            TestData::Creep { .. } => Kind::Creep,
            TestData::Peaks { .. } => Kind::Peaks,
        }
    }

    pub fn launch(&self) -> Option<&Launch> {
        match &self.data {
            TestData::Drop { launch, .. } | TestData::Peaks { launch, .. } => Some(launch),
            _ => None,
        }
    }

    /// The drop to simulate (drop and peaks tests).
    pub fn drop_test(&self) -> Option<DropTest> {
        self.launch().map(|l| l.drop_test(self.sample_length_ft))
    }

    /// The largest integration step that resolves this drop ([`droptest::max_step`]) on
    /// `material`; `None` for a test that is not a drop.
    pub fn max_step(&self, material: &Material) -> Option<f64> {
        let d = self.drop_test()?;
        let default_width = if material.is_fabric() {
            DEFAULT_FABRIC_WIDTH_IN
        } else {
            1.0
        };
        let sample = Sample {
            length: self.sample_length_ft,
            width: self.width_in.unwrap_or(default_width),
        };
        Some(droptest::max_step(material, &sample, d.mass))
    }

    /// The trace file name, for kinds that have one.
    pub fn trace_file(&self) -> Option<&str> {
        match &self.data {
            TestData::Drop { trace, .. } | TestData::Static { trace, .. } => Some(&trace.file),
            TestData::Creep { trace, .. } => Some(&trace.file),
            TestData::Peaks { .. } => None,
        }
    }

    pub fn peaks(&self) -> Option<&Peaks> {
        match &self.data {
            TestData::Peaks { peaks, .. } => Some(peaks),
            _ => None,
        }
    }

    /// Peak load as a total, lbf (a per-width peak times the width).
    pub fn peak_load_total_lbf(&self) -> Option<f64> {
        let p = self.peaks()?;
        if p.per_width {
            self.width_in.map(|w| p.peak_load * w)
        } else {
            Some(p.peak_load)
        }
    }

    /// Peak load per inch of width, lbf/in (a total peak divided by the width).
    pub fn peak_load_per_in(&self) -> Option<f64> {
        let p = self.peaks()?;
        if p.per_width {
            Some(p.peak_load)
        } else {
            self.width_in.map(|w| p.peak_load / w)
        }
    }
}
