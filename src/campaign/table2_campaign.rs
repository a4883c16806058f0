//! Table 2 as a peaks campaign: the report's dynamic rows in the campaign shape.

use super::loaded::{Campaign, Launch, Peaks, Test, TestData};
use super::table2::{self, TestRecord};
use crate::core::material::{self, Material};

/// The condition number of a dynamic Table 2 row. Cord: the number before the dash (`8-2` -> `8`,
/// `1M1` -> `1`). Fabric: Table 2 prints none; the nine conditions of the fabric matrix are
/// numbered 1-9 by drop height (low, middle, high) and, within a height, by mass (heaviest first),
/// a numbering that matches the first or last digit of every fabric id (checked by a test).
pub fn table2_condition(rec: &TestRecord, all: &[TestRecord]) -> String {
    if rec.material == "cord" {
        let digits: String = rec.id.chars().take_while(|c| c.is_ascii_digit()).collect();
        return digits;
    }
    let band = |r: &TestRecord| match r.drop_height_ft {
        Some(h) if h < 1.0 => 0,
        Some(h) if h < 2.0 => 1,
        _ => 2,
    };
    let b = band(rec);
    let m = rec.drop_mass_slug.unwrap_or(0.0);
    let heavier = all
        .iter()
        .filter(|r| r.material == rec.material && r.is_dynamic() && band(r) == b)
        .filter(|r| r.drop_mass_slug.unwrap_or(0.0) > m)
        .count();
    (3 * b + heavier + 1).to_string()
}

/// Table 2's dynamic rows of one material as a `peaks` campaign (what `src/data/campaigns/table2-*`
/// holds): fabric peak loads per inch of width at the estimated width
/// [`crate::core::units::DEFAULT_FABRIC_WIDTH_IN`]. The static rows are left out.
pub fn table2_campaign(material: &str) -> Result<Campaign, material::MaterialError> {
    let material_model = Material::builtin(material)?;
    let fabric = material_model.is_fabric();
    let all = table2::records();
    let tests = all
        .iter()
        .filter(|r| r.material == material && r.is_dynamic())
        .map(|r| Test {
            id: r.id.clone(),
            condition: table2_condition(r, &all),
            sample_length_ft: r.sample_length_ft,
            width_in: fabric.then_some(crate::core::units::DEFAULT_FABRIC_WIDTH_IN),
            temperature_degf: None,
            ruptured: r.ruptured,
            load_cal_error_pct: r.load_cal_error_pct,
            displacement_cal_error_pct: r.displacement_cal_error_pct,
            data: TestData::Peaks {
                launch: Launch {
                    drop_mass_slug: r.drop_mass_slug.unwrap_or(f64::NAN),
                    drop_height_ft: r.drop_height_ft,
                    initial_strain_rate: Some(r.initial_strain_rate),
                    bungee: r.bungee,
                },
                peaks: Peaks {
                    peak_load: r.peak_load,
                    per_width: fabric,
                    peak_strain: r.peak_strain,
                },
            },
        })
        .collect();
    Ok(Campaign {
        material: material.to_string(),
        material_model,
        tests,
    })
}
