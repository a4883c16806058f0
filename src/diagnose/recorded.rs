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
}

/// Simulate `setup` with `base` changed by `pert`, and record it through the chain.
pub fn record(base: &Material, setup: &Setup, pert: &Perturbation, rec: &Recording) -> Traces {
    sample(&simulate(base, setup, pert, rec), pert, rec)
}

/// The drop with `base` changed by `pert`'s model terms, through the galvanometers.
pub fn simulate(base: &Material, setup: &Setup, pert: &Perturbation, rec: &Recording) -> Channels {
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
    let steps = (rec.duration_s / rec.dt).round() as usize + 1;
    let mut ch = Channels {
        time_s: Vec::with_capacity(steps),
        load_lbf: Vec::with_capacity(steps),
        displacement_ft: Vec::with_capacity(steps),
    };
    let mut gauges: Option<(Galvanometer, Galvanometer)> = None;
    let lo = model.sample.length;
    droptest::integrate(&model, &drop, &cfg, |_, t, y, e| {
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
    });
    ch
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
    let every = ((rec.sample_dt / rec.dt).round() as usize).max(1);
    let mut out = Traces::default();
    for k in (0..ch.time_s.len()).step_by(every) {
        out.time_s.push(ch.time_s[k]);
        out.load_lbf.push(ch.load_lbf[k] * (1.0 + pert.load_gain));
        out.displacement_ft.push(disp[k] * (1.0 + pert.displacement_gain));
    }
    out
}
