//! Slow tests (static pulls and creep tests) for the diagnosis: the runs of [`crate::sim::slow`]
//! under a [`Perturbation`], through the slow tests' measurement chain (channel gains), and their features.

use crate::core::material::Material;
use crate::core::model::{Model, Options, Sample};
use crate::diagnose::catalog::Perturbation;
use crate::diagnose::recorded::Traces;
use crate::sim::slow::{CreepSetup, RUNAWAY_STRAIN, StaticSetup, run_creep, run_static};

fn model_for(base: &Material, pert: &Perturbation, length: f64, width: f64, temperature: Option<f64>) -> Model {
    Model::new(
        pert.material(base),
        Sample { length, width },
        Options {
            rupture_strain: None,
            temperature_degf: temperature,
        },
    )
}

fn every(dt: f64, sample_dt: f64) -> usize {
    ((sample_dt / dt).round() as usize).max(1)
}

/// Time s, total load lbf and crosshead displacement ft of a static pull of `base` changed by
/// `pert`, sampled every `sample_dt` (a multiple of `dt`); the load and displacement channels are
/// multiplied by `1 + pert.load_gain` and `1 + pert.displacement_gain`. The record ends at
/// `duration_s`, or earlier at rupture (the opt-in rupture term) or where the loading strain leaves
/// the loading spline (the last step before is kept).
pub fn simulate_static(base: &Material, s: &StaticSetup, pert: &Perturbation, dt: f64, sample_dt: f64) -> Traces {
    let model = model_for(base, pert, s.sample_length_ft, s.width_in, s.temperature_degf);
    let run = run_static(&model, s, dt);
    let mut out = Traces::default();
    for p in run.iter().step_by(every(dt, sample_dt)) {
        out.time_s.push(p.t);
        out.load_lbf.push(p.load_lbf * (1.0 + pert.load_gain));
        out.displacement_ft
            .push(p.displacement_ft * (1.0 + pert.displacement_gain));
    }
    out
}

/// Time s and strain of a creep test of `base` changed by `pert`, sampled every `sample_dt` (a
/// multiple of `dt`); the strain channel is multiplied by `1 + pert.displacement_gain`. The load
/// is the true load (a load-channel gain does not change it: the hanging weight is known). The
/// record ends at `duration_s`, or when the sample breaks (see [`RUNAWAY_STRAIN`]).
pub fn simulate_creep(
    base: &Material,
    s: &CreepSetup,
    pert: &Perturbation,
    dt: f64,
    sample_dt: f64,
) -> (Vec<f64>, Vec<f64>) {
    let model = model_for(base, pert, s.sample_length_ft, s.width_in, s.temperature_degf);
    let run = run_creep(&model, s, dt);
    run.iter()
        .step_by(every(dt, sample_dt))
        .map(|p| (p.t, p.strain * (1.0 + pert.displacement_gain)))
        .unzip()
}

/// Slots of a static pull's feature vector.
pub const STATIC_SLOTS: usize = 12;
/// Slots of a creep test's feature vector.
pub const CREEP_SLOTS: usize = 15;

/// Names of the static-pull feature slots, in order.
pub const STATIC_NAMES: [&str; STATIC_SLOTS] = [
    "log load at 10 % of final strain",
    "log load at 20 % of final strain",
    "log load at 30 % of final strain",
    "log load at 40 % of final strain",
    "log load at 50 % of final strain",
    "log load at 60 % of final strain",
    "log load at 70 % of final strain",
    "log load at 80 % of final strain",
    "log load at 90 % of final strain",
    "log load at final strain",
    "log final strain",
    "log crosshead rate / prescribed rate",
];

