//! `--units si|british`: the same test in either system, and headers and fields that say
//! their unit. The SI figures below are the conversions of the report's British values by the
//! exact definitions (1 lbf = 4.4482216152605 N, 1 ft = 0.3048 m, 1 slug = 14.5939029 kg).

use super::cli::{madlot, tmp};
use madlot::campaign::{Campaign, TestData};

fn stdout(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// The number after `peak load ` on the second line, and its unit.
fn peak_load(text: &str) -> (f64, String) {
    let line = text.lines().nth(1).unwrap();
    let mut words = line.strip_prefix("peak load ").unwrap().split([' ', ';']);
    (
        words.next().unwrap().parse().unwrap(),
        words.next().unwrap().to_string(),
    )
}

fn rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|x| x.parse().unwrap_or(f64::NAN)).collect())
        .collect();
    (header, rows)
}

#[test]
fn droptest_in_si_is_the_same_test_in_other_units() {
    let (bcsv, scsv) = (tmp("british.csv"), tmp("si.csv"));
    let (bcyc, scyc) = (tmp("british-cycles.csv"), tmp("si-cycles.csv"));
    let common = ["droptest", "--duration", "0.6", "--every", "50"];
    let british = stdout(&madlot(
        &[
            &common[..],
            &["--csv", bcsv.to_str().unwrap(), "--cycles", bcyc.to_str().unwrap()],
        ]
        .concat(),
    ));
    // the defaults are the same test in both systems ...
    let si = stdout(&madlot(
        &[
            &common[..],
            &[
                "--units",
                "si",
                "--csv",
                scsv.to_str().unwrap(),
                "--cycles",
                scyc.to_str().unwrap(),
            ],
        ]
        .concat(),
    ));
    let (b, bu) = peak_load(&british);
    let (s, su) = peak_load(&si);
    assert_eq!((bu.as_str(), su.as_str()), ("lbf", "N"));
    assert!((s / (b * 4.448_221_615_260_5) - 1.0).abs() < 1e-5, "{s} N vs {b} lbf");
    assert!(si.starts_with("cord drop test: LO 0.999744 m, M 3.99873 kg"), "{si}");
    assert!(si.contains("peak_N"), "{si}");
    // ... and so are the same inputs given in SI: 3.28 ft, 0.274 slug, 2.86 ft
    let given = stdout(&madlot(&[
        "droptest",
        "--duration",
        "0.6",
        "--units",
        "si",
        "--length",
        "0.999744",
        "--mass",
        "3.998729",
        "--height",
        "0.871728",
    ]));
    let (g, _) = peak_load(&given);
    assert!((g / s - 1.0).abs() < 1e-4, "{g} vs {s}");

    let (bh, br) = rows(&bcsv);
    let (sh, sr) = rows(&scsv);
    assert_eq!(
        bh,
        [
            "time_s",
            "strain",
            "load_lbf",
            "velocity_ftps",
            "creep_strain",
            "residual_strain"
        ]
    );
    assert_eq!(
        sh,
        [
            "time_s",
            "strain",
            "load_N",
            "velocity_mps",
            "creep_strain",
            "residual_strain"
        ]
    );
    assert_eq!(br.len(), sr.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300);
    for (x, y) in br.iter().zip(&sr) {
        assert!(close(y[2], x[2] * 4.448_221_615_260_5), "{x:?} / {y:?}");
        assert!(close(y[3], x[3] * 0.3048), "{x:?} / {y:?}");
        for k in [0, 1, 4, 5] {
            assert_eq!(x[k], y[k]);
        }
    }
    let (bh, br) = rows(&bcyc);
    let (sh, sr) = rows(&scyc);
    assert_eq!(bh[2], "peak_load_lbf");
    assert_eq!(sh[2], "peak_load_N");
    assert!(close(sr[0][2], br[0][2] * 4.448_221_615_260_5));
}

#[test]
fn fabric_loads_per_width_are_in_newtons_per_centimetre() {
    let si = stdout(&madlot(&[
        "droptest",
        "--material",
        "warp",
        "--duration",
        "0.3",
        "--units",
        "si",
        "--width",
        "55.118",
    ]));
    assert!(si.lines().next().unwrap().contains("width 55.118 mm"), "{si}");
    let line = si.lines().nth(1).unwrap();
    // "peak load X N (Y N/cm)": Y = X / 5.5118 cm
    let x: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
    let y: f64 = line
        .split(['(', ' '])
        .find_map(|w| w.parse::<f64>().ok().filter(|v| *v != x))
        .unwrap();
    assert!(line.contains("N/cm"), "{line}");
    assert!((y - x / 5.5118).abs() < 2e-3, "{line}");
}

