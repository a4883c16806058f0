//! A parachute system: one `Parachute` and its N `NylonLine` instances wired port to port,
//! described once in a JSON file (`systems/*.json`, [`description`]) and written as the
//! System Structure Description of an SSP 1.0 file ([`ssd`]) that libcosim runs and that the
//! fmpy master of `systems/master.py` reads. `./fmu-build --system FILE` packages the SSP.

pub mod description;
pub mod ssd;

pub use description::{Component, System, SystemError, Value};
