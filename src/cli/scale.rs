//! `madlot scale`: a material for a similar cord or fabric of another breaking strength, by
//! McCarty's similarity rule (Section VII; docs/scale.md).

use super::CliResult;
use super::args::check_positive;
use super::files::write_json;
use super::output::out;
use madlot::Material;
use madlot::core::material::{LoadUnit, Source};
use madlot::core::scale::{ScaleError, scale_from};
use std::path::PathBuf;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The material to scale: a built-in name (cord, warp, fill) or a material file.
    #[arg(long)]
    from: String,
    /// The new minimum breaking strength, in the material's load unit (lbf for cords, lbf/in for
    /// fabrics); every load is scaled by it over the original's.
    #[arg(long, allow_hyphen_values = true)]
    strength: f64,
    /// Every strain times this factor (0.2 to 5; 1 keeps the original's strains).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    strain_factor: f64,
    /// The material file to write (an existing one is refused without --force).
    #[arg(long)]
    out: PathBuf,
    /// The name of the new material (default: the name of --from, a dash, the strength: `cord-550`).
    #[arg(long)]
    name: Option<String>,
    /// Replace --out if it exists.
    #[arg(long)]
    force: bool,
}

pub(crate) fn run(args: Args) -> CliResult {
    check_positive("strength", args.strength)?;
    check_positive("strain-factor", args.strain_factor)?;
    if args.out.exists() && !args.force {
        return Err(format!(
            "--out {} exists: give another path, or --force to replace it",
            args.out.display()
        )
        .into());
    }
    let (text, origin) = Source::resolve(&args.from, &[])?.read()?;
    let m = Material::from_json(&text, &origin)?;
    let mut scaled = scale_from(&m, &origin, args.strength, args.strain_factor).map_err(|e| match e {
        ScaleError::Strength(_) => format!("--strength: {e}"),
        ScaleError::StrainFactor(_) | ScaleError::NotSimilar(_) => format!("--strain-factor: {e}"),
        _ => format!("--from {}: {e}", args.from),
    })?;
    if let Some(name) = &args.name {
        scaled.name = name.clone();
    }
    if let Err((field, reason)) = scaled.validate() {
        return Err(format!(
            "the scaled material fails a check, so {} was not written: field `{field}`: {reason}",
            args.out.display()
        )
        .into());
    }
    write_json(&args.out, &scaled)?;
    let unit = match scaled.load_unit {
        LoadUnit::Pound => "lbf",
        LoadUnit::PoundPerInch => "lbf/in",
    };
    out!("wrote {}: material `{}`", args.out.display(), scaled.name);
    out!("  {}", scaled.title);
    out!(
        "  loads x {} (breaking strength {} -> {} {unit}), strains x {}, times unchanged",
        args.strength / m.breaking_strength,
        m.breaking_strength,
        scaled.breaking_strength,
        args.strain_factor
    );
    out!(
        "  loading spline ends at strain {:.6} and load {:.4} {unit}",
        scaled.valid_strain().1,
        {
            let c = &scaled.loading;
            let n = c.coefficients.len();
            c.right_end(n - 1)[0] - c.values[0]
        }
    );
    Ok(())
}
