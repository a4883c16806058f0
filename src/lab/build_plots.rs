//! PNG figures of a material build, drawn as the report draws its chain's stages (McCarty 1978):
//! the loading characteristic over the first loadings (Fig. 26), the creep records (Fig. 28),
//! the residual strain bounds (Figs. 36 and 37), the unloading decrement and its factors
//! (Fig. 41), the simulated against the measured loads (Appendix A), and the held-out peaks.

use crate::builder::bounce::TAUT_SLACK_S;
use crate::builder::extend::Spline;
use crate::builder::{BuildReport, verify};
use crate::campaign::{Campaign, TestData};
use crate::core::material::{LoadUnit, Material, cubic_through_origin};
use crate::lab::plot::PlotError;
use crate::lab::png_file::draw_png;
use plotters::coord::Shift;
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::types::{RangedCoordf64, RangedCoordi32};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Points along each drawn curve.
const CURVE_POINTS: usize = 400;
/// The load-time panels show the first second of each record.
const SHOWN_S: f64 = 1.0;
/// At most this many load-time panels, in this many columns.
const MAX_PANELS: usize = 12;
const COLUMNS: usize = 3;
/// The band of a good peak prediction, fraction.
const PEAK_BAND: f64 = 0.03;

type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A drawing step; the reason is plotters' message, the path is added by [`draw_all`].
type Drawn<T = ()> = Result<T, String>;
/// A figure's file name and its drawing (false: nothing to draw, no file).
type Figure<'f> = (&'static str, &'f dyn Fn(&Path) -> Drawn<bool>);
/// Points of a plot, (x, y).
type Points = Vec<(f64, f64)>;
/// (x, centre, low, high) rows of a bootstrap band.
type Band = [(f64, f64, f64, f64)];

fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Every figure of the build into `dir` (created), the paths of those drawn: figures with nothing
/// to draw (no creep records, no held-out predictions, ...) are left out. The comparison material
/// of the load-time panels is loaded by the name the verification gives it (as `--compare` took
/// it); a name that does not load leaves it out of the panels.
pub fn draw_all(
    report: &BuildReport,
    material: &Material,
    campaign: &Campaign,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    let compare = report
        .verification
        .get(1)
        .and_then(|v| Material::load(&v.material).ok());
    draw_all_compared(report, material, compare.as_ref(), campaign, dir)
}

