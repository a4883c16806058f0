//! CREEP: the creep strain-rate table `CSR(TC, FC)` from creep tests, or the report's own.
//!
//! Under a held load the model's strain is `ELO(F) + EC(t)`, with `dEC/dt` interpolated linearly
//! in the time under load between the table's times TC. So a creep record is, exactly, linear in
//! the table's rates at one load: `strain(t) = e0 + sum_j r_j B_j(t)`, `B_j` the integral of the
//! j-th hat function of TC. A least squares smooths and differentiates the records in one step
//! (no numerical derivative of noisy strain).
//!
//! The levels are fitted together, as one time shape shared by every level times one amplitude
//! per level (`r_lj = a_l s_j`): the form of the report's own table (the same rates at every load
//! above FC(2), a linear fall below). Fitted level by level, the rates zigzag: the integrals of
//! neighbouring hat functions overlap, so in the LVDT's reading noise the first rate trades
//! against the second (docs/build-material.md, "CREEP's levels fitted together").

use crate::builder::BOOTSTRAP_SEED;
use crate::builder::lsq;
use crate::campaign::{Test, TestData};
use crate::core::material::Creep;
use nalgebra::{DMatrix, DVector};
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
    /// The standard errors of the first [`EARLY`] rates (TC = 0 and 0.2 s) as fractions of
    /// themselves, from the records' least squares with their residual's correlation
    /// ([`early_rate_spread`]); none without creep tests. The refinement reads those rates from
    /// the drops within them.
    pub early_rate_sd: Option<[f64; EARLY]>,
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

/// One creep record's least-squares sums over its settled samples, on the design rows
/// `[1, B_1(t), ..., B_n(t)]` against the strain: what every fit below needs of it.
#[derive(Clone)]
struct Sums {
    /// Sum of row times row transposed.
    g: DMatrix<f64>,
    /// Sum of row times strain.
    h: DVector<f64>,
    /// Sum of strain squared, and the samples.
    ee: f64,
    count: usize,
}

fn sums(time: &[f64], strain: &[f64], tc: &[f64]) -> Sums {
    let n = tc.len() + 1;
    let mut out = Sums {
        g: DMatrix::zeros(n, n),
        h: DVector::zeros(n),
        ee: 0.0,
        count: 0,
    };
    for (k, r) in design(time, tc) {
        let r = DVector::from_vec(r);
        out.g += &r * r.transpose();
        out.h += &r * strain[k];
        out.ee += strain[k] * strain[k];
        out.count += 1;
    }
    out
}

/// The levels fitted together: each level's rates, and each record's initial strain (by level).
struct Joint {
    rates: Vec<Vec<f64>>,
    initial: Vec<Vec<f64>>,
}

/// The rates of every level at once: one time shape `s` shared by all levels, one amplitude
/// `a_l` per level, each record with its own initial strain, by alternating least squares
/// (amplitudes given the shape, then the shape given the amplitudes) from `start`, the shape of
/// the levels' own rates.
fn fit_levels(levels: &[Vec<Sums>], start: &[f64]) -> Option<Joint> {
    let n = start.len();
    let records: usize = levels.iter().map(Vec::len).sum();
    let scale = |s: &mut Vec<f64>| {
        let top = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (top > 0.0).then(|| s.iter_mut().for_each(|v| *v /= top))
    };
    let mut shape = start.to_vec();
    scale(&mut shape)?;
    let mut amp = vec![0.0; levels.len()];
    let mut e0: Vec<Vec<f64>> = levels.iter().map(|l| vec![0.0; l.len()]).collect();
    for _ in 0..ALTERNATIONS {
        // amplitudes: per level, its records' initial strains and one amplitude on c = s . B
        for (l, recs) in levels.iter().enumerate() {
            let m = recs.len();
            let (mut a, mut b) = (DMatrix::zeros(m + 1, m + 1), DVector::zeros(m + 1));
            for (i, r) in recs.iter().enumerate() {
                let gs = r.g.view((1, 1), (n, n)) * DVector::from_column_slice(&shape);
                let g0s: f64 = (0..n).map(|j| r.g[(0, 1 + j)] * shape[j]).sum();
                a[(i, i)] = r.g[(0, 0)];
                a[(i, m)] = g0s;
                a[(m, i)] = g0s;
                a[(m, m)] += (0..n).map(|j| shape[j] * gs[j]).sum::<f64>();
                b[i] = r.h[0];
                b[m] += (0..n).map(|j| shape[j] * r.h[1 + j]).sum::<f64>();
            }
            let x = a.lu().solve(&b)?;
            e0[l].copy_from_slice(&x.as_slice()[..m]);
            amp[l] = x[m];
        }
        // the shape: every record's initial strain and the shared shape, the amplitudes given
        let size = records + n;
        let (mut a, mut b) = (DMatrix::zeros(size, size), DVector::zeros(size));
        let mut i0 = 0;
        for (l, recs) in levels.iter().enumerate() {
            let al = amp[l];
            for (i, r) in recs.iter().enumerate() {
                let row = i0 + i;
                a[(row, row)] = r.g[(0, 0)];
                b[row] = r.h[0];
                for j in 0..n {
                    a[(row, records + j)] = al * r.g[(0, 1 + j)];
                    a[(records + j, row)] = al * r.g[(0, 1 + j)];
                    b[records + j] += al * r.h[1 + j];
                    for k in 0..n {
                        a[(records + j, records + k)] += al * al * r.g[(1 + j, 1 + k)];
                    }
                }
            }
            i0 += recs.len();
        }
        let x = a.lu().solve(&b)?;
        shape.copy_from_slice(&x.as_slice()[records..]);
        // the product a s is what is determined: the shape carries unit size, the amplitudes the rest
        scale(&mut shape)?;
    }
    Some(Joint {
        rates: amp.iter().map(|a| shape.iter().map(|s| a * s).collect()).collect(),
        initial: e0,
    })
}

