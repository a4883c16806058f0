//! madlot: McCarty's empirical model of the dynamic tensile behaviour of nylon parachute
//! materials (AFFDL 1978), its MADLOT drop-test simulation, and the tools around them.
//!
//! The model ([`model`]) is kept free of any I/O, simulation or FMI code: it is one pure
//! function from a history and the inputs to the outputs and the next history.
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
pub mod campaign;
pub mod core;
#[cfg(feature = "lab")]
pub mod diagnose;
pub mod fmi;
#[cfg(feature = "lab")]
pub mod lab;
pub mod sim;

pub use crate::core::material::Material;
pub use crate::core::model::{Evaluation, History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
