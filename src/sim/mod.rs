//! Time integration of the model: the drop test (MADLOT), the line that the FMU steps, and the
//! slow tests (static pulls and creep tests).

pub mod droptest;
pub mod line;
pub mod rk4;
pub mod slow;
