//! `madlot droptest`: one drop-weight test; the peaks and the cycles on stdout, optionally the
//! time series and per-cycle CSVs and a plot.

use super::CliResult;
use super::args::{History, Turn, Units, check_positive, check_step};
use super::output::out;
use madlot::Material;
use madlot::core::model::{HistoryPolicy, Model, Options, Sample};
use madlot::core::units::{DEFAULT_FABRIC_WIDTH_IN, Quantity, System, short};
use madlot::lab::plot;
use madlot::lab::plot::load_axis;
use madlot::sim::droptest::{self, DropTest, Run, RunConfig, TurnChoice, WarningLog};
use std::path::PathBuf;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// cord, warp, fill, or a material JSON file.
    #[arg(long, default_value = "cord")]
    material: String,
    /// The units of the options below and of everything printed and written: british (ft, slug,
    /// lbf, in, as in the report) or si (m, kg, N, mm). The defaults are the same test in both.
    #[arg(long, value_enum, default_value = "british")]
    units: Units,
    /// Sample length LO, ft (m with --units si) [default: 3.28 ft].
    #[arg(long, allow_hyphen_values = true)]
    length: Option<f64>,
    /// Drop height to load rise, ft (m) (initial velocity sqrt(2 g h)) [default: 2.86 ft].
    #[arg(long, allow_hyphen_values = true)]
    height: Option<f64>,
    /// Sled mass M, slug (kg) [default: 0.274 slug].
    #[arg(long, allow_hyphen_values = true)]
    mass: Option<f64>,
    /// Fabric sample width, in (mm) [default: 2.17 in, the width estimated from Table 2].
    #[arg(long, allow_hyphen_values = true)]
    width: Option<f64>,
    /// Initial velocity, ft/s (m/s) (overrides --height; for bungee drops).
    #[arg(long, allow_hyphen_values = true)]
    velocity: Option<f64>,
    /// Simulated time, s.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    duration: f64,
    /// RK4 step, s (1e-5 is converged; a step too coarse for the drop is refused).
    #[arg(long, default_value_t = 1e-5, allow_hyphen_values = true)]
    dt: f64,
    /// The model's history between the RK4 stages: committed once per step, or changed by every
    /// evaluation as the FORTRAN does (docs/model.md).
    #[arg(long, value_enum, default_value = "per-step")]
    history: History,
    /// Continuous-loading test: the listing's acceleration form or the strain-rate form.
    /// Default: acceleration with --history faithful, strain-rate otherwise.
    #[arg(long, value_enum)]
    turn: Option<Turn>,
    /// Opt-in rupture: tension is zero once the strain EL reaches this value (a fraction, e.g. 0.3).
    #[arg(long, allow_hyphen_values = true)]
    rupture_strain: Option<f64>,
    /// Keep a run that leaves the model (the loading spline's strain range or the material's
    /// strain-rate limit) instead of refusing it; it is still reported on stderr.
    #[arg(long)]
    allow_extrapolation: bool,
    /// Time series CSV: time_s, strain, load_lbf, velocity_ftps, creep_strain, residual_strain
    /// (load_N and velocity_mps with --units si).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write every N-th step to the CSV and plot.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    every: usize,
    /// Per-cycle CSV: peak load (lbf or N), peak strain, period (s), plastic strain.
    #[arg(long)]
    cycles: Option<PathBuf>,
    /// PNG plot: load against strain and against time.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub(crate) fn run(args: Args) -> CliResult {
    let mat = Material::load(&args.material)?;
    check_numbers(&args)?;
    let inputs = Inputs::of(&args);
    let width = sample_width(&mat, args.width, inputs.units)?;
    let policy: HistoryPolicy = args.history.into();
    let turn = args.turn.map(TurnChoice::from).unwrap_or(match policy {
        HistoryPolicy::Faithful => TurnChoice::Acceleration,
        HistoryPolicy::PerStep => TurnChoice::StrainRate,
    });
    let test = match inputs.velocity_ftps {
        Some(v) => DropTest {
            mass: inputs.mass_slug,
            initial_velocity: v,
            rail_friction: 0.0,
        },
        None => DropTest::free_drop(inputs.mass_slug, inputs.height_ft),
    };
    let title = title(&mat, &inputs, &test, width);
    let model = Model::new(
        mat.clone(),
        Sample {
            length: inputs.length_ft,
            width,
        },
        Options {
            rupture_strain: args.rupture_strain,
            temperature_degf: None,
        },
    );
    let cfg = RunConfig {
        duration: args.duration,
        dt: args.dt,
        policy,
        turn,
        every: args.every,
    };
    let peak = droptest::time_to_peak(&mat, model.sample(), inputs.mass_slug);
    check_step(
        args.dt,
        droptest::max_step(&mat, model.sample(), inputs.mass_slug),
        &format!("this drop, whose first loading lasts about {peak:.3} s,"),
    )?;
    check_size(&args)?;
    // The time series goes to its file as it is computed (into FILE.partial, renamed when the
    // run is accepted); the plot keeps at most PLOT_POINTS of it.
    let mut csv = args
        .csv
        .as_deref()
        .map(|p| PartialCsv::create(p, inputs.units))
        .transpose()?;
    let plot_every = plot_stride(&args);
    let (mut plot_points, mut n) = (Vec::new(), 0usize);
    let run = droptest::run_with(&model, &test, &cfg, |p| {
        if let Some(w) = csv.as_mut() {
            w.row(p);
        }
        if args.plot.is_some() && n % plot_every == 0 {
            plot_points.push(*p);
        }
        n += 1;
    });
    let w = &run.warnings;
    if w.outside_model() {
        let what = outside_model(w, &mat);
        if !(args.allow_extrapolation || args.rupture_strain.is_some()) {
            if let Some(c) = csv {
                c.discard();
            }
            return Err(format!(
                "the drop left the model, so its result is not the model's:\n{what}\n  Rerun with \
                 --allow-extrapolation to keep the extrapolated result, or turn rupture on with \
                 --rupture-strain X (docs/model.md, \"Outside the model\")."
            )
            .into());
        }
        eprintln!("madlot: warning: the drop left the model; kept as asked:\n{what}");
    }
    if let Some(c) = csv {
        c.finish()?;
    }
    // every file before stdout, so a closed stdout (`| head`) loses none of them
    write_files(&args, &title, &run, &plot_points, &mat, width, inputs.units)?;
    warn(&run.warnings);
    print_run(&title, &run, &mat, width, inputs.units)
}

