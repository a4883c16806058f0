//! The campaign format (docs/campaign-format.md): the shipped Table 2 campaigns, bit-exact round
//! trips, unit conversion, and an error naming file, line and field for every kind of bad input.

use madlot::campaign::table2;
use madlot::campaign::{
    Campaign, ErrorKind, Kind, Launch, LoadTrace, Peaks, StrainTrace, Test, TestData, table2_campaign,
};
use madlot::core::units::{KG_PER_SLUG, N_PER_LBF};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh folder under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "madlot-campaign-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
    fn path(&self) -> &Path {
        &self.0
    }
    fn put(&self, name: &str, text: &str) {
        std::fs::write(self.0.join(name), text).unwrap();
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn shipped(material: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("src/data/campaigns/table2-{material}"))
}

// ------------------------------------------------------------------------------------------
// The shipped Table 2 campaigns
// ------------------------------------------------------------------------------------------

#[test]
fn shipped_table2_campaigns_agree_with_table2_row_for_row() {
    let records = table2::records();
    for m in ["cord", "warp", "fill"] {
        let c = Campaign::load(&shipped(m)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.material, m);
        assert_eq!(c.material_model.name, m);
        let rows: Vec<&table2::TestRecord> = records.iter().filter(|r| r.material == m && r.is_dynamic()).collect();
        assert_eq!(c.tests.len(), rows.len(), "{m}: one peaks test per dynamic row");
        let fabric = m != "cord";
        for (t, r) in c.tests.iter().zip(&rows) {
            assert_eq!(t.id, r.id);
            assert_eq!(t.kind(), Kind::Peaks);
            assert_eq!(t.trace_file(), None);
            assert_eq!(t.sample_length_ft.to_bits(), r.sample_length_ft.to_bits(), "{}", r.id);
            let l = t.launch().unwrap();
            assert_eq!(l.drop_height_ft, r.drop_height_ft, "{}", r.id);
            assert_eq!(Some(l.drop_mass_slug), r.drop_mass_slug, "{}", r.id);
            assert_eq!(l.initial_strain_rate, Some(r.initial_strain_rate), "{}", r.id);
            assert_eq!(l.bungee, r.bungee, "{}", r.id);
            assert_eq!(t.ruptured, r.ruptured, "{}", r.id);
            assert_eq!(t.load_cal_error_pct, r.load_cal_error_pct, "{}", r.id);
            assert_eq!(t.displacement_cal_error_pct, r.displacement_cal_error_pct, "{}", r.id);
            let p = t.peaks().unwrap();
            assert_eq!(p.peak_strain.to_bits(), r.peak_strain.to_bits(), "{}", r.id);
            assert_eq!(p.per_width, fabric, "{}", r.id);
            assert_eq!(p.peak_load.to_bits(), r.peak_load.to_bits(), "{}", r.id);
            if fabric {
                assert_eq!(
                    t.width_in,
                    Some(madlot::core::units::DEFAULT_FABRIC_WIDTH_IN),
                    "{}",
                    r.id
                );
                assert_eq!(t.peak_load_per_in(), Some(r.peak_load));
                let total = t.peak_load_total_lbf().unwrap();
                assert!((total - r.peak_load * 2.17).abs() < 1e-9, "{}: {total}", r.id);
            } else {
                assert_eq!(t.width_in, None);
                assert_eq!(t.peak_load_total_lbf(), Some(r.peak_load));
            }
            // The drop the simulation runs is Table 2's.
            assert_eq!(t.drop_test(), r.drop_test(), "{}", r.id);
        }
    }
}

#[test]
fn shipped_campaigns_are_what_the_generator_writes() {
    for m in ["cord", "warp", "fill"] {
        let generated = table2_campaign(m).unwrap();
        let loaded = Campaign::load(&shipped(m)).unwrap();
        assert_eq!(
            format!("{loaded:?}"),
            format!("{generated:?}"),
            "{m}: re-run `cargo run --example table2_campaigns`"
        );
        let tmp = TempDir::new("gen");
        generated.write(tmp.path()).unwrap();
        let a = std::fs::read(tmp.path().join("campaign.json")).unwrap();
        let b = std::fs::read(shipped(m).join("campaign.json")).unwrap();
        assert!(a == b, "{m}: shipped campaign.json differs from the generator's output");
    }
}