/// [`draw_all`] with the comparison material given (the second verification's).
pub fn draw_all_compared(
    report: &BuildReport,
    material: &Material,
    compare: Option<&Material>,
    campaign: &Campaign,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|e| PlotError {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let figures: [Figure; 6] = [
        ("loading.png", &|p| draw_loading(p, report, material)),
        ("creep.png", &|p| draw_creep(p, report)),
        ("residual_strain.png", &|p| draw_residual(p, report, material)),
        ("unloading.png", &|p| draw_unloading(p, report, material)),
        ("agreement.png", &|p| {
            draw_agreement(p, report, material, compare, campaign)
        }),
        ("heldout.png", &|p| draw_heldout(p, report)),
    ];
    let mut written = Vec::new();
    for (name, draw) in figures {
        let path = dir.join(name);
        let drawn = draw(&path).map_err(|reason| PlotError {
            path: path.display().to_string(),
            reason,
        })?;
        if drawn {
            written.push(path);
        }
    }
    Ok(written)
}

// ---------------------------------------------------------------------------------------------
// the figures

/// Fig. 26: the loading characteristic FS(ELO). Every drop's first loading (ELO = EL - EC,
/// load) as dots, the built material's curve (refined) with its knots, the stages' EXTEND fit
/// dashed over it, and the bootstrap's 95 % band. A peaks campaign shows its peaks (creep taken
/// out) and the peaks fit instead.
fn draw_loading(path: &Path, report: &BuildReport, material: &Material) -> Drawn<bool> {
    let data = loading_data(report);
    let top = last_knot(material);
    if data.points.is_empty() && top <= 0.0 {
        return Ok(false);
    }
    let built = sampled(|e| material.loading.above_origin(e), top);
    let band = &report.uncertainty.loading;
    let xs = data.points.iter().map(|p| p.0).chain([top]);
    let ys = data
        .points
        .iter()
        .chain(&built)
        .map(|p| p.1)
        .chain(band.iter().map(|b| b.3));
    let (x_range, y_range) = ((0.0, upper(xs)), span(ys));
    let title = format!("{}: loading characteristic (cf. McCarty 1978, Fig. 26)", report.name);
    figure(path, (1000, 700), &title, |root| {
        let caption = format!(
            "{} points of the data; the built curve's knots marked",
            data.points.len()
        );
        let axes = Axes::new(
            &caption,
            x_range,
            y_range,
            "strain, ELO = EL - EC (in/in)",
            load_label(report.load_unit),
        );
        let mut c = chart(root, &axes)?;
        let resamples = report.uncertainty.resamples;
        band_series(
            &mut c,
            band,
            BLUE.mix(0.25).filled(),
            &format!("95 % bootstrap band ({resamples} resamples)"),
        )?;
        // a few peaks as marks, thousands of samples as a cloud
        let (radius, style) = if data.points.len() < 200 {
            (5, RED.filled())
        } else {
            (2, RGBColor(90, 90, 90).mix(0.35).filled())
        };
        dots(&mut c, data.points, radius, style, &data.what)?;
        let refined = if report.refinement.is_some() { " (refined)" } else { "" };
        line(&mut c, built, BLUE.stroke_width(2), &format!("built material{refined}"))?;
        if let Some((s, range, label)) = data.fit {
            dashed(&mut c, sampled(|e| s.value(e), range), RED.stroke_width(2), label)?;
        }
        let knots: Vec<(f64, f64)> = material
            .loading
            .knots
            .iter()
            .map(|&k| (k, material.loading.above_origin(k)))
            .collect();
        c.draw_series(knots.into_iter().map(|p| TriangleMarker::new(p, 8, BLACK.filled())))
            .map_err(msg)?
            .label("knots of the built curve")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, BLACK.filled()));
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })?;
    Ok(true)
}

/// What the loading figure shows of the data.
struct LoadingData<'r> {
    /// (ELO, load) points.
    points: Points,
    what: String,
    /// The curve fitted to them, its range and name.
    fit: Option<(&'r Spline, f64, &'static str)>,
}

fn loading_data(report: &BuildReport) -> LoadingData<'_> {
    match (&report.stages, &report.peaks) {
        (None, Some(p)) => LoadingData {
            points: p.points.iter().map(|q| (q.strain - q.creep_strain, q.load)).collect(),
            what: format!("{} measured peaks, creep strain taken out", p.points.len()),
            fit: Some((&p.loading, p.strain_range, "fit to the peaks")),
        },
        (stages, _) => LoadingData {
            points: report
                .drops
                .iter()
                .flat_map(|d| (0..=d.peak).map(move |k| (d.elo(k), d.load[k])))
                .collect(),
            what: format!("first loadings of {} drops, creep strain taken out", report.drops.len()),
            fit: stages
                .as_ref()
                .map(|s| (&s.loading, s.strain_range, "fit of the stages (EXTEND)")),
        },
    }
}

/// Fig. 28: strain against time of every creep record (thin) with the CREEP fit through it (thick,
/// the same colour), one colour per record.
fn draw_creep(path: &Path, report: &BuildReport) -> Drawn<bool> {
    let records = &report.creep.records;
    if records.is_empty() {
        return Ok(false);
    }
    let t_end = upper(records.iter().flat_map(|r| r.time_s.iter().copied()));
    let ys = records.iter().flat_map(|r| r.strain.iter().chain(&r.fitted).copied());
    figure(
        path,
        (1000, 700),
        &format!("{}: creep under constant load (cf. McCarty 1978, Fig. 28)", report.name),
        |root| {
            let caption = format!(
                "{} creep records (thin) and the fitted creep table (thick)",
                records.len()
            );
            let axes = Axes::new(
                &caption,
                (0.0, t_end),
                span(ys),
                "time under load (s)",
                "strain, EL (in/in)",
            );
            let mut c = chart(root, &axes)?;
            let unit = unit_of(report.load_unit);
            for (i, r) in records.iter().enumerate() {
                let colour = Palette99::pick(i).to_rgba();
                let pts = |v: &[f64]| r.time_s.iter().copied().zip(v.iter().copied()).collect::<Vec<_>>();
                line(&mut c, pts(&r.strain), colour.mix(0.5).stroke_width(1), "")?;
                line(
                    &mut c,
                    pts(&r.fitted),
                    colour.stroke_width(3),
                    &format!("{}: {} {unit}", r.id, three_figures(r.load)),
                )?;
            }
            legend(&mut c, SeriesLabelPosition::LowerRight)?;
            Ok(())
        },
    )?;
    Ok(true)
}