#[test]
fn table2_json_says_its_units_and_converts_only_the_loads() {
    let json = |units: &str| -> serde_json::Value {
        serde_json::from_str(&stdout(&madlot(&["table2", "--json", "--units", units]))).unwrap()
    };
    let (b, s) = (json("british"), json("si"));
    assert_eq!(b["units"], "british");
    assert_eq!(s["units"], "si");
    assert_eq!(b["width_in"], 2.17);
    assert!((s["width_mm"].as_f64().unwrap() - 55.118).abs() < 1e-9);
    assert_eq!(b["dt_s"], 1e-5);
    let (br, sr) = (b["rows"].as_array().unwrap(), s["rows"].as_array().unwrap());
    assert_eq!(br.len(), sr.len());
    for (x, y) in br.iter().zip(sr) {
        let unit = (x["load_unit"].as_str().unwrap(), y["load_unit"].as_str().unwrap());
        let factor = match unit {
            ("lbf", "N") => 4.448_221_615_260_5,
            ("lbf/in", "N/cm") => 4.448_221_615_260_5 / 2.54,
            other => panic!("units {other:?} in {x}"),
        };
        for f in ["measured_peak_load", "model_peak_load"] {
            let (a, c) = (x[f].as_f64().unwrap(), y[f].as_f64().unwrap());
            assert!((c / (a * factor) - 1.0).abs() < 1e-12, "{f}: {x} / {y}");
        }
        for f in ["load_error_pct", "strain_error_pct", "model_peak_strain"] {
            assert_eq!(x[f], y[f], "{f}");
        }
    }
    // the first cord test of Table 2: 17.7 lbf measured
    assert_eq!(br[0]["id"], "1M1");
    assert!((sr[0]["measured_peak_load"].as_f64().unwrap() - 78.733_523).abs() < 1e-5);
    let text = stdout(&madlot(&["table2", "--units", "si"]));
    assert!(text.contains("sample width of 55.118 mm"), "{text}");
}

#[test]
fn a_campaign_written_in_si_loads_as_the_same_campaign() {
    let (b, s) = (tmp("synth-british"), tmp("synth-si"));
    for (dir, units) in [(&b, "british"), (&s, "si")] {
        let _ = std::fs::remove_dir_all(dir);
        let o = madlot(&[
            "synth",
            "--conditions",
            "2",
            "--replicates",
            "1",
            "--slow-tests",
            "--units",
            units,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let text = std::fs::read_to_string(s.join("campaign.json")).unwrap();
    for unit in [
        "\"load\": \"N\"",
        "\"length\": \"m\"",
        "\"mass\": \"kg\"",
        "\"temperature\": \"degC\"",
    ] {
        assert!(text.contains(unit), "{unit} not in {text}");
    }
    let (cb, cs) = (Campaign::load(&b).unwrap(), Campaign::load(&s).unwrap());
    assert_eq!(cb.tests.len(), cs.tests.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-12;
    // the same times, and loads and displacements within rounding
    let same_trace = |t: &madlot::campaign::LoadTrace, u: &madlot::campaign::LoadTrace| {
        assert_eq!(t.time_s, u.time_s);
        assert!(t.load_lbf.iter().zip(&u.load_lbf).all(|(a, b)| close(*a, *b)));
        assert!(
            t.displacement_ft
                .iter()
                .zip(&u.displacement_ft)
                .all(|(a, b)| close(*a, *b))
        );
    };
    for (x, y) in cb.tests.iter().zip(&cs.tests) {
        assert_eq!(x.id, y.id);
        assert!(close(x.sample_length_ft, y.sample_length_ft));
        assert!(close(x.temperature_degf.unwrap(), y.temperature_degf.unwrap()));
        match (&x.data, &y.data) {
            (TestData::Drop { launch: l, trace: t }, TestData::Drop { launch: m, trace: u }) => {
                assert!(close(l.drop_mass_slug, m.drop_mass_slug));
                assert!(close(l.drop_height_ft.unwrap(), m.drop_height_ft.unwrap()));
                same_trace(t, u);
            }
            (TestData::Static { trace: t, .. }, TestData::Static { trace: u, .. }) => same_trace(t, u),
            (TestData::Creep { load_lbf: a, trace: t }, TestData::Creep { load_lbf: b, trace: u }) => {
                assert!(close(*a, *b));
                assert_eq!(t.strain, u.strain);
            }
            other => panic!("kinds differ: {other:?}"),
        }
    }
}
