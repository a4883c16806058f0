//! The `madlot` command line: its outputs, and its refusals of bad input.

use madlot::Material;
use madlot::core::model::{Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, RunConfig};
use std::process::Command;

/// One run of the binary (also used by the other CLI tests of this crate).
pub(crate) fn madlot(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_madlot"))
        .args(args)
        .output()
        .expect("run madlot")
}

/// A scratch file `name` in this process's temporary folder.
pub(crate) fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("madlot-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn droptest_csv_reads_back_to_the_same_bits() {
    let csv = tmp("run.csv");
    let cyc = tmp("cycles.csv");
    let png = tmp("run.png");
    let out = madlot(&[
        "droptest",
        "--material",
        "cord",
        "--length",
        "3.28",
        "--height",
        "2.86",
        "--mass",
        "0.274",
        "--duration",
        "0.4",
        "--every",
        "7",
        "--csv",
        csv.to_str().unwrap(),
        "--cycles",
        cyc.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let model = Model::new(
        Material::builtin("cord").unwrap(),
        Sample {
            length: 3.28,
            width: 1.0,
        },
        Options::default(),
    );
    let run = droptest::run(
        &model,
        &DropTest::free_drop(0.274, 2.86),
        &RunConfig {
            duration: 0.4,
            every: 7,
            ..Default::default()
        },
    );
    let mut rd = csv::Reader::from_path(&csv).unwrap();
    assert_eq!(
        rd.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "time_s",
            "strain",
            "load_lbf",
            "velocity_ftps",
            "creep_strain",
            "residual_strain"
        ]
    );
    let mut n = 0;
    for (rec, p) in rd.records().zip(&run.series) {
        let rec = rec.unwrap();
        let vals: Vec<f64> = rec.iter().map(|s| s.parse().unwrap()).collect();
        let want = [
            p.time_s,
            p.strain,
            p.load_lbf,
            p.velocity_ftps,
            p.creep_strain,
            p.residual_strain,
        ];
        for (a, b) in vals.iter().zip(want) {
            assert_eq!(a.to_bits(), b.to_bits(), "row {n}: {a} vs {b}");
        }
        n += 1;
    }
    assert_eq!(n, run.series.len());
    assert!(n > 5000);
    let cycles = std::fs::read_to_string(&cyc).unwrap();
    assert!(cycles.starts_with("index,start_s,peak_load_lbf"));
    assert!(cycles.lines().count() >= 2);
    let png = std::fs::read(&png).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // the summary names the peak
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(&format!("peak load {:.3} lbf", run.peak_load_lbf)),
        "{stdout}"
    );
}

