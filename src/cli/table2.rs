//! `madlot table2`: every dynamic test of Table 2 simulated and compared with the measured
//! peaks; optionally one plot per test.

use super::CliResult;
use super::args::{History, Units, check_positive, check_step};
use super::output::{out, outp};
use super::progress::Progress;
use madlot::Material;
use madlot::campaign::table2::TestRecord;
use madlot::core::units::{DEFAULT_FABRIC_WIDTH_IN, Quantity, System};
use madlot::lab::plot;
use madlot::lab::plot::load_axis;
use madlot::lab::table2;
use madlot::sim::droptest::RunConfig;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The table as Markdown (as in docs/table2.md) instead of plain text.
    #[arg(long)]
    markdown: bool,
    /// The rows and the summary as JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// The units of --width and of the loads printed: british (lbf, lbf/in, in, as in Table 2) or
    /// si (N, N/cm, mm).
    #[arg(long, value_enum, default_value = "british")]
    units: Units,
    /// Fabric sample width, in (mm with --units si) [default: 2.17 in, estimated by `madlot width`].
    #[arg(long, allow_hyphen_values = true)]
    width: Option<f64>,
    /// RK4 step, s.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    dt: f64,
    /// The model's history between the RK4 stages (see `madlot droptest --help`).
    #[arg(long, value_enum, default_value = "per-step")]
    history: History,
    /// Also draw each test (3 s, load-strain and load-time, measured peak marked) into DIR.
    #[arg(long)]
    plots: Option<PathBuf>,
}

pub(crate) fn run(args: Args) -> CliResult {
    let units: System = args.units.into();
    if let Some(w) = args.width {
        check_positive("width", w)?;
    }
    let width = args
        .width
        .map_or(DEFAULT_FABRIC_WIDTH_IN, |w| units.to_core(Quantity::Width, w));
    check_positive("dt", args.dt)?;
    check_step(args.dt, table2::max_step(width), "the fastest test of Table 2")?;
    let cfg = RunConfig {
        duration: table2::PEAK_WINDOW_S,
        dt: args.dt,
        policy: args.history.into(),
        ..Default::default()
    };
    let n = table2::dynamic_tests().len();
    let pb = Progress::new("Table 2", Some(n));
    let rows = table2::compare_all(width, &cfg, &|| pb.inc());
    pb.finish();
    let rows: Vec<_> = rows.into_iter().map(|r| r.in_units(units)).collect();
    if let Some(dir) = &args.plots {
        // The whole drop, not only the peak window; every 10th step is plenty for a plot.
        let cfg = RunConfig {
            duration: 3.0,
            every: 10,
            ..cfg
        };
        draw_all(dir, width, &cfg, units)?;
    }
    if args.json {
        out!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "units": units.id(),
                format!("width_{}", units.suffix(Quantity::Width)): units.of_core(Quantity::Width, width),
                "dt_s": args.dt,
                "rows": rows,
                "summary": table2::summarize(&rows)
            }))?
        );
    } else {
        outp!("{}", table2::render(&rows, width, args.markdown, units));
    }
    Ok(())
}

/// One PNG per dynamic Table 2 test, the measured peak marked, as in Appendix A.
fn draw_all(dir: &Path, width: f64, cfg: &RunConfig, units: System) -> CliResult {
    use rayon::prelude::*;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let recs = table2::dynamic_tests();
    let pb = Progress::new("plots", Some(recs.len()));
    recs.par_iter()
        .map(|r| {
            draw_one(r, dir, width, cfg, units)?;
            pb.inc();
            Ok(())
        })
        .collect::<Result<Vec<()>, String>>()?;
    pb.finish();
    Ok(())
}

/// `DIR/<test id>.png`, titled with the model's peaks and their errors against the measured ones.
fn draw_one(r: &TestRecord, dir: &Path, width: f64, cfg: &RunConfig, units: System) -> Result<(), String> {
    let m = Material::builtin(&r.material).map_err(|e| e.to_string())?;
    let (c, run) = table2::simulate(r, &m, width, cfg).ok_or("not a drop test")?;
    let c = c.in_units(units);
    let (div, label) = load_axis(&m, width, units);
    let title = format!(
        "TEST {} ({}), EDOT {:.2} 1/s: model peak {:.1} {} ({:+.1} %), strain {:.3} ({:+.1} %)",
        r.id,
        r.material,
        r.initial_strain_rate,
        c.model_peak_load,
        c.load_unit,
        c.load_error_pct,
        c.model_peak_strain,
        c.strain_error_pct
    );
    let spec = plot::PlotSpec {
        title: &title,
        series: &run.series,
        load_divisor: div,
        load_label: &label,
        measured_peak: Some((r.peak_strain, c.measured_peak_load)),
    };
    plot::draw_run(&dir.join(format!("{}.png", r.id)), &spec).map_err(|e| e.to_string())
}
