//! CREEP: the creep strain-rate table `CSR(TC, FC)` from creep tests, or the report's own.
//!
//! Under a held load the model's strain is `ELO(F) + EC(t)`, with `dEC/dt` interpolated linearly
//! in the time under load between the table's times TC. So a creep record is, exactly, linear in
//! the table's rates at one load: `strain(t) = e0 + sum_j r_j B_j(t)`, `B_j` the integral of the
//! j-th hat function of TC. One least squares per load level smooths and differentiates the
//! record in one step (no numerical derivative of noisy strain).

use crate::builder::BOOTSTRAP_SEED;
use crate::builder::lsq;
use crate::campaign::{Test, TestData};
use crate::core::material::Creep;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// The report's creep times TC (s): the same in all three listings.
pub const REPORT_TIMES: [f64; 6] = [0.0, 0.2, 0.5, 0.9, 1.8, 20.0];
/// The report's creep strain rates (1/s) at TC, at and above 20 % of the breaking strength (the
/// fabric listings hold them as printed; the cord multiplies them by its factor 1.8).
pub const REPORT_RATES: [f64; 6] = [0.06779, 0.03510, 0.01870, 0.01010, 0.001919, 0.001919];
/// FC of the report's table as fractions of the breaking strength: zero, 20 % (below it the rate
/// falls linearly with the load), and 250 % (flat above 20 %).
pub const REPORT_LOAD_FRACTIONS: [f64; 3] = [0.0, 0.2, 2.5];
/// Samples of a creep record before this time are left out: the load is still being applied.
const SETTLE_S: f64 = 0.02;

/// The creep stage's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct CreepFit {
    pub table: Creep,
    /// `fitted` from creep tests, or `report` (the report's material-independent table).
    pub origin: &'static str,
    /// One entry per load level fitted: load (material unit), tests, RMS residual of strain.
    pub levels: Vec<CreepLevel>,
    /// Creep records for the report's plot: (test id, load, time, strain, fitted strain).
    #[serde(skip)]
    pub records: Vec<CreepRecord>,
}

#[derive(Debug, Clone, Serialize)]
pub struct CreepLevel {
    pub load: f64,
    pub tests: Vec<String>,
    pub rates: Vec<f64>,
    /// 95 % bootstrap interval of each rate, over the level's tests (absent with one test).
    pub rate_intervals: Option<Vec<(f64, f64)>>,
    pub rms_strain: f64,
}

#[derive(Debug, Clone)]
pub struct CreepRecord {
    pub id: String,
    pub load: f64,
    pub time_s: Vec<f64>,
    pub strain: Vec<f64>,
    pub fitted: Vec<f64>,
}

/// The report's table for a material of `strength` (material unit).
pub fn report_table(strength: f64) -> Creep {
    Creep {
        times: REPORT_TIMES.to_vec(),
        loads: REPORT_LOAD_FRACTIONS.iter().map(|f| f * strength).collect(),
        rates: vec![vec![0.0; 6], REPORT_RATES.to_vec(), REPORT_RATES.to_vec()],
        rate_factor: 1.0,
    }
}

/// `B_j(t)`: the integral from 0 to t of the j-th hat function on `tc`.
fn hat_integral(tc: &[f64], j: usize, t: f64) -> f64 {
    let n = tc.len();
    let mut s = 0.0;
    // rising part on [tc[j-1], tc[j]], falling part on [tc[j], tc[j+1]]
    if j > 0 {
        let (a, b) = (tc[j - 1], tc[j]);
        let u = t.clamp(a, b);
        s += (u - a).powi(2) / (2.0 * (b - a));
    }
    if j + 1 < n {
        let (a, b) = (tc[j], tc[j + 1]);
        let u = t.clamp(a, b);
        s += (u - a) - (u - a).powi(2) / (2.0 * (b - a));
    }
    s
}

/// One creep record's design rows: `[1, B_1(t), ..., B_n(t)]`, over its settled samples.
fn design(time: &[f64], tc: &[f64]) -> Vec<(usize, Vec<f64>)> {
    time.iter()
        .enumerate()
        .filter(|(_, t)| **t >= SETTLE_S && **t <= tc[tc.len() - 1])
        .map(|(k, &t)| {
            let mut r = vec![1.0];
            r.extend((0..tc.len()).map(|j| hat_integral(tc, j, t)));
            (k, r)
        })
        .collect()
}

/// Fit one load level's rates from its records (each with its own initial strain).
fn fit_level(records: &[(&str, &[f64], &[f64])], tc: &[f64]) -> Option<(Vec<f64>, f64, Vec<Vec<f64>>)> {
    let n = tc.len();
    let m = records.len();
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for (i, (_, t, e)) in records.iter().enumerate() {
        for (k, r) in design(t, tc) {
            // one initial strain per record, shared rates
            let mut row = vec![0.0; m];
            row[i] = 1.0;
            row.extend_from_slice(&r[1..]);
            rows.push(row);
            rhs.push(e[k]);
        }
    }
    let x = lsq::solve(&rows, &rhs, None)?;
    let rms = (lsq::sse(&rows, &rhs, &x) / rows.len() as f64).sqrt();
    let fitted = records
        .iter()
        .enumerate()
        .map(|(i, (_, t, _))| {
            t.iter()
                .map(|&tt| x[i] + (0..n).map(|j| x[m + j] * hat_integral(tc, j, tt.max(0.0))).sum::<f64>())
                .collect()
        })
        .collect();
    Some((x[m..].to_vec(), rms, fitted))
}

