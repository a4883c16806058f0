//! The judgement of candidate causes on a campaign: linear fits from the signatures,
//! Gauss-Newton refinement of one or two parameters, grid search for a fit stuck at an edge,
//! profile-likelihood intervals, the audit-led judgement of a calibration error, and the
//! rupture candidate; each judged by its held-out gain (leave one condition out).

use crate::core::material::Material;
use crate::core::units::G;
use crate::diagnose::audit::AuditSummary;
use crate::diagnose::cases::{Case, model_features};
use crate::diagnose::catalog::{self, Candidate, Perturbation};
use crate::diagnose::features::{FeatureKind, Features};
use crate::diagnose::heldout::{self, Form, gain, percentile, profiled, signature};
use crate::diagnose::measurement::{DISPLACEMENT_CHANNEL_HZ, GALVANOMETER_DAMPING, LOAD_CHANNEL_HZ};
use crate::diagnose::recorded::Traces;
use rayon::prelude::*;

/// A candidate must cut the held-out error by at least this fraction (besides its interval
/// excluding zero and its parameter's interval excluding the neutral value).
pub const MIN_GAIN: f64 = 0.02;
/// Intervals of the grid searched when a one-parameter fit ends at an edge of its range.
pub const GRID: usize = 8;

/// One candidate's fit and held-out judgement, at the current stage.
pub(crate) struct CandidateEval {
    pub(crate) k: Candidate,
    /// Per-test forms in its parameter, at the stage's model (linear signatures).
    pub(crate) forms: Vec<Form>,
    pub(crate) heldout: Vec<f64>,
    pub(crate) estimate: f64,
    pub(crate) interval: (f64, f64),
    pub(crate) gain: f64,
    pub(crate) gain_ci: (f64, f64),
    pub(crate) identifiable: bool,
    /// The parameter fitted without each condition, per condition (what its held-out tests saw).
    pub(crate) loco: Vec<f64>,
    /// Accepted from the audit (a systematic calibration error) rather than the features alone.
    pub(crate) from_audit: bool,
}

/// Whether a recorded drop broke: over the last 40 % of the record the line carries less than
/// half the sled's weight (an intact line ends up holding it).
pub(crate) fn ruptured(tr: &Traces, mass: f64) -> bool {
    let n = tr.load_lbf.len();
    if n < 20 {
        return false;
    }
    let tail = &tr.load_lbf[(6 * n) / 10..];
    tail.iter().sum::<f64>() / (tail.len() as f64) < 0.5 * mass * G
}

/// The measured strain `offset` s after a drop's load peaked (NaN without a trace), linear
/// between samples.
fn strain_after_peak_load(c: &Case, offset: f64) -> f64 {
    c.data_traces.as_ref().map_or(f64::NAN, |tr| {
        let ip = tr
            .load_lbf
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |x| x.0);
        let t = tr.time_s[ip] + offset;
        let dt = tr.time_s[1] - tr.time_s[0];
        let k = ((t - tr.time_s[0]) / dt)
            .floor()
            .clamp(0.0, (tr.time_s.len() - 2) as f64) as usize;
        let a = ((t - tr.time_s[k]) / dt).clamp(0.0, 1.0);
        ((1.0 - a) * tr.displacement_ft[k] + a * tr.displacement_ft[k + 1]) / c.setup.sample_length_ft
    })
}

