//! The report's model (Section III and Appendix B), free of any I/O, time integration or FMI:
//! the listings' FORTRAN helpers, the piecewise cubics, the material data and its checks, the
//! force law as one pure function over an explicit history, the named extensions, and units.

pub mod extensions;
pub mod fortran;
pub mod material;
pub mod material_check;
pub mod model;
pub mod scale;
pub mod spline;
pub mod units;
