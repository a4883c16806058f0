//! Features of a drop-test record, computed identically on data and on recorded simulations:
//! per cycle the peak load and strain, pulse width, free-flight time, plastic strain at unload,
//! the first loop's energy, the second cycle's reload slope, and the periods.

use crate::diagnose::recorded::Traces;
use crate::diagnose::slowtest;
use serde::{Serialize, Serializer};

/// Slots of a drop's feature vector.
pub const DROP_SLOTS: usize = 16;

/// Names of the feature slots, in order.
pub const NAMES: [&str; DROP_SLOTS] = [
    "log peak load 1",
    "log peak load 2",
    "log peak load 3",
    "log peak strain 1",
    "log peak strain 2",
    "log peak strain 3",
    "log pulse width 1",
    "log pulse width 2",
    "free flight 1 (s)",
    "free flight 2 (s)",
    "plastic strain 1",
    "plastic strain 2",
    "loop energy ratio 1",
    "log reload slope 2",
    "period 1-2 (s)",
    "period 2-3 (s)",
];

/// Typical measurement scatter of each feature (its unit): residuals are divided by these.
pub const SCALES: [f64; DROP_SLOTS] = [
    0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.02, 0.02, 0.005, 0.005, 0.002, 0.002, 0.02, 0.03, 0.003, 0.003,
];

/// How a per-test load gain and displacement gain (as log factors) move each feature.
pub fn nuisance_design(f: &Features) -> [[f64; 2]; DROP_SLOTS] {
    let z1 = f.values[10].unwrap_or(0.0);
    let z2 = f.values[11].unwrap_or(0.0);
    [
        [1.0, 0.0],
        [1.0, 0.0],
        [1.0, 0.0],
        [0.0, 1.0],
        [0.0, 1.0],
        [0.0, 1.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, z1],
        [0.0, z2],
        [0.0, 0.0],
        [1.0, -1.0],
        [0.0, 0.0],
        [0.0, 0.0],
    ]
}

/// One cycle found in a record.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CycleFeatures {
    pub start_s: f64,
    pub end_s: f64,
    pub peak_load_lbf: f64,
    pub peak_load_time_s: f64,
    pub peak_strain: f64,
    pub pulse_width_s: f64,
    pub free_flight_s: f64,
    pub plastic_strain: f64,
}

/// What a feature vector was taken from: each kind has its own slots, scales and nuisance design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FeatureKind {
    /// A drop (or its peaks): the slots of `NAMES`.
    #[default]
    Drop,
    /// A static pull: `slowtest::STATIC_NAMES`.
    Static,
    /// A creep test: `slowtest::CREEP_NAMES`.
    Creep,
}

impl FeatureKind {
    /// How many slots a feature vector of this kind has.
    pub fn slots(self) -> usize {
        self.names().len()
    }

    pub fn names(self) -> &'static [&'static str] {
        match self {
            FeatureKind::Drop => &NAMES,
            FeatureKind::Static => &slowtest::STATIC_NAMES,
            FeatureKind::Creep => &slowtest::CREEP_NAMES,
        }
    }

    pub fn scales(self) -> &'static [f64] {
        match self {
            FeatureKind::Drop => &SCALES,
            FeatureKind::Static => &slowtest::STATIC_SCALES,
            FeatureKind::Creep => &slowtest::CREEP_SCALES,
        }
    }

    /// Per slot, how a per-test log load gain and log displacement gain move it.
    pub fn design(self, f: &Features) -> Vec<[f64; 2]> {
        match self {
            FeatureKind::Drop => nuisance_design(f).to_vec(),
            FeatureKind::Static => slowtest::static_design(&f.values).to_vec(),
            FeatureKind::Creep => slowtest::creep_design(&f.values).to_vec(),
        }
    }
}

/// A feature vector: as many slots as its kind has (`kind.slots()`).
#[derive(Debug, Clone, Serialize)]
pub struct Features {
    pub kind: FeatureKind,
    pub values: Vec<Option<f64>>,
    pub cycles: Vec<CycleFeatures>,
}

impl Features {
    pub fn of_drop(values: [Option<f64>; DROP_SLOTS], cycles: Vec<CycleFeatures>) -> Features {
        Features {
            kind: FeatureKind::Drop,
            values: values.to_vec(),
            cycles,
        }
    }

    pub fn of_static(values: [Option<f64>; slowtest::STATIC_SLOTS]) -> Features {
        Features {
            kind: FeatureKind::Static,
            values: values.to_vec(),
            cycles: Vec::new(),
        }
    }

    pub fn of_creep(values: [Option<f64>; slowtest::CREEP_SLOTS]) -> Features {
        Features {
            kind: FeatureKind::Creep,
            values: values.to_vec(),
            cycles: Vec::new(),
        }
    }
}

/// Feature vectors and their names are written to JSON with this many entries, the drop's
/// (the most of any kind): a shorter kind's are padded with `"(unused)"` names and null values.
pub const SERIALIZED_SLOTS: usize = DROP_SLOTS;

fn padded<T: Serialize, S: Serializer>(v: &[T], fill: T, s: S) -> Result<S::Ok, S::Error> {
    let pad = SERIALIZED_SLOTS.saturating_sub(v.len());
    s.collect_seq(v.iter().chain(std::iter::repeat_n(&fill, pad)))
}

