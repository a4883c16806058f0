//! The listing in FORTRAN itself against the library, bit for bit.
//!
//! `benches/fortran/` holds Appendix B transcribed into FORTRAN 77 (fixed form, DOUBLE
//! PRECISION for REAL, the garbles resolved as docs/transcription.md decides) and a MADLOT-style
//! RK4 driver that does what the library's faithful drop test does. This test builds it with
//! gfortran (`benches/fortran/build.sh`, `-O2 -ffp-contract=off`, into `target/fortran/`), runs
//! a 1 s drop per case with every accepted point printed as the hex of its bits, and requires
//! that every point, the peaks and the final state equal the library's
//! `droptest::run_with` with `HistoryPolicy::Faithful` and `TurnChoice::Acceleration` to the
//! bit. Without gfortran the test fails and says how to install it.
//!
//! Two builds are checked: the listing's layout (FSW, RLIM and TBL2 compiled apart from F, so
//! every call is a call, as on the CDC) and one translation unit (which lets gfortran inline
//! them); the bench times both.

use madlot::Material;
use madlot::core::model::{HistoryPolicy, Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, Point, RunConfig, TurnChoice};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

#[path = "../../benches/fortran/gfortran.rs"]
mod gfortran;

const DURATION: f64 = 1.0;
const DT: f64 = 1e-5;
const FABRIC_WIDTH: f64 = 2.17;

/// Builds the FORTRAN once per test process; panics with the reason if it cannot.
fn build() -> &'static Path {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let built = BUILT.get_or_init(gfortran::build);
    match built {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

/// What the FORTRAN driver printed for one drop, as bits.
#[derive(Default)]
struct Fortran {
    /// LO, H, M, WIDTH, DT as read from the command line, and NSTEP.
    input: Vec<u64>,
    nstep: usize,
    /// (I, [T, EL, FTR, VX, X-LO, EC]) of every accepted point.
    recs: Vec<(usize, [u64; 6])>,
    /// peak FTR, peak EL
    peak: [u64; 2],
    /// T, VX, X, EC, X-LO, EL, FTR after the last step
    last: [u64; 7],
    /// lines the driver did not write (the listing's PRINT 100/200)
    other: Vec<String>,
}

fn hex(s: &str) -> u64 {
    u64::from_str_radix(s, 16).unwrap_or_else(|e| panic!("not a hex word: {s:?} ({e})"))
}

fn run_fortran(exe: &Path, lo: f64, h: f64, m: f64, width: f64) -> Fortran {
    let args = [
        "drop".to_string(),
        format!("{lo}"),
        format!("{h}"),
        format!("{m}"),
        format!("{width}"),
        format!("{DURATION}"),
        format!("{DT}"),
        "1".to_string(),
    ];
    let r = Command::new(exe)
        .args(&args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", exe.display()));
    let text = String::from_utf8_lossy(&r.stdout);
    assert!(
        r.status.success(),
        "{} {} failed ({}): {}\n{}",
        exe.display(),
        args.join(" "),
        r.status,
        String::from_utf8_lossy(&r.stderr),
        text.lines().rev().take(5).collect::<Vec<_>>().join("\n")
    );
    let mut f = Fortran::default();
    let (mut got_peak, mut got_last) = (false, false);
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("INPUT") => {
                f.input = w[1..6].iter().map(|s| hex(s)).collect();
                f.nstep = w[6].parse().unwrap();
            }
            Some("REC") => {
                let i = w[1].parse().unwrap();
                let v: Vec<u64> = w[2..8].iter().map(|s| hex(s)).collect();
                f.recs.push((i, v.try_into().unwrap()));
            }
            Some("PEAK") => {
                f.peak = [hex(w[1]), hex(w[2])];
                got_peak = true;
            }
            Some("FINAL") => {
                let v: Vec<u64> = w[1..8].iter().map(|s| hex(s)).collect();
                f.last = v.try_into().unwrap();
                got_last = true;
            }
            Some("FINALDEC" | "TIME") => {}
            _ => f.other.push(line.to_string()),
        }
    }
    assert!(
        got_peak && got_last,
        "{}: no PEAK or FINAL line:\n{text}",
        exe.display()
    );
    f
}

fn show(bits: u64) -> String {
    format!("{:e} ({bits:#018x})", f64::from_bits(bits))
}

