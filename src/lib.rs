//! madlot: McCarty's empirical model of the dynamic tensile behaviour of nylon parachute
//! materials (AFFDL 1978), its MADLOT drop-test simulation, and the tools around them.
//!
//! The layers, each importing only those before it (docs/architecture.md):
//!
//! - [`core`]: the report's model, free of any I/O, time integration or FMI code: the force law
//!   is one pure function from a history and the inputs to the outputs and the next history;
//! - [`sim`]: time integration (one RK4 step): the drop test, the line the FMU steps, slow tests;
//! - [`fmi`]: the FMI 2.0 glue of `NylonLine.fmu` around [`sim::line`];
//! - [`campaign`] (feature `campaign`, part of `lab`): measured data, the campaign format and Table 2's records;
//! - [`diagnose`] (feature `campaign`): what the simulation gets wrong on a campaign, and why;
//! - [`builder`] (feature `lab`): a material model from a campaign of tests (the report's chain);
//! - [`lab`] (feature `lab`): Table 2 reproduced, studies, plots and the diagnosis report.
//!
//! The command line (`src/cli/`) is the `madlot` binary's, not the library's.
//!
//! ```
//! use madlot::sim::droptest::{self, DropTest, RunConfig};
//! use madlot::{Material, Model, Options, Sample};
//!
//! // Table 2, test 8-2: cord, LO 3.28 ft, dropped 2.86 ft with 0.274 slug.
//! let cord = Material::builtin("cord").unwrap();
//! let model = Model::new(cord, Sample { length: 3.28, width: 1.0 }, Options::default());
//! let cfg = RunConfig { duration: 0.5, ..RunConfig::default() };
//! let run = droptest::run(&model, &DropTest::free_drop(0.274, 2.86), &cfg);
//! // Measured: 125.3 lbf at strain 0.165; the model is within 5 % of both.
//! assert!((run.peak_load_lbf / 125.3 - 1.0).abs() < 0.05);
//! assert!((run.peak_strain / 0.165 - 1.0).abs() < 0.05);
//! ```

// Numerical code indexes several arrays in step; index loops read better than zipped iterators.
#![allow(clippy::needless_range_loop)]

#[cfg(feature = "lab")]
pub mod builder;
#[cfg(feature = "campaign")]
pub mod campaign;
pub mod core;
#[cfg(feature = "campaign")]
pub mod diagnose;
pub mod fmi;
#[cfg(feature = "lab")]
pub mod lab;
pub mod sim;
pub mod system;

pub use crate::core::material::Material;
pub use crate::core::model::{Evaluation, History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