#[test]
fn table2_conditions_follow_the_ids() {
    for m in ["cord", "warp", "fill"] {
        let c = Campaign::load(&shipped(m)).unwrap();
        let mut seen = std::collections::HashSet::new();
        for t in &c.tests {
            if m == "cord" {
                let prefix: String = t.id.chars().take_while(|c| c.is_ascii_digit()).collect();
                assert_eq!(t.condition, prefix, "{}", t.id);
            } else {
                // The fabric matrix numbered 1-9 matches the first or last digit of every id.
                let first = t.id.chars().next().unwrap().to_string();
                let last = t.id.chars().last().unwrap().to_string();
                assert!(
                    t.condition == first || t.condition == last,
                    "{}: condition {}",
                    t.id,
                    t.condition
                );
            }
            assert!(
                seen.insert(t.condition.clone()),
                "{m}: one test per condition in Table 2"
            );
        }
    }
    // Warp and fill share the matrix: same condition, same nominal drop.
    let warp = Campaign::load(&shipped("warp")).unwrap();
    let fill = Campaign::load(&shipped("fill")).unwrap();
    for w in &warp.tests {
        let f = fill.tests.iter().find(|f| f.condition == w.condition).unwrap();
        let (lw, lf) = (w.launch().unwrap(), f.launch().unwrap());
        assert!(
            (lw.drop_mass_slug - lf.drop_mass_slug).abs() < 0.002,
            "{} / {}",
            w.id,
            f.id
        );
        assert!(
            (lw.drop_height_ft.unwrap() - lf.drop_height_ft.unwrap()).abs() < 0.03,
            "{} / {}",
            w.id,
            f.id
        );
    }
}

// ------------------------------------------------------------------------------------------
// Round trip
// ------------------------------------------------------------------------------------------

