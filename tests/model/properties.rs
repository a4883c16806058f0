//! Properties of the force law and of drop tests, over random inputs (proptest).

use madlot::Material;
use madlot::core::model::{History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
use madlot::sim::droptest::{self, DropTest, RunConfig, TurnChoice};
use proptest::prelude::*;

fn model(name: &str, lo: f64) -> Model {
    let m = Material::builtin(name).unwrap();
    let width = if m.is_fabric() { 2.17 } else { 1.0 };
    Model::new(m, Sample { length: lo, width }, Options::default())
}

fn material() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("cord"), Just("warp"), Just("fill")]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Along any random motion (segments of constant velocity, in and far beyond the valid strain
    /// range, with the creep strain integrated), every evaluation gives a finite, non-negative
    /// tension and an unloading decrement FD between 0 and FS.
    #[test]
    fn tension_finite_nonnegative_and_fd_within_fs(
        name in material(),
        lo in 1.0f64..5.0,
        segments in prop::collection::vec((-30.0f64..30.0, 0.001f64..0.2), 1..12),
        accel_test in any::<bool>(),
        accel in -100.0f64..100.0,
    ) {
        let m = model(name, lo);
        let mut h = History::initial(0.0);
        let (mut t, mut x, mut ec) = (0.0f64, lo, 0.0f64);
        let dt = 1e-3;
        for (v, dur) in segments {
            let n = (dur / dt).ceil() as usize;
            for _ in 0..n {
                let turn = if accel_test { TurnTest::RelativeAcceleration(accel) } else { TurnTest::StrainRateHistory };
                let (e, next) = m.evaluate(&h, &Inputs { t, velocity: v, length: x, creep_strain: ec }, turn);
                prop_assert!(e.ft.is_finite() && e.ftr.is_finite(), "non-finite tension {} at x={x}, v={v}", e.ft);
                prop_assert!(e.ft >= 0.0, "negative tension {} at x={x}, v={v}", e.ft);
                prop_assert!(e.fd >= 0.0 && e.fd <= e.fs, "FD {} outside [0, FS={}]", e.fd, e.fs);
                prop_assert!(e.creep_rate.is_finite() && e.creep_rate >= 0.0);
                h = next;
                t += dt;
                x = (x + v * dt).max(0.0);
                ec += e.creep_rate * dt;
            }
        }
    }
}

/// Work done on the line over [a, b] of the series: the integral of FTR dX = FTR * v dt.
fn line_work(series: &[droptest::Point], a: f64, b: f64) -> f64 {
    series
        .windows(2)
        .filter(|w| w[0].time_s >= a && w[1].time_s <= b)
        .map(|w| {
            0.5 * (w[0].load_lbf * w[0].velocity_ftps + w[1].load_lbf * w[1].velocity_ftps)
                * (w[1].time_s - w[0].time_s)
        })
        .sum()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// In drop tests over the range of Table 2: every bounce (a cycle between two slack tops)
    /// absorbs net work in the line, so it dissipates energy, and each bounce peaks lower.
    #[test]
    fn bounces_dissipate_energy_and_peaks_decrease(
        name in material(),
        lo in 2.7f64..3.3,
        mass in 0.05f64..0.7,
        height in 0.2f64..2.7,
        faithful in any::<bool>(),
    ) {
        let m = model(name, lo);
        let policy = if faithful { HistoryPolicy::Faithful } else { HistoryPolicy::PerStep };
        let cfg = RunConfig { duration: 1.5, dt: 2e-5, policy, turn: TurnChoice::StrainRate, every: 1 };
        let run = droptest::run(&m, &DropTest::free_drop(mass, height), &cfg);
        let bounces: Vec<_> = run.cycles.iter().filter(|c| c.load_returned_to_zero && c.period_s.is_some()).collect();
        prop_assume!(!bounces.is_empty());
        for (k, c) in run.cycles.iter().enumerate() {
            if !c.load_returned_to_zero || k + 1 >= run.cycles.len() {
                continue;
            }
            let end = run.cycles[k + 1].start_s;
            let w = line_work(&run.series, c.start_s, end);
            prop_assert!(w > 0.0, "cycle {k} of {name} did not dissipate: work {w}");
        }
        for pair in bounces.windows(2) {
            prop_assert!(pair[1].peak_load_lbf < pair[0].peak_load_lbf,
                "peak {} of cycle {} not below {} of cycle {}", pair[1].peak_load_lbf, pair[1].index, pair[0].peak_load_lbf, pair[0].index);
        }
    }
}
