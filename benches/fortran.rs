//! The library against the listing compiled as FORTRAN (issue 13, "a model as fast as its
//! FORTRAN"): `cargo bench --bench fortran`.
//!
//! Builds `benches/fortran/` with gfortran (`build.sh`: `-O2 -ffp-contract=off`, into
//! `target/fortran/`), checks that the FORTRAN and the library compute the same bits for the
//! work timed, then measures in interleaved rounds (the order within a round alternates), as
//! ratios Rust / FORTRAN:
//! (a) a 10 s cord drop (Table 2 test 8-2: LO 3.28 ft, h 2.86 ft, M 0.274 slug) at dt = 1e-5 s:
//!     the FORTRAN executable as a whole process against `madlot droptest` as a whole process
//!     (`--history faithful`, the same work; and the default per-step mode), and, without
//!     process start-up, the FORTRAN's own clock around its loop against `droptest::run_with`
//!     in this process;
//! (b) one evaluation: the FORTRAN's `F` against `Model::evaluate` (and `P(1)`) over the same
//!     states (every 97th point of a 1 s drop), the history reset to the presets before each
//!     call on both sides.
//!
//! Two FORTRAN builds: the listing's layout (FSW, RLIM, TBL2 separately compiled, so each is a
//! call) and one translation unit (gfortran may inline them). Rounds: `FORTRAN_BENCH_ROUNDS`
//! (default 21).

use madlot::Material;
use madlot::core::model::{History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
use madlot::core::units::G;
use madlot::sim::droptest::{self, DropTest, Point, RunConfig, TurnChoice};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const LO: f64 = 3.28;
const H: f64 = 2.86;
const MASS: f64 = 0.274;
const DURATION: f64 = 10.0;
const DT: f64 = 1e-5;
/// Evaluations per timed evaluation run.
const EVALS: u64 = 5_000_000;
/// Every how many points of the 1 s drop a state for the evaluation timing is taken (as
/// benches/model.rs does).
const STATE_EVERY: usize = 97;

#[path = "fortran/gfortran.rs"]
mod gfortran;

fn build() -> PathBuf {
    gfortran::build().unwrap_or_else(|e| panic!("{e}"))
}

/// Runs a command to its end; its stdout and wall time (spawn to exit), s.
fn run(cmd: &mut Command) -> (String, f64) {
    let t = Instant::now();
    let r = cmd.output().expect("cannot run");
    let wall = t.elapsed().as_secs_f64();
    assert!(
        r.status.success(),
        "{cmd:?} failed: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    (String::from_utf8_lossy(&r.stdout).into_owned(), wall)
}

/// The whitespace-separated words of the first line starting with `tag`.
fn line<'a>(text: &'a str, tag: &str) -> Vec<&'a str> {
    text.lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .find(|w| w.first() == Some(&tag))
        .unwrap_or_else(|| panic!("no {tag} line in:\n{text}"))
}

fn bits(hex: &str) -> u64 {
    u64::from_str_radix(hex, 16).unwrap()
}

fn model() -> Model {
    Model::new(
        Material::builtin("cord").unwrap(),
        Sample { length: LO, width: 1.0 },
        Options::default(),
    )
}

fn config(policy: HistoryPolicy, every: usize, duration: f64) -> RunConfig {
    RunConfig {
        duration,
        dt: DT,
        policy,
        turn: match policy {
            HistoryPolicy::Faithful => TurnChoice::Acceleration,
            HistoryPolicy::PerStep => TurnChoice::StrainRate,
        },
        every,
    }
}

fn fortran_drop(exe: &Path) -> Command {
    let mut c = Command::new(exe);
    c.args(["drop", "3.28", "2.86", "0.274", "1", "10", "1e-5", "0"]);
    c
}

fn fortran_eval(exe: &Path) -> Command {
    let mut c = Command::new(exe);
    c.args(["eval", "3.28", "2.86", "0.274", "1", &EVALS.to_string()]);
    c
}

