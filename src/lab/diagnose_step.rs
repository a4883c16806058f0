//! What integration step `diagnose` needs: the same campaigns (null, one planted cause of each
//! kind, a pair) diagnosed at several steps, each held against the finest step in the units a
//! verdict is read in: the verdict, each estimate's shift in half-widths of its interval, each
//! held-out gain's shift in percentage points (`madlot study diagnose-step`, docs/performance.md).

use crate::diagnose::catalog::Candidate;
use crate::diagnose::synth::{SynthConfig, hidden_effect, planted_pair, synthesize};
use crate::diagnose::{DiagnoseConfig, Diagnosis, diagnose};
use std::time::Instant;

/// The steps compared, s; the first is the reference.
pub const STEPS: [f64; 4] = [1e-5, 2e-5, 4e-5, 5e-5];

/// One campaign of the study: a name, the material, the planted effects, the seed, slow tests.
struct Setup {
    name: String,
    cfg: SynthConfig,
}

fn campaigns() -> Vec<Setup> {
    // the null study's materials and seeds (seed % 3: warp, fill, cord)
    let mut v: Vec<Setup> = [(1001, "warp"), (1002, "fill"), (1003, "cord")]
        .into_iter()
        .map(|(seed, material)| Setup {
            name: format!("null {material} {seed}"),
            cfg: SynthConfig::new(material, vec![], seed),
        })
        .collect();
    // one of each kind of cause, drawn as the hidden-effect tests draw them
    let drawn = [
        (Candidate::ReloadStiffening, 1, false),
        (Candidate::ResidualStrainScale, 2, false),
        (Candidate::DampingScale, 3, false),
        (Candidate::RailFriction, 4, false),
        // the hidden-effect test's friction (`rail_friction_is_found_or_left_ambiguous`): its
        // verdict is on the edge of the margin against damping_scale
        (Candidate::RailFriction, 1, false),
        (Candidate::ChannelLag, 5, false),
        (Candidate::PrimaryCreepScale, 6, true),
        (Candidate::StiffnessScale, 7, true),
        (Candidate::TertiaryCreep, 8, true),
    ];
    for (k, seed, slow) in drawn {
        let (material, effect) = hidden_effect(k, seed);
        let mut cfg = SynthConfig::new(material, vec![effect], seed);
        cfg.slow_tests = slow;
        v.push(Setup {
            name: format!(
                "{}={:.4} {material} {seed}{}",
                k.id(),
                effect.value,
                if slow { " +slow" } else { "" }
            ),
            cfg,
        });
    }
    // the pair of the diagnose bench
    let cfg = planted_pair();
    let effects: Vec<String> = cfg
        .effects
        .iter()
        .map(|e| format!("{}={}", e.candidate.id(), e.value))
        .collect();
    v.push(Setup {
        name: format!("{} {} {}", effects.join(" + "), cfg.material, cfg.seed),
        cfg,
    });
    v
}

/// How many diagnoses the study runs (for a progress bar).
pub fn count() -> usize {
    campaigns().len() * STEPS.len()
}

/// The largest shift of any candidate's estimate from the reference's, in half-widths of the
/// reference's interval (infinite where a fixed estimate moved), with the candidate's id; and the
/// largest shift of a held-out gain, percentage points.
fn shifts(d: &Diagnosis, reference: &Diagnosis) -> ((f64, &'static str), f64) {
    let mut est = (0.0f64, "-");
    let mut gain = 0.0f64;
    for r in &reference.candidates {
        let Some(c) = d.candidates.iter().find(|c| c.id == r.id) else {
            continue;
        };
        gain = gain.max((c.heldout_gain_pct - r.heldout_gain_pct).abs());
        if !(r.estimate.is_finite() && c.estimate.is_finite()) {
            if r.estimate != c.estimate {
                est = (f64::INFINITY, r.id);
            }
            continue;
        }
        let half = 0.5 * (r.interval.1 - r.interval.0);
        let delta = (c.estimate - r.estimate).abs();
        let s = if half > 0.0 {
            delta / half
        } else if delta > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        if s > est.0 {
            est = (s, r.id);
        }
    }
    (est, gain)
}

fn verdict(d: &Diagnosis) -> String {
    let causes: Vec<String> = d
        .verdict
        .causes
        .iter()
        .map(|id| match d.candidates.iter().find(|c| c.id == *id) {
            Some(c) if d.verdict.status == crate::diagnose::Status::Found => format!("{id} {:.4}", c.estimate),
            _ => id.to_string(),
        })
        .collect();
    format!("{} {}", d.verdict.status, causes.join(" + "))
}

/// The study's markdown: one row per campaign and step.
pub fn run(tick: &(dyn Fn() + Sync)) -> String {
    let mut s = format!(
        "Each campaign (18 drop tests; `+slow`: with 6 creep tests and 2 static pulls) diagnosed at the steps {}; \
each held against the first: the verdict, the largest shift of any candidate's estimate in half-widths of \
its interval at the reference step (which candidate), and the largest shift of any candidate's held-out gain, \
percentage points. Wall time on this machine.\n\n\
| campaign | step, s | wall, s | verdict | same verdict | largest estimate shift, half-widths | largest gain shift, points |\n\
|---|---:|---:|---|---|---:|---:|\n",
        STEPS.map(|x| format!("{x:e}")).join(", ")
    );
    for c in campaigns() {
        let (campaign, _) = synthesize(&c.cfg).expect("built-in material");
        let mut reference: Option<Diagnosis> = None;
        for dt in STEPS {
            let t = Instant::now();
            let d = diagnose(
                &campaign,
                &DiagnoseConfig {
                    dt,
                    ..Default::default()
                },
                &|| {},
            );
            let wall = t.elapsed().as_secs_f64();
            tick();
            let v = verdict(&d);
            let row = match &reference {
                None => format!("| {} | {dt:e} | {wall:.1} | {v} | reference | | |\n", c.name),
                Some(r) => {
                    let ((e, which), g) = shifts(&d, r);
                    let same = d.verdict.status == r.verdict.status && d.verdict.causes == r.verdict.causes;
                    format!(
                        "| {} | {dt:e} | {wall:.1} | {v} | {} | {e:.2} ({which}) | {g:.1} |\n",
                        c.name,
                        if same { "yes" } else { "**no**" }
                    )
                }
            };
            s.push_str(&row);
            if reference.is_none() {
                reference = Some(d);
            }
        }
    }
    s
}
