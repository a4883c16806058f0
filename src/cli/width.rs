//! `madlot width`: the fabric sample width estimated from the Table 2 fabric tests.

use super::CliResult;
use super::args::{check_positive, check_step};
use super::output::{out, outp};
use super::progress::Progress;
use madlot::lab::table2;
use madlot::sim::droptest::RunConfig;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The estimate as JSON instead of text.
    #[arg(long)]
    json: bool,
    /// RK4 step, s.
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    dt: f64,
}

pub(crate) fn run(args: Args) -> CliResult {
    check_positive("dt", args.dt)?;
    // the estimate tries widths up to 6 in, and a wider sample is stiffer: its drop is faster
    check_step(
        args.dt,
        table2::max_step(6.0),
        "the fastest fabric test of Table 2 at 6 in",
    )?;
    let cfg = RunConfig {
        duration: table2::PEAK_WINDOW_S,
        dt: args.dt,
        ..Default::default()
    };
    // The tests the estimate simulates, for the length of the bar.
    let n = table2::width_tests().len();
    let pb = Progress::new("width", Some(n));
    let w = table2::estimate_width(&cfg, &|| pb.inc());
    pb.finish();
    if args.json {
        out!("{}", serde_json::to_string_pretty(&w)?);
    } else {
        outp!("{}", table2::render_width(&w));
    }
    Ok(())
}
