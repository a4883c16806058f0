//! `madlot synth`: a synthetic campaign written to a folder, optionally with what was planted.

use super::CliResult;
use super::args::Units;
use super::files::write_json;
use madlot::diagnose::synth::{SynthConfig, synthesize};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The material the campaign is of: cord, warp or fill (its Table 2 drops are the conditions).
    #[arg(long, default_value = "cord")]
    material: String,
    /// A planted effect ID=VALUE (repeatable), e.g. reload_stiffening=1.6; leave it out for a null
    /// campaign.
    #[arg(long = "effect", long_help = effect_help())]
    effects: Vec<madlot::diagnose::catalog::Effect>,
    /// Seed of every random draw: the same seed writes the same campaign.
    #[arg(long, default_value_t = 7, allow_hyphen_values = true)]
    seed: u64,
    /// The campaign folder to write (must be empty or new; see --force).
    #[arg(long)]
    out: PathBuf,
    /// Replace the campaign already in --out (its campaign.json and CSV traces; a folder holding
    /// anything else is refused).
    #[arg(long)]
    force: bool,
    /// Also write what was planted (never read by diagnose).
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Test conditions, each a Table 2 free drop of the material, spread over the table (at most
    /// the material's: cord 10, warp 8, fill 8).
    #[arg(long, default_value_t = 6, allow_hyphen_values = true)]
    conditions: usize,
    /// Replicate tests per condition.
    #[arg(long, default_value_t = 3, allow_hyphen_values = true)]
    replicates: usize,
    /// Reading noise, fraction of each channel's full scale.
    #[arg(long, default_value_t = 0.005, allow_hyphen_values = true)]
    noise: f64,
    /// Simulate the data with this material file while the campaign names --material: a cause
    /// outside diagnose's catalog (a loading curve of another shape, another unloading curve).
    #[arg(long)]
    data_material: Option<PathBuf>,
    /// Write every sample length this fraction off the one simulated (0.05: 5 % long), a cause
    /// outside diagnose's catalog.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    length_error: f64,
    /// The units the campaign is written in: british (lbf, ft, slug, in, degF, as the report) or
    /// si (N, m, kg, m, degC); `diagnose` reads either.
    #[arg(long, value_enum, default_value = "british")]
    units: Units,
    /// Add slow tests, two replicates each: creep at 10, 20 and 30 % of the breaking strength
    /// (20 s) and a static pull at 0.05 1/s.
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
    let available = madlot::diagnose::synth::available_conditions(&args.material);
    if args.conditions > available {
        return Err(format!(
            "--conditions {}: {} has {available} Table 2 free drops to draw conditions from",
            args.conditions, args.material
        )
        .into());
    }
    if !(args.length_error.is_finite() && args.length_error > -0.5 && args.length_error < 0.5) {
        return Err(format!(
            "--length-error must be a fraction between -0.5 and 0.5, got {}",
            args.length_error
        )
        .into());
    }
    let data_material = args
        .data_material
        .as_ref()
        .map(|p| madlot::Material::load(&p.to_string_lossy()))
        .transpose()?;
    clear_out(&args.out, args.force)?;
    let mut cfg = SynthConfig::new(&args.material, args.effects, args.seed);
    cfg.conditions = args.conditions;
    cfg.replicates = args.replicates;
    cfg.noise = args.noise;
    cfg.slow_tests = args.slow_tests;
    cfg.hidden = madlot::diagnose::synth::Hidden {
        data_material,
        sample_length_error: args.length_error,
    };
    let (campaign, truth) = synthesize(&cfg)?;
    campaign.write_in(&args.out, args.units.into())?;
    if let Some(p) = &args.truth {
        write_json(p, &truth)?;
    }
    eprintln!("madlot: wrote {} tests to {}", campaign.tests.len(), args.out.display());
    Ok(())
}

/// `--out` must be new or empty; with `--force`, a campaign already there (campaign.json and CSV
/// traces, nothing else) is removed first, so no stale trace of it stays.
fn clear_out(out: &Path, force: bool) -> CliResult {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(()); // new (or not a folder: writing says so)
    };
    let files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    if files.is_empty() {
        return Ok(());
    }
    if !force {
        return Err(format!(
            "--out {} is not empty ({} entries): give a new folder, or --force to replace the campaign in it",
            out.display(),
            files.len()
        )
        .into());
    }
    let ours = |p: &Path| {
        p.is_file() && (p.file_name() == Some("campaign.json".as_ref()) || p.extension() == Some("csv".as_ref()))
    };
    if let Some(other) = files.iter().find(|p| !ours(p)) {
        return Err(format!(
            "--out {}: holds {}, which is no part of a campaign; not replacing it",
            out.display(),
            other.display()
        )
        .into());
    }
    for f in &files {
        std::fs::remove_file(f).map_err(|e| format!("cannot remove {}: {e}", f.display()))?;
    }
    Ok(())
}

/// `--effect`'s long help: every candidate with its parameter and the range it may be planted in.
fn effect_help() -> String {
    let mut h = String::from(
        "A planted effect ID=VALUE (repeatable), e.g. reload_stiffening=1.6; leave it out for a null campaign.\n\nIDs, what VALUE is, and its range:",
    );
    for c in madlot::diagnose::catalog::ALL {
        let i = c.info();
        h.push_str(&format!(
            "\n  {:<22} {} ({} to {}; none: {})",
            i.id, i.parameter, i.range.0, i.range.1, i.neutral
        ));
    }
    h
}