/// A float anywhere in the f64 range, or an awkward one: serde_json's default parser does not
/// round-trip such values, the loader must.
fn any_float(rng: &mut impl Rng) -> f64 {
    loop {
        let x = match rng.gen_range(0..4) {
            0 => f64::from_bits(rng.r#gen::<u64>()),
            1 => rng.gen_range(-1.0..1.0) * 10f64.powi(rng.gen_range(-30..30)),
            2 => rng.r#gen::<f64>() * 3.0,
            _ => [0.1, 1.0 / 3.0, -0.0, 5e-324, 1e300, 2.2250738585072014e-308][rng.gen_range(0..6)],
        };
        if x.is_finite() {
            return x;
        }
    }
}

fn pos_float(rng: &mut impl Rng) -> f64 {
    let x = any_float(rng).abs();
    if x > 0.0 { x } else { 1.5 }
}

fn increasing(rng: &mut impl Rng, n: usize) -> Vec<f64> {
    let mut t = rng.r#gen::<f64>() * 1e-3;
    (0..n)
        .map(|_| {
            t += rng.r#gen::<f64>() * 1e-3 + 1e-9;
            t
        })
        .collect()
}

fn random_campaign(seed: u64) -> Campaign {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let warp = madlot::Material::builtin("warp").unwrap();
    let mut tests = Vec::new();
    for (i, kind) in [Kind::Drop, Kind::Static, Kind::Creep, Kind::Peaks, Kind::Drop]
        .into_iter()
        .enumerate()
    {
        let n = rng.gen_range(2..200);
        let launch = Launch {
            drop_mass_slug: pos_float(&mut rng),
            drop_height_ft: if i == 4 { None } else { Some(pos_float(&mut rng)) },
            initial_strain_rate: Some(pos_float(&mut rng)),
            bungee: i == 4,
        };
        let load_trace = |rng: &mut rand_chacha::ChaCha8Rng, file: &str| LoadTrace {
            file: file.to_string(),
            time_s: increasing(rng, n),
            load_lbf: (0..n).map(|_| any_float(rng)).collect(),
            displacement_ft: (0..n).map(|_| any_float(rng)).collect(),
        };
        let data = match kind {
            Kind::Drop => TestData::Drop {
                launch,
                trace: load_trace(&mut rng, &format!("traces/drop-{i}.csv")),
            },
            Kind::Static => TestData::Static {
                strain_rate: pos_float(&mut rng),
                trace: load_trace(&mut rng, "static.csv"),
            },
            Kind::Creep => TestData::Creep {
                load_lbf: any_float(&mut rng),
                trace: StrainTrace {
                    file: "creep.csv".into(),
                    time_s: increasing(&mut rng, n),
                    strain: (0..n).map(|_| any_float(&mut rng)).collect(),
                },
            },
            Kind::Peaks => TestData::Peaks {
                launch,
                peaks: Peaks {
                    peak_load: any_float(&mut rng),
                    per_width: true,
                    peak_strain: any_float(&mut rng),
                },
            },
        };
        tests.push(Test {
            id: format!("T{i} \"quoted\" ü"),
            condition: format!("c{}", i % 2),
            sample_length_ft: pos_float(&mut rng),
            width_in: Some(pos_float(&mut rng)),
            temperature_degf: if i % 2 == 0 { Some(any_float(&mut rng)) } else { None },
            ruptured: i == 1,
            load_cal_error_pct: Some(any_float(&mut rng)),
            displacement_cal_error_pct: None,
            data,
        });
        // the loader refuses a drop that no step resolves (one that would peak in 0 s)
        let t = tests.last_mut().unwrap();
        if t.max_step(&warp).is_some_and(|l| !(l.is_finite() && l > 0.0)) {
            t.sample_length_ft = 3.0;
            t.width_in = Some(1.0);
            if let TestData::Drop { launch, .. } | TestData::Peaks { launch, .. } = &mut t.data {
                launch.drop_mass_slug = 0.25;
            }
        }
    }
    Campaign {
        material: "warp".into(),
        material_model: madlot::Material::builtin("warp").unwrap(),
        tests,
    }
}

#[test]
fn written_campaign_round_trips_bit_for_bit() {
    for seed in 0..8 {
        let c = random_campaign(seed);
        let tmp = TempDir::new("rt");
        c.write(tmp.path()).unwrap();
        let back = Campaign::load(tmp.path()).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        // Debug prints every f64 in shortest round-trip form, -0.0 included: equal strings are
        // equal bits.
        assert_eq!(format!("{back:?}"), format!("{c:?}"), "seed {seed}");
        let bits = |c: &Campaign| -> Vec<u64> {
            c.tests
                .iter()
                .flat_map(|t| match &t.data {
                    TestData::Drop { trace, .. } | TestData::Static { trace, .. } => trace
                        .time_s
                        .iter()
                        .chain(&trace.load_lbf)
                        .chain(&trace.displacement_ft)
                        .map(|x| x.to_bits())
                        .collect::<Vec<_>>(),
                    TestData::Creep { trace, .. } => {
                        trace.time_s.iter().chain(&trace.strain).map(|x| x.to_bits()).collect()
                    }
                    TestData::Peaks { peaks, .. } => vec![peaks.peak_load.to_bits(), peaks.peak_strain.to_bits()],
                })
                .collect()
        };
        assert_eq!(bits(&back), bits(&c), "seed {seed}");
        // And writing it again gives the same bytes.
        let tmp2 = TempDir::new("rt2");
        back.write(tmp2.path()).unwrap();
        for f in ["campaign.json", "traces/drop-0.csv", "static.csv", "creep.csv"] {
            assert_eq!(
                std::fs::read(tmp.path().join(f)).unwrap(),
                std::fs::read(tmp2.path().join(f)).unwrap(),
                "{f}"
            );
        }
    }
}

// ------------------------------------------------------------------------------------------
// Units
// ------------------------------------------------------------------------------------------

#[test]
fn si_units_are_converted_to_the_core_units() {
    let tmp = TempDir::new("si");
    tmp.put(
        "campaign.json",
        r#"{ "format": "madlot-campaign/1", "material": "fill",
  "units": {"time": "s", "load": "N", "displacement": "m", "length": "in", "mass": "kg", "width": "m",
            "temperature": "degC"},
  "tests": [
    {"id": "a", "kind": "drop", "condition": "1", "trace": "a.csv", "sample_length": 36.0,
     "drop_height": 12.0, "drop_mass": 14.593902937206364, "width": 0.0254, "temperature": 25.0},
    {"id": "b", "kind": "creep", "condition": "2", "trace": "b.csv", "sample_length": 24.0, "load": 4.4482216152605},
    {"id": "c", "kind": "peaks", "condition": "3", "sample_length": 12.0, "drop_height": 6.0, "drop_mass": 1.0,
     "width": 0.0508, "peak_load": 175.12683524647636, "peak_load_per_width": true, "peak_strain": 0.2}
  ] }"#,
    );
    tmp.put("a.csv", "time,load,displacement\n0,0,0\n0.01,444.82216152605,0.3048\n");
    tmp.put("b.csv", "time,strain,extra\n0,0.1,x\n10,0.12,y\n");
    let c = Campaign::load(tmp.path()).unwrap_or_else(|e| panic!("{e}"));
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    let a = &c.tests[0];
    assert!(close(a.sample_length_ft, 3.0));
    let l = a.launch().unwrap();
    assert!(close(l.drop_height_ft.unwrap(), 1.0));
    assert!(close(l.drop_mass_slug, 1.0));
    assert!(close(a.width_in.unwrap(), 1.0));
    assert!(close(a.temperature_degf.unwrap(), 77.0));
    let TestData::Drop { trace, .. } = &a.data else {
        panic!("drop")
    };
    assert!(close(trace.load_lbf[1], 100.0));
    assert!(close(trace.displacement_ft[1], 1.0));
    let b = &c.tests[1];
    assert!(close(b.sample_length_ft, 2.0));
    let TestData::Creep { load_lbf, trace } = &b.data else {
        panic!("creep")
    };
    assert!(close(*load_lbf, 1.0));
    assert_eq!(trace.strain, vec![0.1, 0.12]);
    // 175.12683524647636 N/m is 1 lbf/in; 2 in wide.
    let p = &c.tests[2];
    assert!(close(p.peak_load_per_in().unwrap(), 1.0), "{:?}", p.peak_load_per_in());
    assert!(close(p.peak_load_total_lbf().unwrap(), 2.0));
    assert!(close(KG_PER_SLUG, 14.593902937206364) && N_PER_LBF == 4.4482216152605);
}

