//! Time integration of the model: the drop test (MADLOT), the line that the FMU steps, the slow
//! tests (static pulls and creep tests), and the one-body law they share.

pub mod body;
pub mod droptest;
pub mod line;
pub mod rk4;
pub mod slow;
