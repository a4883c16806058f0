//! madlot: McCarty's empirical model of the dynamic tensile behaviour of nylon parachute
//! materials (AFFDL 1978), its MADLOT drop-test simulation, and the tools around them.
//!
//! The model ([`model`]) is kept free of any I/O, simulation or FMI code: it is one pure
//! function from a history and the inputs to the outputs and the next history.

pub mod droptest;
pub mod fortran;
pub mod material;
pub mod model;
pub mod plot;
pub mod spline;
pub mod study;
pub mod table2;

pub use material::Material;
pub use model::{Evaluation, History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest};
