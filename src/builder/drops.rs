//! A drop test as the chain's later stages read it: OKDATA's corrected motion turned into the
//! model's strains, with the creep strain the creep table gives along the measured load taken
//! out (`ELO = EL - EC`), and the landmarks of the first cycle.

use crate::builder::okdata::Motion;
use crate::campaign::Test;
use crate::core::material::Creep;
use serde::Serialize;

/// A load above this fraction of the test's peak counts as "under load" for the time under load
/// TF (the reading noise of a slack line must not add to it).
pub const UNDER_LOAD: f64 = 0.02;

/// One drop, processed.
#[derive(Debug, Clone, Serialize)]
pub struct Drop {
    pub id: String,
    pub condition: String,
    /// LO, ft.
    pub sample_length_ft: f64,
    /// in (1 for a cord).
    pub width_in: f64,
    pub mass_slug: f64,
    pub initial_velocity_ftps: f64,
    pub time_s: Vec<f64>,
    /// Load per unit width (the material's load unit).
    pub load: Vec<f64>,
    /// EL.
    pub strain: Vec<f64>,
    /// EC along the measured load.
    pub creep_strain: Vec<f64>,
    /// DELO, 1/s.
    pub strain_rate: Vec<f64>,
    /// TF, s.
    pub time_under_load: Vec<f64>,
    /// Index of the first peak of strain (the velocity's first turn).
    pub peak: usize,
    /// The first reloading after the first unloading, if the record has one: its first and last
    /// index (the velocity positive between them), and the time the line was slack before it.
    pub reload: Option<Reload>,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Reload {
    pub start: usize,
    pub end: usize,
    /// Time at no load between the first unloading and this reloading, s (0: continuously loaded).
    pub slack_s: f64,
}

impl Drop {
    /// ELO at sample k.
    pub fn elo(&self, k: usize) -> f64 {
        self.strain[k] - self.creep_strain[k]
    }

    /// ELM of the first cycle.
    pub fn elm(&self) -> f64 {
        self.elo(self.peak)
    }

    /// DELOMAX up to the first peak.
    pub fn delomax(&self) -> f64 {
        self.strain_rate[..=self.peak].iter().cloned().fold(0.0, f64::max)
    }

    /// The first unloading: from the peak to the load's end (under `UNDER_LOAD`) or the
    /// velocity's next turn.
    pub fn unloading(&self) -> std::ops::Range<usize> {
        let peak_load = self.load[self.peak];
        let n = self.time_s.len();
        let end = (self.peak + 1..n)
            .find(|&k| self.load[k] < UNDER_LOAD * peak_load || self.strain_rate[k] > 0.0)
            .unwrap_or(n);
        self.peak..end
    }

    /// A drop from OKDATA's motion, with EC integrated along its load through `creep`.
    pub fn new(
        test: &Test,
        width_in: f64,
        mass_slug: f64,
        initial_velocity_ftps: f64,
        m: &Motion,
        creep: &Creep,
    ) -> Option<Drop> {
        let sample_length_ft = test.sample_length_ft;
        let n = m.time_s.len();
        let load: Vec<f64> = m.load_lbf.iter().map(|f| f / width_in).collect();
        let peak_load = load.iter().cloned().fold(0.0, f64::max);
        let strain: Vec<f64> = m.displacement_ft.iter().map(|x| x / sample_length_ft).collect();
        let strain_rate: Vec<f64> = m.velocity_ftps.iter().map(|v| v / sample_length_ft).collect();
        let mut tf = vec![0.0; n];
        let mut ec = vec![0.0; n];
        for k in 1..n {
            let dt = m.time_s[k] - m.time_s[k - 1];
            let loaded = load[k] > UNDER_LOAD * peak_load;
            tf[k] = tf[k - 1] + if loaded { dt } else { 0.0 };
            let f = if loaded { load[k].max(0.0) } else { 0.0 };
            let f0 = if load[k - 1] > UNDER_LOAD * peak_load {
                load[k - 1].max(0.0)
            } else {
                0.0
            };
            // trapezoid of the rate, as the model's integrator sees a smooth load
            ec[k] = ec[k - 1] + 0.5 * dt * (creep.rate_at(tf[k - 1], f0) + creep.rate_at(tf[k], f));
        }
        let peak = (1..n).find(|&k| strain_rate[k] <= 0.0)?;
        let mut d = Drop {
            id: test.id.clone(),
            condition: test.condition.clone(),
            sample_length_ft,
            width_in,
            mass_slug,
            initial_velocity_ftps,
            time_s: m.time_s.clone(),
            load,
            strain,
            creep_strain: ec,
            strain_rate,
            time_under_load: tf,
            peak,
            reload: None,
        };
        d.reload = d.find_reload();
        Some(d)
    }

    fn find_reload(&self) -> Option<Reload> {
        let n = self.time_s.len();
        let start = (self.peak + 1..n).find(|&k| self.strain_rate[k] > 0.0)?;
        let end = (start..n).find(|&k| self.strain_rate[k] <= 0.0 || self.elo(k) >= self.elm())?;
        let peak_load = self.load[self.peak];
        // The line is slack from where the first unloading's load reaches the floor to where
        // the second loading leaves it. Both are read on the load smoothed over five samples,
        // and the second loading is found from where it passes a fifth of the first peak: a
        // slack line's reading noise crosses the floor now and then (a low drop's noise is
        // several percent of its peak), and neither a count of the samples below the floor
        // nor its first crossing is the time the line was slack.
        let s = smoothed(&self.load);
        let floor = UNDER_LOAD * peak_load;
        let slack = match (self.peak..end).find(|&k| s[k] <= floor) {
            None => 0.0,
            Some(off) => {
                let up = (off..end).find(|&k| s[k] > 0.2 * peak_load).unwrap_or(end);
                let rise = (off..up).rev().find(|&k| s[k] <= floor).map_or(off, |k| k + 1);
                self.time_s[rise.min(n - 1)] - self.time_s[off]
            }
        };
        (end > start + 5).then_some(Reload {
            start,
            end,
            slack_s: slack,
        })
    }
}

/// The load smoothed over five samples (centred; fewer at the ends).
fn smoothed(load: &[f64]) -> Vec<f64> {
    let n = load.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(2), (k + 3).min(n));
            load[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect()
}
