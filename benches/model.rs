//! Nanoseconds per model evaluation and per simulated second of a drop test, per material.
//! `cargo bench --bench model`; the numbers go into docs/performance.md.

use criterion::{BenchmarkId, Criterion, black_box, criterion_group, criterion_main};
use madlot::Material;
use madlot::core::model::{History, Inputs, Model, Options, Sample, TurnTest};
use madlot::sim::droptest::{self, DropTest, RunConfig};

/// A Table 2 test per material (8-2, 1W5, 5F2).
fn setups() -> [(&'static str, f64, f64, f64); 3] {
    [
        ("cord", 3.28, 2.86, 0.274),
        ("warp", 2.71, 1.46, 0.278),
        ("fill", 2.72, 1.47, 0.279),
    ]
}

fn model(name: &str, lo: f64) -> Model {
    let m = Material::builtin(name).unwrap();
    let w = if m.is_fabric() { 2.17 } else { 1.0 };
    Model::new(m, Sample { length: lo, width: w }, Options::default())
}

fn evaluation(c: &mut Criterion) {
    let mut g = c.benchmark_group("evaluate");
    for (name, lo, h, mass) in setups() {
        let m = model(name, lo);
        // States along a real drop (loading, unloading, slack), cycled through.
        let run = droptest::run(
            &m,
            &DropTest::free_drop(mass, h),
            &RunConfig {
                duration: 1.0,
                every: 97,
                ..Default::default()
            },
        );
        let states: Vec<Inputs> = run
            .series
            .iter()
            .map(|p| Inputs {
                t: p.time_s,
                velocity: p.velocity_ftps,
                length: lo * (1.0 + p.strain),
                creep_strain: p.creep_strain,
            })
            .collect();
        let hist = History::initial(0.0);
        g.bench_with_input(BenchmarkId::from_parameter(name), &states, |b, states| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % states.len();
                black_box(m.evaluate(black_box(&hist), black_box(&states[i]), TurnTest::StrainRateHistory))
            })
        });
    }
    g.finish();
}

fn drop_second(c: &mut Criterion) {
    let mut g = c.benchmark_group("droptest_1s_dt1e-5");
    g.sample_size(10);
    for (name, lo, h, mass) in setups() {
        let m = model(name, lo);
        let cfg = RunConfig {
            duration: 1.0,
            every: usize::MAX,
            ..Default::default()
        };
        let t = DropTest::free_drop(mass, h);
        g.bench_function(name, |b| {
            b.iter(|| black_box(droptest::run(&m, &t, &cfg).peak_load_lbf))
        });
    }
    g.finish();
}

criterion_group!(benches, evaluation, drop_second);
criterion_main!(benches);
