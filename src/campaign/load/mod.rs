//! Loading: `campaign.json` read, checked and converted to the core's units, test by test.

mod creep;
mod drop;
mod entry;
mod launch;
mod peaks;
mod rules;
mod static_pull;
mod test;

use crate::campaign::error::{CampaignError, ErrorKind};
use crate::campaign::file::CampaignFile;
use crate::campaign::loaded::Campaign;
use crate::campaign::locate::{JsonCtx, JsonMap, offset_of};
use crate::campaign::units::UnitSet;
use crate::campaign::{CAMPAIGN_FILE, CAMPAIGN_FORMAT};
use crate::core::material::{Material, MaterialError};
use crate::sim::droptest::MIN_STEPS_TO_PEAK;
use std::collections::HashSet;
use std::path::Path;

impl Campaign {
    /// Read `dir/campaign.json` and every trace it names, check them, and convert to the core's
    /// units. Never panics on bad input: every problem is an error naming file, line and field.
    pub fn load(dir: &Path) -> Result<Campaign, CampaignError> {
        let file = dir.join(CAMPAIGN_FILE);
        let text = std::fs::read_to_string(&file).map_err(|source| CampaignError::Io {
            file: file.clone(),
            source,
        })?;
        let ctx = JsonCtx {
            file: file.clone(),
            text: &text,
            map: JsonMap::scan(&text),
        };
        // First pass for errors with their position; second, exact floats.
        let json_err = |e: serde_json::Error| {
            let offset = offset_of(&text, e.line(), e.column());
            CampaignError::Invalid {
                file: file.clone(),
                line: e.line(),
                field: ctx.map.field_of_error(offset, &e.to_string()),
                kind: ErrorKind::Syntax,
                reason: e.to_string(),
            }
        };
        serde_json::from_str::<CampaignFile>(&text).map_err(json_err)?;
        let mut value: serde_json::Value = serde_json::from_str(&text).map_err(json_err)?;
        ctx.map.exact_floats(&mut value);
        let cf: CampaignFile =
            serde_json::from_value(value).map_err(|e| ctx.err("", ErrorKind::Syntax, e.to_string()))?;
        Campaign::from_file(dir, &cf, &ctx)
    }

    fn from_file(dir: &Path, cf: &CampaignFile, ctx: &JsonCtx) -> Result<Campaign, CampaignError> {
        if cf.format != CAMPAIGN_FORMAT {
            return Err(ctx.err(
                "format",
                ErrorKind::Format,
                format!("expected \"{CAMPAIGN_FORMAT}\", found \"{}\"", cf.format),
            ));
        }
        let units = UnitSet::check(&cf.units, ctx)?;
        let material_model = resolve_material(dir, &cf.material, ctx)?;
        let mut ids = HashSet::new();
        let mut tests = Vec::with_capacity(cf.tests.len());
        for (i, entry) in cf.tests.iter().enumerate() {
            let t = test::parse_test(dir, i, entry, &units, ctx)?;
            // a drop that some step resolves: its time to the first peak finite and above zero
            // (a sample length of 5e-324 ft gave 0, and a diagnosis that halved its step for ever)
            if let Some(limit) = t.max_step(&material_model) {
                let peak_s = limit * MIN_STEPS_TO_PEAK;
                if !(peak_s.is_finite() && peak_s > 0.0) {
                    return Err(ctx.err(
                        &format!("tests[{i}].sample_length"),
                        ErrorKind::BadValue,
                        format!(
                            "test \"{}\": a sample of {} ft under {} slug reaches its first peak in {peak_s} s, \
                             which no integration step resolves: check the sample length, width and drop mass",
                            t.id,
                            t.sample_length_ft,
                            t.drop_test().map_or(f64::NAN, |d| d.mass)
                        ),
                    ));
                }
            }
            if !ids.insert(t.id.clone()) {
                return Err(ctx.err(
                    &format!("tests[{i}].id"),
                    ErrorKind::DuplicateId,
                    format!("duplicate test id \"{}\"", t.id),
                ));
            }
            tests.push(t);
        }
        Ok(Campaign {
            material: cf.material.clone(),
            material_model,
            tests,
        })
    }
}

fn resolve_material(dir: &Path, name: &str, ctx: &JsonCtx) -> Result<Material, CampaignError> {
    match Material::resolve(name, &[dir]) {
        Err(MaterialError::Unknown(_) | MaterialError::NotFound { .. }) => Err(ctx.err(
            "material",
            ErrorKind::UnknownMaterial,
            format!(
                "unknown material \"{name}\": not a built-in name (cord, warp, fill) and no file {}",
                dir.join(name).display()
            ),
        )),
        r => r.map_err(|e| ctx.err("material", ErrorKind::InvalidMaterial, e.to_string())),
    }
}