/// The test's inputs in the core's units, and how the title shows them (in the user's units).
struct Inputs {
    units: System,
    length_ft: f64,
    height_ft: f64,
    mass_slug: f64,
    velocity_ftps: Option<f64>,
    shown_length: String,
    shown_mass: String,
}

/// The defaults, in the core's (British) units: the first cord test of the README.
const DEFAULT_LENGTH_FT: f64 = 3.28;
const DEFAULT_HEIGHT_FT: f64 = 2.86;
const DEFAULT_MASS_SLUG: f64 = 0.274;

impl Inputs {
    fn of(args: &Args) -> Inputs {
        let units: System = args.units.into();
        let core = |given: Option<f64>, default: f64, q: Quantity| given.map_or(default, |v| units.to_core(q, v));
        Inputs {
            units,
            length_ft: core(args.length, DEFAULT_LENGTH_FT, Quantity::Length),
            height_ft: core(args.height, DEFAULT_HEIGHT_FT, Quantity::Length),
            mass_slug: core(args.mass, DEFAULT_MASS_SLUG, Quantity::Mass),
            velocity_ftps: args.velocity.map(|v| units.to_core(Quantity::Velocity, v)),
            shown_length: shown(args.length, DEFAULT_LENGTH_FT, Quantity::Length, units),
            shown_mass: shown(args.mass, DEFAULT_MASS_SLUG, Quantity::Mass, units),
        }
    }
}

/// A value as the user gave it, or the default in their units (shortened when converted).
fn shown(given: Option<f64>, default: f64, q: Quantity, units: System) -> String {
    match (given, units) {
        (Some(v), _) => format!("{v}"),
        (None, System::British) => format!("{default}"),
        (None, System::Si) => short(units.of_core(q, default)),
    }
}

/// Most rows a run may write, and most steps it may take (about 500 ns a step: 8 minutes).
const MAX_CSV_BYTES: f64 = 10e9;
const MAX_STEPS: f64 = 1e9;
/// A CSV row of six shortest-form floats is at most about this long, bytes.
const CSV_ROW_BYTES: f64 = 120.0;
/// Points of the time series the plot draws at most.
const PLOT_POINTS: usize = 20_000;

/// Refuses runs too long to compute or to write, saying how much they would take.
fn check_size(args: &Args) -> Result<(), String> {
    let steps = (args.duration / args.dt).round();
    if steps > MAX_STEPS {
        return Err(format!(
            "--duration {} s at --dt {} s is {steps:.3e} steps, about {:.1} hours: at most {MAX_STEPS:.0e} steps ({} s at this step)",
            args.duration,
            args.dt,
            steps * 5e-7 / 3600.0,
            MAX_STEPS * args.dt
        ));
    }
    let bytes = steps / args.every as f64 * CSV_ROW_BYTES;
    if args.csv.is_some() && bytes > MAX_CSV_BYTES {
        let every = (bytes / MAX_CSV_BYTES).ceil();
        return Err(format!(
            "--csv would be about {:.1} GB ({:.3e} rows); at most {:.0} GB: write every N-th step with --every {every} or more, or a shorter --duration",
            bytes / 1e9,
            steps / args.every as f64,
            MAX_CSV_BYTES / 1e9
        ));
    }
    Ok(())
}

