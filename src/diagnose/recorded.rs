//! A drop test as the rig records it: the simulation, then the measurement chain (channel
//! gains, galvanometers, channel delay), sampled like the data. `synth` adds noise to it;
//! `diagnose` compares data with it, so that model and data pass through the same chain.

use crate::core::material::Material;
use crate::core::model::{Model, Options, Sample};
use crate::diagnose::catalog::Perturbation;
use crate::diagnose::measurement::{
    DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING, Galvanometer, LOAD_CHANNEL_HZ, delayed,
};
use crate::sim::droptest::{self, DropTest, RunConfig};

/// One drop test's setup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    pub sample_length_ft: f64,
    /// in (1 for cords).
    pub width_in: f64,
    pub temperature_degf: Option<f64>,
    pub drop: DropTest,
}

/// How to simulate and sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recording {
    pub duration_s: f64,
    /// Integration step, s.
    pub dt: f64,
    /// Sampling interval of the recorded traces, s (a multiple of dt).
    pub sample_dt: f64,
}

impl Recording {
    /// A recording like a measured trace's (`time_s`, at least two samples): over its duration,
    /// integrated at `dt`, sampled at its interval rounded to a whole number of steps.
    pub fn like(time_s: &[f64], dt: f64) -> Recording {
        let n = time_s.len();
        let interval = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
        Recording {
            duration_s: time_s[n - 1],
            dt,
            sample_dt: (interval / dt).round().max(1.0) * dt,
        }
    }
}

impl Default for Recording {
    fn default() -> Self {
        Recording {
            duration_s: 3.0,
            dt: 1e-5,
            sample_dt: 1e-3,
        }
    }
}

/// Recorded traces: time from load rise, total load (lbf), sled displacement (ft).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Traces {
    pub time_s: Vec<f64>,
    pub load_lbf: Vec<f64>,
    pub displacement_ft: Vec<f64>,
}

/// The two channels as the galvanometers give them, at every integration step: what the chain's
/// delay, gains and sampling then act on. They depend on the perturbation's model terms only
/// (material and rail friction), so perturbations of the chain alone can share one simulation.
#[derive(Debug, Clone, Default)]
pub struct Channels {
    pub time_s: Vec<f64>,
    pub load_lbf: Vec<f64>,
    pub displacement_ft: Vec<f64>,
    /// The first step whose evaluation left the model (`Warnings::outside_model`: what
    /// `droptest::WarningLog::outside_model` counts), if one did.
    pub left_model_step: Option<usize>,
}

/// Simulate `setup` with `base` changed by `pert`, and record it through the chain.
pub fn record(base: &Material, setup: &Setup, pert: &Perturbation, rec: &Recording) -> Traces {
    sample(&simulate(base, setup, pert, rec), pert, rec)
}

/// The drop with `base` changed by `pert`'s model terms, through the galvanometers.
pub fn simulate(base: &Material, setup: &Setup, pert: &Perturbation, rec: &Recording) -> Channels {
    simulate_while(base, setup, pert, rec, usize::MAX, |_| false)
}

