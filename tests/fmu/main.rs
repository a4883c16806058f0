//! NylonLine: the committed modelDescription, the state machine, FMU states, stepping, and the
//! packaged FMU through a second importer (the rust-fmi `fmi` crate); the Parachute unit; the
//! system file and its SSD.

mod blobs;
mod instantiation;
mod model_description;
mod parachute;
mod rust_importer;
mod sequences;
mod state;
mod state_machine;
mod steps;
mod support;
mod system;