// ------------------------------------------------------------------------------------------
// Errors: every one names the file, the line and the field
// ------------------------------------------------------------------------------------------

const UNITS: &str = r#"{"time": "s", "load": "lbf", "displacement": "ft", "length": "ft", "mass": "slug", "width": "in", "temperature": "degF"}"#;
const DROP_CSV: &str = "time,load,displacement\n0,0,0\n0.001,5,0.01\n0.002,9,0.02\n";

/// A campaign folder: `tests` is the JSON of the tests array body, one test a line.
fn folder(material: &str, units: &str, tests: &[&str]) -> TempDir {
    let tmp = TempDir::new("err");
    let body = tests.join(",\n    ");
    tmp.put(
        "campaign.json",
        &format!(
            "{{\n  \"format\": \"madlot-campaign/1\",\n  \"material\": \"{material}\",\n  \"units\": {units},\n  \"tests\": [\n    {body}\n  ]\n}}\n"
        ),
    );
    tmp.put("d.csv", DROP_CSV);
    tmp
}

const DROP_OK: &str = r#"{"id": "d1", "kind": "drop", "condition": "1", "trace": "d.csv", "sample_length": 3.28, "drop_height": 2.86, "drop_mass": 0.274}"#;

/// Load must fail with `kind`; its message must hold `file:line:` and the field.
fn expect_error(dir: &TempDir, kind: ErrorKind, file: &str, line: usize, field: &str) -> String {
    let e = match Campaign::load(dir.path()) {
        Ok(_) => panic!("accepted a bad campaign (expected {kind:?} in {file}:{line} at {field})"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert_eq!(e.kind(), Some(kind), "{msg}");
    let path = dir.path().join(file).display().to_string();
    assert!(
        msg.contains(&format!("{path}:{line}:")),
        "expected {path}:{line}: in: {msg}"
    );
    assert!(
        msg.contains(&format!("`{field}`")),
        "expected field `{field}` in: {msg}"
    );
    msg
}

#[test]
fn unknown_unit() {
    let d = folder("cord", &UNITS.replace("\"lbf\"", "\"kip\""), &[DROP_OK]);
    let m = expect_error(&d, ErrorKind::UnknownUnit, "campaign.json", 4, "units.load");
    assert!(m.contains("kip") && m.contains("\"N\""), "{m}");
    let d = folder("cord", &UNITS.replace("\"degF\"", "\"K\""), &[DROP_OK]);
    expect_error(&d, ErrorKind::UnknownUnit, "campaign.json", 4, "units.temperature");
}

#[test]
fn missing_column() {
    let d = folder("cord", UNITS, &[DROP_OK]);
    d.put("d.csv", "time,load\n0,0\n0.001,1\n");
    let m = expect_error(&d, ErrorKind::MissingColumn, "d.csv", 1, "displacement");
    assert!(m.contains("missing column"), "{m}");
}

#[test]
fn nan_and_non_numeric_values() {
    let d = folder("cord", UNITS, &[DROP_OK]);
    d.put("d.csv", "time,load,displacement\n0,0,0\n0.001,NaN,0.01\n");
    expect_error(&d, ErrorKind::BadValue, "d.csv", 3, "load");
    d.put("d.csv", "time,load,displacement\n0,0,0\n0.001,1,0.01\n0.002,2,abc\n");
    let m = expect_error(&d, ErrorKind::BadValue, "d.csv", 4, "displacement");
    assert!(m.contains("abc"), "{m}");
    d.put("d.csv", "time,load,displacement\n0,0,0\n0.001,inf,0.01\n");
    expect_error(&d, ErrorKind::BadValue, "d.csv", 3, "load");
    d.put("d.csv", "time,load,displacement\n0,0,0\n0.001,1\n");
    expect_error(&d, ErrorKind::BadValue, "d.csv", 3, "(row)");
}

#[test]
fn time_not_increasing() {
    let d = folder("cord", UNITS, &[DROP_OK]);
    d.put("d.csv", "time,load,displacement\n0,0,0\n0.002,1,0.01\n0.002,2,0.02\n");
    expect_error(&d, ErrorKind::TimeNotIncreasing, "d.csv", 4, "time");
    d.put("d.csv", "time,load,displacement\n0,0,0\n");
    expect_error(&d, ErrorKind::TooFewRows, "d.csv", 2, "time");
}

#[test]
fn unknown_material() {
    let d = folder("nylon-rope", UNITS, &[DROP_OK]);
    let m = expect_error(&d, ErrorKind::UnknownMaterial, "campaign.json", 3, "material");
    assert!(m.contains("nylon-rope"), "{m}");
    // A material file next to the campaign is found relative to the folder, and checked.
    let d = folder("mine.json", UNITS, &[DROP_OK]);
    d.put("mine.json", madlot::core::material::BUILTIN[0].1);
    assert_eq!(Campaign::load(d.path()).unwrap().material_model.name, "cord");
    d.put("mine.json", "{}");
    expect_error(&d, ErrorKind::InvalidMaterial, "campaign.json", 3, "material");
}

#[test]
fn trace_missing_from_the_test_or_from_the_folder() {
    let no_trace = DROP_OK.replace(r#""trace": "d.csv", "#, "");
    let d = folder("cord", UNITS, &[DROP_OK, &no_trace.replace("d1", "d2")]);
    let m = expect_error(&d, ErrorKind::NoTrace, "campaign.json", 7, "tests[1].trace");
    assert!(m.contains("d2"), "{m}");
    let d = folder("cord", UNITS, &[&DROP_OK.replace("d.csv", "gone.csv")]);
    let m = expect_error(&d, ErrorKind::MissingTraceFile, "campaign.json", 6, "tests[0].trace");
    assert!(m.contains("gone.csv"), "{m}");
    let creep = r#"{"id": "c", "kind": "creep", "condition": "1", "sample_length": 1.67, "load": 40.0}"#;
    let d = folder("cord", UNITS, &[creep]);
    expect_error(&d, ErrorKind::NoTrace, "campaign.json", 6, "tests[0].trace");
    let peaks_with_trace = r#"{"id": "p", "kind": "peaks", "condition": "1", "trace": "d.csv", "sample_length": 3.28,
     "drop_height": 2.86, "drop_mass": 0.274, "peak_load": 125.3, "peak_strain": 0.165}"#;
    let d = folder("cord", UNITS, &[peaks_with_trace]);
    expect_error(&d, ErrorKind::FieldNotForKind, "campaign.json", 6, "tests[0].trace");
}

#[test]
fn duplicate_test_ids() {
    let d = folder("cord", UNITS, &[DROP_OK, DROP_OK]);
    let m = expect_error(&d, ErrorKind::DuplicateId, "campaign.json", 7, "tests[1].id");
    assert!(m.contains("d1"), "{m}");
}

#[test]
fn required_per_kind_fields() {
    let cases: [(&str, &str, &str); 6] = [
        (r#""drop_height": 2.86, "#, "", "tests[1].drop_height"),
        (r#", "drop_mass": 0.274"#, "", "tests[1].drop_mass"),
        (r#""sample_length": 3.28, "#, "", "tests[1].sample_length"),
        (r#""condition": "1", "#, "", "tests[1].condition"),
        (r#""kind": "drop", "#, "", "tests[1].kind"),
        (
            r#""drop_mass": 0.274"#,
            r#""drop_mass": 0.274, "strain_rate": 0.01"#,
            "tests[1].strain_rate",
        ),
    ];
    for (cut, with, field) in cases {
        let bad = DROP_OK.replace("d1", "d2").replace(cut, with);
        assert_ne!(bad, DROP_OK.replace("d1", "d2"), "{cut}");
        let d = folder("cord", UNITS, &[DROP_OK, &bad]);
        let kind = if field.ends_with("strain_rate") {
            ErrorKind::FieldNotForKind
        } else {
            ErrorKind::MissingField
        };
        let m = expect_error(&d, kind, "campaign.json", 7, field);
        if field != "tests[1].kind" {
            assert!(m.contains("d2"), "{m}");
        }
    }
    let stat = r#"{"id": "s", "kind": "static", "condition": "1", "trace": "d.csv", "sample_length": 1.67}"#;
    expect_error(
        &folder("cord", UNITS, &[stat]),
        ErrorKind::MissingField,
        "campaign.json",
        6,
        "tests[0].strain_rate",
    );
    let creep = r#"{"id": "c", "kind": "creep", "condition": "1", "trace": "c.csv", "sample_length": 1.67}"#;
    expect_error(
        &folder("cord", UNITS, &[creep]),
        ErrorKind::MissingField,
        "campaign.json",
        6,
        "tests[0].load",
    );
    let peaks = r#"{"id": "p", "kind": "peaks", "condition": "1", "sample_length": 2.7, "drop_height": 2.7,
      "drop_mass": 0.166, "width": 2.17, "peak_load": 39.2, "peak_load_per_width": true}"#;
    expect_error(
        &folder("warp", UNITS, &[peaks]),
        ErrorKind::MissingField,
        "campaign.json",
        6,
        "tests[0].peak_strain",
    );
    let per_width_no_width = r#"{"id": "p", "kind": "peaks", "condition": "1", "sample_length": 2.7, "drop_height": 2.7,
      "drop_mass": 0.166, "peak_load": 39.2, "peak_load_per_width": true, "peak_strain": 0.156}"#;
    expect_error(
        &folder("warp", UNITS, &[per_width_no_width]),
        ErrorKind::MissingField,
        "campaign.json",
        6,
        "tests[0].width",
    );
    let bungee_no_rate = r#"{"id": "b", "kind": "peaks", "condition": "11", "sample_length": 3.32, "bungee": true,
      "drop_mass": 0.052, "drop_height": 1.0, "peak_load": 85.0, "peak_strain": 0.12}"#;
    expect_error(
        &folder("cord", UNITS, &[bungee_no_rate]),
        ErrorKind::MissingField,
        "campaign.json",
        6,
        "tests[0].initial_strain_rate",
    );
}

#[test]
fn unknown_kind_bad_values_and_format() {
    let d = folder(
        "cord",
        UNITS,
        &[DROP_OK, &DROP_OK.replace("d1", "d2").replace("\"drop\"", "\"impact\"")],
    );
    expect_error(&d, ErrorKind::UnknownKind, "campaign.json", 7, "tests[1].kind");
    let d = folder("cord", UNITS, &[&DROP_OK.replace("0.274", "-0.274")]);
    expect_error(&d, ErrorKind::BadValue, "campaign.json", 6, "tests[0].drop_mass");
    let d = folder("cord", UNITS, &[&DROP_OK.replace("3.28", "0")]);
    expect_error(&d, ErrorKind::BadValue, "campaign.json", 6, "tests[0].sample_length");
    let d = folder("cord", UNITS, &[DROP_OK]);
    let text = std::fs::read_to_string(d.path().join("campaign.json")).unwrap();
    d.put("campaign.json", &text.replace("madlot-campaign/1", "madlot-campaign/9"));
    expect_error(&d, ErrorKind::Format, "campaign.json", 2, "format");
}

#[test]
fn json_type_errors_and_unknown_fields_name_the_field() {
    let d = folder(
        "cord",
        UNITS,
        &[DROP_OK, &DROP_OK.replace("d1", "d2").replace("2.86", "\"high\"")],
    );
    let m = expect_error(&d, ErrorKind::Syntax, "campaign.json", 7, "tests[1].drop_height");
    assert!(m.contains("invalid type"), "{m}");
    let d = folder(
        "cord",
        UNITS,
        &[
            DROP_OK,
            &DROP_OK.replace("d1", "d2").replace("drop_height", "drop_heigth"),
        ],
    );
    let m = expect_error(&d, ErrorKind::Syntax, "campaign.json", 7, "tests[1].drop_heigth");
    assert!(m.contains("unknown field"), "{m}");
    let d = folder("cord", UNITS, &[DROP_OK]);
    d.put(
        "campaign.json",
        "{\n  \"format\": \"madlot-campaign/1\",\n  \"material\": \"cord\",\n  \"units\": {\n",
    );
    expect_error(&d, ErrorKind::Syntax, "campaign.json", 5, "units");
    let d = folder("cord", &UNITS.replace(r#""width": "in", "#, ""), &[DROP_OK]);
    let m = expect_error(&d, ErrorKind::Syntax, "campaign.json", 4, "units.width");
    assert!(m.contains("width"), "{m}");
}

#[test]
fn a_missing_folder_names_the_file() {
    let tmp = TempDir::new("none");
    let e = Campaign::load(&tmp.path().join("nowhere")).unwrap_err();
    assert!(e.kind().is_none());
    assert!(e.to_string().contains("campaign.json"), "{e}");
}

#[test]
fn the_documented_example_loads() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/campaign-format.md")).unwrap();
    let start = doc.find("```json\n").expect("a json example") + "```json\n".len();
    let json = &doc[start..start + doc[start..].find("```").unwrap()];
    let tmp = TempDir::new("doc");
    tmp.put("campaign.json", json);
    tmp.put("8-2.csv", DROP_CSV);
    tmp.put("2C.csv", DROP_CSV);
    tmp.put("C1.csv", "time,strain\n0,0.1\n1,0.11\n");
    let c = Campaign::load(tmp.path()).unwrap_or_else(|e| panic!("{e}"));
    let kinds: Vec<Kind> = c.tests.iter().map(Test::kind).collect();
    assert_eq!(kinds, [Kind::Drop, Kind::Static, Kind::Creep, Kind::Peaks]);
    // The bungee drop starts at EDOT * LO.
    let v0 = c.tests[3].drop_test().unwrap().initial_velocity;
    assert!((v0 - 6.88 * 3.32).abs() < 1e-12, "{v0}");
    assert_eq!(c.tests[0].temperature_degf, Some(75.0));
}

#[test]
fn mangled_files_give_errors_not_panics() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let base = folder(
        "cord",
        UNITS,
        &[DROP_OK, &DROP_OK.replace("d1", "d2").replace("d.csv", "e.csv")],
    );
    base.put("e.csv", DROP_CSV);
    let json = std::fs::read_to_string(base.path().join("campaign.json")).unwrap();
    let pieces = [
        "\"", "{", "}", "[", "]", ",", ":", "0", "-", "e", "a", "\n", "\\", "é", "1e999", "",
    ];
    let mut errors = 0;
    for _ in 0..400 {
        let mangle = |rng: &mut rand_chacha::ChaCha8Rng, s: &str| {
            let mut s: Vec<char> = s.chars().collect();
            for _ in 0..rng.gen_range(1..4) {
                let at = rng.gen_range(0..s.len());
                if rng.gen_bool(0.5) {
                    s.remove(at);
                } else {
                    s.splice(at..at, pieces[rng.gen_range(0..pieces.len())].chars());
                }
            }
            s.into_iter().collect::<String>()
        };
        let (j, c) = if rng.gen_bool(0.5) {
            (mangle(&mut rng, &json), DROP_CSV.to_string())
        } else {
            (json.clone(), mangle(&mut rng, DROP_CSV))
        };
        base.put("campaign.json", &j);
        base.put("d.csv", &c);
        if let Err(e) = Campaign::load(base.path()) {
            errors += 1;
            let msg = e.to_string();
            assert!(msg.contains(&base.path().display().to_string()), "{msg}");
            if let madlot::campaign::CampaignError::Invalid { line, .. } = &e {
                assert!(*line >= 1, "{msg}");
            }
        }
    }
    assert!(errors > 200, "only {errors} of 400 mangled campaigns were refused");
}