fn madlot_drop(faithful: bool, duration: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_madlot"));
    c.args(["droptest", "--length", "3.28", "--height", "2.86", "--mass", "0.274"]);
    c.args(["--duration", duration, "--dt", "1e-5"]);
    if faithful {
        c.args(["--history", "faithful"]);
    }
    c
}

/// The states of the evaluation timing: every 97th point of the library's faithful 1 s drop,
/// as the FORTRAN driver takes them from its own.
fn states(m: &Model) -> Vec<Inputs> {
    let mut s = Vec::new();
    droptest::run_with(
        m,
        &DropTest::free_drop(MASS, H),
        &config(HistoryPolicy::Faithful, STATE_EVERY, 1.0),
        |p: &Point| {
            s.push(Inputs {
                t: p.time_s,
                velocity: p.velocity_ftps,
                // exact: X - LO was exact (Sterbenz), so LO + (X - LO) is X
                length: LO + p.displacement_ft,
                creep_strain: p.creep_strain,
            })
        },
    );
    s
}

/// What the FORTRAN driver's eval loop does, call for call: the history reset to the presets,
/// except TT (a local the FORTRAN keeps), which is the time of the previous call; the listing's
/// `M*32.155 - FTR` turn test with that history's FTR; and `P(1) = g - FTR/M` from the result.
/// Returns the sums of P(1) and P(3) over `n` calls cycling through `s` from its first state.
#[inline(never)]
fn evaluate_cycling(m: &Model, s: &[Inputs], n: u64) -> (f64, f64) {
    let initial = History::initial(0.0);
    let (mut s1, mut s3) = (0.0, 0.0);
    let mut prev_t = s[s.len() - 1].t;
    let mut i = 0;
    for _ in 0..n {
        let h = History { tt: prev_t, ..initial };
        let y = &s[i];
        let (e, _) = m.evaluate(
            black_box(&h),
            black_box(y),
            TurnTest::RelativeAcceleration(MASS * G - h.ftr),
        );
        s1 += G - e.ftr / MASS;
        s3 += e.creep_rate;
        prev_t = y.t;
        i += 1;
        if i == s.len() {
            i = 0;
        }
    }
    (black_box(s1), s3)
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg").map_or_else(|_| "?".to_string(), |s| s.trim().to_string())
}

/// One timed quantity: its value in each round.
struct Series {
    name: &'static str,
    unit: &'static str,
    v: Vec<f64>,
}