/// Alternations of [`fit_levels`]: on the round trips' campaigns the rates after these differ from
/// those after 400 by 2e-11 of themselves.
const ALTERNATIONS: usize = 40;

/// RMS strain residual of one level's records with rates `rates` and initial strains `e0`.
fn level_rms(recs: &[Sums], rates: &[f64], e0: &[f64]) -> f64 {
    let (mut sse, mut count) = (0.0, 0);
    for (r, &e) in recs.iter().zip(e0) {
        let mut x = vec![e];
        x.extend_from_slice(rates);
        let x = DVector::from_vec(x);
        sse += r.ee - 2.0 * x.dot(&r.h) + (x.transpose() * &r.g * &x)[(0, 0)];
        count += r.count;
    }
    (sse.max(0.0) / count.max(1) as f64).sqrt()
}

/// One level's own rates (its records only, each rate free): the joint fit's start.
fn own_rates(recs: &[Sums]) -> Option<Vec<f64>> {
    let m = recs.len();
    let n = recs.first()?.h.len() - 1;
    let (mut a, mut b) = (DMatrix::zeros(m + n, m + n), DVector::zeros(m + n));
    for (i, r) in recs.iter().enumerate() {
        a[(i, i)] = r.g[(0, 0)];
        b[i] = r.h[0];
        for j in 0..n {
            a[(i, m + j)] = r.g[(0, 1 + j)];
            a[(m + j, i)] = r.g[(0, 1 + j)];
            b[m + j] += r.h[1 + j];
            for k in 0..n {
                a[(m + j, m + k)] += r.g[(1 + j, 1 + k)];
            }
        }
    }
    let x = a.lu().solve(&b)?;
    Some(x.as_slice()[m..].to_vec())
}

/// The joint fit's start from the levels' own rates: their sum, a higher load weighing more.
fn start_of(own: &[Vec<f64>]) -> Vec<f64> {
    let n = own.first().map_or(0, Vec::len);
    (0..n).map(|j| own.iter().map(|r| r[j].max(0.0)).sum()).collect()
}