/// Rupture is not a smooth term: it is judged from the tests that broke. The strain at
/// rupture lies between the largest strain of the unbroken tests and the smallest peak strain
/// of the broken ones; held out, a condition is predicted with the strain from the others.
pub(crate) fn rupture_eval(
    cs: &[Case],
    cond: &[usize],
    base_cost: &[f64],
    boots: &[Vec<usize>],
    base: &Material,
) -> CandidateEval {
    let broke: Vec<bool> = cs
        .iter()
        .map(|c| c.data_traces.as_ref().is_some_and(|t| ruptured(t, c.setup.drop.mass)))
        .collect();
    // Strain when the load peaked, where a broken sample let go: the displacement channel is
    // read later by the difference of the galvanometer lags (2 zeta / w_n of each channel).
    let lag = 2.0 * GALVANOMETER_DAMPING / (2.0 * std::f64::consts::PI)
        * (1.0 / DISPLACEMENT_CHANNEL_HZ - 1.0 / LOAD_CHANNEL_HZ);
    let sample = |c: &Case| c.data_traces.as_ref().map_or(0.0, |tr| tr.time_s[1] - tr.time_s[0]);
    let peak_strain = |c: &Case| strain_after_peak_load(c, lag);
    let max_strain = |c: &Case| c.data.cycles.iter().map(|x| x.peak_strain).fold(0.0, f64::max);
    // The median over broken tests: each reading carries its own displacement gain error.
    let estimate_without = |skip: Option<usize>| -> Option<f64> {
        let mut v: Vec<f64> = cs
            .iter()
            .enumerate()
            .filter(|(i, _)| broke[*i] && skip.is_none_or(|c| cond[*i] != c))
            .map(|(_, c)| peak_strain(c))
            .collect();
        if v.is_empty() {
            return None;
        }
        Some(percentile(&mut v, 0.5))
    };
    let info = Candidate::Rupture.info();
    let n_cond = cond.iter().max().map_or(0, |m| m + 1);
    let Some(estimate) = estimate_without(None) else {
        return CandidateEval {
            k: Candidate::Rupture,
            forms: Vec::new(),
            heldout: base_cost.to_vec(),
            estimate: info.neutral,
            interval: (info.neutral, info.neutral),
            gain: 0.0,
            gain_ci: (0.0, 0.0),
            identifiable: true,
            loco: vec![info.neutral; n_cond],
            from_audit: false,
        };
    };
    let lower = cs
        .iter()
        .enumerate()
        .filter(|(i, _)| !broke[*i])
        .map(|(_, c)| max_strain(c))
        .fold(0.0, f64::max);
    // the break lies within a sample either side of the load peak
    let (lo_b, hi_b) =
        cs.iter()
            .enumerate()
            .filter(|(i, _)| broke[*i])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |m, (_, c)| {
                (
                    m.0.min(strain_after_peak_load(c, lag - sample(c))),
                    m.1.max(strain_after_peak_load(c, lag + 2.0 * sample(c))),
                )
            });
    let heldout: Vec<f64> = cs
        .par_iter()
        .enumerate()
        .map(|(i, case)| match estimate_without(Some(cond[i])) {
            None => base_cost[i],
            Some(e) => {
                let mut p = Perturbation::default();
                p.add(Candidate::Rupture, e);
                profiled(&case.data, &model_features(base, case, &p), &[]).c
            }
        })
        .collect();
    let (g, gci) = gain(base_cost, &heldout, boots);
    CandidateEval {
        k: Candidate::Rupture,
        forms: Vec::new(),
        heldout,
        estimate,
        interval: (lo_b.max(lower).min(estimate), hi_b.max(estimate)),
        gain: g,
        gain_ci: gci,
        identifiable: true,
        loco: (0..n_cond)
            .map(|c| estimate_without(Some(c)).unwrap_or(info.neutral))
            .collect(),
        from_audit: false,
    }
}
/// A fit of one or two candidates together (Gauss-Newton), with its held-out judgement.
#[derive(Debug, Clone)]
pub(crate) struct Fit {
    pub(crate) ks: Vec<Candidate>,
    pub(crate) estimate: Vec<f64>,
    /// The bootstrap interval, widened to the linearized standard error.
    pub(crate) interval: Vec<(f64, f64)>,
    /// The bootstrap interval alone.
    pub(crate) boot_interval: Vec<(f64, f64)>,
    /// Per condition, the parameters fitted without it.
    pub(crate) loco_values: Vec<Vec<f64>>,
    pub(crate) heldout: Vec<f64>,
    pub(crate) gain: f64,
    pub(crate) gain_ci: (f64, f64),
}

/// The campaign prepared for judgement: its cases, their conditions and the bootstrap draws.
pub(crate) struct Judge<'a> {
    pub(crate) base: &'a Material,
    /// Integration step of the drops, s.
    pub(crate) dt: f64,
    pub(crate) cs: Vec<Case>,
    pub(crate) cond: Vec<usize>,
    pub(crate) n_cond: usize,
    pub(crate) boots: Vec<Vec<usize>>,
    pub(crate) progress: &'a dyn super::Progress,
}

