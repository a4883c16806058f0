//! BOUNCE and POLYFIT: the residual strain against the maximum strain.
//!
//! On reloading below the maximum strain the model's load is the loading spline at
//! `ELOT = (ELO - ELR) ELM / (ELM - ELR)`: the whole reloading curve is the first loading's,
//! squeezed into `[ELR, ELM]`. So each drop's first reloading, against the loading spline
//! already fitted, gives its residual strain ELR by a one-parameter least squares over the
//! reloading (not by where the load leaves zero, which the toe and the reading noise blur).
//! The reading belongs to the bound the line was at: the upper one (ELRL, continuous load)
//! after no slack time, the lower one (ELRR) after the relaxation time at zero load, and the
//! listing's linear mix in between. POLYFIT puts a cubic through the origin through each.

use crate::builder::drops::Drop;
use crate::builder::extend::Spline;
use crate::builder::lsq;
use serde::Serialize;

/// The report's relaxation time, s (not fitted: it needs slack times spread around it).
pub const RELAXATION_TIME_S: f64 = 0.3;

/// A reading after less slack than this, s, is mostly the upper bound's (the continuously loaded
/// kind): the lower bound weighs under a half in it.
pub const TAUT_SLACK_S: f64 = 0.5 * RELAXATION_TIME_S;

/// One drop's residual-strain reading.
#[derive(Debug, Clone, Serialize)]
pub struct Reading {
    pub id: String,
    pub elm: f64,
    pub elr: f64,
    /// Time at zero load before the reloading, s.
    pub slack_s: f64,
    /// RMS of the reloading fit, in the load unit.
    pub rms: f64,
}

/// ELR of one drop's first reloading, if it has one with enough load to read.
pub fn read(d: &Drop, fs: &Spline) -> Option<Reading> {
    let r = d.reload?;
    let elm = d.elm();
    let peak = d.load[d.peak];
    let samples: Vec<(f64, f64)> = (r.start..r.end)
        .filter(|&k| d.load[k] > 0.05 * peak && d.elo(k) < 0.98 * elm)
        .map(|k| (d.elo(k), d.load[k]))
        .collect();
    if samples.len() < 5 {
        return None;
    }
    let sse = |elr: f64| {
        samples
            .iter()
            .map(|&(elo, f)| {
                let elot = ((elo - elr) * elm / (elm - elr)).clamp(0.0, elo);
                (f - fs.value(elot)).powi(2)
            })
            .sum::<f64>()
    };
    let elr = lsq::golden(0.0, 0.95 * elm, 1e-6 * elm, sse);
    Some(Reading {
        id: d.id.clone(),
        elm,
        elr,
        slack_s: r.slack_s,
        rms: (sse(elr) / samples.len() as f64).sqrt(),
    })
}

/// The two bounds, cubics through the origin, and what could be fitted.
#[derive(Debug, Clone, Serialize)]
pub struct Bounds {
    pub upper: [f64; 3],
    pub lower: [f64; 3],
    /// What the data determined: `both`, `lower only`, `upper only`, `one curve`.
    pub determined: &'static str,
    pub note: Option<String>,
}

use crate::core::material::cubic_through_origin as cubic;

/// How many distinct maximum strains `elms` holds (within 5 % of each other counts as one: a
/// condition's replicates).
fn distinct(elms: impl Iterator<Item = f64>) -> usize {
    let mut e: Vec<f64> = elms.collect();
    e.sort_by(f64::total_cmp);
    e.dedup_by(|a, b| (*a - *b).abs() < 0.05 * b.abs());
    e.len()
}

/// The weight of the lower bound in a reading after `slack` s at zero load (the listing's TSS).
fn lower_weight(slack: f64) -> f64 {
    (slack / RELAXATION_TIME_S).min(1.0)
}

