//! `madlot synth`: a synthetic campaign written to a folder, optionally with what was planted.

use super::CliResult;
use super::files::write_json;
use madlot::diagnose::synth::{SynthConfig, synthesize};
use std::path::PathBuf;

#[derive(clap::Args)]
pub(crate) struct Args {
    #[arg(long, default_value = "cord")]
    material: String,
    /// A planted effect ID=VALUE (repeatable), e.g. reload_stiffening=1.6; none for a null campaign.
    #[arg(long = "effect")]
    effects: Vec<madlot::diagnose::catalog::Effect>,
    #[arg(long, default_value_t = 7, allow_hyphen_values = true)]
    seed: u64,
    #[arg(long)]
    out: PathBuf,
    /// Also write what was planted (never read by diagnose).
    #[arg(long)]
    truth: Option<PathBuf>,
    #[arg(long, default_value_t = 6, allow_hyphen_values = true)]
    conditions: usize,
    #[arg(long, default_value_t = 3, allow_hyphen_values = true)]
    replicates: usize,
    /// Reading noise, fraction of each channel's full scale.
    #[arg(long, default_value_t = 0.005, allow_hyphen_values = true)]
    noise: f64,
    /// Add slow tests: creep at 5 % and 10 % of the breaking strength (20 s) and a static pull
    #[arg(long)]
    slow_tests: bool,
}

pub(crate) fn run(args: Args) -> CliResult {
    if args.conditions == 0 || args.replicates == 0 {
        return Err("--conditions and --replicates must be at least 1".into());
    }
    if !(args.noise.is_finite() && args.noise >= 0.0) {
        return Err(format!("--noise must be a number >= 0, got {}", args.noise).into());
    }
    let mut cfg = SynthConfig::new(&args.material, args.effects, args.seed);
    cfg.conditions = args.conditions;
    cfg.replicates = args.replicates;
    cfg.noise = args.noise;
    cfg.slow_tests = args.slow_tests;
    let (campaign, truth) = synthesize(&cfg)?;
    campaign.write(&args.out)?;
    if let Some(p) = &args.truth {
        write_json(p, &truth)?;
    }
    eprintln!("madlot: wrote {} tests to {}", campaign.tests.len(), args.out.display());
    Ok(())
}