/// [`simulate`], asking `done` with the channels so far after every `check_steps` steps whether
/// the run can stop there.
pub fn simulate_while(
    base: &Material,
    setup: &Setup,
    pert: &Perturbation,
    rec: &Recording,
    check_steps: usize,
    mut done: impl FnMut(&Channels) -> bool,
) -> Channels {
    let material = pert.material(base);
    let model = Model::new(
        material,
        Sample {
            length: setup.sample_length_ft,
            width: setup.width_in,
        },
        Options {
            rupture_strain: None,
            temperature_degf: setup.temperature_degf,
        },
    );
    let drop = DropTest {
        rail_friction: pert.rail_friction,
        ..setup.drop
    };
    let cfg = RunConfig {
        duration: rec.duration_s,
        dt: rec.dt,
        every: 1,
        ..Default::default()
    };
    // the galvanometers follow the run as it goes: only their readings are kept
    let steps = rec.steps() + 1;
    let mut ch = Channels {
        time_s: Vec::with_capacity(steps),
        load_lbf: Vec::with_capacity(steps),
        displacement_ft: Vec::with_capacity(steps),
        left_model_step: None,
    };
    let mut gauges: Option<(Galvanometer, Galvanometer)> = None;
    let lo = model.sample().length;
    droptest::integrate_while(&model, &drop, &cfg, |i, t, y, e| {
        let (load_lbf, displacement_ft) = (e.ftr, y[1] - lo);
        let (load, disp) = match &mut gauges {
            Some((gl, gd)) => (gl.feed(load_lbf), gd.feed(displacement_ft)),
            None => {
                let at_rest = |u, hz| Galvanometer::at_rest(u, rec.dt, hz, GALVANOMETER_DAMPING);
                gauges = Some((
                    at_rest(load_lbf, LOAD_CHANNEL_HZ),
                    at_rest(displacement_ft, DISPLACEMENT_CHANNEL_HZ),
                ));
                (load_lbf, displacement_ft)
            }
        };
        ch.time_s.push(t);
        ch.load_lbf.push(load);
        ch.displacement_ft.push(disp);
        if ch.left_model_step.is_none() && e.warnings.outside_model() {
            ch.left_model_step = Some(i);
        }
        (i + 1) % check_steps != 0 || !done(&ch)
    });
    ch
}

impl Recording {
    /// Integration steps of the whole run (as `droptest::integrate` counts them).
    pub fn steps(&self) -> usize {
        (self.duration_s / self.dt).round() as usize
    }

    /// Integration steps per recorded sample.
    pub fn steps_per_sample(&self) -> usize {
        ((self.sample_dt / self.dt).round() as usize).max(1)
    }

    /// The sampling interval of the whole record as [`features::interval`] reads it from the
    /// record's ends, known before the run (the times are `i * dt`, as `droptest::integrate`
    /// counts them).
    ///
    /// [`features::interval`]: crate::diagnose::features::interval
    pub fn whole_interval(&self) -> f64 {
        let steps = self.steps();
        let every = self.steps_per_sample();
        let last = steps / every;
        (last * every) as f64 * self.dt / last as f64
    }
}

/// How many of the samples that [`sample`] takes from `ch` (a run's first steps) the run's
/// later steps cannot change: the displacement delay reads ahead when `pert` advances it.
pub fn settled_samples(ch: &Channels, pert: &Perturbation, rec: &Recording) -> usize {
    let every = rec.steps_per_sample();
    if ch.time_s.len() > rec.steps() {
        return ch.time_s.len().div_ceil(every); // the whole run: no later steps
    }
    let ahead = if pert.channel_lag_s < 0.0 {
        (-pert.channel_lag_s / rec.dt).ceil() as usize + 2
    } else {
        0
    };
    match ch.time_s.len().checked_sub(1 + ahead) {
        Some(last) => last / every + 1,
        None => 0,
    }
}