/// Figs. 36 and 37: BOUNCE's residual strain ELR against the cycle's maximum strain ELM, the
/// readings marked by the time the line was slack before reloading, with the upper (continuous
/// load) and lower (relaxed) bounds of the built material and their bootstrap bands.
fn draw_residual(path: &Path, report: &BuildReport, material: &Material) -> Drawn<bool> {
    let readings = report.stages.as_ref().map_or(&[][..], |s| &s.readings[..]);
    let rs = &material.residual_strain;
    let knot = last_knot(material);
    let bound = |c: [f64; 3]| sampled(move |e| cubic_through_origin(&c, e) + rs.offset, knot);
    let top = upper(readings.iter().map(|r| r.elm).chain([knot]));
    let (hi, lo) = (bound(rs.upper), bound(rs.lower));
    let u = &report.uncertainty;
    if readings.is_empty() && report.stages.is_none() {
        return Ok(false);
    }
    let ys = readings.iter().map(|r| r.elr).chain(hi.iter().chain(&lo).map(|p| p.1));
    let ys = ys.chain(u.residual_upper.iter().chain(&u.residual_lower).map(|b| b.3));
    let y_range = span(ys);
    figure(
        path,
        (1000, 700),
        &format!("{}: residual strain (cf. McCarty 1978, Figs. 36 and 37)", report.name),
        |root| {
            let determined = report.stages.as_ref().map_or("", |s| s.bounds.determined);
            let caption = format!(
                "{} first reloadings (BOUNCE); bounds determined: {determined}",
                readings.len()
            );
            let axes = Axes::new(
                &caption,
                (0.0, top),
                y_range,
                "maximum strain of the cycle, ELM (in/in)",
                "residual strain, ELR (in/in)",
            );
            let mut c = chart(root, &axes)?;
            band_series(
                &mut c,
                &u.residual_upper,
                RED.mix(0.2).filled(),
                "95 % band, upper bound",
            )?;
            band_series(
                &mut c,
                &u.residual_lower,
                BLUE.mix(0.2).filled(),
                "95 % band, lower bound",
            )?;
            // the upper bound dashed over the lower: visible where BOUNCE could fit one curve only
            line(&mut c, lo, BLUE.stroke_width(2), "lower bound ELRRC (relaxed)")?;
            dashed(&mut c, hi, RED.stroke_width(2), "upper bound ELRLC (continuous load)")?;
            let (short, long): (Vec<_>, Vec<_>) = readings.iter().partition(|r| r.slack_s < TAUT_SLACK_S);
            let pts =
                |v: Vec<&crate::builder::bounce::Reading>| v.into_iter().map(|r| (r.elm, r.elr)).collect::<Vec<_>>();
            dots(
                &mut c,
                pts(short),
                5,
                RED.filled(),
                &format!("slack < {TAUT_SLACK_S} s"),
            )?;
            dots(
                &mut c,
                pts(long),
                5,
                BLUE.filled(),
                &format!("slack >= {TAUT_SLACK_S} s"),
            )?;
            legend(&mut c, SeriesLabelPosition::UpperLeft)?;
            Ok(())
        },
    )?;
    Ok(true)
}