/// Typical scatter of each static feature in its unit. Reasoning: the load reading scatters by
/// about 0.5 % of the load link's full scale (synth's drop-test chain) and is averaged over a
/// window of 5 % of the record (local linear fit, tens of samples but strongly correlated noise),
/// and the replicates differ in sample length by about 1 %: 0.01 on a log load near the top of
/// the pull. Early in the pull the load is a few per cent of full scale, so the same absolute
/// scatter is a larger log: 0.05 at 10 %, 0.03 at 20 %, 0.02 at 30 %. The final strain is known
/// to the sampling interval unless the sample broke, where the rupture strain scatters: 0.02.
/// The crosshead-rate slot is a regression slope over the whole record: 0.005.
pub const STATIC_SCALES: [f64; STATIC_SLOTS] =
    [0.05, 0.03, 0.02, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.02, 0.005];

/// Names of the creep feature slots, in order.
pub const CREEP_NAMES: [&str; CREEP_SLOTS] = [
    "log strain at 0.05 s",
    "log strain at 0.1 s",
    "log strain at 0.2 s",
    "log strain at 0.5 s",
    "log strain at 1 s",
    "log strain at 2 s",
    "log strain at 5 s",
    "log strain at 10 s",
    "log strain at 15 s",
    "log strain at 20 s",
    "log creep increment 0.05-1 s",
    "log creep increment 0.05-5 s",
    "log creep increment 0.05-10 s",
    "log creep increment 0.05-20 s",
    "log record length (s)",
];

/// Typical scatter of each creep feature in its unit. Reasoning: a strain reading scatters by a
/// few 1e-4 to 1e-3 (an extensometer, or an LVDT at 0.5 % of +-10 in on a 20 in sample, averaged
/// over a window of +-5 % of the time) and replicate samples differ by about 1 % in strain: 0.01
/// on a log strain of 0.1-0.3. An increment is a difference of two such readings of a quantity
/// 2-10 times smaller than the strain, so its log scatters more: 0.05 at 1 s (increment about
/// 0.02), 0.03 from 5 s on (0.04-0.1). The record length matters only when the sample breaks, and
/// the time to rupture of replicates scatters: 0.02 (an unbroken record has the same length in data
/// and model).
pub const CREEP_SCALES: [f64; CREEP_SLOTS] = [
    0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.05, 0.03, 0.03, 0.03, 0.02,
];

const CREEP_TIMES: [f64; 10] = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0];
/// Where `CREEP_TIMES` holds the increments' ends (1, 5, 10, 20 s).
const INCREMENT_AT: [usize; 4] = [4, 6, 7, 9];

