//! Loading: `campaign.json` read, checked and converted to the core's units, test by test.

use super::error::{CampaignError, ErrorKind};
use super::file::{CampaignFile, TestEntry};
use super::loaded::{Campaign, Kind, Launch, LoadTrace, Peaks, StrainTrace, Test, TestData};
use super::locate::{JsonCtx, JsonMap, offset_of};
use super::trace::read_trace;
use super::units::{
    LENGTH_UNITS, LOAD_UNITS, MASS_UNITS, TEMPERATURE_UNITS, TIME_UNITS, UnitSet, WIDTH_UNITS, pick_unit,
};
use super::{CAMPAIGN_FILE, CAMPAIGN_FORMAT};
use crate::core::material::{Material, MaterialError};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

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
        let units = UnitSet {
            time: pick_unit(ctx, "time", &cf.units.time, TIME_UNITS)?,
            load: pick_unit(ctx, "load", &cf.units.load, LOAD_UNITS)?,
            displacement: pick_unit(ctx, "displacement", &cf.units.displacement, LENGTH_UNITS)?,
            length: pick_unit(ctx, "length", &cf.units.length, LENGTH_UNITS)?,
            mass: pick_unit(ctx, "mass", &cf.units.mass, MASS_UNITS)?,
            width: pick_unit(ctx, "width", &cf.units.width, WIDTH_UNITS)?,
            temperature: pick_unit(ctx, "temperature", &cf.units.temperature, TEMPERATURE_UNITS)?,
        };
        let material_model = resolve_material(dir, &cf.material, ctx)?;
        let mut ids = HashSet::new();
        let mut tests = Vec::with_capacity(cf.tests.len());
        for (i, entry) in cf.tests.iter().enumerate() {
            let t = load_test(dir, i, entry, &units, ctx)?;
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
    match Material::resolve(name, Some(dir)) {
        Err(MaterialError::Unknown(_)) => Err(ctx.err(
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

/// Which per-kind fields a kind requires (R), allows (A); absent ones are forbidden.
fn field_rule(kind: Kind, field: &str) -> Option<bool> {
    use Kind::*;
    let required = match (kind, field) {
        (Drop | Static | Creep, "trace") => true,
        (Drop | Peaks, "drop_mass") => true,
        (Drop | Peaks, "drop_height" | "initial_strain_rate" | "bungee") => false,
        (Static, "strain_rate") => true,
        (Creep, "load") => true,
        (Peaks, "peak_load" | "peak_strain") => true,
        (Peaks, "peak_load_per_width") => false,
        _ => return None,
    };
    Some(required)
}

const KIND_FIELDS: [&str; 10] = [
    "trace",
    "drop_height",
    "drop_mass",
    "initial_strain_rate",
    "bungee",
    "strain_rate",
    "load",
    "peak_load",
    "peak_load_per_width",
    "peak_strain",
];

fn entry_has(e: &TestEntry, field: &str) -> bool {
    match field {
        "trace" => e.trace.is_some(),
        "drop_height" => e.drop_height.is_some(),
        "drop_mass" => e.drop_mass.is_some(),
        "initial_strain_rate" => e.initial_strain_rate.is_some(),
        "bungee" => e.bungee.is_some(),
        "strain_rate" => e.strain_rate.is_some(),
        "load" => e.load.is_some(),
        "peak_load" => e.peak_load.is_some(),
        "peak_load_per_width" => e.peak_load_per_width.is_some(),
        "peak_strain" => e.peak_strain.is_some(),
        _ => false,
    }
}

fn load_test(dir: &Path, i: usize, e: &TestEntry, units: &UnitSet, ctx: &JsonCtx) -> Result<Test, CampaignError> {
    let f = |name: &str| format!("tests[{i}].{name}");
    let id =
        e.id.clone()
            .ok_or_else(|| ctx.err(&f("id"), ErrorKind::MissingField, "every test needs an `id`"))?;
    let who = format!("test \"{id}\"");
    let kind_s = e.kind.as_deref().ok_or_else(|| {
        ctx.err(
            &f("kind"),
            ErrorKind::MissingField,
            format!("{who}: `kind` is required"),
        )
    })?;
    let kind = Kind::parse(kind_s).ok_or_else(|| {
        ctx.err(
            &f("kind"),
            ErrorKind::UnknownKind,
            format!("{who}: unknown kind \"{kind_s}\" (accepted: drop, static, creep, peaks)"),
        )
    })?;
    let who = format!("test \"{id}\" (kind {kind})");
    for field in KIND_FIELDS {
        let has = entry_has(e, field);
        match field_rule(kind, field) {
            None if has => {
                let reason = if field == "trace" {
                    format!("{who}: a peaks test has no trace")
                } else {
                    format!("{who}: `{field}` does not apply to kind {kind}")
                };
                return Err(ctx.err(&f(field), ErrorKind::FieldNotForKind, reason));
            }
            Some(true) if !has => {
                let (k, reason) = if field == "trace" {
                    (
                        ErrorKind::NoTrace,
                        format!("{who}: names no trace file (CSV) but its kind needs one"),
                    )
                } else {
                    (
                        ErrorKind::MissingField,
                        format!("{who}: `{field}` is required for kind {kind}"),
                    )
                };
                return Err(ctx.err(&f(field), k, reason));
            }
            _ => {}
        }
    }
    let condition = e.condition.clone().ok_or_else(|| {
        ctx.err(
            &f("condition"),
            ErrorKind::MissingField,
            format!("{who}: `condition` is required"),
        )
    })?;
    let bad = |field: &str, v: f64, why: &str| {
        ctx.err(&f(field), ErrorKind::BadValue, format!("{who}: `{field}` = {v} {why}"))
    };
    let positive = |field: &str, v: f64| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(bad(field, v, "must be positive"))
        }
    };
    let nonneg = |field: &str, v: f64| {
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(bad(field, v, "must not be negative"))
        }
    };
    let finite = |field: &str, v: f64| {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad(field, v, "must be finite"))
        }
    };

    let sample_length = e.sample_length.ok_or_else(|| {
        ctx.err(
            &f("sample_length"),
            ErrorKind::MissingField,
            format!("{who}: `sample_length` is required"),
        )
    })?;
    let sample_length_ft = positive("sample_length", units.length.to_core(sample_length))?;
    let width_in = e.width.map(|w| positive("width", units.width.to_core(w))).transpose()?;
    let temperature_degf = e
        .temperature
        .map(|t| finite("temperature", units.temperature.to_core(t)))
        .transpose()?;
    let load_cal_error_pct = e
        .load_cal_error_pct
        .map(|v| finite("load_cal_error_pct", v))
        .transpose()?;
    let displacement_cal_error_pct = e
        .displacement_cal_error_pct
        .map(|v| finite("displacement_cal_error_pct", v))
        .transpose()?;

    let launch = || -> Result<Launch, CampaignError> {
        let drop_mass_slug = positive("drop_mass", units.mass.to_core(e.drop_mass.unwrap_or(f64::NAN)))?;
        let drop_height_ft = e
            .drop_height
            .map(|h| nonneg("drop_height", units.length.to_core(h)))
            .transpose()?;
        let initial_strain_rate = e
            .initial_strain_rate
            .map(|r| positive("initial_strain_rate", r))
            .transpose()?;
        let bungee = e.bungee.unwrap_or(false);
        if drop_height_ft.is_none() && initial_strain_rate.is_none() {
            return Err(ctx.err(
                &f("drop_height"),
                ErrorKind::MissingField,
                format!("{who}: `drop_height` is required (or `initial_strain_rate` for a bungee-assisted drop)"),
            ));
        }
        if bungee && initial_strain_rate.is_none() {
            return Err(ctx.err(
                &f("initial_strain_rate"),
                ErrorKind::MissingField,
                format!("{who}: a bungee-assisted drop needs `initial_strain_rate`"),
            ));
        }
        Ok(Launch {
            drop_mass_slug,
            drop_height_ft,
            initial_strain_rate,
            bungee,
        })
    };
    let trace_ref = || -> Result<(String, PathBuf), CampaignError> {
        let name = e.trace.clone().unwrap_or_default();
        let path = dir.join(&name);
        if name.is_empty() || !path.is_file() {
            return Err(ctx.err(
                &f("trace"),
                ErrorKind::MissingTraceFile,
                format!("{who}: trace file {} does not exist", path.display()),
            ));
        }
        Ok((name, path))
    };

    let data = match kind {
        Kind::Drop | Kind::Static => {
            let (name, path) = trace_ref()?;
            let cols = read_trace(&path, &["time", "load", "displacement"])?;
            let [time, load, disp]: [Vec<f64>; 3] = cols.try_into().expect("three columns asked for");
            let trace = LoadTrace {
                file: name,
                time_s: time.into_iter().map(|v| units.time.to_core(v)).collect(),
                load_lbf: load.into_iter().map(|v| units.load.to_core(v)).collect(),
                displacement_ft: disp.into_iter().map(|v| units.displacement.to_core(v)).collect(),
            };
            if kind == Kind::Drop {
                TestData::Drop {
                    launch: launch()?,
                    trace,
                }
            } else {
                let strain_rate = positive("strain_rate", e.strain_rate.unwrap_or(f64::NAN))?;
                TestData::Static { strain_rate, trace }
            }
        }
        Kind::Creep => {
            let load_lbf = finite("load", units.load.to_core(e.load.unwrap_or(f64::NAN)))?;
            let (name, path) = trace_ref()?;
            let cols = read_trace(&path, &["time", "strain"])?;
            let [time, strain]: [Vec<f64>; 2] = cols.try_into().expect("two columns asked for");
            TestData::Creep {
                load_lbf,
                trace: StrainTrace {
                    file: name,
                    time_s: time.into_iter().map(|v| units.time.to_core(v)).collect(),
                    strain,
                },
            }
        }
        Kind::Peaks => {
            let launch = launch()?;
            let per_width = e.peak_load_per_width.unwrap_or(false);
            let raw = e.peak_load.unwrap_or(f64::NAN);
            let peak_load = if per_width {
                if width_in.is_none() {
                    return Err(ctx.err(
                        &f("width"),
                        ErrorKind::MissingField,
                        format!("{who}: `width` is required when `peak_load_per_width` is true"),
                    ));
                }
                units.per_width_to_core(raw)
            } else {
                units.load.to_core(raw)
            };
            let peak_load = finite("peak_load", peak_load)?;
            let peak_strain = finite("peak_strain", e.peak_strain.unwrap_or(f64::NAN))?;
            TestData::Peaks {
                launch,
                peaks: Peaks {
                    peak_load,
                    per_width,
                    peak_strain,
                },
            }
        }
    };
    Ok(Test {
        id,
        condition,
        sample_length_ft,
        width_in,
        temperature_degf,
        ruptured: e.ruptured.unwrap_or(false),
        load_cal_error_pct,
        displacement_cal_error_pct,
        data,
    })
}