/// Serialize slot names padded to SERIALIZED_SLOTS.
pub fn serialize_names<S: Serializer>(names: &[&'static str], s: S) -> Result<S::Ok, S::Error> {
    padded(names, "(unused)", s)
}

/// Serialize slot values padded to SERIALIZED_SLOTS.
pub fn serialize_values<S: Serializer>(values: &[Option<f64>], s: S) -> Result<S::Ok, S::Error> {
    padded(values, None, s)
}

/// Centered moving average of width 2k+1 (ends shortened).
fn smooth(x: &[f64], k: usize) -> Vec<f64> {
    let n = x.len();
    let mut c = vec![0.0; n + 1];
    for i in 0..n {
        c[i + 1] = c[i] + x[i];
    }
    (0..n)
        .map(|i| {
            let a = i.saturating_sub(k);
            let b = (i + k + 1).min(n);
            (c[b] - c[a]) / (b - a) as f64
        })
        .collect()
}

/// Cycle boundaries: displacement minima (the tops of the motion) between maxima, found on
/// the smoothed displacement `xs` with a hysteresis of 2 % of its range; the record's ends too.
fn cycle_bounds(xs: &[f64]) -> Vec<usize> {
    let n = xs.len();
    let range = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let hyst = 0.02 * range.max(1e-12);
    let mut bounds = vec![0usize];
    let (mut going_up, mut ext_i) = (true, 0usize);
    for i in 1..n {
        if going_up {
            if xs[i] > xs[ext_i] {
                ext_i = i;
            } else if xs[ext_i] - xs[i] > hyst {
                going_up = false;
                ext_i = i;
            }
        } else if xs[i] < xs[ext_i] {
            ext_i = i;
        } else if xs[i] - xs[ext_i] > hyst {
            bounds.push(ext_i);
            going_up = true;
            ext_i = i;
        }
    }
    bounds.push(n - 1);
    bounds
}

/// The energy of a load `ls` over a displacement `xs`, by the trapezoid rule.
fn loop_energy(ls: &[f64], xs: &[f64]) -> f64 {
    let mut e = 0.0;
    for i in 0..ls.len() - 1 {
        e += 0.5 * (ls[i] + ls[i + 1]) * (xs[i + 1] - xs[i]);
    }
    e
}

/// The log slope of load over displacement between 20 % and 60 % of the peak load `pl`, on the
/// rise of a cycle (`ls`, `xs` from its start to its peak).
fn log_reload_slope(ls: &[f64], xs: &[f64], pl: f64) -> Option<f64> {
    let lo20 = (0..ls.len()).find(|&i| ls[i] > 0.2 * pl);
    let hi60 = (0..ls.len()).find(|&i| ls[i] > 0.6 * pl);
    let (Some(i), Some(j)) = (lo20, hi60) else {
        return None;
    };
    let dx = xs[j] - xs[i];
    (dx > 0.0 && j > i).then(|| ((ls[j] - ls[i]) / dx).ln())
}

/// Extract the features of a record of a sample of length `lo` ft.
pub fn extract(tr: &Traces, lo: f64) -> Features {
    let n = tr.time_s.len();
    let mut values = [None; DROP_SLOTS];
    if n < 10 {
        return Features::of_drop(values, Vec::new());
    }
    let dt = (tr.time_s[n - 1] - tr.time_s[0]) / (n - 1) as f64;
    let k = ((0.005 / dt).round() as usize).max(1); // 5 ms half-window
    let xs = smooth(&tr.displacement_ft, k);
    let ls = smooth(&tr.load_lbf, k.div_ceil(2));
    let peak_all = ls.iter().cloned().fold(0.0, f64::max).max(1e-12);
    let low = 0.05 * peak_all;
    let mut cycles = Vec::new();
    for w in cycle_bounds(&xs[..n]).windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a + 2 {
            continue;
        }
        let (mut ip, mut pl) = (a, f64::NEG_INFINITY);
        let mut ps = f64::NEG_INFINITY;
        for i in a..=b {
            if ls[i] > pl {
                pl = ls[i];
                ip = i;
            }
            ps = ps.max(xs[i] / lo);
        }
        if pl < 2.0 * low {
            continue; // no real loading in this stretch
        }
        let half = 0.5 * pl;
        let width = (a..=b).filter(|&i| ls[i] > half).count() as f64 * dt;
        let flight = (ip..=b).filter(|&i| ls[i] < low).count() as f64 * dt;
        let unload = (ip..=b)
            .find(|&i| ls[i] < 0.05 * pl)
            .unwrap_or_else(|| (ip..=b).min_by(|&i, &j| ls[i].total_cmp(&ls[j])).unwrap_or(ip));
        cycles.push(CycleFeatures {
            start_s: tr.time_s[a],
            end_s: tr.time_s[b],
            peak_load_lbf: pl,
            peak_load_time_s: tr.time_s[ip],
            peak_strain: ps,
            pulse_width_s: width,
            free_flight_s: flight,
            plastic_strain: xs[unload] / lo,
        });
        // loop energy and reload slope need the cycle's samples
        if cycles.len() == 1 {
            values[12] = Some(loop_energy(&ls[a..=b], &xs[a..=b]) / (pl * (ps * lo).max(1e-12)));
        }
        if cycles.len() == 2 {
            values[13] = log_reload_slope(&ls[a..=ip], &xs[a..=ip], pl);
        }
    }
    for (c, cyc) in cycles.iter().take(3).enumerate() {
        values[c] = Some(cyc.peak_load_lbf.ln());
        values[3 + c] = (cyc.peak_strain > 0.0).then(|| cyc.peak_strain.ln());
        if c < 2 {
            values[6 + c] = (cyc.pulse_width_s > 0.0).then(|| cyc.pulse_width_s.ln());
            values[8 + c] = Some(cyc.free_flight_s);
            values[10 + c] = Some(cyc.plastic_strain);
        }
    }
    if cycles.len() >= 2 {
        values[14] = Some(cycles[1].peak_load_time_s - cycles[0].peak_load_time_s);
    }
    if cycles.len() >= 3 {
        values[15] = Some(cycles[2].peak_load_time_s - cycles[1].peak_load_time_s);
    }
    Features::of_drop(values, cycles)
}
