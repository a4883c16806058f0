//! Writing a campaign back, in the core's units (every float in a form that reads back to the
//! same bits) or in SI.

use super::error::CampaignError;
use super::file::{CampaignFile, TestEntry};
use super::loaded::{Campaign, TestData};
use super::units::UnitSet;
use super::{CAMPAIGN_FILE, CAMPAIGN_FORMAT};
use crate::core::units::System;
use std::path::Path;

/// A float in the shortest form that reads back to the same bits (`1e-7`, `0.1`, `2.0`).
fn float(v: f64) -> String {
    format!("{v:?}")
}

impl Campaign {
    /// The file shape of this campaign, in the core's units ([`Units::british`](super::file::Units::british)).
    pub fn to_file(&self) -> CampaignFile {
        self.to_file_in(System::British)
    }

    /// The file shape of this campaign in the units of `system`.
    pub fn to_file_in(&self, system: System) -> CampaignFile {
        let u = UnitSet::of(system);
        let tests = self
            .tests
            .iter()
            .map(|t| {
                let mut e = TestEntry {
                    id: Some(t.id.clone()),
                    kind: Some(t.kind().as_str().to_string()),
                    condition: Some(t.condition.clone()),
                    trace: t.trace_file().map(str::to_string),
                    sample_length: Some(u.length.of_core(t.sample_length_ft)),
                    width: t.width_in.map(|w| u.width.of_core(w)),
                    temperature: t.temperature_degf.map(|v| u.temperature.of_core(v)),
                    ruptured: t.ruptured.then_some(true),
                    load_cal_error_pct: t.load_cal_error_pct,
                    displacement_cal_error_pct: t.displacement_cal_error_pct,
                    ..TestEntry::default()
                };
                if let Some(l) = t.launch() {
                    e.drop_mass = Some(u.mass.of_core(l.drop_mass_slug));
                    e.drop_height = l.drop_height_ft.map(|h| u.length.of_core(h));
                    e.initial_strain_rate = l.initial_strain_rate;
                    e.bungee = l.bungee.then_some(true);
                }
                match &t.data {
                    TestData::Static { strain_rate, .. } => e.strain_rate = Some(*strain_rate),
                    TestData::Creep { load_lbf, .. } => e.load = Some(u.load.of_core(*load_lbf)),
                    TestData::Peaks { peaks, .. } => {
                        e.peak_load = Some(if peaks.per_width {
                            u.per_width_from_core(peaks.peak_load)
                        } else {
                            u.load.of_core(peaks.peak_load)
                        });
                        e.peak_load_per_width = peaks.per_width.then_some(true);
                        e.peak_strain = Some(peaks.peak_strain);
                    }
                    TestData::Drop { .. } => {}
                }
                e
            })
            .collect();
        CampaignFile {
            format: CAMPAIGN_FORMAT.to_string(),
            material: self.material.clone(),
            units: u.to_file(),
            tests,
        }
    }

    /// Write `dir/campaign.json` and every trace (creating `dir` and the traces' folders), in the
    /// core's units, floats in shortest round-trip form: [`Campaign::load`] reads back the same
    /// bits. The material is written as named; a relative material path must resolve from `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), CampaignError> {
        self.write_in(dir, System::British)
    }

    /// [`Campaign::write`] in the units of `system` (SI values read back to within rounding).
    pub fn write_in(&self, dir: &Path, system: System) -> Result<(), CampaignError> {
        let u = UnitSet::of(system);
        let io = |file: &Path| {
            let file = file.to_path_buf();
            move |source| CampaignError::Io { file, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        for t in &self.tests {
            let (file, body) = match &t.data {
                TestData::Drop { trace, .. } | TestData::Static { trace, .. } => {
                    let mut s = String::from("time,load,displacement\n");
                    for ((a, b), c) in trace.time_s.iter().zip(&trace.load_lbf).zip(&trace.displacement_ft) {
                        let (b, c) = (u.load.of_core(*b), u.displacement.of_core(*c));
                        s.push_str(&format!("{},{},{}\n", float(*a), float(b), float(c)));
                    }
                    (&trace.file, s)
                }
                TestData::Creep { trace, .. } => {
                    let mut s = String::from("time,strain\n");
                    for (a, b) in trace.time_s.iter().zip(&trace.strain) {
                        s.push_str(&format!("{},{}\n", float(*a), float(*b)));
                    }
                    (&trace.file, s)
                }
                TestData::Peaks { .. } => continue,
            };
            let path = dir.join(file);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).map_err(io(parent))?;
            }
            std::fs::write(&path, body).map_err(io(&path))?;
        }
        let path = dir.join(CAMPAIGN_FILE);
        let mut text = serde_json::to_string_pretty(&self.to_file_in(system)).map_err(|e| CampaignError::Io {
            file: path.clone(),
            source: std::io::Error::other(e),
        })?;
        text.push('\n');
        std::fs::write(&path, text).map_err(io(&path))
    }
}
