//! The `madlot` command line: the parser and one module per subcommand.

mod args;
mod build_material;
mod check_material;
mod diagnose;
mod droptest;
mod files;
mod output;
mod progress;
mod scale;
mod study;
mod synth;
mod table2;
mod width;

use clap::{Parser, Subcommand};

/// What a command returns; `main` prints the error and exits with failure.
pub(crate) type CliResult = Result<(), Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(
    name = "madlot",
    version,
    about = "McCarty's (AFFDL 1978) dynamic model of nylon parachute materials: drop tests and Table 2"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    command: Command,
}

// The variants' doc comments are the subcommands' one-line help in `madlot --help`.
#[derive(Subcommand)]
enum Command {
    /// Simulate one drop-weight test (British units, as in the report).
    #[command(allow_hyphen_values = true)]
    Droptest(droptest::Args),
    /// Simulate every dynamic test of Table 2 and compare the peaks with the measured ones.
    Table2(table2::Args),
    /// Estimate the fabric sample width from the Table 2 fabric tests.
    Width(width::Args),
    /// Write a synthetic campaign: the model plus planted effects, through the 1970s measurement chain.
    Synth(synth::Args),
    /// What the simulation gets wrong on a campaign, the cause, and the gain of the extension.
    Diagnose(diagnose::Args),
    /// Numerical studies for the docs: step convergence, history policies, the two turn tests.
    Study(study::Args),
    /// Check a material file (structure and physics) and print every check, running nothing.
    CheckMaterial(check_material::Args),
    /// Build a material file from a campaign of tests (the report's OKDATA ... MADLOT chain).
    BuildMaterial(build_material::Args),
    /// Write a material for a similar cord or fabric of another breaking strength (loads and strains scaled).
    Scale(scale::Args),
}

/// Run the parsed command.
pub(crate) fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Droptest(args) => droptest::run(args),
        Command::Table2(args) => table2::run(args),
        Command::Width(args) => width::run(args),
        Command::Synth(args) => synth::run(args),
        Command::Diagnose(args) => diagnose::run(args),
        Command::Study(args) => study::run(args),
        Command::CheckMaterial(args) => check_material::run(args),
        Command::BuildMaterial(args) => build_material::run(args),
        Command::Scale(args) => scale::run(args),
    }
}