fn main() {
    let rounds: usize = std::env::var("FORTRAN_BENCH_ROUNDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(21);
    let dir = build();
    let f_listing = dir.join("madlot-cord");
    let f_inline = dir.join("madlot-cord-inline");
    let version = std::fs::read_to_string(dir.join("version")).unwrap_or_default();
    let m = model();
    let load_start = loadavg();

    // --- the same work, to the bit ---------------------------------------------------------
    // (a) the 10 s drop: peaks and final state of both FORTRAN builds against the library
    let mut last = None;
    let lib = droptest::run_with(
        &m,
        &DropTest::free_drop(MASS, H),
        &config(HistoryPolicy::Faithful, 1, DURATION),
        |p| last = Some(*p),
    );
    let last = last.unwrap();
    for exe in [&f_listing, &f_inline] {
        let (out, _) = run(&mut fortran_drop(exe));
        let peak = line(&out, "PEAK");
        let fin = line(&out, "FINAL");
        assert_eq!(
            (bits(peak[1]), bits(peak[2])),
            (lib.peak_load_lbf.to_bits(), lib.peak_strain.to_bits()),
            "{}: peak differs from the library",
            exe.display()
        );
        let got = [fin[1], fin[2], fin[5], fin[4], fin[6], fin[7]].map(bits);
        let want = [
            last.time_s,
            last.velocity_ftps,
            last.displacement_ft,
            last.creep_strain,
            last.strain,
            last.load_lbf,
        ]
        .map(f64::to_bits);
        assert_eq!(got, want, "{}: final state differs from the library", exe.display());
    }
    println!(
        "10 s cord drop (8-2), faithful: FORTRAN (both builds) and library agree to the bit: peak {} lbf, final VX {} ft/s, EC {}",
        lib.peak_load_lbf, last.velocity_ftps, last.creep_strain
    );
    // (b) the evaluation: the same states, the same sums of P(1) and P(3)
    let s = states(&m);
    let (c1, c3) = evaluate_cycling(&m, &s, s.len() as u64);
    for exe in [&f_listing, &f_inline] {
        let mut c = Command::new(exe);
        c.args(["eval", "3.28", "2.86", "0.274", "1", "1"]);
        let (out, _) = run(&mut c);
        assert_eq!(line(&out, "STATES")[1].parse::<usize>().unwrap(), s.len());
        let chk = line(&out, "CHECK");
        assert_eq!(
            (bits(chk[1]), bits(chk[2])),
            (c1.to_bits(), c3.to_bits()),
            "{}: one pass over the states gives other sums of P(1), P(3)",
            exe.display()
        );
    }
    println!(
        "evaluation: {} states, one pass: sums of P(1) and P(3) agree to the bit ({c1}, {c3})",
        s.len()
    );

    // --- interleaved rounds ---------------------------------------------------------------
    let mut fl_proc = Series {
        name: "FORTRAN (listing layout) process, 10 s drop",
        unit: "s",
        v: vec![],
    };
    let mut fi_proc = Series {
        name: "FORTRAN (one unit) process, 10 s drop",
        unit: "s",
        v: vec![],
    };
    let mut rf_proc = Series {
        name: "madlot droptest --history faithful, process",
        unit: "s",
        v: vec![],
    };
    let mut rp_proc = Series {
        name: "madlot droptest (per-step, default), process",
        unit: "s",
        v: vec![],
    };
    let mut fl_loop = Series {
        name: "FORTRAN (listing layout) own clock, drop loop",
        unit: "s",
        v: vec![],
    };
    let mut fi_loop = Series {
        name: "FORTRAN (one unit) own clock, drop loop",
        unit: "s",
        v: vec![],
    };
    let mut rf_loop = Series {
        name: "run_with faithful, in process",
        unit: "s",
        v: vec![],
    };
    let mut rp_loop = Series {
        name: "run_with per-step, in process",
        unit: "s",
        v: vec![],
    };
    let mut f_start = Series {
        name: "FORTRAN process, 1-step drop (start-up)",
        unit: "s",
        v: vec![],
    };
    let mut r_start = Series {
        name: "madlot droptest process, 1-step drop (start-up)",
        unit: "s",
        v: vec![],
    };
    let mut fl_eval = Series {
        name: "FORTRAN (listing layout) F",
        unit: "ns/eval",
        v: vec![],
    };
    let mut fi_eval = Series {
        name: "FORTRAN (one unit) F",
        unit: "ns/eval",
        v: vec![],
    };
    let mut r_eval = Series {
        name: "Model::evaluate + P(1)",
        unit: "ns/eval",
        v: vec![],
    };
    let cfg_f = config(HistoryPolicy::Faithful, usize::MAX, DURATION);
    let cfg_p = config(HistoryPolicy::PerStep, usize::MAX, DURATION);
    let test = DropTest::free_drop(MASS, H);
    for round in 0..rounds {
        // each step of a round is one measurement; odd rounds run them in reverse order
        let mut steps: Vec<Box<dyn FnMut()>> = vec![
            Box::new(|| {
                let (out, wall) = run(&mut fortran_drop(&f_listing));
                fl_proc.v.push(wall);
                fl_loop.v.push(line(&out, "TIME")[1].parse().unwrap());
            }),
            Box::new(|| rf_proc.v.push(run(&mut madlot_drop(true, "10")).1)),
            Box::new(|| {
                let (out, wall) = run(&mut fortran_drop(&f_inline));
                fi_proc.v.push(wall);
                fi_loop.v.push(line(&out, "TIME")[1].parse().unwrap());
            }),
            Box::new(|| rp_proc.v.push(run(&mut madlot_drop(false, "10")).1)),
            Box::new(|| {
                let t = Instant::now();
                black_box(droptest::run_with(&m, &test, &cfg_f, |_| {}).peak_load_lbf);
                rf_loop.v.push(t.elapsed().as_secs_f64());
            }),
            Box::new(|| {
                let t = Instant::now();
                black_box(droptest::run_with(&m, &test, &cfg_p, |_| {}).peak_load_lbf);
                rp_loop.v.push(t.elapsed().as_secs_f64());
            }),
            Box::new(|| {
                let mut c = Command::new(&f_listing);
                c.args(["drop", "3.28", "2.86", "0.274", "1", "1e-5", "1e-5", "0"]);
                f_start.v.push(run(&mut c).1);
            }),
            Box::new(|| {
                r_start.v.push(run(&mut madlot_drop(true, "1e-5")).1);
            }),
            Box::new(|| {
                let (out, _) = run(&mut fortran_eval(&f_listing));
                fl_eval.v.push(line(&out, "EVAL")[4].parse().unwrap());
            }),
            Box::new(|| {
                let t = Instant::now();
                black_box(evaluate_cycling(&m, &s, EVALS));
                r_eval.v.push(t.elapsed().as_secs_f64() / EVALS as f64 * 1e9);
            }),
            Box::new(|| {
                let (out, _) = run(&mut fortran_eval(&f_inline));
                fi_eval.v.push(line(&out, "EVAL")[4].parse().unwrap());
            }),
        ];
        if round % 2 == 1 {
            steps.reverse();
        }
        for step in steps.iter_mut() {
            step();
        }
        eprint!("\rround {}/{rounds}", round + 1);
    }
    eprintln!();
    let load_end = loadavg();

    println!();
    println!("gfortran build: {}", version.lines().collect::<Vec<_>>().join("; "));
    println!("{rounds} rounds; load average (1, 5, 15 min) at start {load_start}, at end {load_end}");
    println!();
    println!("| what | median | unit |");
    println!("|---|---:|---|");
    for s in [
        &fl_proc, &fi_proc, &rf_proc, &rp_proc, &f_start, &r_start, &fl_loop, &fi_loop, &rf_loop, &rp_loop, &fl_eval,
        &fi_eval, &r_eval,
    ] {
        println!("| {} | {:.4} | {} |", s.name, median(&s.v), s.unit);
    }
    println!();
    println!("| ratio Rust / FORTRAN | of the medians | median of per-round ratios | per-round min..max |");
    println!("|---|---:|---:|---|");
    let pairs: [(&str, &Series, &Series); 11] = [
        ("process, faithful / listing layout", &rf_proc, &fl_proc),
        ("process, faithful / one unit", &rf_proc, &fi_proc),
        ("process, per-step / listing layout", &rp_proc, &fl_proc),
        ("process, per-step / one unit", &rp_proc, &fi_proc),
        ("process start-up (1-step drop)", &r_start, &f_start),
        ("in process, faithful / listing layout (own clock)", &rf_loop, &fl_loop),
        ("in process, faithful / one unit (own clock)", &rf_loop, &fi_loop),
        ("in process, per-step / listing layout (own clock)", &rp_loop, &fl_loop),
        ("in process, per-step / one unit (own clock)", &rp_loop, &fi_loop),
        ("evaluation / listing layout", &r_eval, &fl_eval),
        ("evaluation / one unit", &r_eval, &fi_eval),
    ];
    for (name, r, f) in pairs {
        let ratios: Vec<f64> = r.v.iter().zip(&f.v).map(|(a, b)| a / b).collect();
        let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        println!(
            "| {name} | {:.3} | {:.3} | {lo:.3}..{hi:.3} |",
            median(&r.v) / median(&f.v),
            median(&ratios)
        );
    }
}