/// Fig. 41: left, HYSTER's unloading decrement, each first unloading's samples (ELS, FD/RR over
/// its factor) with the built material's DP and the bootstrap band; right, the drops' factors
/// against ELM with the built RATIO(ELM) times VSFD at the campaign's median DELOMAX.
fn draw_unloading(path: &Path, report: &BuildReport, material: &Material) -> Drawn<bool> {
    if report.drops.is_empty() {
        return Ok(false);
    }
    let title = format!("{}: unloading decrement (cf. McCarty 1978, Fig. 41)", report.name);
    figure(path, (1500, 650), &title, |root| {
        let (left, right) = root.split_horizontally(750);
        decrement_panel(&left, report, material)?;
        factor_panel(&right, report, material)?;
        Ok(())
    })?;
    Ok(true)
}

/// The left panel of [`draw_unloading`]: DP against ELS.
fn decrement_panel(area: &Area, report: &BuildReport, material: &Material) -> Drawn {
    let hyst = report.stages.as_ref().and_then(|s| s.hysteresis.as_ref());
    let unloadings = hyst.map_or(&[][..], |h| &h.unloadings[..]);
    let samples: Vec<(f64, f64)> = unloadings
        .iter()
        .flat_map(|u| u.samples.iter().map(move |&(els, y)| (els, y / u.factor)))
        .filter(|p| p.1.is_finite())
        .collect();
    let dp = &material.unloading;
    let curve = sampled(|e| dp.eval_piece(dp.locate(e).piece, e), 1.0);
    let band = &report.uncertainty.unloading;
    let ys = samples
        .iter()
        .chain(&curve)
        .map(|p| p.1)
        .chain(band.iter().map(|b| b.3));
    let caption = match hyst {
        Some(_) => format!("first unloadings of {} drops", unloadings.len()),
        None => "from the base material (no usable unloading)".to_string(),
    };
    let y_desc = format!("decrement per unit factor, DP ({})", unit_of(report.load_unit));
    let axes = Axes::new(&caption, (0.0, 1.0), span(ys), "normalized strain, ELS", &y_desc);
    let mut c = chart(area, &axes)?;
    band_series(&mut c, band, BLUE.mix(0.25).filled(), "95 % bootstrap band")?;
    dots(
        &mut c,
        samples,
        1,
        RGBColor(90, 90, 90).mix(0.5).filled(),
        "samples: FD / (RR^p * factor)",
    )?;
    line(&mut c, curve, BLUE.stroke_width(2), "DP of the built material")?;
    legend(&mut c, SeriesLabelPosition::UpperRight)
}

/// The right panel of [`draw_unloading`]: each drop's factor against ELM, and the built law.
fn factor_panel(area: &Area, report: &BuildReport, material: &Material) -> Drawn {
    let unloadings = report
        .stages
        .as_ref()
        .and_then(|s| s.hysteresis.as_ref())
        .map_or(&[][..], |h| &h.unloadings[..]);
    let points: Vec<(f64, f64)> = unloadings.iter().map(|u| (u.elm, u.factor)).collect();
    let mut rates: Vec<f64> = report.drops.iter().map(|d| d.delomax()).collect();
    let rate = median(&mut rates);
    let top = upper(points.iter().map(|p| p.0).chain([last_knot(material)]));
    let law = |e: f64| ratio_at(material, e) * vsfd(material, e, rate);
    let curve = sampled(law, last_knot(material));
    let band: Vec<_> = report
        .uncertainty
        .ratio
        .iter()
        .map(|&(e, r, l, h)| {
            let v = vsfd(material, e, rate);
            (e, r * v, l * v, h * v)
        })
        .collect();
    let ys = points.iter().chain(&curve).map(|p| p.1).chain(band.iter().map(|b| b.3));
    let caption = format!("area-equalizing factors; law at the median DELOMAX {rate:.2} 1/s");
    let axes = Axes::new(
        &caption,
        (0.0, top),
        span(ys),
        "maximum strain, ELM (in/in)",
        "factor, RATIO x VSFD",
    );
    let mut c = chart(area, &axes)?;
    band_series(&mut c, &band, BLUE.mix(0.25).filled(), "95 % band of RATIO (x VSFD)")?;
    dots(
        &mut c,
        points,
        5,
        RED.filled(),
        &format!("{} drops' factors", unloadings.len()),
    )?;
    line(
        &mut c,
        curve,
        BLUE.stroke_width(2),
        &format!("RATIO(ELM) x VSFD({rate:.2} 1/s)"),
    )?;
    legend(&mut c, SeriesLabelPosition::UpperLeft)
}

