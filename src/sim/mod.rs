//! Time integration of the model: the drop test (MADLOT), the line that the FMU steps, the slow
//! tests (static pulls and creep tests), the parachute's two bodies on their lines, and the
//! one-body law the drop test and the parachute share.

pub mod body;
pub mod droptest;
pub mod line;
pub mod parachute;
pub mod rk4;
pub mod slow;