#[test]
fn bad_input_is_refused_with_a_message() {
    let out = madlot(&["droptest", "--mass", "-1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mass must be a positive number"));
    let out = madlot(&["droptest", "--dt", "NaN"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt"));
    let out = madlot(&["droptest", "--material", "/no/such/file.json"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("material file `/no/such/file.json` not found"));
    let bad = tmp("bad.json");
    std::fs::write(&bad, "{\"format\": \"madlot-material/1\"}").unwrap();
    let out = madlot(&["droptest", "--material", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.json") && err.contains("missing field"), "{err}");
}

#[test]
fn table2_markdown_has_every_dynamic_test() {
    let out = madlot(&["table2", "--markdown"]);
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        s.lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| test"))
            .count(),
        29
    );
    assert!(s.contains("within 10 %: 26"), "{s}");
}

#[test]
fn beyond_the_strain_rate_limit_is_refused_unless_asked_for() {
    // 11-1 style: cord at EDOT 8/s > 7/s, the FORTRAN would STOP.
    let args = [
        "droptest",
        "--velocity",
        "26.2",
        "--length",
        "3.28",
        "--mass",
        "0.052",
        "--duration",
        "0.2",
    ];
    let out = madlot(&args);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the strain rate exceeded the material's limit of 7 1/s: up to 7.99"),
        "{err}"
    );
    let mut kept = args.to_vec();
    kept.push("--allow-extrapolation");
    let out = madlot(&kept);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("kept as asked") && err.contains("strain rate exceeded"),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("peak load"));
}

/// `synth --slow-tests` writes creep and static tests that load back as such, with their
/// traces, and a broken creep sample marked `ruptured`.
#[test]
fn synth_slow_tests_write_creep_and_static_traces() {
    let dir = tmp("slow-campaign");
    let _ = std::fs::remove_dir_all(&dir);
    let out = madlot(&[
        "synth",
        "--material",
        "cord",
        "--effect",
        "tertiary_creep=20",
        "--seed",
        "3",
        "--conditions",
        "1",
        "--replicates",
        "1",
        "--slow-tests",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let c = madlot::campaign::Campaign::load(&dir).unwrap();
    use madlot::campaign::Kind;
    let count = |k: Kind| c.tests.iter().filter(|t| t.kind() == k).count();
    assert_eq!((count(Kind::Drop), count(Kind::Creep), count(Kind::Static)), (1, 6, 2));
    // with onset at 5 % creep strain the creep tests at 20 and 30 % of the breaking strength
    // run away before the creep table ends
    let broken: Vec<&str> = c.tests.iter().filter(|t| t.ruptured).map(|t| t.id.as_str()).collect();
    assert!(broken.contains(&"C30-r1") && broken.contains(&"C20-r1"), "{broken:?}");
    assert!(!broken.iter().any(|id| id.starts_with('S')), "{broken:?}");
    let csv = std::fs::read_to_string(dir.join("C10-r1.csv")).unwrap();
    assert!(csv.starts_with("time,strain"), "{}", &csv[..40.min(csv.len())]);
}

#[test]
fn check_material_reports_every_check_and_fails_on_nonsense() {
    let out = madlot(&["check-material", "warp"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("all 8 checks passed") && !text.contains("FAIL"), "{text}");

    let mut v: serde_json::Value = serde_json::from_str(madlot::core::material::BUILTIN[0].1).unwrap();
    v["creep"]["rates"][0][1] = (-0.5).into();
    v["breaking_strength"] = 1.0e5.into();
    let bad = tmp("bad-material.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let out = madlot(&["check-material", bad.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{text}");
    // both failures are listed, each with its field, and the rest still checked
    assert!(
        text.contains("FAIL  creep rates are not negative (creep.rates[0][1]): found -0.5"),
        "{text}"
    );
    assert!(
        text.contains("FAIL  the loading spline ends near the breaking strength"),
        "{text}"
    );
    assert_eq!(text.matches("ok    ").count(), 6, "{text}");
    assert!(err.contains("2 of 7 physics checks failed"), "{err}");
    // and the same file is refused where it would be used, with its first failure
    let out = madlot(&["droptest", "--material", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("field `loading.values`") && err.contains("breaking strength"),
        "{err}"
    );
}

#[test]
fn a_drop_beyond_the_loading_spline_is_refused_unless_asked_for() {
    let base = [
        "droptest",
        "--material",
        "cord",
        "--height",
        "12",
        "--mass",
        "0.274",
        "--duration",
        "0.5",
    ];
    let csv = tmp("beyond.csv");
    let mut args = base.to_vec();
    args.extend(["--csv", csv.to_str().unwrap()]);
    let out = madlot(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    // what, when and by how much; and how to go on
    assert!(err.contains("passed the end of the loading spline (0.237515)"), "{err}");
    assert!(err.contains("from t = ") && err.contains("% beyond it"), "{err}");
    assert!(
        err.contains("strain rate exceeded the material's limit of 7 1/s"),
        "{err}"
    );
    assert!(
        err.contains("--allow-extrapolation") && err.contains("--rupture-strain"),
        "{err}"
    );
    // no result is printed or written
    assert!(out.stdout.is_empty());
    assert!(!csv.exists());

    let mut kept = base.to_vec();
    kept.push("--allow-extrapolation");
    let out = madlot(&kept);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("the drop left the model; kept as asked"));
    assert!(String::from_utf8_lossy(&out.stdout).contains("peak strain"));

    let mut rupture = base.to_vec();
    rupture.extend(["--rupture-strain", "0.22"]);
    let out = madlot(&rupture);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn steps_that_cannot_resolve_the_motion_and_bad_numbers_are_refused() {
    let refused = |args: &[&str], needle: &str| {
        let out = madlot(args);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(!out.status.success(), "{args:?} accepted");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} printed a result");
    };
    // a step of 1 s on a drop whose loading lasts 46 ms: refused with the largest useful step
    refused(&["droptest", "--dt", "1"], "needs a step of at most 4.58e-4 s");
    refused(
        &["table2", "--dt", "1e-3"],
        "the fastest test of Table 2 needs a step of at most",
    );
    refused(&["width", "--dt", "1e-3"], "needs a step of at most");
    refused(
        &["diagnose", "src/data/campaigns/table2-cord", "--dt", "1"],
        "the campaign's fastest drop",
    );
    // negative numbers are values, refused by range, not by the parser
    refused(&["droptest", "--dt", "-1e-5"], "--dt must be a positive number");
    refused(&["droptest", "--mass", "-0.2"], "--mass must be a positive number");
    refused(
        &["droptest", "--rupture-strain", "0"],
        "--rupture-strain must be a positive number",
    );
    refused(&["droptest", "--every", "0"], "--every must be at least 1");
    refused(
        &["synth", "--noise", "-0.1", "--out", "x"],
        "--noise must be a number >= 0",
    );
    refused(
        &["synth", "--length-error", "0.7", "--out", "x"],
        "--length-error must be a fraction between -0.5 and 0.5",
    );
    refused(
        &["synth", "--data-material", "no-such-material.json", "--out", "x"],
        "no-such-material.json",
    );
    // the largest useful step itself is accepted, and gives the converged peak
    let fine = madlot(&["droptest", "--duration", "0.3"]);
    let coarse = madlot(&["droptest", "--duration", "0.3", "--dt", "4.5e-4"]);
    assert!(fine.status.success() && coarse.status.success());
    // "peak load 131.231 lbf; ...": the third word
    let peak = |o: &std::process::Output| -> f64 {
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        text.lines()
            .nth(1)
            .unwrap()
            .split_whitespace()
            .nth(2)
            .unwrap()
            .parse()
            .unwrap()
    };
    let (a, b) = (peak(&fine), peak(&coarse));
    assert!((a / b - 1.0).abs() < 1e-4, "{a} vs {b}");
}

#[test]
fn runs_too_long_or_too_big_are_refused_saying_how_much() {
    let out = madlot(&["droptest", "--duration", "1e9"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("1.000e14 steps") && err.contains("hours") && err.contains("at most 1e9 steps"),
        "{err}"
    );
    let csv = tmp("huge.csv");
    let out = madlot(&["droptest", "--duration", "9000", "--csv", csv.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("would be about 108.0 GB") && err.contains("--every 11"),
        "{err}"
    );
    assert!(!csv.exists());
}

#[test]
fn a_closed_stdout_loses_none_of_the_files() {
    let (csv, cycles, png) = (tmp("pipe.csv"), tmp("pipe-cycles.csv"), tmp("pipe.png"));
    for f in [&csv, &cycles, &png] {
        let _ = std::fs::remove_file(f);
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_madlot"))
        .args(["droptest", "--duration", "0.5", "--csv", csv.to_str().unwrap()])
        .args(["--cycles", cycles.to_str().unwrap(), "--plot", png.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away, as `| head -0` does
    assert!(child.wait().unwrap().success());
    for f in [&csv, &cycles, &png] {
        assert!(
            f.is_file() && std::fs::metadata(f).unwrap().len() > 0,
            "{} missing",
            f.display()
        );
    }
    // the same for diagnose's files
    let (json, report) = (tmp("pipe-diagnosis.json"), tmp("pipe-report"));
    let _ = std::fs::remove_file(&json);
    let _ = std::fs::remove_dir_all(&report);
    let mut child = Command::new(env!("CARGO_BIN_EXE_madlot"))
        .args([
            "diagnose",
            "src/data/campaigns/table2-warp",
            "--json",
            json.to_str().unwrap(),
        ])
        .args(["--report", report.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    assert!(child.wait().unwrap().success());
    assert!(json.is_file() && report.join("report.md").is_file());
}

#[test]
fn a_sled_at_rest_makes_no_cycles() {
    let cycles = tmp("rest-cycles.csv");
    let out = madlot(&[
        "droptest",
        "--material",
        "fill",
        "--height",
        "2",
        "--mass",
        "0.05",
        "--duration",
        "5",
        "--cycles",
        cycles.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let mut rd = csv::Reader::from_path(&cycles).unwrap();
    let periods: Vec<Option<f64>> = rd
        .deserialize::<std::collections::HashMap<String, String>>()
        .map(|r| r.unwrap()["period_s"].parse().ok())
        .collect();
    // the drop bounces 8 times, then rests on the line (1.6 s on): no cycle of chatter
    assert!(periods.len() <= 10, "{} cycles", periods.len());
    assert!(periods.iter().flatten().all(|&p| p > 0.1), "{periods:?}");
}

#[test]
fn synth_refuses_a_used_folder_unless_forced_and_leaves_no_stale_trace() {
    let dir = tmp("synth-out");
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_str().unwrap();
    assert!(madlot(&["synth", "--out", out]).status.success());
    let refused = madlot(&["synth", "--out", out, "--conditions", "2"]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("is not empty"));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        19,
        "the first campaign is untouched"
    );
    let forced = madlot(&["synth", "--out", out, "--conditions", "2", "--force"]);
    assert!(forced.status.success());
    // 2 conditions x 3 replicates, and campaign.json: nothing of the first campaign is left
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 7);
    madlot::campaign::Campaign::load(&dir).unwrap();
    // a folder holding anything else is not cleared
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let kept = madlot(&["synth", "--out", out, "--force"]);
    assert!(!kept.status.success());
    assert!(dir.join("notes.txt").exists());
    // more conditions than Table 2 has: said, not silently capped
    let many = madlot(&[
        "synth",
        "--out",
        tmp("synth-many").to_str().unwrap(),
        "--conditions",
        "99",
    ]);
    assert!(String::from_utf8_lossy(&many.stderr).contains("cord has 10 Table 2 free drops"));
    // the help lists every effect id with its range
    let help = String::from_utf8_lossy(&madlot(&["synth", "--help"]).stdout).to_string();
    for c in madlot::diagnose::catalog::ALL {
        assert!(help.contains(c.id()), "{} missing from synth --help", c.id());
    }
    assert!(help.contains("reload_stiffening      reload exponent after slack (1 = report) (0.4 to 2.5"));
}

#[test]
fn diagnose_checks_its_outputs_before_the_work() {
    let file = tmp("report-is-a-file");
    std::fs::write(&file, "x").unwrap();
    let out = madlot(&[
        "diagnose",
        "src/data/campaigns/table2-cord",
        "--report",
        file.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a file; the report is a folder"));
    let out = madlot(&[
        "diagnose",
        "src/data/campaigns/table2-cord",
        "--json",
        "/no/such/dir/d.json",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no folder /no/such/dir"));
}

#[test]
fn progress_off_a_terminal_is_a_line_per_stage() {
    let out = madlot(&["table2"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success());
    assert!(
        err.contains("madlot: Table 2 (29 simulations)") && err.contains("madlot: Table 2: done in"),
        "{err}"
    );
    let dir = tmp("progress-campaign");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    assert!(
        madlot(&["synth", "--out", d, "--conditions", "2", "--replicates", "2"])
            .status
            .success()
    );
    let out = madlot(&["diagnose", d]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // the first stage says its size (4 tests, each once for the baseline and once per candidate
    // with a smooth signature: all but rupture), every stage says when it is done, and nothing
    // runs past a total
    let sims = 4 * madlot::diagnose::catalog::ALL.len();
    assert!(
        err.contains(&format!(
            "madlot: diagnose: baseline and candidate signatures ({sims} simulations)"
        )),
        "{err}"
    );
    assert!(err.contains("baseline and candidate signatures done in"), "{err}");
    assert!(err.contains("madlot: diagnose: done in"), "{err}");
    assert!(!err.contains('/'), "{err}");
}

#[test]
fn diagnose_says_which_tests_it_left_out_and_why() {
    let json = tmp("warp-diagnosis.json");
    let report = tmp("warp-report");
    let out = madlot(&[
        "diagnose",
        "src/data/campaigns/table2-warp",
        "--json",
        json.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("left out: 1W4: ruptured: the model has no rupture"),
        "{text}"
    );
    let d: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(d["left_out"][0]["id"], "1W4");
    assert_eq!(d["tests"], 8);
    let md = std::fs::read_to_string(report.join("report.md")).unwrap();
    assert!(
        md.contains("Left out of the diagnosis (1 tests):") && md.contains("- 1W4: ruptured"),
        "{md}"
    );
}

#[test]
fn one_condition_is_too_few_to_judge_and_says_so() {
    let dir = tmp("one-condition");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    assert!(madlot(&["synth", "--out", d, "--conditions", "1"]).status.success());
    let out = madlot(&["diagnose", d]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.starts_with("verdict: too_few_conditions []"), "{text}");
    assert!(
        text.contains("needs at least two conditions; this campaign has 1"),
        "{text}"
    );
    assert!(
        text.contains("to separate or reveal: tests at a second condition"),
        "{text}"
    );
}

#[test]
fn a_run_on_an_extended_material_says_so() {
    let mut v: serde_json::Value = serde_json::from_str(madlot::core::material::BUILTIN[0].1).unwrap();
    v["extensions"] = serde_json::json!({ "reload_stiffening": { "exponent": 1.6 } });
    let file = tmp("extended-cord.json");
    std::fs::write(&file, v.to_string()).unwrap();
    let out = madlot(&["droptest", "--material", file.to_str().unwrap(), "--duration", "0.3"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with("; extended model: reload_stiffening.exponent = 1.6"),
        "{text}"
    );
    // the report's model says nothing of the kind
    let plain = madlot(&["droptest", "--duration", "0.3"]);
    assert!(!String::from_utf8_lossy(&plain.stdout).contains("extended"));
}

#[test]
fn cycles_are_numbered_alike_on_screen_and_in_the_csv() {
    let cycles = tmp("numbered-cycles.csv");
    let out = madlot(&["droptest", "--duration", "0.6", "--cycles", cycles.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let screen: Vec<String> = text
        .lines()
        .skip(3)
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .collect();
    let mut rd = csv::Reader::from_path(&cycles).unwrap();
    let file: Vec<String> = rd.records().map(|r| r.unwrap()[0].to_string()).collect();
    assert_eq!(screen, file);
    assert_eq!(file[0], "1");
}

#[test]
fn every_option_of_every_command_has_help() {
    for cmd in [
        "droptest",
        "table2",
        "width",
        "synth",
        "diagnose",
        "study",
        "check-material",
    ] {
        let help = String::from_utf8_lossy(&madlot(&[cmd, "--help"]).stdout).to_string();
        let lines: Vec<&str> = help.lines().collect();
        let mut options = 0;
        for (i, l) in lines.iter().enumerate() {
            let flag = l.trim_start();
            if (l.starts_with("  -") || l.starts_with("      --")) && flag.starts_with('-') {
                options += 1;
                // the help on the same line (the short layout) or on the next (the long one)
                let same_line = flag.split_once("  ").is_some_and(|(_, h)| !h.trim().is_empty());
                let next = lines.get(i + 1).copied().unwrap_or("");
                let next_line = next.starts_with("          ") && !next.trim().is_empty();
                assert!(same_line || next_line, "{cmd}: `{flag}` has no help");
            }
        }
        assert!(options >= 1, "{cmd}: no options read from\n{help}");
    }
}

#[test]
fn the_report_reads_as_a_sentence_and_plots_every_drop() {
    let dir = tmp("report-campaign");
    let rep = tmp("report-found");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&rep);
    let d = dir.to_str().unwrap();
    assert!(
        madlot(&["synth", "--out", d, "--effect", "reload_stiffening=1.6"])
            .status
            .success()
    );
    let out = madlot(&["diagnose", d, "--report", rep.to_str().unwrap()]);
    assert!(out.status.success());
    let md = std::fs::read_to_string(rep.join("report.md")).unwrap();
    // the verdict as an engineer would say it, with the size and the gain
    assert!(
        md.contains("**The drops show reload stiffening, reload exponent after slack (1 = report) 1.59"),
        "{md}"
    );
    assert!(md.contains("held-out error down 98 %"), "{md}");
    // every one of the 18 drops drawn, and said so; the extended model over data and baseline
    assert!(md.contains(
        "Every drop with a trace (18): data in black, the baseline model in blue, the extended model in red."
    ));
    assert_eq!(md.matches("](test-").count(), 18);
    // tables say their units, and no cell is infinite
    assert!(md.contains("| parameter (unit) |") && md.contains("held-out gain (%)"));
    assert!(!md.contains("inf"), "{md}");
}
