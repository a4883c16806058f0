//! The command line's value enums (the library's choices, named for clap) and the check of a
//! positive flag.

use madlot::core::model::HistoryPolicy;
use madlot::core::units::System;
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

/// A study on the command line: the library's [`study::Which`], whose ids and descriptions are
/// the possible values and their help.
#[derive(Clone, Copy)]
pub(crate) struct Study(pub study::Which);

const STUDIES: [Study; 8] = {
    let w = study::Which::ALL;
    [
        Study(w[0]),
        Study(w[1]),
        Study(w[2]),
        Study(w[3]),
        Study(w[4]),
        Study(w[5]),
        Study(w[6]),
        Study(w[7]),
    ]
};

impl clap::ValueEnum for Study {
    fn value_variants<'a>() -> &'a [Self] {
        &STUDIES
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.id()).help(self.0.describe()))
    }
}

/// `--dt` must resolve the motion: at most `limit`, the largest meaningful step of `what`.
pub(crate) fn check_step(dt: f64, limit: f64, what: &str) -> Result<(), String> {
    if dt <= limit {
        return Ok(());
    }
    Err(format!(
        "--dt {dt} s cannot resolve the motion: {what} needs a step of at most {limit:.2e} s ({} steps \
         to the first peak; leave --dt out for the command's default, docs/model.md)",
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

/// `--units`: the units the command reads and prints (the core's [`System`]).
#[derive(Clone, Copy, Default, clap::ValueEnum)]
pub(crate) enum Units {
    /// ft, slug, lbf, in (lbf/in for fabric loads), as in the report.
    #[default]
    British,
    /// m, kg, N, mm (N/cm for fabric loads, the unit of fabric strength).
    Si,
}

impl From<Units> for System {
    fn from(u: Units) -> Self {
        match u {
            Units::British => System::British,
            Units::Si => System::Si,
        }
    }
}
