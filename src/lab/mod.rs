//! The lab: Table 2 reproduced, the numerical studies, plots and the diagnosis report.

pub mod build_heldout;
pub mod build_plots;
pub mod diagnose_step;
pub mod plot;
pub mod png_file;
pub mod report;
pub mod study;
pub mod table2;