/// Appendix A: load against time of each verified drop (at most twelve, three a row): the
/// record, the built material through the rig's chain with the drop's own calibration, and the
/// comparison material dashed; each panel titled by the test and its trace error.
fn draw_agreement(
    path: &Path,
    report: &BuildReport,
    material: &Material,
    compare: Option<&Material>,
    campaign: &Campaign,
) -> Drawn<bool> {
    let panels = agreement_panels(report, material, compare, campaign);
    if panels.is_empty() {
        return Ok(false);
    }
    let rows = panels.len().div_ceil(COLUMNS);
    let cols = panels.len().min(COLUMNS);
    let title = format!(
        "{}: measured and simulated loads (cf. McCarty 1978, Appendix A)",
        report.name
    );
    figure(path, (520 * cols as u32, 360 * rows as u32 + 10), &title, |root| {
        let names = (
            report.verification[0].material.as_str(),
            report.verification.get(1).map(|v| v.material.as_str()),
        );
        for (i, (area, p)) in root.split_evenly((rows, cols)).iter().zip(&panels).enumerate() {
            agreement_panel(area, p, report.load_unit, names, i == 0)?;
        }
        Ok(())
    })?;
    Ok(true)
}

/// One drop of [`draw_agreement`], loads in the material's unit.
struct Panel {
    caption: String,
    measured: Vec<(f64, f64)>,
    built: Vec<(f64, f64)>,
    compared: Option<Vec<(f64, f64)>>,
}

/// The panels of the verified drops found in the campaign, simulated in parallel. The runs stop
/// at the end of the shown window: the model and the chain are causal, so the window's loads are
/// those of a run to the record's end.
fn agreement_panels(
    report: &BuildReport,
    material: &Material,
    compare: Option<&Material>,
    campaign: &Campaign,
) -> Vec<Panel> {
    let Some(v) = report.verification.first() else {
        return Vec::new();
    };
    let fabric = report.load_unit == LoadUnit::PoundPerInch;
    let shown: Vec<_> = v.tests.iter().take(MAX_PANELS).collect();
    shown
        .par_iter()
        .filter_map(|a| {
            let t = campaign.tests.iter().find(|t| t.id == a.id)?;
            let TestData::Drop { trace, .. } = &t.data else {
                return None;
            };
            let cal = report.calibration.iter().find(|c| c.id == a.id)?;
            let w = if fabric { t.width_in.unwrap_or(1.0) } else { 1.0 };
            let n = trace.time_s.len();
            if n < 2 {
                return None;
            }
            let dt = (trace.time_s[n - 1] - trace.time_s[0]) / (n - 1) as f64;
            let end = trace.time_s[n - 1].min(SHOWN_S + dt);
            let window = |t: &[f64], l: &[f64]| -> Vec<(f64, f64)> {
                t.iter()
                    .zip(l)
                    .take_while(|p| *p.0 <= SHOWN_S)
                    .map(|(&t, &l)| (t, l / w))
                    .collect()
            };
            let run = |m: &Material| {
                verify::simulate(m, t, w, cal, end, dt, verify::VERIFY_DT).map(|(_, s)| window(&s.time_s, &s.load_lbf))
            };
            Some(Panel {
                caption: format!("{}: trace error {:.1} %", a.id, 100.0 * a.trace_error),
                measured: window(&trace.time_s, &trace.load_lbf),
                built: run(material)?,
                compared: compare.and_then(run),
            })
        })
        .collect()
}

