//! The per-step drop test calls the model twice at each accepted point: once to commit the
//! step's history, once with that history for the next step's first stage. Where
//! `Model::repeated_creep_rate` says the second call repeats the first's load, `droptest::run_with`
//! keeps the first call's derivative with the creep rate it gives. This holds it to the loop that
//! always makes the second call, bit for bit, on every material, with every material term of the
//! diagnosis catalog planted, and checks that every branch is taken (neither the skip, nor its
//! creep rate evaluated again, nor the second call is dead); and the line that the FMU steps,
//! whose sub-steps keep it the same way.

use madlot::core::material::{BUILTIN, Material};
use madlot::core::model::{History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
use madlot::core::units::M_PER_FT;
use madlot::diagnose::catalog::{ALL, Candidate};
use madlot::sim::droptest::{DropTest, RunConfig, TurnChoice, run};
use madlot::sim::line::{Line, LineParams, LineState};
use madlot::sim::rk4;

/// Each accepted point of the run as bits: time, load, velocity, length, creep strain.
type Bits = [u64; 5];

fn bits(t: f64, load: f64, y: &[f64; 3]) -> Bits {
    [
        t.to_bits(),
        load.to_bits(),
        y[0].to_bits(),
        y[1].to_bits(),
        y[2].to_bits(),
    ]
}

/// The per-step loop as it was before the skip: two calls at every point. Also counts the
/// points where `repeated_creep_rate` holds, and of those where the creep rate it gives is not
/// the first call's (its TF rounded), checking at each that it is the second call's.
fn two_calls_per_point(model: &Model, test: &DropTest, cfg: &RunConfig) -> (Vec<Bits>, (usize, usize)) {
    let turn = cfg.turn;
    let mut y = [test.initial_velocity, model.sample().length, 0.0];
    let mut t = 0.0f64;
    let (_, e0, mut hist) = test.derivatives(model, t, y, &History::initial(0.0), turn);
    let mut k1 = test.derivatives(model, t, y, &hist, turn).0;
    let mut points = vec![bits(t, e0.ftr, &y)];
    let mut repeats = (0, 0);
    let stage = |t: f64, y: [f64; 3], h: &History| {
        let (k, _, after) = test.derivatives(model, t, y, h, turn);
        (k, after)
    };
    let steps = (cfg.duration / cfg.dt).round() as usize;
    for i in 1..=steps {
        let h4;
        (y, h4) = rk4::step(
            y,
            k1,
            cfg.dt,
            t + cfg.dt / 2.0,
            t + cfg.dt,
            &hist,
            HistoryPolicy::PerStep,
            stage,
        );
        t = i as f64 * cfg.dt;
        let (_, e, h_out) = test.derivatives(model, t, y, &h4, turn);
        hist = h_out;
        let (k, second, _) = test.derivatives(model, t, y, &hist, turn);
        let at = Inputs {
            t,
            velocity: y[0],
            length: y[1],
            creep_strain: y[2],
        };
        if let Some(rate) = model.repeated_creep_rate(&h4, &e, &h_out, &at) {
            // the claim itself: the second call's load and creep rate
            assert_eq!(
                (second.ftr.to_bits(), rate.to_bits()),
                (e.ftr.to_bits(), second.creep_rate.to_bits()),
                "at step {i}"
            );
            repeats.0 += 1;
            repeats.1 += (rate.to_bits() != e.creep_rate.to_bits()) as usize;
        }
        k1 = k;
        points.push(bits(t, e.ftr, &y));
    }
    (points, repeats)
}

fn run_bits(model: &Model, test: &DropTest, cfg: &RunConfig) -> Vec<Bits> {
    run(model, test, cfg)
        .series
        .iter()
        .map(|p| {
            bits(
                p.time_s,
                p.load_lbf,
                &[
                    p.velocity_ftps,
                    p.displacement_ft + model.sample().length,
                    p.creep_strain,
                ],
            )
        })
        .collect()
}

fn model_of(material: Material) -> Model {
    let width = if material.is_fabric() { 2.17 } else { 1.0 };
    Model::new(
        material,
        Sample { length: 3.28, width },
        Options {
            rupture_strain: None,
            temperature_degf: Some(95.0),
        },
    )
}

#[test]
fn keeping_the_first_call_changes_no_bit_of_any_drop() {
    let cfg = RunConfig {
        duration: 2.0,
        dt: 4e-5,
        ..Default::default()
    };
    assert_eq!((cfg.policy, cfg.turn), (HistoryPolicy::PerStep, TurnChoice::StrainRate));
    let test = DropTest::free_drop(0.274, 2.86);
    let (mut points, mut repeats, mut new_rates) = (0, 0, 0);
    for name in ["cord", "warp", "fill"] {
        let base = Material::load(name).unwrap();
        let terms = ALL.iter().filter(|c| {
            !matches!(
                c,
                Candidate::LoadGain | Candidate::DisplacementGain | Candidate::RailFriction | Candidate::ChannelLag
            )
        });
        let planted = terms.map(|&c| {
            let (lo, hi) = c.info().range;
            let mut m = base.clone();
            c.apply_to_material(&mut m, 0.5 * (lo + hi));
            (c.id(), m)
        });
        for (what, material) in std::iter::once(("none", base.clone())).chain(planted) {
            let model = model_of(material);
            let (reference, r) = two_calls_per_point(&model, &test, &cfg);
            let got = run_bits(&model, &test, &cfg);
            assert_eq!(got.len(), reference.len(), "{name} + {what}");
            if let Some(i) = (0..got.len()).find(|&i| got[i] != reference[i]) {
                panic!(
                    "{name} + {what}: the runs part at point {i}: {:?} against {:?}",
                    got[i], reference[i]
                );
            }
            points += reference.len() - 1;
            repeats += r.0;
            new_rates += r.1;
        }
    }
    // every branch, in quantity: the skip where the line has been off load long enough, the
    // second call elsewhere; and within the skip, the creep rate of a TF that rounded
    assert!(
        repeats > points / 10 && repeats < points * 9 / 10 && new_rates > repeats / 100,
        "{repeats} repeats ({new_rates} with a creep rate of their own) in {points} points"
    );
}

/// The line's sub-step loop as it was before the skip (`Line::do_step`, two calls at every
/// sub-step's end): the creep strain and the history after a communication step.
fn line_step_with_two_calls(
    model: &Model,
    start: &LineState,
    length_m: f64,
    velocity_mps: f64,
    h: f64,
) -> (f64, History) {
    let (x0, v, t0) = (length_m / M_PER_FT, velocity_mps / M_PER_FT, start.t);
    let n = Line::substeps(h);
    let dt = h / n as f64;
    let eval = |hist: &History, tau: f64, ec: f64| {
        let inputs = Inputs {
            t: t0 + tau,
            velocity: v,
            length: x0 + v * tau,
            creep_strain: ec,
        };
        model.evaluate(hist, &inputs, TurnTest::StrainRateHistory)
    };
    let stage = |tau: f64, [ec]: [f64; 1], hist: &History| ([eval(hist, tau, ec).0.creep_rate], *hist);
    let (mut hist, mut ec) = (start.history, start.creep_strain);
    for i in 0..n {
        let tau = i as f64 * dt;
        let tau1 = if i + 1 == n { h } else { (i + 1) as f64 * dt };
        let d = tau1 - tau;
        let k1 = eval(&hist, tau, ec).0.creep_rate;
        [ec] = rk4::step([ec], [k1], d, tau + d / 2.0, tau1, &hist, HistoryPolicy::PerStep, stage).0;
        hist = eval(&hist, tau1, ec).1;
    }
    (ec, hist)
}

#[test]
fn the_line_steps_bit_for_bit_as_with_the_second_call() {
    for (name, text) in BUILTIN {
        let params = LineParams::default();
        let mut line = Line::new(text, name, params, 1.0, 0.0).unwrap();
        // stretch, release to slack for longer than the relaxation time, reload, at 1 ms steps
        // of 100 sub-steps each
        let lengths = (0..1500).map(|k| {
            let t = k as f64 * 1e-3;
            1.0 + 0.06 * (t * 6.0).sin().max(-0.5)
        });
        let mut last = 1.0;
        for (k, x) in lengths.enumerate().skip(1) {
            let v = (x - last) / 1e-3;
            let (ec, hist) = line_step_with_two_calls(line.model(), line.state(), x, v, 1e-3);
            line.do_step(x, v, 1e-3).unwrap();
            let s = line.state();
            assert_eq!(
                (s.creep_strain.to_bits(), s.history),
                (ec.to_bits(), hist),
                "{name}: the lines part at step {k}"
            );
            last = x;
        }
        assert!(
            line.state().history.tf < line.state().t - 0.3,
            "{name}: the line was off load long enough"
        );
    }
}
