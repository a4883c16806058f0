//! Where the model misses, feature by feature: which features depart from the data beyond the
//! replicate scatter, in which direction, in which conditions and by how much. This is the
//! first half of a diagnosis ("what the simulation gets wrong"), stated with or without a cause.

use crate::diagnose::MISFIT_RATIO;
use crate::diagnose::features::{FeatureKind, Features};
use crate::diagnose::judge::Judge;
use serde::Serialize;

/// One feature that departs systematically.
#[derive(Debug, Clone, Serialize)]
pub struct Miss {
    pub kind: FeatureKind,
    pub feature: &'static str,
    /// `above` when the data lie above the model in most conditions, else `below`.
    pub direction: &'static str,
    /// Conditions whose mean departs in `direction`, of `conditions` that have the feature.
    pub conditions_in_direction: usize,
    pub conditions: usize,
    /// The departure of the condition means, data against model, % of the model's value (for a
    /// log feature, of the quantity itself): the smallest and largest over the conditions.
    pub departure_pct: (f64, f64),
    /// Condition-mean misfit of this feature over its replicate scatter (the campaign's misfit
    /// ratio, for one feature): about 1 when the model is right.
    pub misfit_ratio: f64,
    /// Per condition: its name and departure, %.
    pub per_condition: Vec<(String, f64)>,
}

impl Miss {
    /// One line: "plastic strain 1: data above the model in 6 of 6 conditions, by +25.0 to
    /// +40.0 % (misfit ratio 41.0)".
    pub fn sentence(&self) -> String {
        let (lo, hi) = self.departure_pct;
        let name = self.feature.strip_prefix("log ").unwrap_or(self.feature);
        let size = if (hi - lo).abs() < 0.05 {
            format!("{lo:+.1} %")
        } else {
            format!("{lo:+.1} to {hi:+.1} %")
        };
        format!(
            "{name}: data {} the model in {} of {} conditions, by {size} (misfit ratio {:.1})",
            self.direction, self.conditions_in_direction, self.conditions, self.misfit_ratio
        )
    }
}

/// Features whose condition means depart beyond [`MISFIT_RATIO`] times their replicate scatter,
/// the largest ratio first, for `models` (one per test) against the data. The departures are
/// the raw ones, data minus model as measured (calibration errors included): the replicate
/// scatter they are judged against is then the scatter an engineer sees between replicates.
pub(crate) fn misses(judge: &Judge, models: &[Features]) -> Vec<Miss> {
    let res: Vec<Vec<Option<f64>>> = judge
        .cs
        .iter()
        .zip(models)
        .map(|(c, m)| {
            c.data
                .values
                .iter()
                .zip(&m.values)
                .map(|(d, m)| Some(d.as_ref()? - m.as_ref()?))
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        for (k, &feature) in kind.names().iter().enumerate() {
            if feature == "(unused)" {
                continue;
            }
            if let Some(m) = one_feature(judge, models, &res, kind, k, feature) {
                out.push(m);
            }
        }
    }
    out.sort_by(|a, b| b.misfit_ratio.total_cmp(&a.misfit_ratio));
    out
}

fn one_feature(
    judge: &Judge,
    models: &[Features],
    res: &[Vec<Option<f64>>],
    kind: FeatureKind,
    k: usize,
    feature: &'static str,
) -> Option<Miss> {
    let log = feature.starts_with("log ");
    let (mut between, mut within, mut n, mut groups) = (0.0, 0.0, 0usize, 0usize);
    let mut per_condition = Vec::new();
    for ci in 0..judge.n_cond {
        let members: Vec<usize> = (0..judge.n())
            .filter(|&i| judge.cond[i] == ci && judge.cs[i].data.kind == kind)
            .filter(|&i| res[i][k].is_some() && models[i].values[k].is_some() && judge.cs[i].data.values[k].is_some())
            .collect();
        if members.is_empty() {
            continue;
        }
        let e: Vec<f64> = members.iter().map(|&i| res[i][k].unwrap()).collect();
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        between += e.len() as f64 * mean * mean;
        within += e.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        n += e.len();
        groups += 1;
        let avg = |f: &dyn Fn(usize) -> f64| members.iter().map(|&i| f(i)).sum::<f64>() / members.len() as f64;
        let d = avg(&|i| judge.cs[i].data.values[k].unwrap());
        let m = avg(&|i| models[i].values[k].unwrap());
        let pct = if log {
            100.0 * ((d - m).exp() - 1.0)
        } else if m.abs() > 1e-12 {
            100.0 * (d / m - 1.0)
        } else {
            continue;
        };
        per_condition.push((judge.cs[members[0]].condition.clone(), pct));
    }
    if n <= groups || per_condition.is_empty() {
        return None;
    }
    let ratio = (between / groups as f64) / (within / (n - groups) as f64).max(1e-12);
    if ratio <= MISFIT_RATIO {
        return None;
    }
    let above = per_condition.iter().filter(|(_, p)| *p > 0.0).count();
    let below = per_condition.len() - above;
    let (direction, count) = if above >= below {
        ("above", above)
    } else {
        ("below", below)
    };
    let lo = per_condition.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let hi = per_condition.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    Some(Miss {
        kind,
        feature,
        direction,
        conditions_in_direction: count,
        conditions: per_condition.len(),
        departure_pct: (lo, hi),
        misfit_ratio: ratio,
        per_condition,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_miss_reads_as_a_sentence_with_its_direction_and_size() {
        let m = Miss {
            kind: FeatureKind::Drop,
            feature: "log pulse width 1",
            direction: "below",
            conditions_in_direction: 6,
            conditions: 6,
            departure_pct: (-5.7, -2.5),
            misfit_ratio: 45.3,
            per_condition: vec![("1M1".into(), -5.7), ("2-2".into(), -2.5)],
        };
        assert_eq!(
            m.sentence(),
            "pulse width 1: data below the model in 6 of 6 conditions, by -5.7 to -2.5 % (misfit ratio 45.3)"
        );
        let one = Miss {
            departure_pct: (12.0, 12.0),
            feature: "plastic strain 1",
            direction: "above",
            ..m
        };
        assert!(
            one.sentence()
                .starts_with("plastic strain 1: data above the model in 6 of 6 conditions, by +12.0 %")
        );
    }
}