/// The joint fit of `levels` from their own rates.
fn fit_all(levels: &[Vec<Sums>]) -> Option<Joint> {
    let own: Vec<Vec<f64>> = levels.iter().map(|l| own_rates(l)).collect::<Option<_>>()?;
    fit_levels(levels, &start_of(&own))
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
            early_rate_sd: None,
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
    let sums_of: Vec<Vec<Sums>> = levels
        .iter()
        .map(|(_, members)| members.iter().map(|&i| sums(creep[i].2, creep[i].3, &tc)).collect())
        .collect();
    let ids_of = |members: &[usize]| members.iter().map(|&i| creep[i].0.id.clone()).collect::<Vec<String>>();
    let mut own = Vec::with_capacity(levels.len());
    for ((load, members), s) in levels.iter().zip(&sums_of) {
        match own_rates(s).filter(|_| s.iter().all(|r| r.count > tc.len())) {
            Some(r) => own.push(r),
            None => {
                return Err(format!(
                    "creep tests {} at load {load:.4}: the records do not determine the creep rates at times {tc:?} s \
                     (each needs samples from {SETTLE_S} s to 20 s)",
                    ids_of(members).join(", ")
                ));
            }
        }
    }
    let Joint { rates, initial: e0 } = fit_levels(&sums_of, &start_of(&own)).ok_or_else(|| {
        "creep tests: the levels' records do not determine one time shape of the creep rates".to_string()
    })?;
    let intervals = bootstrap_rates(&sums_of);
    let groups: Vec<Vec<(&[f64], &[f64])>> = levels
        .iter()
        .map(|(_, members)| members.iter().map(|&i| (creep[i].2, creep[i].3)).collect())
        .collect();
    let mut out_levels = Vec::new();
    let mut records = Vec::new();
    let mut rows = vec![vec![0.0; tc.len()]];
    let mut loads = vec![0.0];
    for (l, (load, members)) in levels.iter().enumerate() {
        // a rate below zero is reading noise on a flat record: creep does not reverse
        let clamped: Vec<f64> = rates[l].iter().map(|r| r.max(0.0)).collect();
        for (i, &m) in members.iter().enumerate() {
            let t = creep[m].2;
            records.push(CreepRecord {
                id: creep[m].0.id.clone(),
                load: *load,
                time_s: t.to_vec(),
                strain: creep[m].3.to_vec(),
                fitted: t
                    .iter()
                    .map(|&tt| {
                        e0[l][i]
                            + (0..tc.len())
                                .map(|j| rates[l][j] * hat_integral(&tc, j, tt.max(0.0)))
                                .sum::<f64>()
                    })
                    .collect(),
            });
        }
        out_levels.push(CreepLevel {
            load: *load,
            tests: ids_of(members),
            rates: clamped.clone(),
            rate_intervals: intervals.as_ref().map(|v| v[l].clone()),
            rms_strain: level_rms(&sums_of[l], &rates[l], &e0[l]),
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
        early_rate_sd: early_rate_spread(&groups, &tc, &rates),
        records,
    })
}

/// The rates a drop's first pulses lie in: those at TC = 0 and 0.2 s.
pub const EARLY: usize = 2;

/// The standard errors of a factor on each of the first [`EARLY`] rates of `rates` (per level,
/// the joint fit's), over the levels: each level's own least squares (every rate free, an
/// initial strain per record) gives its rates' errors, with the sandwich covariance of an AR(1) residual whose
/// lag-one correlation is read from the residual itself; the levels are combined by their
/// inverse variances in units of their `rates`. The bootstrap over a level's two or three records
/// cannot give it (its intervals missed the truth's first rate on round trips), and the
/// ordinary least-squares error would take the reading noise as independent from sample to
/// sample, where it holds over tens of them: about as long as the first rate acts.
fn early_rate_spread(levels: &[Vec<(&[f64], &[f64])>], tc: &[f64], rates: &[Vec<f64>]) -> Option<[f64; EARLY]> {
    let n = tc.len();
    let mut information = [0.0; EARLY];
    for (records, rates) in levels.iter().zip(rates) {
        let m = records.len();
        let rows: Vec<Vec<(usize, Vec<f64>)>> = records.iter().map(|(t, _)| design(t, tc)).collect();
        let total: usize = rows.iter().map(Vec::len).sum();
        let mut x = DMatrix::zeros(total, m + n);
        let mut y = DVector::zeros(total);
        let mut at = 0;
        for (i, (rec, (_, strain))) in rows.iter().zip(records).enumerate() {
            for (k, r) in rec {
                x[(at, i)] = 1.0;
                for j in 0..n {
                    x[(at, m + j)] = r[1 + j];
                }
                y[at] = strain[*k];
                at += 1;
            }
        }
        let xtx = x.transpose() * &x;
        let inv = xtx.clone().try_inverse()?;
        let beta = &inv * x.transpose() * &y;
        let e = &y - &x * &beta;
        // the residual's lag-one correlation within records, and its variance
        let (mut lag, mut sq) = (0.0, 0.0);
        let mut start = 0;
        for rec in &rows {
            let seg = e.rows(start, rec.len());
            sq += seg.norm_squared();
            lag += (1..rec.len()).map(|k| seg[k] * seg[k - 1]).sum::<f64>();
            start += rec.len();
        }
        let rho = (lag / sq.max(1e-300)).clamp(0.0, 0.999);
        let var = sq / (total - m - n).max(1) as f64;
        // X' Omega X, Omega_kl = rho^|k-l| within a record: each column filtered both ways
        let mut omega_x = DMatrix::zeros(total, m + n);
        let mut start = 0;
        for rec in &rows {
            let len = rec.len();
            for c in 0..m + n {
                let (mut f, mut b) = (vec![0.0; len], vec![0.0; len]);
                for k in 0..len {
                    f[k] = x[(start + k, c)] + if k > 0 { rho * f[k - 1] } else { 0.0 };
                }
                for k in (0..len).rev() {
                    b[k] = x[(start + k, c)] + if k + 1 < len { rho * b[k + 1] } else { 0.0 };
                }
                for k in 0..len {
                    omega_x[(start + k, c)] = f[k] + b[k] - x[(start + k, c)];
                }
            }
            start += len;
        }
        let cov = &inv * (x.transpose() * omega_x) * &inv * var;
        for (j, info) in information.iter_mut().enumerate() {
            let sd = cov[(m + j, m + j)].max(0.0).sqrt() / rates[j];
            if rates[j] > 0.0 && sd.is_finite() && sd > 0.0 {
                *info += 1.0 / (sd * sd);
            }
        }
    }
    information
        .iter()
        .all(|&i| i > 0.0)
        .then(|| information.map(|i| 1.0 / i.sqrt()))
}

/// 95 % interval of each level's rates over bootstrap resamples of the records, within each level
/// (none when no level has replicates: a resample would be the campaign again).
fn bootstrap_rates(levels: &[Vec<Sums>]) -> Option<Vec<Vec<(f64, f64)>>> {
    if levels.iter().all(|l| l.len() < 2) {
        return None;
    }
    let n = levels.first()?.first()?.h.len() - 1;
    let mut draws: Vec<Vec<Vec<f64>>> = vec![vec![Vec::new(); n]; levels.len()];
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    for _ in 0..CREEP_RESAMPLES {
        let pick: Vec<Vec<Sums>> = levels
            .iter()
            .map(|l| (0..l.len()).map(|_| l[rng.gen_range(0..l.len())].clone()).collect())
            .collect();
        if let Some(joint) = fit_all(&pick) {
            for (l, r) in joint.rates.into_iter().enumerate() {
                for (j, v) in r.into_iter().enumerate() {
                    draws[l][j].push(v.max(0.0));
                }
            }
        }
    }
    Some(
        draws
            .into_iter()
            .map(|level| {
                level
                    .into_iter()
                    .map(|mut d| (lsq::quantile(&mut d, 0.025), lsq::quantile(&mut d, 0.975)))
                    .collect()
            })
            .collect(),
    )
}

/// Resamples of the creep rates' bootstrap.
const CREEP_RESAMPLES: usize = 200;

#[cfg(test)]
mod tests {
    use super::*;

    /// The first rate's standard error against its spread over many noisy replicates of the
    /// same two records (both as fractions of the true rate; the synthetic LVDT's noise: AR(1),
    /// 0.9 from sample to sample): within a quarter (0.58 against 0.57 when written). The
    /// ordinary least-squares error, the noise taken as independent, was 0.26: under half.
    #[test]
    fn the_first_rates_error_is_its_spread_over_noisy_replicates() {
        use crate::diagnose::measurement::ar1_noise;
        let time: Vec<f64> = (0..=2000).map(|k| k as f64 * 0.01).collect();
        let clean: Vec<f64> = time
            .iter()
            .map(|&t| {
                0.1 + (0..6)
                    .map(|j| REPORT_RATES[j] * hat_integral(&REPORT_TIMES, j, t))
                    .sum::<f64>()
            })
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut firsts, mut errors) = (Vec::new(), Vec::new());
        for _ in 0..120 {
            let records: Vec<Vec<f64>> = (0..2)
                .map(|_| {
                    clean
                        .iter()
                        .zip(ar1_noise(time.len(), 2.5e-3, 0.9, &mut rng))
                        .map(|(c, n)| c + n)
                        .collect()
                })
                .collect();
            let sums: Vec<Sums> = records.iter().map(|e| sums(&time, e, &REPORT_TIMES)).collect();
            firsts.push(own_rates(&sums).unwrap()[0]);
            let level: Vec<(&[f64], &[f64])> = records.iter().map(|e| (time.as_slice(), e.as_slice())).collect();
            errors.push(early_rate_spread(&[level], &REPORT_TIMES, &[REPORT_RATES.to_vec()]).unwrap()[0]);
        }
        let n = firsts.len() as f64;
        let mean = firsts.iter().sum::<f64>() / n;
        let spread = (firsts.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() / REPORT_RATES[0];
        let said = errors.iter().sum::<f64>() / n;
        eprintln!("said {said:.3}, spread {spread:.3}");
        assert!((said / spread - 1.0).abs() < 0.25, "said {said:.3}, spread {spread:.3}");
    }

    #[test]
    fn hat_integrals_add_up_to_the_elapsed_time() {
        for t in [0.0, 0.1, 0.2, 0.7, 5.0, 20.0] {
            let s: f64 = (0..6).map(|j| hat_integral(&REPORT_TIMES, j, t)).sum();
            assert!((s - t).abs() < 1e-12, "t {t}: {s}");
        }
    }
}