impl Judge<'_> {
    pub(crate) fn n(&self) -> usize {
        self.cs.len()
    }

    pub(crate) fn models(&self, pert: &Perturbation) -> Vec<Features> {
        self.cs
            .par_iter()
            .map(|case| {
                let f = model_features(self.base, case, pert);
                self.progress.tick();
                f
            })
            .collect()
    }

    pub(crate) fn costs(&self, models: &[Features]) -> Vec<f64> {
        self.cs
            .iter()
            .zip(models)
            .map(|(case, m)| profiled(&case.data, m, &[]).c)
            .collect()
    }

    /// Condition-mean misfit over replicate scatter (None without replicates).
    pub(crate) fn misfit(&self, models: &[Features]) -> Option<f64> {
        self.misfit_over(models, &vec![true; self.n()])
    }

    /// [`Judge::misfit`] over the tests `keep` marks.
    pub(crate) fn misfit_over(&self, models: &[Features], keep: &[bool]) -> Option<f64> {
        let costs = self.costs(models);
        let own: Vec<f64> = (0..self.n()).filter(|&i| keep[i]).map(|i| costs[i]).collect();
        let groups: Vec<Vec<usize>> = (0..self.n_cond)
            .map(|ci| {
                (0..self.n())
                    .filter(|&i| keep[i] && self.cond[i] == ci)
                    .collect::<Vec<_>>()
            })
            .filter(|m| !m.is_empty())
            .collect();
        let of_means: Vec<f64> = groups
            .iter()
            .map(|members| {
                // the condition mean of data and of model, over the features all replicates have
                let kind = self.cs[members[0]].data.kind;
                let avg = |rows: &[&Features]| {
                    let mut v = vec![None; kind.slots()];
                    for (k, slot) in v.iter_mut().enumerate() {
                        let xs: Vec<f64> = rows.iter().filter_map(|f| f.values.get(k).copied().flatten()).collect();
                        if xs.len() == members.len() && !xs.is_empty() {
                            *slot = Some(xs.iter().sum::<f64>() / xs.len() as f64);
                        }
                    }
                    Features {
                        kind,
                        values: v,
                        cycles: Vec::new(),
                    }
                };
                let d = avg(&members.iter().map(|&i| &self.cs[i].data).collect::<Vec<_>>());
                let m = avg(&members.iter().map(|&i| &models[i]).collect::<Vec<_>>());
                profiled(&d, &m, &[]).c * members.len() as f64
            })
            .collect();
        heldout::misfit_ratio(&own, &of_means, groups.len())
    }

    /// Per test, whether the sample broke in the data: a drop whose line let go, or a creep
    /// test whose record ends more than 1 % before the baseline's (which never breaks).
    pub(crate) fn broke(&self, base_models: &[Features]) -> Vec<bool> {
        self.cs
            .iter()
            .zip(base_models)
            .map(|(c, m)| match c.data.kind {
                FeatureKind::Creep => {
                    let slot = crate::diagnose::slowtest::CREEP_NAMES
                        .iter()
                        .position(|n| *n == "log record length (s)");
                    slot.is_some_and(|k| matches!((c.data.values[k], m.values[k]), (Some(d), Some(b)) if d < b - 0.01))
                }
                _ => c.data_traces.as_ref().is_some_and(|t| ruptured(t, c.setup.drop.mass)),
            })
            .collect()
    }

    /// One candidate, linear about the stage's models `at` with the signature from the baseline
    /// pair of simulations `(m0, m1)`: fit, held-out gain, interval.
    pub(crate) fn linear(&self, k: Candidate, at: &[Features], sims: &[(Features, Features)]) -> CandidateEval {
        let info = k.info();
        let forms: Vec<Form> = self
            .cs
            .iter()
            .zip(sims)
            .zip(at)
            .map(|((case, (m0, m1)), m)| profiled(&case.data, m, &[signature(m0, m1, info.step)]))
            .collect();
        let (lo, hi) = ([info.range.0 - info.neutral], [info.range.1 - info.neutral]);
        let (heldout, steps) = heldout::loco(&forms, &self.cond, self.n_cond, &lo, &hi);
        let before: Vec<f64> = forms.iter().map(|f| f.c).collect();
        let (g, gci) = gain(&before, &heldout, &self.boots);
        let fit =
            |ix: &mut dyn Iterator<Item = usize>| info.neutral + heldout::fit(&heldout::total(&forms, ix), &lo, &hi)[0];
        let estimate = fit(&mut (0..self.n()));
        let mut bs: Vec<f64> = self.boots.iter().map(|ix| fit(&mut ix.iter().copied())).collect();
        let interval = (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975));
        // Identifiable: across its plausible range the signature can move the features by more
        // than their scatter, summed over the campaign.
        let width = (info.range.1 - info.range.0).max(info.step);
        let reach: f64 = forms.iter().map(|f| f.a[0]).sum::<f64>() * width * width / 4.0;
        CandidateEval {
            k,
            forms,
            heldout,
            estimate,
            interval,
            gain: g,
            gain_ci: gci,
            identifiable: reach > self.n() as f64,
            loco: steps.iter().map(|d| info.neutral + d[0]).collect(),
            from_audit: false,
        }
    }

    /// Gauss-Newton fit of `ks` together on top of `prior`, from `start`: signatures are
    /// recomputed at the estimate until the step is small; held-out costs come from
    /// leave-one-condition-out fits linearized at the final estimate. The interval is the
    /// bootstrap over tests, widened where needed to the least-squares standard error with the
    /// residual variance estimated from the fit.
    pub(crate) fn refine(&self, ks: &[Candidate], start: &[f64], prior: &Perturbation, before: &[f64]) -> Fit {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let p = ks.len();
        let (mut theta, mut forms) = self.gauss_newton(ks, start, prior);
        // A threshold term ending at an edge of its range may be a step that overshot a cliff
        // in the cost (tertiary creep runs away once its onset is reached): search a grid of the
        // range for the lowest cost, and start again from there if it lies inside.
        // (only where it could matter: the fit at the edge cuts the held-out error by MIN_GAIN)
        let edge_gain = || {
            let (lo, hi) = self.bounds(&infos, &theta);
            let (held, _) = heldout::loco(&forms, &self.cond, self.n_cond, &lo, &hi);
            let (b, a) = (before.iter().sum::<f64>(), held.iter().sum::<f64>());
            if b > 0.0 { 1.0 - a / b } else { 0.0 }
        };
        if p == 1 && ks[0].has_threshold() && at_edge(ks[0], theta[0]) && edge_gain() >= MIN_GAIN {
            let here: f64 = forms.iter().map(|f| f.c).sum();
            let range = infos[0].range;
            // a coarse grid over the range, then a fine one around its best point (a term like
            // tertiary creep has a cliff in its cost where a break enters the records)
            let grid = |lo: f64, hi: f64| -> Vec<(f64, f64)> {
                (0..=GRID)
                    .map(|g| lo + (hi - lo) * g as f64 / GRID as f64)
                    .map(|v| (v, self.total_cost(ks, &[v], prior)))
                    .collect()
            };
            let best = |g: &[(f64, f64)]| (0..g.len()).min_by(|&x, &y| g[x].1.total_cmp(&g[y].1)).unwrap_or(0);
            let coarse = grid(range.0, range.1);
            let h = (range.1 - range.0) / GRID as f64;
            let c = coarse[best(&coarse)].0;
            let fine = grid((c - h).max(range.0), (c + h).min(range.1));
            let b = best(&fine);
            if b > 0 && b < GRID && fine[b].1 < here {
                // the vertex of the parabola through the best point and its neighbours, and the
                // forms linearized there with a step of a quarter of the fine grid's spacing
                let hf = fine[1].0 - fine[0].0;
                let (c0, c1, c2) = (fine[b - 1].1, fine[b].1, fine[b + 1].1);
                let curv = c0 - 2.0 * c1 + c2;
                let shift = if curv > 0.0 { 0.5 * hf * (c0 - c2) / curv } else { 0.0 };
                theta[0] = fine[b].0 + shift.clamp(-hf, hf);
                forms = self.linearize_with(ks, &theta, prior, &[(hf / 4.0).min(infos[0].step)]);
            }
        }
        let (lo, hi) = self.bounds(&infos, &theta);
        let (heldout, steps) = heldout::loco(&forms, &self.cond, self.n_cond, &lo, &hi);
        let loco_values: Vec<Vec<f64>> = steps
            .iter()
            .map(|d| theta.iter().zip(d).map(|(t, x)| t + x).collect())
            .collect();
        let (g, gci) = gain(before, &heldout, &self.boots);
        let all = heldout::total(&forms, &mut (0..self.n()));
        let dof = forms
            .iter()
            .map(|f| f.used as f64 - 2.0)
            .sum::<f64>()
            .max(p as f64 + 1.0)
            - p as f64;
        let var = all.c / dof;
        let se = standard_errors(&all.a, p, var);
        let boot_fits: Vec<Vec<f64>> = self
            .boots
            .iter()
            .map(|ix| heldout::fit(&heldout::total(&forms, &mut ix.iter().copied()), &lo, &hi))
            .collect();
        let boot_interval: Vec<(f64, f64)> = (0..p)
            .map(|i| {
                let mut bs: Vec<f64> = boot_fits.iter().map(|d| theta[i] + d[i]).collect();
                (percentile(&mut bs, 0.025), percentile(&mut bs, 0.975))
            })
            .collect();
        let interval = (0..p)
            .map(|i| {
                (
                    boot_interval[i].0.min(theta[i] - 1.96 * se[i]).max(infos[i].range.0),
                    boot_interval[i].1.max(theta[i] + 1.96 * se[i]).min(infos[i].range.1),
                )
            })
            .collect();
        Fit {
            ks: ks.to_vec(),
            estimate: theta,
            interval,
            boot_interval,
            loco_values,
            heldout,
            gain: g,
            gain_ci: gci,
        }
    }

    /// The perturbation `prior` with `ks` set to `theta`.
    pub(crate) fn with(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> Perturbation {
        let mut q = prior.clone();
        for (k, v) in ks.iter().zip(theta) {
            q.add(*k, *v);
        }
        q
    }

    /// The campaign's total profiled cost with `ks` at `theta` on top of `prior`.
    pub(crate) fn total_cost(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> f64 {
        let models = self.models(&self.with(ks, theta, prior));
        self.costs(&models).iter().sum()
    }

    /// Per-test forms at `theta`, with signatures from one finite-difference step per parameter
    /// (the catalog's).
    pub(crate) fn linearize(&self, ks: &[Candidate], theta: &[f64], prior: &Perturbation) -> Vec<Form> {
        let steps: Vec<f64> = ks.iter().map(|k| k.info().step).collect();
        self.linearize_with(ks, theta, prior, &steps)
    }

    /// The same with given finite-difference steps (taken backwards where a step would leave
    /// the range).
    pub(crate) fn linearize_with(
        &self,
        ks: &[Candidate],
        theta: &[f64],
        prior: &Perturbation,
        step: &[f64],
    ) -> Vec<Form> {
        self.forms(ks, theta, prior, step, None)
    }

    /// The per-test forms at `theta`; `at`: the models there, if already simulated.
    fn forms(
        &self,
        ks: &[Candidate],
        theta: &[f64],
        prior: &Perturbation,
        step: &[f64],
        at: Option<Vec<Features>>,
    ) -> Vec<Form> {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let steps: Vec<f64> = (0..ks.len())
            .map(|i| {
                if theta[i] + step[i] <= infos[i].range.1 {
                    step[i]
                } else {
                    -step[i]
                }
            })
            .collect();
        let mut perts: Vec<Perturbation> = (0..ks.len())
            .map(|i| {
                let mut t = theta.to_vec();
                t[i] += steps[i];
                self.with(ks, &t, prior)
            })
            .collect();
        if at.is_none() {
            perts.insert(0, self.with(ks, theta, prior));
        }
        let mut sims = self.simulate_all(&perts);
        // each case's runs as [the model at theta, then one per moved parameter]
        if let Some(at) = at {
            sims.iter_mut().zip(at).for_each(|(s, m0)| s.insert(0, m0));
        }
        self.cs
            .iter()
            .zip(&sims)
            .map(|(case, s)| {
                let (m0, moved) = s.split_first().expect("the model at theta");
                let sigs: Vec<Vec<f64>> = moved.iter().zip(&steps).map(|(m1, h)| signature(m0, m1, *h)).collect();
                profiled(&case.data, m0, &sigs)
            })
            .collect()
    }

    /// Every case's model under each of `perts`, as `[case][perturbation]`: one task per
    /// simulation (not per case), so that both cores stay busy to the end of the batch.
    pub(crate) fn simulate_all(&self, perts: &[Perturbation]) -> Vec<Vec<Features>> {
        let np = perts.len();
        let mut flat = (0..self.n() * np)
            .into_par_iter()
            .map(|t| {
                let f = model_features(self.base, &self.cs[t / np], &perts[t % np]);
                self.progress.tick();
                f
            })
            .collect::<Vec<_>>()
            .into_iter();
        (0..self.n()).map(|_| flat.by_ref().take(np).collect()).collect()
    }

    /// Gauss-Newton from `start`, within the plausible ranges: the estimate and the forms
    /// linearized there.
    pub(crate) fn gauss_newton(&self, ks: &[Candidate], start: &[f64], prior: &Perturbation) -> (Vec<f64>, Vec<Form>) {
        let infos: Vec<catalog::Info> = ks.iter().map(|k| k.info()).collect();
        let steps: Vec<f64> = infos.iter().map(|i| i.step).collect();
        let mut theta = start.to_vec();
        let mut forms = self.linearize(ks, &theta, prior);
        // A step that raises the cost is not taken: a single term's step is halved (at most
        // twice) first, since its cost need not be quadratic over a whole step (a reload exponent
        // that a second effect's misfit pulls on swings about its minimum); a pair stops there
        // (a pair that does not fit the data wanders; its steps are costly). A threshold term's
        // cost has cliffs (a break entering the records) that a step must be free to cross: it
        // is not guarded, and `refine` searches its range when it ends at an edge. At most eight
        // steps for a single term, five for a pair.
        let (iterations, halvings) = if ks.len() > 1 { (5, Some(0)) } else { (8, Some(2)) };
        let halvings = halvings.filter(|_| !ks.iter().any(|k| k.has_threshold()));
        for _ in 0..iterations {
            let (lo, hi) = self.bounds(&infos, &theta);
            let d = heldout::fit(&heldout::total(&forms, &mut (0..self.n())), &lo, &hi);
            if (0..ks.len()).all(|i| d[i].abs() < infos[i].step / 20.0) {
                break;
            }
            let step = |fraction: f64| -> Vec<f64> {
                (0..ks.len())
                    .map(|i| (theta[i] + fraction * d[i]).clamp(infos[i].range.0, infos[i].range.1))
                    .collect()
            };
            let Some(halvings) = halvings else {
                theta = step(1.0);
                forms = self.forms(ks, &theta, prior, &steps, None);
                continue;
            };
            let here: f64 = forms.iter().map(|x| x.c).sum();
            // the cost needs the models only: a step refused costs no signatures
            let taken = (0..=halvings).find_map(|h| {
                let next = step(0.5f64.powi(h));
                let models = self.models(&self.with(ks, &next, prior));
                (self.costs(&models).iter().sum::<f64>() <= here).then_some((next, models))
            });
            let Some((next, models)) = taken else { break };
            forms = self.forms(ks, &next, prior, &steps, Some(models));
            theta = next;
        }
        (theta, forms)
    }

    /// Steps that keep each parameter within its plausible range, from `theta`.
    pub(crate) fn bounds(&self, infos: &[catalog::Info], theta: &[f64]) -> (Vec<f64>, Vec<f64>) {
        (
            infos.iter().zip(theta).map(|(i, t)| i.range.0 - t).collect(),
            infos.iter().zip(theta).map(|(i, t)| i.range.1 - t).collect(),
        )
    }

    /// The profile-likelihood interval of one accepted cause: the parameter values whose total
    /// cost stays within the 95 % chi-square bound (one degree of freedom, 3.84) of the
    /// minimum, in units of the residual variance. Unlike the linearized interval it follows a
    /// term that saturates (a longer relaxation time that looks the same in these tests).
    pub(crate) fn profile(&self, k: Candidate, estimate: f64, prior: &Perturbation) -> (f64, f64) {
        let info = k.info();
        let cost_at = |v: f64| -> (f64, usize) {
            let mut q = prior.clone();
            q.add(k, v);
            let models = self.models(&q);
            let forms: Vec<Form> = self
                .cs
                .iter()
                .zip(&models)
                .map(|(case, m)| profiled(&case.data, m, &[]))
                .collect();
            (forms.iter().map(|f| f.c).sum(), forms.iter().map(|f| f.used).sum())
        };
        let (c0, used) = cost_at(estimate);
        let dof = (used as f64 - 2.0 * self.n() as f64 - 1.0).max(1.0);
        let limit = c0 + 3.84 * c0 / dof;
        // walk out in doubling steps until the cost passes the limit, then bisect
        let side = |dir: f64| -> f64 {
            let edge = if dir > 0.0 { info.range.1 } else { info.range.0 };
            let mut inside = estimate;
            let mut h = info.step / 4.0;
            loop {
                let v = (inside + dir * h).clamp(info.range.0, info.range.1);
                if cost_at(v).0 > limit {
                    let mut out = v;
                    for _ in 0..4 {
                        let mid = 0.5 * (inside + out);
                        if cost_at(mid).0 > limit {
                            out = mid;
                        } else {
                            inside = mid;
                        }
                    }
                    return inside;
                }
                inside = v;
                if v == edge {
                    return edge;
                }
                h *= 2.0;
            }
        };
        (side(-1.0), side(1.0))
    }

    /// The audit-led judgement of a rig candidate: its value is the audit's campaign mean, and
    /// held out, a condition is corrected with the mean of the other conditions' readings.
    pub(crate) fn audit_led(
        &self,
        e: &CandidateEval,
        readings: &[Option<f64>],
        summary: &AuditSummary,
    ) -> CandidateEval {
        let to_param = |v: f64| {
            if e.k == Candidate::ChannelLag { v } else { v.exp() - 1.0 }
        };
        let neutral = e.k.info().neutral;
        let per_cond: Vec<f64> = (0..self.n_cond)
            .map(|c| {
                let others: Vec<f64> = (0..self.n())
                    .filter(|&j| self.cond[j] != c)
                    .filter_map(|j| readings[j])
                    .collect();
                if others.is_empty() {
                    neutral
                } else {
                    to_param(others.iter().sum::<f64>() / others.len() as f64)
                }
            })
            .collect();
        let held: Vec<f64> = (0..self.n())
            .map(|i| e.forms[i].at(&[per_cond[self.cond[i]] - neutral]))
            .collect();
        let before: Vec<f64> = e.forms.iter().map(|f| f.c).collect();
        let (g, gci) = gain(&before, &held, &self.boots);
        CandidateEval {
            k: e.k,
            forms: e.forms.clone(),
            heldout: held,
            estimate: summary.mean,
            interval: summary.interval,
            gain: g,
            gain_ci: gci,
            identifiable: true,
            loco: per_cond,
            from_audit: true,
        }
    }
}

/// Standard errors from the summed form's matrix (`A^-1` times the residual variance).
pub(crate) fn standard_errors(a: &[f64], p: usize, var: f64) -> Vec<f64> {
    match p {
        1 if a[0] > 0.0 => vec![(var / a[0]).sqrt()],
        2 => {
            let det = a[0] * a[3] - a[1] * a[2];
            if det > 0.0 {
                vec![(var * a[3] / det).sqrt(), (var * a[0] / det).sqrt()]
            } else {
                vec![f64::INFINITY; 2]
            }
        }
        _ => vec![f64::INFINITY; p],
    }
}

/// Whether an estimate sits at the edge of its candidate's plausible range.
pub(crate) fn at_edge(k: Candidate, v: f64) -> bool {
    let info = k.info();
    let span = info.range.1 - info.range.0;
    k != Candidate::Rupture && ((v - info.range.0).abs() < 1e-6 * span || (v - info.range.1).abs() < 1e-6 * span)
}

pub(crate) fn excludes_neutral(k: Candidate, interval: (f64, f64)) -> bool {
    let n = k.info().neutral;
    !n.is_finite() || n < interval.0 || n > interval.1
}

/// A single candidate passes: identifiable, held-out gain of at least MIN_GAIN with its interval
/// above zero (for an audit-led calibration error, the audit is the independent evidence and
/// the gain need only be positive), parameter interval excluding neutral, not pinned at the edge.
pub(crate) fn passes(e: &CandidateEval) -> bool {
    let enough = if e.from_audit { e.gain > 0.0 } else { e.gain >= MIN_GAIN };
    e.identifiable && enough && e.gain_ci.0 > 0.0 && excludes_neutral(e.k, e.interval) && !at_edge(e.k, e.estimate)
}
