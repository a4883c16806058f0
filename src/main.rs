//! `madlot`: the report's MADLOT drop-test simulation and Table 2, from the command line.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run(cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("madlot: error: {e}");
            ExitCode::FAILURE
        }
    }
}
