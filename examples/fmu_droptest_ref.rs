//! The library's own MADLOT run of one free drop, for the FMU co-simulation comparison
//! (tests/python/droptest_master.py). Per-step history, strain-rate turn test, RK4 at dt.
//!
//! `cargo run --release --example fmu_droptest_ref -- MATERIAL LO_FT HEIGHT_FT MASS_SLUG DURATION_S DT_S`
//! prints JSON: the initial velocity and the first cycle's peak load and its time.

use madlot::Material;
use madlot::core::model::{HistoryPolicy, Model, Options, Sample};
use madlot::sim::droptest::{self, DropTest, RunConfig, TurnChoice};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() != 6 {
        eprintln!("usage: fmu_droptest_ref MATERIAL LO_FT HEIGHT_FT MASS_SLUG DURATION_S DT_S");
        std::process::exit(2);
    }
    let num = |i: usize| {
        a[i].parse::<f64>()
            .unwrap_or_else(|_| panic!("argument {} is not a number: {}", i + 1, a[i]))
    };
    let material = Material::load(&a[0]).unwrap_or_else(|e| panic!("{e}"));
    let (lo, height, mass, duration, dt) = (num(1), num(2), num(3), num(4), num(5));
    // a fabric at the FMU's default width (the command line's); cords use the listing's 1.
    let width = if material.is_fabric() {
        madlot::core::units::DEFAULT_FABRIC_WIDTH_IN
    } else {
        1.0
    };
    let model = Model::new(material, Sample { length: lo, width }, Options::default());
    let test = DropTest::free_drop(mass, height);
    let cfg = RunConfig {
        duration,
        dt,
        policy: HistoryPolicy::PerStep,
        turn: TurnChoice::StrainRate,
        every: 1,
    };
    let run = droptest::run(&model, &test, &cfg);
    let first = run
        .series
        .iter()
        .take_while(|p| p.velocity_ftps >= 0.0)
        .fold((0.0f64, 0.0f64), |acc, p| {
            if p.load_lbf > acc.0 {
                (p.load_lbf, p.time_s)
            } else {
                acc
            }
        });
    println!(
        "{{\"initial_velocity_ftps\": {:?}, \"first_peak_load_lbf\": {:?}, \"first_peak_time_s\": {:?}, \"peak_load_lbf\": {:?}}}",
        test.initial_velocity, first.0, first.1, run.peak_load_lbf
    );
}
