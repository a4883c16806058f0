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
/// Each comes with the index at which it was confirmed (the record's end: never, `usize::MAX`).
fn cycle_bounds(xs: &[f64]) -> Vec<(usize, usize)> {
    let n = xs.len();
    let range = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - xs.iter().cloned().fold(f64::INFINITY, f64::min);
    let hyst = 0.02 * range.max(1e-12);
    let mut bounds = vec![(0usize, 0usize)];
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
            bounds.push((ext_i, i));
            going_up = true;
            ext_i = i;
        }
    }
    bounds.push((n - 1, usize::MAX));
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

/// The cycles whose features are read: the first three real ones.
const CYCLES_READ: usize = 3;

/// The record is read in prefixes of whole chunks of this length, s (see [`horizon`]).
pub const HORIZON_CHUNK_S: f64 = 0.1;

/// The features read a record only up to its horizon: the shortest prefix of whole chunks
/// ([`HORIZON_CHUNK_S`]) in which the third real cycle has ended, its end confirmed far enough
/// from the prefix's end for the smoothing not to reach past it; the whole record if it has no
/// such prefix. Nothing after the third cycle enters a feature but through the record's range
/// and largest load, which the first cycles set, so a simulation can stop at the horizon
/// (`cases`): the drops of docs/performance.md reach theirs at 0.6 to 2.4 s of 3 s.
/// `dt` is the whole record's sampling interval; `from` the first chunk count to try.
pub fn horizon(tr: &Traces, lo: f64, dt: f64, from: usize) -> Option<usize> {
    let chunk = horizon_chunk(dt);
    let n = tr.time_s.len();
    (from.max(1)..=n / chunk)
        .map(|j| j * chunk)
        .find(|&m| read(tr, m, lo, dt).1)
}

/// Samples per chunk of [`horizon`] in a record sampled at `dt`.
pub fn horizon_chunk(dt: f64) -> usize {
    ((HORIZON_CHUNK_S / dt).round() as usize).max(1)
}

/// The sampling interval of a record, from its ends (what [`extract`] uses).
pub fn interval(time_s: &[f64]) -> f64 {
    let n = time_s.len();
    (time_s[n - 1] - time_s[0]) / (n - 1) as f64
}

/// Extract the features of a record of a sample of length `lo` ft, up to its [`horizon`].
pub fn extract(tr: &Traces, lo: f64) -> Features {
    let n = tr.time_s.len();
    if n < 10 {
        return Features::of_drop([None; DROP_SLOTS], Vec::new());
    }
    extract_at(tr, lo, interval(&tr.time_s))
}

/// [`extract`] of a record sampled at `dt` (the whole record's interval: a record cut at its
/// horizon has it from the run it was cut from).
pub fn extract_at(tr: &Traces, lo: f64, dt: f64) -> Features {
    let n = horizon(tr, lo, dt, 1).unwrap_or(tr.time_s.len());
    read(tr, n, lo, dt).0
}

/// The features of the first `n` samples of `tr`, and whether their third real cycle ended
/// where the rest of the record cannot move it (the horizon's test).
fn read(tr: &Traces, n: usize, lo: f64, dt: f64) -> (Features, bool) {
    let mut values = [None; DROP_SLOTS];
    if n < 10 {
        return (Features::of_drop(values, Vec::new()), false);
    }
    let k = ((0.005 / dt).round() as usize).max(1); // 5 ms half-window
    let xs = smooth(&tr.displacement_ft[..n], k);
    let ls = smooth(&tr.load_lbf[..n], k.div_ceil(2));
    let peak_all = ls.iter().cloned().fold(0.0, f64::max).max(1e-12);
    let low = 0.05 * peak_all;
    let mut cycles = Vec::new();
    let mut settled = false;
    for w in cycle_bounds(&xs).windows(2) {
        let ((a, _), (b, confirmed)) = (w[0], w[1]);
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
        if cycles.len() == CYCLES_READ {
            // the smoothed samples up to the confirmation read the record up to k beyond it
            settled = confirmed.saturating_add(k) < n;
            break;
        }
    }
    for (c, cyc) in cycles.iter().enumerate() {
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
    (Features::of_drop(values, cycles), settled)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A drop-like record sampled at 1 ms for 3 s: load pulses (half sines) that stretch the line,
    /// each followed by a free flight above the start, all shrinking geometrically.
    fn bouncing() -> Traces {
        let mut tr = Traces::default();
        let (mut t0, mut j) = (0.0, 0);
        for k in 0..3001 {
            let t = k as f64 * 1e-3;
            let (width, flight) = (0.05, 0.3 * 0.7f64.powi(j));
            if t > t0 + width + flight {
                t0 += width + flight;
                j += 1;
            }
            let (pulse, flight) = (0.05, 0.3 * 0.7f64.powi(j));
            let s = t - t0;
            let shrink = 0.6f64.powi(j);
            let (load, x) = if s < pulse {
                let u = (std::f64::consts::PI * s / pulse).sin();
                (100.0 * shrink * u, 0.2 * shrink * u)
            } else {
                let u = (s - pulse) / flight;
                (0.0, -0.4 * shrink * u * (1.0 - u))
            };
            tr.time_s.push(t);
            tr.load_lbf.push(load);
            tr.displacement_ft.push(x);
        }
        tr
    }

    #[test]
    fn the_features_stop_at_the_horizon() {
        let tr = bouncing();
        let dt = interval(&tr.time_s);
        let n = horizon(&tr, 3.0, dt, 1).expect("three cycles end inside the record");
        // the third pulse ends at about 0.15 + 0.3 + 0.21 s; its top is confirmed a little later
        assert!(n < tr.time_s.len() / 2, "horizon at {n} samples");
        let f = extract(&tr, 3.0);
        assert_eq!(f.cycles.len(), CYCLES_READ);
        assert!(f.values.iter().all(Option::is_some), "{:?}", f.values);
        // what follows the horizon does not move a feature, as long as it stays inside the range
        let mut later = tr.clone();
        for k in n..later.time_s.len() {
            later.load_lbf[k] = 50.0 * (k as f64).sin().abs();
            later.displacement_ft[k] = 0.05 * (k as f64 * 0.01).sin();
        }
        let g = extract(&later, 3.0);
        let bits = |f: &Features| f.values.iter().map(|v| v.map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&f), bits(&g));
        // and it is the whole record's reading where the first cycles hold its extremes
        assert_eq!(bits(&f), bits(&read(&tr, tr.time_s.len(), 3.0, dt).0));
        // a record that ends before its third cycle does is read whole
        let mut short = tr.clone();
        for v in [&mut short.time_s, &mut short.load_lbf, &mut short.displacement_ft] {
            v.truncate(500);
        }
        assert_eq!(horizon(&short, 3.0, interval(&short.time_s), 1), None);
        assert_eq!(extract(&short, 3.0).cycles.len(), 2);
    }
}