/// CREEP over the campaign's creep tests (loads per unit width for a fabric: `width` in in, 1
/// for a cord). Without creep tests, the report's table for `strength`. `Err` names a creep test
/// whose record does not determine the rates.
pub fn fit(tests: &[&Test], strength: f64, width_of: impl Fn(&Test) -> f64) -> Result<CreepFit, String> {
    let creep: Vec<(&Test, f64, &[f64], &[f64])> = tests
        .iter()
        .filter_map(|t| match &t.data {
            TestData::Creep { load_lbf, trace } => Some((
                *t,
                load_lbf / width_of(t),
                trace.time_s.as_slice(),
                trace.strain.as_slice(),
            )),
            _ => None,
        })
        .collect();
    if creep.is_empty() {
        return Ok(CreepFit {
            table: report_table(strength),
            origin: "report",
            levels: vec![],
            records: vec![],
        });
    }
    let tc = REPORT_TIMES;
    // load levels: tests within 2 % of each other's load are replicates
    let mut levels: Vec<(f64, Vec<usize>)> = Vec::new();
    for (i, c) in creep.iter().enumerate() {
        match levels.iter_mut().find(|(l, _)| (c.1 / *l - 1.0).abs() < 0.02) {
            Some(level) => level.1.push(i),
            None => levels.push((c.1, vec![i])),
        }
    }
    levels.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out_levels = Vec::new();
    let mut records = Vec::new();
    let mut rows = vec![vec![0.0; tc.len()]];
    let mut loads = vec![0.0];
    for (load, members) in &levels {
        let recs: Vec<(&str, &[f64], &[f64])> = members
            .iter()
            .map(|&i| (creep[i].0.id.as_str(), creep[i].2, creep[i].3))
            .collect();
        let ids: Vec<String> = recs.iter().map(|r| r.0.to_string()).collect();
        let (rates, rms, fitted) = fit_level(&recs, &tc).ok_or_else(|| {
            format!(
                "creep tests {} at load {load:.4}: the records do not determine the creep rates at times {tc:?} s \
                 (each needs samples from {SETTLE_S} s to 20 s)",
                ids.join(", ")
            )
        })?;
        // a rate below zero is reading noise on a flat record: creep does not reverse
        let clamped: Vec<f64> = rates.iter().map(|r| r.max(0.0)).collect();
        let intervals = (members.len() > 1).then(|| bootstrap_rates(&recs, &tc));
        for (r, f) in recs.iter().zip(fitted) {
            records.push(CreepRecord {
                id: r.0.to_string(),
                load: *load,
                time_s: r.1.to_vec(),
                strain: r.2.to_vec(),
                fitted: f,
            });
        }
        out_levels.push(CreepLevel {
            load: *load,
            tests: ids,
            rates: clamped.clone(),
            rate_intervals: intervals,
            rms_strain: rms,
        });
        rows.push(clamped);
        loads.push(*load);
    }
    // above the highest load tested the rate stays (TBL2 would extrapolate the last slope)
    let top = *loads.last().unwrap();
    loads.push(top.max(strength) * 2.5);
    rows.push(rows.last().unwrap().clone());
    Ok(CreepFit {
        table: Creep {
            times: tc.to_vec(),
            loads,
            rates: rows,
            rate_factor: 1.0,
        },
        origin: "fitted",
        levels: out_levels,
        records,
    })
}

/// 95 % interval of each rate over bootstrap resamples of the level's records.
fn bootstrap_rates(recs: &[(&str, &[f64], &[f64])], tc: &[f64]) -> Vec<(f64, f64)> {
    let m = recs.len();
    let mut draws: Vec<Vec<f64>> = vec![Vec::new(); tc.len()];
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    for _ in 0..200 {
        let pick: Vec<(&str, &[f64], &[f64])> = (0..m).map(|_| recs[rng.gen_range(0..m)]).collect();
        if let Some((r, _, _)) = fit_level(&pick, tc) {
            for (j, v) in r.into_iter().enumerate() {
                draws[j].push(v.max(0.0));
            }
        }
    }
    draws
        .into_iter()
        .map(|mut d| (lsq::quantile(&mut d, 0.025), lsq::quantile(&mut d, 0.975)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hat_integrals_add_up_to_the_elapsed_time() {
        for t in [0.0, 0.1, 0.2, 0.7, 5.0, 20.0] {
            let s: f64 = (0..6).map(|j| hat_integral(&REPORT_TIMES, j, t)).sum();
            assert!((s - t).abs() < 1e-12, "t {t}: {s}");
        }
    }
}