/// One load-time panel; the first carries the legend.
fn agreement_panel(area: &Area, p: &Panel, unit: LoadUnit, names: (&str, Option<&str>), first: bool) -> Drawn {
    let all = p.measured.iter().chain(&p.built).chain(p.compared.iter().flatten());
    // a little past the last sample, so that the last tick's label is not cut
    let t_end = upper(all.clone().map(|q| q.0)) / 1.08 * 1.04;
    let axes = Axes::new(
        &p.caption,
        (0.0, t_end),
        span(all.map(|q| q.1)),
        "time from load rise (s)",
        load_label(unit),
    )
    .compact();
    let mut c = chart(area, &axes)?;
    line(&mut c, p.measured.clone(), BLACK.stroke_width(2), "measured")?;
    line(&mut c, p.built.clone(), BLUE.stroke_width(2), names.0)?;
    if let (Some(q), Some(name)) = (&p.compared, names.1) {
        dashed(&mut c, q.clone(), RED.stroke_width(2), name)?;
    }
    if first {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(msg)?;
    }
    Ok(())
}

/// The held-out check: each drop's first (circles) and second (triangles) peak errors when its
/// condition was left out of the build (red), beside those of the material built from every drop
/// (blue), with the ±3 % band.
fn draw_heldout(path: &Path, report: &BuildReport) -> Drawn<bool> {
    let (Some(held), Some(all)) = (&report.heldout, report.verification.first()) else {
        return Ok(false);
    };
    let ids = heldout_ids(&held.tests, &all.tests);
    if ids.is_empty() {
        return Ok(false);
    }
    let of = |tests: &[verify::Agreement], peak: usize| -> Vec<Option<f64>> {
        let find = |id: &str| {
            tests
                .iter()
                .find(|a| a.id == id)
                .and_then(|a| a.peak_error(peak))
                .map(|e| 100.0 * e)
        };
        ids.iter().map(|id| find(id)).collect()
    };
    // (errors, offset in the test's slot, peak, colour, label)
    let series = [
        (of(&held.tests, 0), -21, 0, RED, "held out, first peak"),
        (of(&held.tests, 1), -7, 1, RED, "held out, second peak"),
        (of(&all.tests, 0), 7, 0, BLUE, "in sample, first peak"),
        (of(&all.tests, 1), 21, 1, BLUE, "in sample, second peak"),
    ];
    let worst = series
        .iter()
        .flat_map(|s| s.0.iter().flatten())
        .fold(100.0 * PEAK_BAND, |m, e| m.max(e.abs()));
    let title = format!("{}: peak loads predicted with each condition held out", report.name);
    figure(path, ((160 + 70 * ids.len() as u32).max(1000), 700), &title, |root| {
        let mut c = heldout_chart(root, &ids, worst * 1.15)?;
        let n = ids.len() as i32;
        let band = Rectangle::new(
            [
                (-SLOT / 2, -100.0 * PEAK_BAND),
                (SLOT * n - SLOT / 2, 100.0 * PEAK_BAND),
            ],
            GREEN.mix(0.15).filled(),
        );
        c.draw_series(std::iter::once(band))
            .map_err(msg)?
            .label("±3 %")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], GREEN.mix(0.3).filled()));
        for (errors, offset, peak, colour, label) in series {
            let style = colour.filled();
            let pts = errors
                .iter()
                .enumerate()
                .filter_map(|(i, e)| e.map(|e| (SLOT * i as i32 + offset, e)));
            if peak == 0 {
                c.draw_series(pts.map(|p| Circle::new(p, 6, style)))
                    .map_err(msg)?
                    .label(label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, style));
            } else {
                c.draw_series(pts.map(|p| TriangleMarker::new(p, 7, style)))
                    .map_err(msg)?
                    .label(label)
                    .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, style));
            }
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(msg)?;
        Ok(())
    })?;
    Ok(true)
}

/// The held-out tests' ids, in the order of the verification, then any it does not hold.
fn heldout_ids(held: &[verify::Agreement], all: &[verify::Agreement]) -> Vec<String> {
    let in_held = |id: &str| held.iter().any(|a| a.id == id);
    let mut ids: Vec<String> = all.iter().filter(|a| in_held(&a.id)).map(|a| a.id.clone()).collect();
    for a in held {
        if !ids.contains(&a.id) {
            ids.push(a.id.clone());
        }
    }
    ids
}

/// The width of a test's slot on the held-out figure's axis (its markers sit within it).
const SLOT: i32 = 100;