/// POLYFIT over the readings: `ELR_i = (1 - w_i) U(ELM_i) + w_i L(ELM_i)`, linear in the six
/// coefficients; with too few readings of one kind, one curve for both, fewer terms with few
/// distinct maximum strains.
pub fn fit(readings: &[Reading]) -> Option<Bounds> {
    let terms = distinct(readings.iter().map(|r| r.elm)).clamp(1, 3);
    let w: Vec<f64> = readings.iter().map(|r| lower_weight(r.slack_s)).collect();
    let rhs: Vec<f64> = readings.iter().map(|r| r.elr).collect();
    let pow = |e: f64, n: usize| (1..=n).map(|p| e.powi(p as i32)).collect::<Vec<f64>>();
    let pad = |x: &[f64]| {
        let mut c = [0.0; 3];
        c[..x.len()].copy_from_slice(x);
        c
    };
    let taut: Vec<bool> = readings.iter().map(|r| r.slack_s < TAUT_SLACK_S).collect();
    let continuous = taut.iter().filter(|&&t| t).count();
    let relaxed = w.len() - continuous;
    // Both bounds, as the bound with more readings (the base) and the gap to the other one,
    // `ELR_i = L(ELM_i) + (1 - w_i) G(ELM_i)` or `U(ELM_i) - w_i G(ELM_i)`: with the gap's terms
    // as many as the base's this is the joint fit of the two cubics. The gap has fewer terms
    // than the maximum strains the other bound is read at: with as many, it passes through
    // each one's readings, their errors too, and bends beyond them (a held-out fold that loses
    // the highest of three went 15 % low there). If its cubic still crosses the base, fewer
    // terms again, down to `G = g ELM`, before one curve serves for both.
    let top = readings.iter().map(|r| r.elm).fold(0.0, f64::max);
    let base_is_lower = relaxed >= continuous;
    let (fewer, more) = (continuous.min(relaxed), continuous.max(relaxed));
    let other_at = distinct(
        readings
            .iter()
            .zip(&taut)
            .filter(|(_, t)| **t == base_is_lower)
            .map(|(r, _)| r.elm),
    );
    let gaps = if more >= terms {
        terms.min(fewer).min(other_at.saturating_sub(1).max(1))
    } else {
        0
    };
    for gap in (1..=gaps).rev() {
        let rows: Vec<Vec<f64>> = readings
            .iter()
            .zip(&w)
            .map(|(r, &wi)| {
                let side = if base_is_lower { 1.0 - wi } else { -wi };
                let mut row = pow(r.elm, terms);
                row.extend(pow(r.elm, gap).iter().map(|v| v * side));
                row
            })
            .collect();
        let Some(x) = lsq::solve(&rows, &rhs, None) else {
            continue;
        };
        let (base, g) = (pad(&x[..terms]), pad(&x[terms..]));
        let other: [f64; 3] = std::array::from_fn(|j| if base_is_lower { base[j] + g[j] } else { base[j] - g[j] });
        let (upper, lower) = if base_is_lower { (other, base) } else { (base, other) };
        let ordered = (0..=50).all(|i| {
            let e = top * i as f64 / 50.0;
            cubic(&upper, e) >= cubic(&lower, e) - 1e-9
        });
        if ordered {
            return Some(Bounds {
                upper,
                lower,
                determined: "both",
                note: (gap < terms).then(|| {
                    format!(
                        "the {} bound is read at {other_at} maximum strain(s): the gap between the bounds with {gap} of \
                         {terms} terms",
                        if base_is_lower { "upper" } else { "lower" }
                    )
                }),
            });
        }
    }
    let rows: Vec<Vec<f64>> = readings.iter().map(|r| pow(r.elm, terms)).collect();
    let c = pad(&lsq::solve(&rows, &rhs, None)?);
    let (determined, note) = if relaxed == 0 {
        (
            "upper only",
            "every reloading followed continuous load: the lower bound (after relaxation at zero load) is set \
             to the upper; drops that go slack for 0.3 s or more would give it",
        )
    } else if continuous == 0 {
        (
            "lower only",
            "every reloading followed slack: the upper bound (under continuous load) is set to the lower; drops \
             that stay taut (a heavier mass from a lower height) would give it",
        )
    } else {
        (
            "one curve",
            "the readings do not separate the two bounds: one curve for both",
        )
    };
    Some(Bounds {
        upper: c,
        lower: c,
        determined,
        note: Some(note.to_string()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The warp's bounds (its listing's ELRL and ELRR).
    const UPPER: [f64; 3] = [0.3483, -4.057, 23.30];
    const LOWER: [f64; 3] = [0.2415, -3.211, 19.62];

    /// The residual strain of bounds `u`, `l` after `slack` s at zero load, as `fit` mixes them.
    fn mixed(u: &[f64; 3], l: &[f64; 3], elm: f64, slack: f64) -> f64 {
        let (u, l) = (cubic(u, elm), cubic(l, elm));
        u - lower_weight(slack) * (u - l)
    }

    /// The warp's bounds read at the maximum strains and slack times of its campaign, with the
    /// continuous-load reading of its highest condition (1W1) held out, as a held-out fold has
    /// them: the upper bound is read at two maximum strains only, and POLYFIT's three terms for it
    /// are not determined. The fit keeps both bounds with fewer terms instead of one curve for
    /// both (which put the continuously loaded drops 20 % low on the warp's folds).
    #[test]
    fn a_bound_read_at_two_strains_keeps_both_bounds() {
        // each reading off by a few percent, as BOUNCE's readings are (the calibrations'
        // errors and the creep table's)
        let reading = |elm: f64, slack: f64, off: f64| Reading {
            id: format!("{elm}"),
            elm,
            elr: mixed(&UPPER, &LOWER, elm, slack) * (1.0 + off),
            slack_s: slack,
            rms: 0.0,
        };
        let readings: Vec<Reading> = [
            (0.1117, 0.066),
            (0.0483, 0.122),
            (0.1552, 0.325),
            (0.0675, 0.333),
            (0.1968, 0.420),
            (0.0939, 0.436),
        ]
        .iter()
        .flat_map(|&(e, s)| [reading(e, s, 0.03), reading(e * 1.004, s, -0.02)])
        .collect();
        let b = fit(&readings).expect("bounds");
        assert_eq!(b.determined, "both", "{b:?}");
        for r in &readings {
            let fitted = mixed(&b.upper, &b.lower, r.elm, r.slack_s);
            assert!(
                (fitted - r.elr).abs() < 0.1 * r.elr,
                "{}: {fitted} against {}",
                r.id,
                r.elr
            );
        }
        // the upper bound where the continuously loaded drops were read
        for e in [0.0483, 0.1117] {
            let (got, want) = (cubic(&b.upper, e), cubic(&UPPER, e));
            assert!((got / want - 1.0).abs() < 0.1, "upper at {e}: {got} against {want}");
        }
    }

    /// The warp's held-out fold without 1W1 (seed 12 of its round trip), from its readings as
    /// BOUNCE read them: the true bounds at each drop's maximum strain and slack time plus that
    /// reading's own error (read minus true). The two conditions left that stayed taut (2W1,
    /// 3W1) give the gap between the bounds; 1W1, above them, is predicted from it. A gap with as
    /// many terms as those two maximum strains passed through their errors and fell 15 % low at
    /// 1W1 (0.0457 against 0.0538).
    #[test]
    fn the_gap_holds_above_the_highest_taut_condition() {
        // (ELM, slack s, read minus true)
        let readings: Vec<Reading> = [
            (0.1117, 0.066, 0.0010),
            (0.1118, 0.066, -0.0002),
            (0.0483, 0.122, -0.0013),
            (0.0475, 0.123, 0.0013),
            (0.1552, 0.325, -0.0007),
            (0.1553, 0.323, -0.0054),
            (0.0675, 0.333, -0.0005),
            (0.0675, 0.332, 0.0001),
            (0.1968, 0.420, 0.0017),
            (0.1978, 0.419, -0.0134),
            (0.1544, 0.452, 0.0000),
            (0.1533, 0.452, 0.0009),
            (0.0939, 0.436, -0.0024),
            (0.0938, 0.434, 0.0003),
        ]
        .iter()
        .map(|&(elm, slack, off)| Reading {
            id: format!("{elm}"),
            elm,
            elr: mixed(&UPPER, &LOWER, elm, slack) + off,
            slack_s: slack,
            rms: 0.0,
        })
        .collect();
        let b = fit(&readings).expect("bounds");
        assert_eq!(b.determined, "both", "{b:?}");
        let (got, want) = (
            mixed(&b.upper, &b.lower, 0.1696, 0.058),
            mixed(&UPPER, &LOWER, 0.1696, 0.058),
        );
        assert!(
            (got / want - 1.0).abs() < 0.08,
            "1W1's residual strain {got} against {want}"
        );
    }
}