/// Runs the case through the FORTRAN build `exe` and the library, and compares every bit.
fn check(exe_name: &str, material: &str, lo: f64, h: f64, m: f64) {
    let exe = build().join(exe_name);
    let width = if material == "cord" { 1.0 } else { FABRIC_WIDTH };
    let label = format!("{exe_name}: {material} LO {lo} ft, h {h} ft, M {m} slug, {DURATION} s at dt {DT} s");
    let fortran = run_fortran(&exe, lo, h, m, width);

    let model = Model::new(
        Material::builtin(material).unwrap(),
        Sample { length: lo, width },
        Options::default(),
    );
    let cfg = RunConfig {
        duration: DURATION,
        dt: DT,
        policy: HistoryPolicy::Faithful,
        turn: TurnChoice::Acceleration,
        every: 1,
    };
    let mut points: Vec<Point> = Vec::new();
    let run = droptest::run_with(&model, &DropTest::free_drop(m, h), &cfg, |p| points.push(*p));
    let n = (DURATION / DT).round() as usize;
    assert_eq!(points.len(), n + 1, "{label}: library points");

    // the same inputs, to the bit (the driver reads its decimal arguments itself)
    let want_input = [lo, h, m, width, DT].map(f64::to_bits);
    assert_eq!(fortran.input, want_input, "{label}: the FORTRAN read other inputs");
    assert_eq!(fortran.nstep, n, "{label}: steps");
    // inside the model: the library saw no warning, and the listing printed none
    assert!(!run.warnings.outside_model(), "{label}: the case leaves the model");
    assert!(
        fortran.other.is_empty(),
        "{label}: the FORTRAN printed {:?}",
        fortran.other
    );

    // not vacuous: a load peak, unloading under load (FD and the half power act), a rebound,
    // creep
    assert!(run.peak_load_lbf > 0.0, "{label}: no load");
    let unloading = points
        .iter()
        .filter(|p| p.velocity_ftps < 0.0 && p.load_lbf > 0.0)
        .count();
    assert!(unloading > 1000, "{label}: only {unloading} points unload under load");
    let reversals = points
        .windows(2)
        .filter(|w| (w[0].velocity_ftps < 0.0) != (w[1].velocity_ftps < 0.0))
        .count();
    assert!(reversals >= 2, "{label}: the velocity changes sign {reversals} times");
    assert!(points[n].creep_strain > 0.0, "{label}: no creep");

    // every accepted point
    assert_eq!(fortran.recs.len(), n + 1, "{label}: FORTRAN points");
    const NAMES: [&str; 6] = ["T", "EL", "FTR", "VX", "X-LO", "EC"];
    for (k, (i, got)) in fortran.recs.iter().enumerate() {
        assert_eq!(*i, k, "{label}: FORTRAN point numbering");
        let p = &points[k];
        let want = [
            p.time_s,
            p.strain,
            p.load_lbf,
            p.velocity_ftps,
            p.displacement_ft,
            p.creep_strain,
        ]
        .map(f64::to_bits);
        if let Some(j) = (0..6).find(|&j| got[j] != want[j]) {
            panic!(
                "{label}: {} first differs at step {k} (t = {:e} s): FORTRAN {}, library {}",
                NAMES[j],
                f64::from_bits(want[0]),
                show(got[j]),
                show(want[j])
            );
        }
    }

    // the peaks and the final state
    assert_eq!(
        fortran.peak,
        [run.peak_load_lbf.to_bits(), run.peak_strain.to_bits()],
        "{label}: peak FTR, EL: FORTRAN {} {}, library {} {}",
        show(fortran.peak[0]),
        show(fortran.peak[1]),
        show(run.peak_load_lbf.to_bits()),
        show(run.peak_strain.to_bits())
    );
    let [t, vx, x, ec, x_lo, el, ftr] = fortran.last.map(f64::from_bits);
    let p = &points[n];
    // the library keeps X - LO, not X. With LO/2 <= X <= 2 LO the subtraction is exact
    // (Sterbenz), so X - LO equal to the bit means X equal to the bit.
    assert!(lo / 2.0 <= x && x <= 2.0 * lo, "{label}: X = {x} ft");
    assert_eq!((x - lo).to_bits(), x_lo.to_bits(), "{label}: the driver's X - LO");
    let got = [t, vx, x_lo, ec, el, ftr].map(f64::to_bits);
    let want = [
        p.time_s,
        p.velocity_ftps,
        p.displacement_ft,
        p.creep_strain,
        p.strain,
        p.load_lbf,
    ]
    .map(f64::to_bits);
    assert_eq!(got, want, "{label}: final T, VX, X-LO, EC, EL, FTR");
}

// Table 2 tests (as benches/model.rs and tests/model/transliteration.rs use them): cord 8-2 and
// a light cord drop; warp 1W5 and a heavy, low drop; fill 5F2 and a light, high drop.
const CASES: [(&str, f64, f64, f64); 6] = [
    ("cord", 3.28, 2.86, 0.274),
    ("cord", 3.31, 0.35, 0.052),
    ("warp", 2.71, 1.46, 0.278),
    ("warp", 2.72, 0.22, 0.943),
    ("fill", 2.72, 1.47, 0.279),
    ("fill", 2.71, 2.71, 0.166),
];

fn check_all(material: &str) {
    for (mat, lo, h, m) in CASES {
        if mat == material {
            check(&format!("madlot-{mat}"), mat, lo, h, m);
            check(&format!("madlot-{mat}-inline"), mat, lo, h, m);
        }
    }
}

#[test]
fn fortran_cord_equals_the_library_bit_for_bit() {
    check_all("cord");
}

#[test]
fn fortran_warp_equals_the_library_bit_for_bit() {
    check_all("warp");
}

#[test]
fn fortran_fill_equals_the_library_bit_for_bit() {
    check_all("fill");
}