/// The held-out figure's axes: one slot per test, labelled by its id (turned when they are long);
/// errors within `half` either side of zero, with room above for the legend.
fn heldout_chart<'a, 'b>(
    root: &'a Area<'b>,
    ids: &[String],
    half: f64,
) -> Drawn<ChartContext<'a, BitMapBackend<'b>, Cartesian2d<WithKeyPoints<RangedCoordi32>, RangedCoordf64>>> {
    let n = ids.len() as i32;
    let x = (-SLOT / 2..SLOT * n - SLOT / 2).with_key_points((0..n).map(|i| SLOT * i).collect());
    let long = ids.iter().map(|s| s.len()).max().unwrap_or(0) > 8;
    let mut c = ChartBuilder::on(root)
        .margin(20)
        .x_label_area_size(if long { 130 } else { 55 })
        .y_label_area_size(80)
        .caption("peak error = simulated / measured - 1", ("sans-serif", 20))
        .build_cartesian_2d(x, -half..half * 1.9)
        .map_err(msg)?;
    let label = |v: &i32| ids.get((v / SLOT) as usize).cloned().unwrap_or_default();
    let mut mesh = c.configure_mesh();
    mesh.x_label_formatter(&label)
        .disable_x_mesh()
        .x_desc("test")
        .y_desc("peak error (%)")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18));
    if long {
        mesh.x_label_style(("sans-serif", 14).into_font().transform(FontTransform::Rotate90));
    }
    mesh.draw().map_err(msg)?;
    Ok(c)
}

// ---------------------------------------------------------------------------------------------
// the pieces

/// A white figure of `size` with its title, drawn by `draw` and written to `path`.
fn figure(path: &Path, size: (u32, u32), title: &str, draw: impl FnOnce(&Area) -> Drawn) -> Drawn {
    draw_png(path, size, |root| {
        draw(&root.titled(title, ("sans-serif", 26)).map_err(msg)?)
    })
}

/// A chart's caption, ranges and axis names.
struct Axes<'s> {
    caption: &'s str,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &'s str,
    y_desc: &'s str,
    /// Smaller fonts and margins, for a grid of panels.
    compact: bool,
}

impl<'s> Axes<'s> {
    fn new(caption: &'s str, x: (f64, f64), y: (f64, f64), x_desc: &'s str, y_desc: &'s str) -> Axes<'s> {
        Axes {
            caption,
            x,
            y,
            x_desc,
            y_desc,
            compact: false,
        }
    }

    fn compact(self) -> Axes<'s> {
        Axes { compact: true, ..self }
    }
}

/// A chart with its mesh and axis names drawn.
fn chart<'a, 'b>(area: &'a Area<'b>, a: &Axes) -> Drawn<Chart<'a, 'b>> {
    let (big, small, margin, ylab) = if a.compact { (16, 13, 10, 65) } else { (20, 16, 20, 80) };
    let mut c = ChartBuilder::on(area)
        .margin(margin)
        .margin_right(margin + 15)
        .x_label_area_size(if a.compact { 45 } else { 55 })
        .y_label_area_size(ylab)
        .caption(a.caption, ("sans-serif", big))
        .build_cartesian_2d(a.x.0..a.x.1, a.y.0..a.y.1)
        .map_err(msg)?;
    c.configure_mesh()
        .x_desc(a.x_desc)
        .y_desc(a.y_desc)
        .label_style(("sans-serif", small))
        .axis_desc_style(("sans-serif", small + 2))
        .draw()
        .map_err(msg)?;
    Ok(c)
}

/// The series' legend, boxed, at `pos`.
fn legend<'a, 'b: 'a>(c: &mut Chart<'a, 'b>, pos: SeriesLabelPosition) -> Drawn {
    c.configure_series_labels()
        .position(pos)
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(msg)
}

