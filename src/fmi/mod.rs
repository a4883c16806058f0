//! `NylonLine.fmu`: the line ([`crate::sim::line`]) as an FMI 2.0 Co-Simulation unit.
//!
//! Split as in the Reference FMUs: [`variables`] is the one table of variables (the source of
//! `modelDescription.xml`, written by [`description`]); [`instance`] holds the state machine,
//! get/set rules, logging and FMU states in safe Rust; [`exports`] is the C ABI, checked
//! against the header typedefs of [`ffi`] at compile time. No global mutable state: everything
//! lives in the instance, so instances on different threads are independent.

pub mod description;
pub mod exports;
pub mod ffi;
pub mod logging;
pub mod nylon_line;
pub mod parachute;
pub mod parachute_variables;
pub mod slave;
pub mod variables;
