//! The command line's value enums (the library's choices, named for clap) and the check of a
//! positive flag.

use madlot::core::model::HistoryPolicy;
use madlot::lab::study;
use madlot::sim::droptest::TurnChoice;

#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum History {
    Faithful,
    PerStep,
}

impl From<History> for HistoryPolicy {
    fn from(h: History) -> Self {
        match h {
            History::Faithful => HistoryPolicy::Faithful,
            History::PerStep => HistoryPolicy::PerStep,
        }
    }
}

/// The continuous-loading test (the library's [`TurnChoice`], named for the command line).
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum Turn {
    /// The listing's `M*32.155 - FTR` with the FTR of the previous call.
    Acceleration,
    /// From the strain-rate history alone (what the FMU must use: it knows no mass).
    StrainRate,
}

impl From<Turn> for TurnChoice {
    fn from(t: Turn) -> Self {
        match t {
            Turn::Acceleration => TurnChoice::Acceleration,
            Turn::StrainRate => TurnChoice::StrainRate,
        }
    }
}

/// The numerical studies (the library's [`study::Which`], named for the command line).
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum Study {
    /// Peak loads and strains of every cycle against the RK4 step.
    Convergence,
    /// History committed per step against mutated on every evaluation (the FORTRAN).
    History,
    /// The listing's acceleration test against the strain-rate form.
    Turn,
    /// Table 2 under the rejected readings of the garbled listings (second line of evidence).
    Transcription,
    /// `diagnose` on 40 null synthetic campaigns (nothing planted, correlated noise): how often
    /// it names a cause. Long: about 15 minutes on 2 cores.
    DiagnoseNull,
    /// `diagnose` on campaigns with reload stiffening (drops) and tertiary creep (with creep
    /// tests) planted at several sizes: how often it names the planted cause. Long: about 15
    /// minutes on 2 cores.
    DiagnoseDetection,
}

impl From<Study> for study::Which {
    fn from(s: Study) -> Self {
        match s {
            Study::Convergence => study::Which::Convergence,
            Study::History => study::Which::History,
            Study::Turn => study::Which::Turn,
            Study::Transcription => study::Which::Transcription,
            Study::DiagnoseNull => study::Which::DiagnoseNull,
            Study::DiagnoseDetection => study::Which::DiagnoseDetection,
        }
    }
}

/// `--dt` must resolve the motion: at most `limit`, the largest meaningful step of `what`.
pub(crate) fn check_step(dt: f64, limit: f64, what: &str) -> Result<(), String> {
    if dt <= limit {
        return Ok(());
    }
    Err(format!(
        "--dt {dt} s cannot resolve the motion: {what} needs a step of at most {limit:.2e} s ({} steps \
         to the first peak; the default 1e-5 s is converged, docs/model.md)",
        madlot::sim::droptest::MIN_STEPS_TO_PEAK
    ))
}

/// `--NAME` must be finite and above zero (clap parses the number, not its range).
pub(crate) fn check_positive(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("--{name} must be a positive number, got {v}"))
    }
}
