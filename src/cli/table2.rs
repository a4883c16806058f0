//! `madlot table2`: every dynamic test of Table 2 simulated and compared with the measured
//! peaks; optionally one plot per test.

use super::CliResult;
use super::args::{History, check_positive, check_step};
use super::output::{out, outp};
use super::progress::Progress;
use madlot::Material;
use madlot::campaign::table2::TestRecord;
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
    /// Fabric sample width, in.
    #[arg(long, default_value_t = madlot::core::units::DEFAULT_FABRIC_WIDTH_IN, allow_hyphen_values = true)]
    width: f64,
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
    check_positive("width", args.width)?;
    check_positive("dt", args.dt)?;
    check_step(args.dt, table2::max_step(args.width), "the fastest test of Table 2")?;
    let cfg = RunConfig {
        duration: table2::PEAK_WINDOW_S,
        dt: args.dt,
        policy: args.history.into(),
        ..Default::default()
    };
    let n = table2::dynamic_tests().len();
    let pb = Progress::new("Table 2", Some(n));
    let rows = table2::compare_all(args.width, &cfg, &|| pb.inc());
    pb.finish();
    if let Some(dir) = &args.plots {
        // The whole drop, not only the peak window; every 10th step is plenty for a plot.
        let cfg = RunConfig {
            duration: 3.0,
            every: 10,
            ..cfg
        };
        draw_all(dir, args.width, &cfg)?;
    }
    if args.json {
        out!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "width_in": args.width,
                "dt": args.dt,
                "rows": rows,
                "summary": table2::summarize(&rows)
            }))?
        );
    } else {
        outp!("{}", table2::render(&rows, args.width, args.markdown));
    }
    Ok(())
}

/// One PNG per dynamic Table 2 test, the measured peak marked, as in Appendix A.
fn draw_all(dir: &Path, width: f64, cfg: &RunConfig) -> CliResult {
    use rayon::prelude::*;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let recs = table2::dynamic_tests();
    let pb = Progress::new("plots", Some(recs.len()));
    recs.par_iter()
        .map(|r| {
            draw_one(r, dir, width, cfg)?;
            pb.inc();
            Ok(())
        })
        .collect::<Result<Vec<()>, String>>()?;
    pb.finish();
    Ok(())
}

/// `DIR/<test id>.png`, titled with the model's peaks and their errors against the measured ones.
fn draw_one(r: &TestRecord, dir: &Path, width: f64, cfg: &RunConfig) -> Result<(), String> {
    let m = Material::builtin(&r.material).map_err(|e| e.to_string())?;
    let (c, run) = table2::simulate(r, &m, width, cfg).ok_or("not a drop test")?;
    let (div, label) = load_axis(&m, width);
    let title = format!(
        "TEST {} ({}), EDOT {:.2} 1/s: model peak {:.1} ({:+.1} %), strain {:.3} ({:+.1} %)",
        r.id,
        r.material,
        r.initial_strain_rate,
        c.model_peak_load,
        c.load_error_pct,
        c.model_peak_strain,
        c.strain_error_pct
    );
    let spec = plot::PlotSpec {
        title: &title,
        series: &run.series,
        load_divisor: div,
        load_label: label,
        measured_peak: Some((r.peak_strain, r.peak_load)),
    };
    plot::draw_run(&dir.join(format!("{}.png", r.id)), &spec).map_err(|e| e.to_string())
}
