//! Measured data: the campaign format (`madlot-campaign/1`, documented in `docs/campaign-format.md`).
//!
//! A campaign is a folder with `campaign.json` and one CSV trace per test. [`Campaign::load`] reads
//! and checks it, converting every quantity to the core's British units (s, lbf, ft, slug, in,
//! degF); [`Campaign::write`] writes one back in those units, every float in a form that reads back
//! to the same bits. [`CampaignFile`] is the serde shape of `campaign.json` itself.
//!
//! Every error of a campaign names the file, the line and the field ([`CampaignError`]).

use crate::core::material::{self, Material, MaterialError};
use crate::sim::droptest::DropTest;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};
use table2::TestRecord;

pub mod table2;

/// The format tag of every campaign file.
pub const CAMPAIGN_FORMAT: &str = "madlot-campaign/1";
/// The name of the description file inside a campaign folder.
pub const CAMPAIGN_FILE: &str = "campaign.json";

use crate::core::units::{KG_PER_SLUG, M_PER_FT, M_PER_IN, N_PER_LBF};

// ---------------------------------------------------------------------------------------------
// The file shape
// ---------------------------------------------------------------------------------------------

/// `campaign.json` exactly as written. Units and kinds are kept as strings here; [`Campaign::load`]
/// checks them and reports unknown ones with the line they are on.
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
    /// The core's units, the ones [`Campaign::write`] uses.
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

// ---------------------------------------------------------------------------------------------
// Units
// ---------------------------------------------------------------------------------------------

/// One accepted unit and its factor to the core unit.
#[derive(Debug, Clone, Copy)]
struct UnitDef {
    name: &'static str,
    /// core value = value * scale + offset
    scale: f64,
    offset: f64,
}

const fn u(name: &'static str, scale: f64, offset: f64) -> UnitDef {
    UnitDef { name, scale, offset }
}

const TIME_UNITS: &[UnitDef] = &[u("s", 1.0, 0.0)];
const LOAD_UNITS: &[UnitDef] = &[u("lbf", 1.0, 0.0), u("N", 1.0 / N_PER_LBF, 0.0)];
const LENGTH_UNITS: &[UnitDef] = &[u("ft", 1.0, 0.0), u("m", 1.0 / M_PER_FT, 0.0), u("in", 1.0 / 12.0, 0.0)];
const MASS_UNITS: &[UnitDef] = &[u("slug", 1.0, 0.0), u("kg", 1.0 / KG_PER_SLUG, 0.0)];
const WIDTH_UNITS: &[UnitDef] = &[u("in", 1.0, 0.0), u("m", 1.0 / M_PER_IN, 0.0)];
const TEMPERATURE_UNITS: &[UnitDef] = &[u("degF", 1.0, 0.0), u("degC", 1.8, 32.0)];

impl UnitDef {
    /// To the core unit. The core units themselves are the identity, bit for bit.
    fn to_core(self, v: f64) -> f64 {
        if self.scale == 1.0 && self.offset == 0.0 {
            v
        } else {
            v * self.scale + self.offset
        }
    }
}

/// The checked units of a campaign.
#[derive(Debug, Clone, Copy)]
struct UnitSet {
    time: UnitDef,
    load: UnitDef,
    displacement: UnitDef,
    length: UnitDef,
    mass: UnitDef,
    width: UnitDef,
    temperature: UnitDef,
}

