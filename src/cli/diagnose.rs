//! `madlot diagnose`: the verdict and the candidates on stdout; optionally the diagnosis as
//! JSON, the extended material and a report folder.

use super::CliResult;
use super::args::{Units, check_positive, check_step};
use super::files::write_json;
use super::output::out;
use super::progress::Progress;
use madlot::campaign::Campaign;
use madlot::diagnose::{DiagnoseConfig, Diagnosis};
use std::path::PathBuf;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// Campaign folder (with campaign.json).
    campaign: PathBuf,
    /// Write the whole diagnosis as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write report.md and its figures into this folder.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Write the extended material (base plus fitted extensions) to this file.
    #[arg(long)]
    write_material: Option<PathBuf>,
    /// The units of the report's figures: british (lbf) or si (N). The estimates are in each
    /// candidate's own unit, the one written into the extended material.
    #[arg(long, value_enum, default_value = "british")]
    units: Units,
    /// Integration step of the drops, s. Default: 4e-5 (the library's, which the hidden-effect
    /// tests use and `madlot study diagnose-step` measured), less for drops faster than Table 2's.
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
}

pub(crate) fn run(args: Args) -> CliResult {
    if let Some(dt) = args.dt {
        check_positive("dt", dt)?;
    }
    check_outputs(&args)?;
    let c = Campaign::load(&args.campaign)?;
    let dt = args.dt.unwrap_or_else(|| madlot::diagnose::step_for(&c));
    if let Some(limit) = c.max_drop_step() {
        check_step(dt, limit, "the campaign's fastest drop")?;
    }
    let cfg = DiagnoseConfig {
        dt,
        ..Default::default()
    };
    let pb = Progress::new("diagnose", None);
    let d = madlot::diagnose::diagnose(&c, &cfg, &pb);
    pb.finish();
    // every file before stdout, so a closed stdout (`| head`) loses none of them
    if let Some(p) = &args.json {
        write_json(p, &d)?;
    }
    if let Some(p) = &args.write_material {
        // Nothing fitted: the campaign's own material, so the file is still a usable model.
        let m = d.extended_material.clone().unwrap_or_else(|| c.material_model.clone());
        write_json(p, &m)?;
    }
    if let Some(dir) = &args.report {
        madlot::lab::report::write(dir, &c, &d, args.units.into())?;
    }
    if let Some(e) = c.material_model.extensions.describe() {
        out!("baseline: an extended model, not the report's: {e}");
    }
    print_diagnosis(&d)
}

/// Misses printed on the terminal (all of them go to the JSON and the report).
const MISSES_SHOWN: usize = 6;

/// The verdict, one row per candidate and one line per pair.
fn print_diagnosis(d: &Diagnosis) -> CliResult {
    out!(
        "verdict: {} {:?}: {}",
        d.verdict.status,
        d.verdict.causes,
        d.verdict.reason
    );
    if let Some(s) = &d.verdict.separating_experiment {
        out!("to separate or reveal: {s}");
    }
    for l in &d.left_out {
        out!("left out: {}: {}", l.id, l.reason);
    }
    if let Some(r) = d.residual_misfit_ratio {
        out!(
            "misfit ratio (condition means over replicate scatter; about 1 when the model is right): baseline {}, left by the verdict's causes held out {r:.2}",
            d.misfit_ratio.map_or("-".to_string(), |m| format!("{m:.2}"))
        );
    }
    // what the simulation gets wrong, shown whenever no cause accounts for it
    if d.verdict.status != madlot::diagnose::Status::Found && !d.misses.is_empty() {
        out!("where the baseline misses (features beyond the replicate scatter, largest first):");
        for m in d.misses.iter().take(MISSES_SHOWN) {
            out!("  {}", m.sentence());
        }
        if d.misses.len() > MISSES_SHOWN {
            out!(
                "  ... {} more in the JSON and the report",
                d.misses.len() - MISSES_SHOWN
            );
        }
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
    Ok(())
}

/// The outputs asked for can be written: checked before the work, not after it.
fn check_outputs(args: &Args) -> Result<(), String> {
    for (flag, file) in [("--json", &args.json), ("--write-material", &args.write_material)] {
        let Some(f) = file else { continue };
        if f.is_dir() {
            return Err(format!("{flag} {}: is a folder, not a file", f.display()));
        }
        let parent = f
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        if !parent.is_dir() {
            return Err(format!(
                "{flag} {}: no folder {} to write it in",
                f.display(),
                parent.display()
            ));
        }
    }
    if let Some(dir) = &args.report {
        if dir.exists() && !dir.is_dir() {
            return Err(format!(
                "--report {}: is a file; the report is a folder (report.md and its figures)",
                dir.display()
            ));
        }
        std::fs::create_dir_all(dir).map_err(|e| format!("--report {}: cannot create it: {e}", dir.display()))?;
    }
    Ok(())
}
