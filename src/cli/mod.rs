//! The `madlot` command line.

pub(crate) mod args;
pub(crate) mod output;
pub(crate) mod progress;
