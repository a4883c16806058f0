//! The `madlot` command line.

pub(crate) mod args;
mod droptest;
mod files;
pub(crate) mod output;
mod plot_axis;
pub(crate) mod progress;
mod study;
mod synth;
mod table2;
mod width;

use args::check_positive;
use clap::{Parser, Subcommand};

use output::out;
use progress::bar;
use std::path::PathBuf;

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

#[derive(Subcommand)]
enum Command {
    /// Simulate one drop-weight test (British units, as in the report).
    #[command(allow_negative_numbers = true)]
    Droptest(droptest::Args),
    /// Simulate every dynamic test of Table 2 and compare the peaks with the measured ones.
    Table2(table2::Args),
    /// Estimate the fabric sample width from the Table 2 fabric tests.
    Width(width::Args),
    /// Write a synthetic campaign: the model plus planted effects, through the 1970s measurement chain.
    Synth(synth::Args),
    /// What the simulation gets wrong on a campaign, the cause, and the gain of the extension.
    Diagnose {
        /// Campaign folder (with campaign.json).
        campaign: PathBuf,
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write report.md and its figures into this folder.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Write the extended material (base plus fitted extensions) to this file.
        #[arg(long)]
        write_material: Option<PathBuf>,
        /// Integration step of the simulations, s (the library's default, which the hidden-effect tests use).
        #[arg(long, default_value_t = madlot::diagnose::DiagnoseConfig::default().dt)]
        dt: f64,
    },
    /// Numerical studies for the docs: step convergence, history policies, the two turn tests.
    Study(study::Args),
}

pub(crate) fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Droptest(args) => droptest::run(args)?,
        Command::Table2(args) => table2::run(args)?,
        Command::Width(args) => width::run(args)?,
        Command::Synth(args) => synth::run(args)?,
        Command::Diagnose {
            campaign,
            json,
            report,
            write_material,
            dt,
        } => {
            check_positive("dt", dt)?;
            let c = madlot::campaign::Campaign::load(&campaign)?;
            let cfg = madlot::diagnose::DiagnoseConfig {
                dt,
                ..Default::default()
            };
            let pb = bar(madlot::diagnose::work(&c, &cfg), "diagnose");
            let d = madlot::diagnose::diagnose(&c, &cfg, &|| pb.inc(1));
            pb.finish_and_clear();
            out!(
                "verdict: {} {:?}: {}",
                d.verdict.status,
                d.verdict.causes,
                d.verdict.reason
            );
            if let Some(s) = &d.verdict.separating_experiment {
                out!("to separate or reveal: {s}");
            }
            out!(
                "{:<22} {:>10} {:>22} {:>10} {:>18}  decision",
                "candidate",
                "estimate",
                "interval",
                "gain %",
                "gain interval %"
            );
            for k in &d.candidates {
                out!(
                    "{:<22} {:>10.4} {:>10.4} .. {:<9.4} {:>10.1} {:>8.1} .. {:<7.1}  {}",
                    k.id,
                    k.estimate,
                    k.interval.0,
                    k.interval.1,
                    k.heldout_gain_pct,
                    k.gain_interval_pct.0,
                    k.gain_interval_pct.1,
                    k.decision
                );
            }
            for p in &d.pairs {
                out!(
                    "pair {} + {}: {:.4}, {:.4}, held-out gain {:.1} % ({:.1} .. {:.1}), {}",
                    p.ids[0],
                    p.ids[1],
                    p.estimates[0],
                    p.estimates[1],
                    p.heldout_gain_pct,
                    p.gain_interval_pct.0,
                    p.gain_interval_pct.1,
                    p.decision
                );
            }
            if let Some(p) = json {
                std::fs::write(&p, serde_json::to_string_pretty(&d)?)
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            }
            if let Some(p) = write_material {
                let m = d.extended_material.clone().unwrap_or_else(|| c.material_model.clone());
                std::fs::write(&p, serde_json::to_string_pretty(&m)?)
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            }
            if let Some(dir) = report {
                madlot::lab::report::write(&dir, &c, &d)?;
            }
        }
        Command::Study(args) => study::run(args)?,
    }
    Ok(())
}