/// Every how many kept points the plot takes one.
fn plot_stride(args: &Args) -> usize {
    let kept = (args.duration / args.dt).round() as usize / args.every + 1;
    kept.div_ceil(PLOT_POINTS).max(1)
}

/// The time-series CSV as it is written: into `FILE.partial`, renamed to FILE by `finish`,
/// removed by `discard`, so a refused or failed run leaves no file that looks like a result.
struct PartialCsv {
    path: PathBuf,
    partial: PathBuf,
    writer: csv::Writer<std::fs::File>,
    error: Option<csv::Error>,
    units: System,
}

impl PartialCsv {
    fn create(path: &std::path::Path, units: System) -> Result<PartialCsv, String> {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let mut writer = csv::WriterBuilder::new()
            .has_headers(false)
            .from_path(&partial)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let header = [
            "time_s".to_string(),
            "strain".to_string(),
            format!("load_{}", units.suffix(Quantity::Force)),
            format!("velocity_{}", units.suffix(Quantity::Velocity)),
            "creep_strain".to_string(),
            "residual_strain".to_string(),
        ];
        let error = writer.write_record(&header).err();
        Ok(PartialCsv {
            path: path.to_path_buf(),
            partial,
            writer,
            error,
            units,
        })
    }

    /// One row; the first error is kept for `finish` (the run goes on).
    fn row(&mut self, p: &droptest::Point) {
        if self.error.is_none() {
            let u = self.units;
            let row = [
                p.time_s,
                p.strain,
                u.of_core(Quantity::Force, p.load_lbf),
                u.of_core(Quantity::Velocity, p.velocity_ftps),
                p.creep_strain,
                p.residual_strain,
            ];
            if let Err(e) = self.writer.serialize(row) {
                self.error = Some(e);
            }
        }
    }

    fn finish(mut self) -> CliResult {
        let failed = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", self.path.display());
        if let Some(e) = self.error.take() {
            let _ = std::fs::remove_file(&self.partial);
            return Err(failed(&e).into());
        }
        if let Err(e) = self.writer.flush() {
            let _ = std::fs::remove_file(&self.partial);
            return Err(failed(&e).into());
        }
        std::fs::rename(&self.partial, &self.path).map_err(|e| failed(&e))?;
        Ok(())
    }

    fn discard(self) {
        let _ = std::fs::remove_file(&self.partial);
    }
}

/// The ranges clap does not check, in the order the errors have always been reported.
fn check_numbers(args: &Args) -> Result<(), String> {
    check_positive("length", args.length.unwrap_or(DEFAULT_LENGTH_FT))?;
    check_positive("mass", args.mass.unwrap_or(DEFAULT_MASS_SLUG))?;
    check_positive("duration", args.duration)?;
    check_positive("dt", args.dt)?;
    if let Some(r) = args.rupture_strain {
        check_positive("rupture-strain", r)?;
    }
    if args.every == 0 {
        return Err("--every must be at least 1 (write every N-th step)".to_string());
    }
    let height = args.height.unwrap_or(DEFAULT_HEIGHT_FT);
    if !(height.is_finite() && height >= 0.0) {
        return Err(format!("--height must be a number >= 0, got {height}"));
    }
    if let Some(v) = args.velocity {
        if !v.is_finite() {
            return Err(format!("--velocity must be finite, got {v}"));
        }
    }
    Ok(())
}

/// The sample width, in: the given (in the user's units) or default one for a fabric; 1 for a
/// cord, whose loads are in lbf (a given width is then ignored, with a note).
fn sample_width(mat: &Material, width: Option<f64>, units: System) -> Result<f64, String> {
    if mat.is_fabric() {
        if let Some(w) = width {
            check_positive("width", w)?;
        }
        Ok(width.map_or(DEFAULT_FABRIC_WIDTH_IN, |w| units.to_core(Quantity::Width, w)))
    } else {
        if width.is_some_and(|w| units.to_core(Quantity::Width, w) != 1.0) {
            eprintln!("madlot: note: --width ignored: {} is a cord (loads in lbf)", mat.name);
        }
        Ok(1.0)
    }
}

/// The first line of the output and the plot's title.
fn title(mat: &Material, inputs: &Inputs, test: &DropTest, width: f64) -> String {
    let u = inputs.units;
    format!(
        "{} drop test: LO {} {}, M {} {}, v0 {:.3} {} (EDOT {:.2} 1/s){}{}",
        mat.name,
        inputs.shown_length,
        u.unit(Quantity::Length),
        inputs.shown_mass,
        u.unit(Quantity::Mass),
        u.of_core(Quantity::Velocity, test.initial_velocity),
        u.unit(Quantity::Velocity),
        test.initial_velocity / inputs.length_ft,
        if mat.is_fabric() {
            match u {
                System::British => format!(", width {width} in"),
                System::Si => format!(", width {} mm", short(u.of_core(Quantity::Width, width))),
            }
        } else {
            String::new()
        },
        // a material beyond the report's model says so wherever its results are shown
        mat.extensions
            .describe()
            .map_or(String::new(), |e| format!("; extended model: {e}"))
    )
}