/// The least-squares line through the samples within `half` of `t0` (among the first `n`),
/// evaluated at `t0`; linear interpolation when the window holds fewer than two samples. `None`
/// outside the record.
fn local_linear(time: &[f64], y: &[f64], n: usize, t0: f64, half: f64) -> Option<f64> {
    let n = n.min(time.len()).min(y.len());
    if n < 2 {
        return None;
    }
    let eps = 1e-9 * t0.abs().max(time[n - 1].abs()) + 1e-12;
    if t0 < time[0] - eps || t0 > time[n - 1] + eps {
        return None;
    }
    let (mut s0, mut s1, mut s2, mut sy, mut sty) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let lo = time[..n].partition_point(|&t| t < t0 - half);
    let hi = time[..n].partition_point(|&t| t <= t0 + half);
    for i in lo..hi {
        let d = time[i] - t0;
        s0 += 1.0;
        s1 += d;
        s2 += d * d;
        sy += y[i];
        sty += d * y[i];
    }
    let det = s0 * s2 - s1 * s1;
    if hi >= lo + 2 && det > 1e-12 * s0 * s2.max(f64::MIN_POSITIVE) {
        // value at d = 0 of the fitted line
        return Some((s2 * sy - s1 * sty) / det);
    }
    let j = time[..n].partition_point(|&t| t <= t0).clamp(1, n - 1);
    let (ta, tb) = (time[j - 1], time[j]);
    let w = if tb > ta {
        ((t0 - ta) / (tb - ta)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Some((1.0 - w) * y[j - 1] + w * y[j])
}

fn ln_pos(x: Option<f64>) -> Option<f64> {
    x.filter(|&v| v > 0.0 && v.is_finite()).map(f64::ln)
}

/// Features of a static pull of a sample of `sample_length_ft` at `strain_rate`: the strain axis
/// is the prescribed `strain_rate * time` (the machine's speed), not the displacement channel, so
/// that a displacement-channel gain moves only the crosshead-rate slot. The record's end is its
/// last sample with at least half the peak load (a trace that goes on after the sample broke is
/// cut there); the loads are local linear fits over +-2.5 % of the end time.
pub fn static_features(
    time_s: &[f64],
    load_lbf: &[f64],
    displacement_ft: &[f64],
    sample_length_ft: f64,
    strain_rate: f64,
) -> [Option<f64>; STATIC_SLOTS] {
    let mut v = [None; STATIC_SLOTS];
    let n = time_s.len().min(load_lbf.len()).min(displacement_ft.len());
    if n < 3 || !(sample_length_ft > 0.0 && strain_rate > 0.0) {
        return v;
    }
    let peak = load_lbf[..n].iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if peak.is_nan() || peak <= 0.0 {
        return v;
    }
    let end = (0..n).rev().find(|&i| load_lbf[i] >= 0.5 * peak).unwrap_or(n - 1);
    let t_end = time_s[end];
    if t_end.is_nan() || t_end <= 0.0 || end < 2 {
        return v;
    }
    let half = 0.025 * t_end;
    for k in 1..=10 {
        let t = t_end * k as f64 / 10.0;
        v[k - 1] = ln_pos(local_linear(time_s, load_lbf, end + 1, t, half));
    }
    v[10] = ln_pos(Some(strain_rate * t_end));
    // crosshead speed: least-squares slope of displacement against time up to the end
    let m = end + 1;
    let tm = time_s[..m].iter().sum::<f64>() / m as f64;
    let xm = displacement_ft[..m].iter().sum::<f64>() / m as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for i in 0..m {
        sxy += (time_s[i] - tm) * (displacement_ft[i] - xm);
        sxx += (time_s[i] - tm) * (time_s[i] - tm);
    }
    if sxx > 0.0 {
        v[11] = ln_pos(Some(sxy / sxx / (sample_length_ft * strain_rate)));
    }
    v
}

/// Features of a creep record (time from load application, strain): the log strain at the fixed
/// times of [`CREEP_NAMES`] within the record (local linear fits over +-5 % of each time), the log
/// creep increments `strain(t) - strain(0.05 s)` at 1, 5, 10 and 20 s where positive, and the log
/// length of the record; after the end of a broken record, the runaway strain.
pub fn creep_features(time_s: &[f64], strain: &[f64]) -> [Option<f64>; CREEP_SLOTS] {
    let mut v = [None; CREEP_SLOTS];
    let n = time_s.len().min(strain.len());
    if n < 3 {
        return v;
    }
    // After the end of a record that stopped short of the creep table's end (the sample broke),
    // the strain is taken as the runaway strain: a break is then a large residual in these
    // slots, not a slot left out (which would let a model that breaks too early drop the slots
    // it cannot match). An intact record of the same length in data and model fills both alike.
    let end = time_s[n - 1];
    let table_end = CREEP_TIMES[CREEP_TIMES.len() - 1];
    let at: Vec<Option<f64>> = CREEP_TIMES
        .iter()
        .map(|&t| {
            if t > end && end < table_end {
                Some(RUNAWAY_STRAIN)
            } else {
                local_linear(time_s, strain, n, t, 0.05 * t)
            }
        })
        .collect();
    for k in 0..10 {
        v[k] = ln_pos(at[k]);
    }
    for (j, &k) in INCREMENT_AT.iter().enumerate() {
        if let (Some(a), Some(b)) = (at[0], at[k]) {
            v[10 + j] = ln_pos(Some(b - a));
        }
    }
    v[14] = ln_pos(Some(time_s[n - 1]));
    v
}

/// How a per-test log load gain and log displacement gain move each static slot (`values`: a
/// static pull's features).
pub fn static_design(values: &[Option<f64>]) -> [[f64; 2]; STATIC_SLOTS] {
    let mut d = [[0.0; 2]; STATIC_SLOTS];
    for k in 0..10 {
        if values[k].is_some() {
            d[k] = [1.0, 0.0];
        }
    }
    if values[11].is_some() {
        d[11] = [0.0, 1.0];
    }
    d
}

/// How a per-test log load gain and log displacement gain move each creep slot: the strain channel
/// scales every strain and every increment (all slots but the last, the record length); the load
/// is the hanging weight's, not a reading.
pub fn creep_design(values: &[Option<f64>]) -> [[f64; 2]; CREEP_SLOTS] {
    let mut d = [[0.0; 2]; CREEP_SLOTS];
    for k in 0..CREEP_SLOTS - 1 {
        if values[k].is_some() {
            d[k] = [0.0, 1.0];
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::catalog::Candidate;
    use crate::sim::slow::CREEP_RAMP_S;

    fn cord() -> Material {
        Material::builtin("cord").unwrap()
    }

    fn creep_setup(load: f64) -> CreepSetup {
        CreepSetup {
            sample_length_ft: 1.67,
            width_in: 1.0,
            temperature_degf: None,
            load_lbf: load,
            duration_s: 20.0,
        }
    }

    fn pull(rate: f64, duration: f64) -> StaticSetup {
        StaticSetup {
            sample_length_ft: 1.67,
            width_in: 1.0,
            temperature_degf: None,
            strain_rate: rate,
            duration_s: duration,
        }
    }

    fn tertiary() -> Perturbation {
        let mut p = Perturbation::default();
        p.add(Candidate::TertiaryCreep, 20.0);
        p
    }

    /// FS(e) - EXO(1): the loading spline the model's first loading follows.
    fn spline(m: &Material, e: f64) -> f64 {
        m.loading.above_origin(e)
    }

    /// The creep table's rate `P(3)` at time under load `tf` and load `ft`, computed apart from
    /// the model: the built-in tables are zero at zero load, linear in load up to FC(2) and flat
    /// from there, linear in time between the TC, and zero after TC(6).
    fn table_rate(m: &Material, tf: f64, ft: f64) -> f64 {
        let c = &m.creep;
        assert!(c.rates[0].iter().all(|&r| r == 0.0) && c.rates[1] == c.rates[2]);
        let last = c.times.len() - 1;
        if ft <= 0.0 || tf > c.times[last] {
            return 0.0;
        }
        let j = (1..=last).find(|&j| tf <= c.times[j]).unwrap_or(last);
        let w = (tf - c.times[j - 1]) / (c.times[j] - c.times[j - 1]);
        let r = (1.0 - w) * c.rates[1][j - 1] + w * c.rates[1][j];
        r * (ft / c.loads[1]).min(1.0) * c.rate_factor * m.factors.kcr
    }

    /// Largest |a - b| / scale over the slots where both are present.
    fn moved(a: &[Option<f64>], b: &[Option<f64>], scales: &[f64]) -> (f64, usize) {
        let mut worst = (0.0, 0);
        for k in 0..scales.len() {
            if let (Some(x), Some(y)) = (a[k], b[k]) {
                let d = (x - y).abs() / scales[k];
                if d > worst.0 {
                    worst = (d, k);
                }
            }
        }
        worst
    }

    #[test]
    fn static_pull_follows_the_loading_spline_at_the_loading_strain() {
        // Creep off (KCR = 0): first loading is FS(EL) exactly, the same formulas up to the
        // rounding of x/LO - 1, so 1e-9 of the spline's top load is a generous bound.
        let mut m = cord();
        m.factors.kcr = 0.0;
        let tr = simulate_static(&m, &pull(0.01, 30.0), &Perturbation::default(), 1e-3, 1e-2);
        for strain in [0.05, 0.1, 0.15, 0.2] {
            let k = (strain / 0.01 / 1e-2_f64).round() as usize;
            let e = tr.displacement_ft[k] / 1.67;
            assert!((e - strain).abs() < 1e-12, "prescribed strain {e} vs {strain}");
            let want = spline(&m, strain);
            assert!(
                (tr.load_lbf[k] - want).abs() < 1e-9 * 251.0,
                "{strain}: {} vs {want}",
                tr.load_lbf[k]
            );
        }
        // The record ends where the loading strain leaves the spline (0.237515), one sample short.
        let last = *tr.time_s.last().unwrap() * 0.01;
        assert!(last < 0.237515 && last > 0.237515 - 2e-4, "last strain {last}");

        // Creep on: the load is FS(EL - EC), and EC is the table integrated under the pull's own
        // load. The independent integral is a trapezoid at dt = 1e-3 on a rate with kinks at the
        // table times (and a jump where the load first turns positive): its error is of order
        // dt * (rate jump) ~ 1e-4, a tenth of the 1e-3 strain that moves a log strain of 0.1 by
        // its feature scale; 3e-4 is the tolerance.
        let m = cord();
        let model = model_for(&m, &Perturbation::default(), 1.67, 1.0, None);
        let run = run_static(&model, &pull(0.01, 25.0), 1e-3);
        let (mut tf, mut ec) = (0.0, 0.0);
        let mut indep = vec![0.0; run.len()];
        for i in 1..run.len() {
            let dt = run[i].t - run[i - 1].t;
            let r0 = table_rate(&m, tf, run[i - 1].load_lbf);
            if run[i].load_lbf > 0.0 {
                tf += dt;
            }
            ec += 0.5 * dt * (r0 + table_rate(&m, tf, run[i].load_lbf));
            indep[i] = ec;
        }
        for strain in [0.05, 0.1, 0.15, 0.2] {
            let i = (strain / 0.01 / 1e-3_f64).round() as usize;
            let p = run[i];
            let want = spline(&m, p.strain - p.creep_strain);
            assert!(
                (p.load_lbf - want).abs() < 1e-9 * 251.0,
                "{strain}: {} vs {want}",
                p.load_lbf
            );
            assert!(
                (p.creep_strain - indep[i]).abs() < 3e-4,
                "{strain}: EC {} vs {}",
                p.creep_strain,
                indep[i]
            );
        }
        // and creep matters at 0.01/s: at 20 % strain the load is far below FS(0.2) = 130 lbf
        let p = run[(0.2 / 0.01 / 1e-3_f64).round() as usize];
        assert!(p.creep_strain > 0.03 && spline(&m, 0.2) - p.load_lbf > 40.0, "{p:?}");
    }

    #[test]
    fn creep_strain_rises_under_a_held_load_as_the_creep_table_says() {
        let m = cord();
        let s = creep_setup(200.0);
        let model = model_for(&m, &Perturbation::default(), 1.67, 1.0, None);
        let run = run_creep(&model, &s, 1e-3);
        assert!((run.last().unwrap().t - 20.0).abs() < 1e-9, "the record runs its 20 s");
        let mut worst = 0.0f64;
        for w in run.windows(2) {
            assert!(w[1].strain >= w[0].strain, "strain falls at {} s", w[1].t);
            if w[1].t > CREEP_RAMP_S {
                worst = worst.max((w[1].load_lbf / 200.0 - 1.0).abs());
            }
        }
        assert!(worst < 1e-3, "load held within {worst}");
        // Strictly rising while the table gives creep, by EC alone: ELO = EL - EC stays put.
        let (a, b) = (run[1000], run[19_000]);
        assert!(b.strain > a.strain + 0.05);
        assert!(((b.strain - b.creep_strain) - (a.strain - a.creep_strain)).abs() < 1e-6);
        // The creep strain is the table integrated from the first loaded step (at the flat part,
        // above FC(2) = 80 lbf, once the ramp passes 80 lbf after 4 ms): 0.116 at 20 s.
        let want = |t: f64| {
            let n = 20_000;
            let h = (t - 1e-3) / n as f64;
            (0..n)
                .map(|k| h * table_rate(&m, (k as f64 + 0.5) * h, 200.0))
                .sum::<f64>()
        };
        let (tr, strain) = simulate_creep(&m, &s, &Perturbation::default(), 1e-3, 1e-2);
        let k05 = 5;
        for t in [1.0, 5.0, 10.0, 20.0] {
            let k = (t / 1e-2_f64).round() as usize;
            assert!((tr[k] - t).abs() < 1e-9);
            let rise = strain[k] - strain[k05];
            let table = want(t) - want(0.05);
            assert!((rise - table).abs() < 2e-4, "{t} s: rise {rise} vs table {table}");
        }
        let ec20 = run.last().unwrap().creep_strain;
        assert!((ec20 - 0.1160).abs() < 1e-3, "EC(20 s) = {ec20}");
    }

    #[test]
    fn tertiary_creep_shows_in_creep_tests_not_in_drops() {
        let m = cord();
        let base = Perturbation::default();
        let feats = |load: f64, p: &Perturbation| {
            let (t, s) = simulate_creep(&m, &creep_setup(load), p, 1e-3, 1e-2);
            (creep_features(&t, &s), *t.last().unwrap())
        };
        // At 60 % of the breaking strength (240 lbf, within the loading spline's 251 lbf): the
        // creep table is flat above 80 lbf, EC passes the 5 % onset after about 0.9 s, and
        // `tertiary_creep = 20` runs away: the strain passes RUNAWAY_STRAIN at 3.94 s, where
        // the report's model creeps to EC = 0.116 (strain 0.343) over 20 s. Every load above
        // about 43 lbf (11 %) breaks within 20 s this way.
        let (f0, end0) = feats(240.0, &base);
        let (f1, end1) = feats(240.0, &tertiary());
        assert!(
            (end0 - 20.0).abs() < 1e-9 && end1 < 5.0 && end1 > 3.0,
            "ends {end0} {end1}"
        );
        let d = |k: usize| (f1[k].unwrap() - f0[k].unwrap()).abs() / CREEP_SCALES[k];
        assert!(d(14) > 50.0, "record length moved {} scales", d(14));
        assert!(d(5) > 5.0, "log strain at 2 s moved {} scales", d(5));
        assert!(d(10) > 3.0, "creep increment at 1 s moved {} scales", d(10));
        // after the break the broken record's slots read the runaway strain, far from the
        // intact record's
        for k in [6, 7, 8, 9, 11, 12, 13] {
            assert!(d(k) > 20.0, "slot {k}: {:?} {:?}", f0[k], f1[k]);
        }
        assert_eq!(f1[9], Some(RUNAWAY_STRAIN.ln()));
        // At 10 % (40 lbf) the sample lasts 20 s, and the late increments move by far more than
        // their scales (EC 0.150 against 0.058 at 20 s).
        let (f0, _) = feats(40.0, &base);
        let (f1, end1) = feats(40.0, &tertiary());
        assert!((end1 - 20.0).abs() < 1e-9);
        let d = |k: usize| (f1[k].unwrap() - f0[k].unwrap()).abs() / CREEP_SCALES[k];
        assert!(
            d(12) > 4.0 && d(13) > 20.0,
            "increments moved {} and {} scales",
            d(12),
            d(13)
        );
        // A 3 s drop (Table 2 test 8-2) hardly sees it: the creep strain stays far below the onset.
        use crate::diagnose::features::{SCALES, extract};
        use crate::diagnose::recorded::{Recording, Setup, record};
        use crate::sim::droptest::DropTest;
        let setup = Setup {
            sample_length_ft: 3.28,
            width_in: 1.0,
            temperature_degf: None,
            drop: DropTest::free_drop(0.274, 2.86),
        };
        let rec = Recording {
            dt: 2e-5,
            ..Recording::default()
        };
        let a = extract(&record(&m, &setup, &base, &rec), 3.28);
        let b = extract(&record(&m, &setup, &tertiary(), &rec), 3.28);
        let (w, k) = moved(&a.values, &b.values, &SCALES);
        // measured: 0.046 of a scale at most (log peak load 3)
        assert!(w < 0.2, "drop feature {k} moved {w} scales");
        let present =
            |f: &crate::diagnose::features::Features| f.values.iter().map(|v| v.is_some()).collect::<Vec<_>>();
        assert_eq!(present(&a), present(&b));
    }

    #[test]
    fn channel_gains_scale_their_channels_only() {
        let m = cord();
        let s = pull(0.01, 20.0);
        let base = Perturbation::default();
        let lg = Perturbation {
            load_gain: 0.05,
            ..Perturbation::default()
        };
        let dg = Perturbation {
            displacement_gain: 0.05,
            ..Perturbation::default()
        };
        let t0 = simulate_static(&m, &s, &base, 1e-3, 1e-2);
        let t1 = simulate_static(&m, &s, &lg, 1e-3, 1e-2);
        let t2 = simulate_static(&m, &s, &dg, 1e-3, 1e-2);
        assert_eq!(t0.time_s, t1.time_s);
        assert_eq!(t0.displacement_ft, t1.displacement_ft);
        assert_eq!(t0.load_lbf, t2.load_lbf);
        for k in 0..t0.time_s.len() {
            assert!((t1.load_lbf[k] - 1.05 * t0.load_lbf[k]).abs() <= 1e-12 * t0.load_lbf[k].abs());
            assert!((t2.displacement_ft[k] - 1.05 * t0.displacement_ft[k]).abs() <= 1e-12);
        }
        // features: the load gain moves the log loads by ln 1.05 as the design says, the
        // displacement gain only the crosshead slot
        let f = |t: &Traces| static_features(&t.time_s, &t.load_lbf, &t.displacement_ft, 1.67, 0.01);
        let (f0, f1, f2) = (f(&t0), f(&t1), f(&t2));
        let design = static_design(&f0);
        for k in 0..STATIC_SLOTS {
            match (f0[k], f1[k], f2[k]) {
                (Some(a), Some(b), Some(c)) => {
                    let g = 1.05f64.ln();
                    assert!((b - a - design[k][0] * g).abs() < 1e-9, "slot {k}: load gain");
                    assert!((c - a - design[k][1] * g).abs() < 1e-9, "slot {k}: displacement gain");
                }
                (None, None, None) => assert_eq!(design[k], [0.0, 0.0]),
                other => panic!("slot {k}: {other:?}"),
            }
        }
        // creep: the load gain changes nothing, the displacement gain multiplies the strain
        let c = creep_setup(200.0);
        let (ct0, c0) = simulate_creep(&m, &c, &base, 1e-3, 1e-2);
        let (ct1, c1) = simulate_creep(&m, &c, &lg, 1e-3, 1e-2);
        let (_, c2) = simulate_creep(&m, &c, &dg, 1e-3, 1e-2);
        assert_eq!((&ct0, &c0), (&ct1, &c1));
        for k in 0..c0.len() {
            assert!((c2[k] - 1.05 * c0[k]).abs() <= 1e-12 * c0[k].abs());
        }
        let (g0, g2) = (creep_features(&ct0, &c0), creep_features(&ct0, &c2));
        let design = creep_design(&g0);
        for k in 0..CREEP_SLOTS {
            if let (Some(a), Some(b)) = (g0[k], g2[k]) {
                assert!((b - a - design[k][1] * 1.05f64.ln()).abs() < 1e-9, "creep slot {k}");
                assert_eq!(design[k][0], 0.0);
            }
        }
    }

    #[test]
    fn results_converge_in_the_step() {
        // dt = 1e-3 against 5e-4: the features move by less than a hundredth of their scales
        // (measured: at most 0.002 of a scale, the static pull's log load at 90 %).
        let m = cord();
        for (load, p) in [
            (200.0, Perturbation::default()),
            (40.0, tertiary()),
            (240.0, tertiary()),
        ] {
            let (ta, sa) = simulate_creep(&m, &creep_setup(load), &p, 1e-3, 1e-2);
            let (tb, sb) = simulate_creep(&m, &creep_setup(load), &p, 5e-4, 1e-2);
            let (w, k) = moved(&creep_features(&ta, &sa), &creep_features(&tb, &sb), &CREEP_SCALES);
            assert!(w < 0.01, "creep at {load} lbf: slot {k} moved {w} scales");
        }
        for p in [Perturbation::default(), tertiary()] {
            let f = |dt: f64| {
                let t = simulate_static(&m, &pull(0.01, 40.0), &p, dt, 1e-2);
                static_features(&t.time_s, &t.load_lbf, &t.displacement_ft, 1.67, 0.01)
            };
            let (w, k) = moved(&f(1e-3), &f(5e-4), &STATIC_SCALES);
            assert!(w < 0.01, "static: slot {k} moved {w} scales");
        }
    }

    #[test]
    fn rupture_ends_a_pull_and_the_features_ignore_what_follows() {
        let m = cord();
        let mut p = Perturbation::default();
        p.add(Candidate::Rupture, 0.15);
        let tr = simulate_static(&m, &pull(0.01, 40.0), &p, 1e-3, 1e-2);
        let last = *tr.time_s.last().unwrap() * 0.01;
        assert!(last < 0.15 + 1e-12 && last > 0.15 - 2e-4, "ends at strain {last}");
        let f = static_features(&tr.time_s, &tr.load_lbf, &tr.displacement_ft, 1.67, 0.01);
        assert!((f[10].unwrap() - last.ln()).abs() < 1e-12);
        // a trace that goes on at zero load after the break gives the same features
        let mut t = tr.clone();
        for k in 1..=100 {
            t.time_s.push(tr.time_s.last().unwrap() + k as f64 * 1e-2);
            t.load_lbf.push(0.0);
            t.displacement_ft
                .push(tr.displacement_ft.last().unwrap() + k as f64 * 1.67e-4);
        }
        let g = static_features(&t.time_s, &t.load_lbf, &t.displacement_ft, 1.67, 0.01);
        assert_eq!(f, g);
        // creep: a sample that cannot carry its load ends the record at once
        let (ct, _) = simulate_creep(&m, &creep_setup(200.0), &p, 1e-3, 1e-2);
        assert!(
            *ct.last().unwrap() < 0.2,
            "creep record of a sample breaking at 15 %: {ct:?}"
        );
    }

    #[test]
    fn fabrics_run_both_kinds_with_every_feature() {
        for name in ["warp", "fill"] {
            let m = Material::builtin(name).unwrap();
            let s = StaticSetup {
                width_in: 2.17,
                ..pull(0.01, 20.0)
            };
            let t = simulate_static(&m, &s, &Perturbation::default(), 1e-3, 1e-2);
            let f = static_features(&t.time_s, &t.load_lbf, &t.displacement_ft, 1.67, 0.01);
            assert!(f[..12].iter().all(|v| v.is_some()), "{name} static {f:?}");
            // 50 % of the breaking strength, total over the width
            let c = CreepSetup {
                width_in: 2.17,
                ..creep_setup(0.5 * m.breaking_strength * 2.17)
            };
            let (t, e) = simulate_creep(&m, &c, &Perturbation::default(), 1e-3, 1e-2);
            let f = creep_features(&t, &e);
            assert!(f[..15].iter().all(|v| v.is_some()), "{name} creep {f:?}");
            assert!(e.windows(2).all(|w| w[1] >= w[0]));
        }
    }
}