/// The channels through `pert`'s chain terms (displacement delay, gains), sampled like the data.
pub fn sample(ch: &Channels, pert: &Perturbation, rec: &Recording) -> Traces {
    let lagged;
    let disp = if pert.channel_lag_s != 0.0 {
        lagged = delayed(&ch.displacement_ft, rec.dt, pert.channel_lag_s);
        &lagged
    } else {
        &ch.displacement_ft
    };
    let every = rec.steps_per_sample();
    let mut out = Traces::default();
    for k in (0..ch.time_s.len()).step_by(every) {
        out.time_s.push(ch.time_s[k]);
        out.load_lbf.push(ch.load_lbf[k] * (1.0 + pert.load_gain));
        out.displacement_ft.push(disp[k] * (1.0 + pert.displacement_gain));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where a recording says the run left the model is where a drop test's warning log says
    /// it first did (`WarningLog::outside_model`: the strain-rate limit or the spline's range),
    /// to the step: the builder's agreement reads the one for the other. Drops from 1 to 12 ft:
    /// some stay inside the model, some leave it.
    #[test]
    fn the_step_that_left_the_model_is_the_drop_tests() {
        let base = Material::builtin("cord").unwrap();
        let mut seen = [false; 2];
        for h in [1.0, 2.86, 6.0, 12.0] {
            let setup = Setup {
                sample_length_ft: 3.28,
                width_in: 1.0,
                temperature_degf: None,
                drop: DropTest::free_drop(0.274, h),
            };
            let rec = Recording {
                duration_s: 0.3,
                dt: 1e-5,
                sample_dt: 1e-3,
            };
            let ch = simulate(&base, &setup, &Perturbation::default(), &rec);
            let model = Model::new(
                base.clone(),
                Sample {
                    length: 3.28,
                    width: 1.0,
                },
                Options::default(),
            );
            let cfg = RunConfig {
                duration: rec.duration_s,
                dt: rec.dt,
                every: 1000,
                ..Default::default()
            };
            let log = droptest::run(&model, &setup.drop, &cfg).warnings;
            let first = [log.strain_rate_first_s, log.spline_first_s]
                .into_iter()
                .flatten()
                .reduce(f64::min);
            // the run's times are `i * dt`, as `droptest::integrate` counts them
            let at = ch.left_model_step.map(|i| i as f64 * rec.dt);
            assert_eq!(at, first, "{h} ft: step {:?}", ch.left_model_step);
            assert_eq!(at.is_some(), log.outside_model());
            seen[log.outside_model() as usize] = true;
        }
        assert!(seen[0] && seen[1], "drops inside and outside the model: {seen:?}");
    }

    /// The samples a run's first steps settle are those of the whole run, bit for bit, with the
    /// displacement delayed, advanced (it reads ahead: fewer settle) or neither; the whole run
    /// settles all of its samples.
    #[test]
    fn settled_samples_are_the_whole_runs() {
        let base = Material::builtin("cord").unwrap();
        let setup = Setup {
            sample_length_ft: 3.28,
            width_in: 1.0,
            temperature_degf: None,
            drop: DropTest::free_drop(0.274, 2.86),
        };
        let rec = Recording {
            duration_s: 0.5,
            dt: 4e-5,
            sample_dt: 1e-3,
        };
        let whole = simulate(&base, &setup, &Perturbation::default(), &rec);
        let first = |steps: usize| Channels {
            time_s: whole.time_s[..steps].to_vec(),
            load_lbf: whole.load_lbf[..steps].to_vec(),
            displacement_ft: whole.displacement_ft[..steps].to_vec(),
            left_model_step: None,
        };
        let mut settled_by_lag = Vec::new();
        for lag in [0.0, 0.003, -0.003] {
            let pert = Perturbation {
                channel_lag_s: lag,
                displacement_gain: 0.01,
                ..Perturbation::default()
            };
            let all = sample(&whole, &pert, &rec);
            assert_eq!(settled_samples(&whole, &pert, &rec), all.time_s.len());
            for steps in [1000, 2501, 7000] {
                let part = first(steps);
                let n = settled_samples(&part, &pert, &rec);
                let cut = sample(&part, &pert, &rec);
                let bits = |v: &[f64]| v[..n].iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&cut.displacement_ft),
                    bits(&all.displacement_ft),
                    "lag {lag}, {steps} steps"
                );
                assert_eq!(bits(&cut.load_lbf), bits(&all.load_lbf));
                assert_eq!(bits(&cut.time_s), bits(&all.time_s));
                if steps == 2501 {
                    settled_by_lag.push(n);
                }
            }
        }
        // 2501 steps of 40 us hold 101 samples; an advance of 3 ms settles 3 or 4 fewer
        assert_eq!(&settled_by_lag[..2], &[101, 101]);
        assert!((96..=98).contains(&settled_by_lag[2]), "{settled_by_lag:?}");
    }
}