impl UnitSet {
    /// Factor of a per-width load (`units.load` per `units.width`) to lbf/in.
    fn per_width_to_core(&self, v: f64) -> f64 {
        if self.load.scale == 1.0 && self.width.scale == 1.0 {
            v
        } else {
            v * self.load.scale / self.width.scale
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// What went wrong, for callers that match on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Not valid JSON, or a value of the wrong JSON type, or an unknown field.
    Syntax,
    /// `format` is not `madlot-campaign/1`.
    Format,
    UnknownUnit,
    UnknownMaterial,
    /// The material file exists but is not a valid material.
    InvalidMaterial,
    UnknownKind,
    /// A field the kind requires is absent.
    MissingField,
    /// A field that does not apply to the kind is present.
    FieldNotForKind,
    DuplicateId,
    /// A kind that needs a trace names no file.
    NoTrace,
    /// The trace file named does not exist or cannot be read.
    MissingTraceFile,
    MissingColumn,
    /// Not a number, NaN, infinite, or out of its range (e.g. a negative mass).
    BadValue,
    TimeNotIncreasing,
    /// A trace with fewer than two samples.
    TooFewRows,
}

/// An error of a campaign: the file, the line (1-based; 0 when the file could not be read at all)
/// and the field it concerns, and why.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{}:{line}: field `{field}`: {reason}", file.display())]
    Invalid {
        file: PathBuf,
        line: usize,
        field: String,
        kind: ErrorKind,
        reason: String,
    },
    #[error("{}: {source}", file.display())]
    Io { file: PathBuf, source: std::io::Error },
}

impl CampaignError {
    pub fn kind(&self) -> Option<ErrorKind> {
        match self {
            CampaignError::Invalid { kind, .. } => Some(*kind),
            CampaignError::Io { .. } => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The loaded campaign, in the core's units
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Locating fields in the JSON text
// ---------------------------------------------------------------------------------------------

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Seg {
    Key(String),
    Index(usize),
}

fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Where things are in a JSON text: the byte offset of every key (and of every object), by path,
/// and every number literal as written. Tolerant: on broken JSON it records what it can.
#[derive(Debug, Default)]
struct JsonMap {
    /// (byte offset, path) of every key and every object start, in document order.
    keys: Vec<(usize, Vec<Seg>)>,
    /// Path string -> first byte offset.
    at: BTreeMap<String, usize>,
    numbers: Vec<(Vec<Seg>, String)>,
    /// (start, end) byte offsets and path of every object (end = text length if unclosed).
    objects: Vec<(usize, usize, Vec<Seg>)>,
}

enum Frame {
    Obj {
        path: Vec<Seg>,
        key: Option<String>,
        expect_key: bool,
        start: usize,
    },
    Arr {
        path: Vec<Seg>,
        index: usize,
    },
}

impl JsonMap {
    fn scan(text: &str) -> JsonMap {
        let b = text.as_bytes();
        let mut map = JsonMap::default();
        let mut stack: Vec<Frame> = Vec::new();
        let value_path = |stack: &[Frame]| -> Vec<Seg> {
            match stack.last() {
                None => Vec::new(),
                Some(Frame::Obj { path, key, .. }) => {
                    let mut p = path.clone();
                    p.push(Seg::Key(key.clone().unwrap_or_default()));
                    p
                }
                Some(Frame::Arr { path, index }) => {
                    let mut p = path.clone();
                    p.push(Seg::Index(*index));
                    p
                }
            }
        };
        let mut i = 0;
        while i < b.len() {
            match b[i] {
                b'"' => {
                    let start = i;
                    i += 1;
                    while i < b.len() && b[i] != b'"' {
                        i += if b[i] == b'\\' { 2 } else { 1 };
                    }
                    let end = (i + 1).min(b.len());
                    if let Some(Frame::Obj {
                        path, key, expect_key, ..
                    }) = stack.last_mut()
                    {
                        if *expect_key {
                            let raw = &text[start..end];
                            let k = serde_json::from_str::<String>(raw)
                                .unwrap_or_else(|_| raw.trim_matches('"').to_string());
                            let mut p = path.clone();
                            p.push(Seg::Key(k.clone()));
                            map.record(start, p);
                            *key = Some(k);
                            *expect_key = false;
                        }
                    }
                    i = end;
                }
                b',' => {
                    match stack.last_mut() {
                        Some(Frame::Obj { expect_key, .. }) => *expect_key = true,
                        Some(Frame::Arr { index, .. }) => *index += 1,
                        None => {}
                    }
                    i += 1;
                }
                b'{' => {
                    let path = value_path(&stack);
                    map.record(i, path.clone());
                    stack.push(Frame::Obj {
                        path,
                        key: None,
                        expect_key: true,
                        start: i,
                    });
                    i += 1;
                }
                b'[' => {
                    let path = value_path(&stack);
                    stack.push(Frame::Arr { path, index: 0 });
                    i += 1;
                }
                b'}' | b']' => {
                    if let Some(Frame::Obj { path, start, .. }) = stack.pop() {
                        map.objects.push((start, i, path));
                    }
                    i += 1;
                }
                c if c == b'-' || c.is_ascii_digit() => {
                    let start = i;
                    while i < b.len() && matches!(b[i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E') {
                        i += 1;
                    }
                    map.numbers.push((value_path(&stack), text[start..i].to_string()));
                }
                _ => i += 1,
            }
        }
        while let Some(frame) = stack.pop() {
            if let Frame::Obj { path, start, .. } = frame {
                map.objects.push((start, b.len(), path));
            }
        }
        map
    }

    fn record(&mut self, offset: usize, path: Vec<Seg>) {
        self.at.entry(path_string(&path)).or_insert(offset);
        self.keys.push((offset, path));
    }

    /// The path of the last key at or before `offset` (for serde's errors, which give a position).
    /// The path of the innermost object around `offset` (serde reports a missing field at the
    /// object's end).
    fn object_around(&self, offset: usize) -> Option<&[Seg]> {
        self.objects
            .iter()
            .filter(|(s, e, _)| *s < offset && offset <= e + 1)
            .max_by_key(|(s, _, _)| *s)
            .map(|(_, _, p)| p.as_slice())
    }

    /// The field a serde error is about: for `missing field `x``, the enclosing object's path
    /// plus `x`; otherwise the last key before the error.
    fn field_of_error(&self, offset: usize, message: &str) -> String {
        if let Some(rest) = message.strip_prefix("missing field `") {
            let name = rest.split('`').next().unwrap_or_default();
            let mut path = self.object_around(offset).map(<[Seg]>::to_vec).unwrap_or_default();
            path.push(Seg::Key(name.to_string()));
            return path_string(&path);
        }
        self.field_before(offset)
    }

    fn field_before(&self, offset: usize) -> String {
        self.keys
            .iter()
            .rev()
            .find(|(o, _)| *o <= offset)
            .map(|(_, p)| path_string(p))
            .unwrap_or_default()
    }

    /// Replace every float of `value` by the correctly rounded parse of its literal (serde_json
    /// without `float_roundtrip` may be one ulp off), so a written campaign reads back bit for bit.
    fn exact_floats(&self, value: &mut serde_json::Value) {
        for (path, lit) in &self.numbers {
            let Ok(x) = lit.parse::<f64>() else { continue };
            let target = path.iter().try_fold(&mut *value, |v, seg| match seg {
                Seg::Key(k) => v.get_mut(k.as_str()),
                Seg::Index(i) => v.get_mut(*i),
            });
            if let Some(serde_json::Value::Number(n)) = target {
                if n.is_f64() {
                    if let Some(exact) = serde_json::Number::from_f64(x) {
                        *n = exact;
                    }
                }
            }
        }
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
}

fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut off = 0;
    for (n, l) in text.split_inclusive('\n').enumerate() {
        if n + 1 == line {
            return off + column.saturating_sub(1).min(l.len());
        }
        off += l.len();
    }
    text.len()
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// Context for errors in `campaign.json`.
struct JsonCtx<'a> {
    file: PathBuf,
    text: &'a str,
    map: JsonMap,
}

impl JsonCtx<'_> {
    /// Error at `field` (a path like `tests[3].drop_height`); if that key is absent, at the line
    /// of its nearest enclosing object that is present.
    fn err(&self, field: &str, kind: ErrorKind, reason: impl Into<String>) -> CampaignError {
        let mut probe = field.to_string();
        let offset = loop {
            if let Some(o) = self.map.at.get(&probe) {
                break *o;
            }
            match probe.rfind(['.', '[']) {
                Some(cut) => probe.truncate(cut),
                None => break 0,
            }
        };
        CampaignError::Invalid {
            file: self.file.clone(),
            line: line_of(self.text, offset),
            field: field.to_string(),
            kind,
            reason: reason.into(),
        }
    }
}

fn pick_unit(ctx: &JsonCtx, field: &str, found: &str, allowed: &[UnitDef]) -> Result<UnitDef, CampaignError> {
    allowed.iter().copied().find(|d| d.name == found).ok_or_else(|| {
        let names: Vec<String> = allowed.iter().map(|d| format!("\"{}\"", d.name)).collect();
        ctx.err(
            &format!("units.{field}"),
            ErrorKind::UnknownUnit,
            format!("unknown unit \"{found}\" (accepted: {})", names.join(", ")),
        )
    })
}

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

/// Read the named columns of a trace CSV (header line first; other columns are ignored), every
/// value a finite number, `time` (the first column asked for) strictly increasing, two rows or more.
fn read_trace(path: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>, CampaignError> {
    let err = |line: usize, field: &str, kind: ErrorKind, reason: String| CampaignError::Invalid {
        file: path.to_path_buf(),
        line,
        field: field.to_string(),
        kind,
        reason,
    };
    let bytes = std::fs::read(path).map_err(|source| CampaignError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .has_headers(true)
        .from_reader(bytes.as_slice());
    let csv_err = |e: &csv::Error, field: &str| {
        let line = e.position().map_or(1, |p| p.line() as usize);
        err(line, field, ErrorKind::BadValue, format!("not readable as CSV: {e}"))
    };
    let headers = rdr.headers().map_err(|e| csv_err(&e, "(header)"))?.clone();
    let mut idx = Vec::with_capacity(columns.len());
    for c in columns {
        let at = headers.iter().position(|h| h == *c).ok_or_else(|| {
            let have: Vec<&str> = headers.iter().collect();
            err(
                1,
                c,
                ErrorKind::MissingColumn,
                format!(
                    "missing column `{c}` (header has: {}; expected {})",
                    have.join(","),
                    columns.join(",")
                ),
            )
        })?;
        idx.push(at);
    }
    let mut out: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut last_line = 1;
    for rec in rdr.records() {
        let rec = rec.map_err(|e| csv_err(&e, "(row)"))?;
        let line = rec.position().map_or(last_line + 1, |p| p.line() as usize);
        last_line = line;
        for (k, (&at, c)) in idx.iter().zip(columns).enumerate() {
            let s = rec.get(at).unwrap_or("");
            let v: f64 = s
                .parse()
                .map_err(|_| err(line, c, ErrorKind::BadValue, format!("\"{s}\" is not a number")))?;
            if !v.is_finite() {
                return Err(err(
                    line,
                    c,
                    ErrorKind::BadValue,
                    format!("\"{s}\" is not a finite number"),
                ));
            }
            let prev = if k == 0 { out[0].last().copied() } else { None };
            if let Some(prev) = prev.filter(|&p| v <= p) {
                return Err(err(
                    line,
                    c,
                    ErrorKind::TimeNotIncreasing,
                    format!("time not increasing: {v} after {prev}"),
                ));
            }
            out[k].push(v);
        }
    }
    if out[0].len() < 2 {
        return Err(err(
            last_line,
            columns[0],
            ErrorKind::TooFewRows,
            format!("a trace needs at least two rows, found {}", out[0].len()),
        ));
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

/// A float in the shortest form that reads back to the same bits (`1e-7`, `0.1`, `2.0`).
fn float(v: f64) -> String {
    format!("{v:?}")
}

impl Campaign {
    /// The file shape of this campaign, in the core's units ([`Units::british`]).
    pub fn to_file(&self) -> CampaignFile {
        let tests = self
            .tests
            .iter()
            .map(|t| {
                let mut e = TestEntry {
                    id: Some(t.id.clone()),
                    kind: Some(t.kind().as_str().to_string()),
                    condition: Some(t.condition.clone()),
                    trace: t.trace_file().map(str::to_string),
                    sample_length: Some(t.sample_length_ft),
                    width: t.width_in,
                    temperature: t.temperature_degf,
                    ruptured: t.ruptured.then_some(true),
                    load_cal_error_pct: t.load_cal_error_pct,
                    displacement_cal_error_pct: t.displacement_cal_error_pct,
                    ..TestEntry::default()
                };
                if let Some(l) = t.launch() {
                    e.drop_mass = Some(l.drop_mass_slug);
                    e.drop_height = l.drop_height_ft;
                    e.initial_strain_rate = l.initial_strain_rate;
                    e.bungee = l.bungee.then_some(true);
                }
                match &t.data {
                    TestData::Static { strain_rate, .. } => e.strain_rate = Some(*strain_rate),
                    TestData::Creep { load_lbf, .. } => e.load = Some(*load_lbf),
                    TestData::Peaks { peaks, .. } => {
                        e.peak_load = Some(peaks.peak_load);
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
            units: Units::british(),
            tests,
        }
    }

    /// Write `dir/campaign.json` and every trace (creating `dir` and the traces' folders), in the
    /// core's units, floats in shortest round-trip form: [`Campaign::load`] reads back the same
    /// bits. The material is written as named; a relative material path must resolve from `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), CampaignError> {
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
                        s.push_str(&format!("{},{},{}\n", float(*a), float(*b), float(*c)));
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
        let mut text = serde_json::to_string_pretty(&self.to_file()).map_err(|e| CampaignError::Io {
            file: path.clone(),
            source: std::io::Error::other(e),
        })?;
        text.push('\n');
        std::fs::write(&path, text).map_err(io(&path))
    }
}

// ---------------------------------------------------------------------------------------------
// Table 2 as a peaks campaign
// ---------------------------------------------------------------------------------------------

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