/// The title, the peaks and one row per loading cycle.
fn print_run(title: &str, run: &Run, mat: &Material, width: f64, u: System) -> CliResult {
    let force = |lbf: f64| u.of_core(Quantity::Force, lbf);
    out!("{title}");
    out!(
        "peak load {:.3} {}{}; peak strain {:.5}",
        force(run.peak_load_lbf),
        u.unit(Quantity::Force),
        if mat.is_fabric() {
            format!(
                " ({:.3} {})",
                u.of_core(Quantity::ForcePerWidth, run.peak_load_lbf / width),
                u.unit(Quantity::ForcePerWidth)
            )
        } else {
            String::new()
        },
        run.peak_strain
    );
    out!(
        "{:>5} {:>9} {:>10} {:>10} {:>10} {:>10}",
        "cycle",
        "start_s",
        format!("peak_{}", u.suffix(Quantity::Force)),
        "peak_EL",
        "period_s",
        "plastic"
    );
    for c in &run.cycles {
        out!(
            "{:>5} {:>9.4} {:>10.3} {:>10.5} {:>10} {:>10.5}",
            c.index,
            c.start_s,
            force(c.peak_load_lbf),
            c.peak_strain,
            c.period_s.map_or("-".to_string(), |p| format!("{p:.4}")),
            c.plastic_strain
        );
    }
    Ok(())
}

/// What left the model, when, and by how much: one line per limit passed.
fn outside_model(w: &WarningLog, mat: &Material) -> String {
    let mut lines = Vec::new();
    if let Some(t) = w.spline_first_s {
        let end = mat.valid_strain().1;
        lines.push(format!(
            "  - from t = {t:.4} s the loading strain ELO passed the end of the loading spline ({end}): up to {:.4}, {:.0} % beyond it ({} of the steps)",
            w.max_elo,
            (w.max_elo / end - 1.0) * 100.0,
            w.elo_out_of_range.max(w.elot_out_of_range)
        ));
    }
    if let Some(t) = w.strain_rate_first_s {
        lines.push(format!(
            "  - from t = {t:.4} s the strain rate exceeded the material's limit of {} 1/s: up to {:.3} 1/s ({} of the steps)",
            mat.strain_rate_limit, w.max_strain_rate, w.strain_rate_exceeded
        ));
    }
    lines.join("\n")
}

/// A note on stderr if the sample ruptured (opt-in rupture).
fn warn(w: &WarningLog) {
    if w.ruptured > 0 {
        eprintln!("madlot: note: the sample ruptured; the tension is zero from then on");
    }
}

/// The CSVs and the plot asked for, in that order.
fn write_files(
    args: &Args,
    title: &str,
    run: &Run,
    plot_points: &[droptest::Point],
    mat: &Material,
    width: f64,
    units: System,
) -> CliResult {
    if let Some(p) = &args.cycles {
        write_cycles(p, &run.cycles, units)?;
    }
    if let Some(p) = &args.plot {
        let (div, label) = load_axis(mat, width, units);
        plot::draw_run(
            p,
            &plot::PlotSpec {
                title,
                series: plot_points,
                load_divisor: div,
                load_label: &label,
                measured_peak: None,
            },
        )?;
    }
    Ok(())
}

/// The cycle table as CSV, loads in the chosen units (British: the core's values, unchanged).
fn write_cycles(path: &std::path::Path, cycles: &[droptest::Cycle], u: System) -> CliResult {
    let failed = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let mut wr = csv::WriterBuilder::new()
        .has_headers(false)
        .from_path(path)
        .map_err(|e| failed(&e))?;
    let load = format!("peak_load_{}", u.suffix(Quantity::Force));
    wr.write_record([
        "index",
        "start_s",
        &load,
        "peak_load_time_s",
        "peak_strain",
        "peak_strain_time_s",
        "period_s",
        "plastic_strain",
        "load_returned_to_zero",
    ])?;
    for c in cycles {
        wr.serialize((
            c.index,
            c.start_s,
            u.of_core(Quantity::Force, c.peak_load_lbf),
            c.peak_load_time_s,
            c.peak_strain,
            c.peak_strain_time_s,
            c.period_s,
            c.plastic_strain,
            c.load_returned_to_zero,
        ))?;
    }
    wr.flush().map_err(|e| failed(&e))?;
    Ok(())
}
