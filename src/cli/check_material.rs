//! `madlot check-material`: every check of a material file, without running anything.

use super::CliResult;
use super::output::out;
use madlot::Material;
use madlot::core::material::Source;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// A material file (or a built-in name: cord, warp, fill).
    material: String,
}

pub(crate) fn run(args: Args) -> CliResult {
    let (text, origin) = Source::resolve(&args.material, &[])?.read()?;
    let m = Material::parse(&text, &origin)?;
    let unit = if m.is_fabric() { "lbf per inch of width" } else { "lbf" };
    out!("material {origin}: {} (loads in {unit})", m.name);
    if let Err((field, reason)) = m.validate_structure() {
        out!("FAIL  structure: field `{field}`: {reason}");
        return Err(format!("{origin}: the structure check failed, so the physics was not checked").into());
    }
    out!("ok    structure: formats, array lengths, finite and positive numbers");
    let checks = m.physics();
    for c in &checks {
        let mark = if c.passed { "ok  " } else { "FAIL" };
        out!("{mark}  {} ({}): {}", c.rule, c.field, c.detail);
    }
    let failed = checks.iter().filter(|c| !c.passed).count();
    if failed > 0 {
        return Err(format!("{origin}: {failed} of {} physics checks failed", checks.len()).into());
    }
    out!("all {} checks passed", checks.len() + 1);
    Ok(())
}
