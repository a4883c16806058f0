//! `madlot build-material`: a material file from a campaign of tests, by the report's chain.

use super::CliResult;
use super::output::out;
use super::progress::Progress;
use madlot::Material;
use madlot::builder::{BuildConfig, build, summary};
use madlot::campaign::Campaign;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// Campaign folder (with campaign.json): drop tests with traces, creep and static tests, or
    /// peaks only. Its `material` is not read.
    campaign: PathBuf,
    /// The material file to write.
    #[arg(long)]
    out: PathBuf,
    /// Write report.md, report.json and the stages' figures into this folder.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Take what the campaign cannot supply from this material (a built-in name or a file): the
    /// breaking strength when --strength is absent, and for a peaks campaign the unloading,
    /// residual strain and damping. Stated in the file's `source`.
    #[arg(long)]
    base: Option<String>,
    /// The line's minimum breaking strength, lbf (lbf/in for a fabric): it sets the creep table's
    /// loads.
    #[arg(long, allow_hyphen_values = true)]
    strength: Option<f64>,
    /// The material's name (default: the output file's stem).
    #[arg(long)]
    name: Option<String>,
    /// Also simulate every drop with this material, for comparison (e.g. cord, the report's).
    #[arg(long)]
    compare: Option<String>,
    /// Bootstrap resamples over tests for the uncertainties (0: none).
    #[arg(long, default_value_t = 100)]
    bootstrap: usize,
    /// Skip the held-out predictions (each condition by a material built without it).
    #[arg(long)]
    no_heldout: bool,
    /// Replace an existing --out file.
    #[arg(long)]
    force: bool,
}

fn check_out(path: &Path, force: bool) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!("--out {}: is a folder, not a file", path.display()));
    }
    if path.exists() && !force {
        return Err(format!("--out {}: exists; give --force to replace it", path.display()));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(format!(
            "--out {}: no folder {} to write it in",
            path.display(),
            parent.display()
        ));
    }
    Ok(())
}

pub(crate) fn run(args: Args) -> CliResult {
    check_out(&args.out, args.force)?;
    if let Some(s) = args.strength {
        if !(s.is_finite() && s > 0.0) {
            return Err(format!("--strength must be a positive number, got {s}").into());
        }
    }
    if let Some(dir) = &args.report {
        if dir.exists() && !dir.is_dir() {
            return Err(format!("--report {}: is a file; the report is a folder", dir.display()).into());
        }
    }
    let c = Campaign::load(&args.campaign)?;
    let name = args.name.clone().unwrap_or_else(|| {
        args.out
            .file_stem()
            .map_or("built".to_string(), |s| s.to_string_lossy().into_owned())
    });
    let mut cfg = BuildConfig::new(&name);
    cfg.strength = args.strength;
    cfg.bootstrap = args.bootstrap;
    cfg.heldout = !args.no_heldout;
    cfg.origin = args.campaign.display().to_string();
    if let Some(b) = &args.base {
        cfg.base = Some((b.clone(), Material::load(b)?));
    }
    if let Some(b) = &args.compare {
        cfg.compare = Some((b.clone(), Material::load(b)?));
    }
    let pb = Progress::new("build-material", None);
    let built = build(&c, &cfg, &pb);
    pb.finish();
    let built = built?;
    // every file before stdout, so that a closed stdout loses none of them
    std::fs::write(&args.out, serde_json::to_string_pretty(&built.material)?)
        .map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    let text = summary::text(&built.report, &built.material);
    if let Some(dir) = &args.report {
        std::fs::create_dir_all(dir).map_err(|e| format!("--report {}: cannot create it: {e}", dir.display()))?;
        std::fs::write(dir.join("report.json"), serde_json::to_string_pretty(&built.report)?)?;
        let figures = madlot::lab::build_plots::draw_all(&built.report, &built.material, &c, dir)?;
        let mut md = format!("# Material `{name}` built from {}\n\n```text\n{text}```\n", cfg.origin);
        for f in figures {
            if let Some(n) = f.file_name() {
                md.push_str(&format!("\n![{}]({})\n", n.to_string_lossy(), n.to_string_lossy()));
            }
        }
        std::fs::write(dir.join("report.md"), md)?;
    }
    out!("{text}");
    out!("wrote {}", args.out.display());
    Ok(())
}