/// A curve, in the legend under `label` (none when empty).
fn line(c: &mut Chart, pts: Vec<(f64, f64)>, style: ShapeStyle, label: &str) -> Drawn {
    let s = c.draw_series(LineSeries::new(pts, style)).map_err(msg)?;
    if !label.is_empty() {
        s.label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    Ok(())
}

/// A dashed curve.
fn dashed(c: &mut Chart, pts: Vec<(f64, f64)>, style: ShapeStyle, label: &str) -> Drawn {
    c.draw_series(DashedLineSeries::new(pts, 8, 5, style))
        .map_err(msg)?
        .label(label)
        .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 24, y)], 6, 3, style));
    Ok(())
}

/// Points as dots of `radius` pixels (none drawn, and no legend entry, when empty).
fn dots(c: &mut Chart, pts: Vec<(f64, f64)>, radius: i32, style: ShapeStyle, label: &str) -> Drawn {
    if pts.is_empty() {
        return Ok(());
    }
    c.draw_series(pts.into_iter().map(|p| Circle::new(p, radius, style)))
        .map_err(msg)?
        .label(label)
        .legend(move |(x, y)| Circle::new((x + 10, y), radius.max(3), style));
    Ok(())
}

/// A bootstrap band: shaded between its low and high rows, with a bar at each row (nothing when
/// it has no finite row).
fn band_series(c: &mut Chart, rows: &Band, fill: ShapeStyle, label: &str) -> Drawn {
    let rows: Vec<_> = rows
        .iter()
        .filter(|r| r.0.is_finite() && r.2.is_finite() && r.3.is_finite())
        .collect();
    if rows.is_empty() {
        return Ok(());
    }
    let outline: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.0, r.2))
        .chain(rows.iter().rev().map(|r| (r.0, r.3)))
        .collect();
    c.draw_series(std::iter::once(Polygon::new(outline, fill)))
        .map_err(msg)?
        .label(label)
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill));
    let bar = ShapeStyle {
        color: fill.color.mix(1.0),
        filled: false,
        stroke_width: 1,
    };
    c.draw_series(rows.iter().map(|r| PathElement::new(vec![(r.0, r.2), (r.0, r.3)], bar)))
        .map_err(msg)?;
    Ok(())
}

/// `f` at `CURVE_POINTS` + 1 points over [0, `top`].
fn sampled(f: impl Fn(f64) -> f64, top: f64) -> Vec<(f64, f64)> {
    (0..=CURVE_POINTS)
        .map(|i| {
            let x = top * i as f64 / CURVE_POINTS as f64;
            (x, f(x))
        })
        .filter(|p| p.1.is_finite())
        .collect()
}

/// The axis's upper end: the largest finite value with a margin (1 when there is none).
fn upper(values: impl Iterator<Item = f64>) -> f64 {
    let m = values.filter(|v| v.is_finite()).fold(0.0, f64::max);
    if m > 0.0 { m * 1.08 } else { 1.0 }
}

/// A value axis from zero (or below it, for negative values) to above the largest value.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let hi = if hi > lo { hi } else { lo + 1.0 };
    let pad = 0.06 * (hi - lo);
    (if lo < 0.0 { lo - pad } else { 0.0 }, hi + pad)
}

fn last_knot(m: &Material) -> f64 {
    m.loading.knots.last().copied().unwrap_or(0.0)
}

/// RATIO(ELM) of a material.
fn ratio_at(m: &Material, e: f64) -> f64 {
    cubic_through_origin(&m.ratio, e)
}

/// VSFD at ELM `elm` and DELOMAX `rate`, times the material's factor KDP (as the model applies it).
fn vsfd(m: &Material, elm: f64, rate: f64) -> f64 {
    m.damping.vsfd(elm, rate) * m.factors.kdp
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// `v` to three significant figures (at least none after the point).
fn three_figures(v: f64) -> String {
    let digits = 2 - v.abs().max(1e-9).log10().floor() as i32;
    format!("{v:.*}", digits.max(0) as usize)
}

fn load_label(u: LoadUnit) -> &'static str {
    match u {
        LoadUnit::Pound => "load, FTR (lbf)",
        LoadUnit::PoundPerInch => "load per width, FT (lbf/in)",
    }
}

fn unit_of(u: LoadUnit) -> &'static str {
    match u {
        LoadUnit::Pound => "lbf",
        LoadUnit::PoundPerInch => "lbf/in",
    }
}
