//! `madlot study`: one of the numerical studies of the docs, its text on stdout.

use super::CliResult;
use super::args::Study;
use super::output::outp;
use super::progress::Progress;
use madlot::lab::study;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// Which study (the long ones say how long they take).
    #[arg(value_enum)]
    which: Study,
}

pub(crate) fn run(args: Args) -> CliResult {
    let which = args.which.0;
    let pb = Progress::new("study", Some(study::count(which)));
    let out = study::run(which, &|| pb.inc());
    pb.finish();
    outp!("{out}");
    Ok(())
}
