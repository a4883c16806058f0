//! PNG plots of a drop-test run, as in Appendix A: load against strain, and load against time.

use crate::core::material::Material;
use crate::core::units::{Quantity, System};
use crate::lab::png_file::{Canvas, draw_png};
use crate::sim::droptest::Point;
use plotters::prelude::*;
use std::path::Path;

#[derive(Debug, thiserror::Error)]
#[error("could not draw plot {path}: {reason}")]
pub struct PlotError {
    pub path: String,
    pub reason: String,
}

/// The load axis of a drop-test plot, in the units Table 2 gives (or their SI counterparts):
/// the divisor that takes a load in lbf to the axis's unit, and the label (load per width for a
/// fabric, load for a cord).
pub fn load_axis(material: &Material, width_in: f64, units: System) -> (f64, String) {
    let (q, label) = if material.is_fabric() {
        (Quantity::ForcePerWidth, "load per width, FT")
    } else {
        (Quantity::Force, "load, FTR")
    };
    let per_width = if material.is_fabric() { width_in } else { 1.0 };
    // British: the divisor is the width (or 1) itself, so the plotted values are unchanged
    let divisor = match units {
        System::British => per_width,
        System::Si => per_width / units.of_core(q, 1.0),
    };
    (divisor, format!("{label} ({})", units.unit(q)))
}

/// One model curve, and optionally measured peaks to mark (strain, load).
pub struct PlotSpec<'a> {
    pub title: &'a str,
    pub series: &'a [Point],
    /// Divide loads by this before plotting (the width for fabric, to plot lbf/in as Table 2).
    pub load_divisor: f64,
    pub load_label: &'a str,
    pub measured_peak: Option<(f64, f64)>,
}

/// Two panels side by side: load-strain and load-time.
pub fn draw_run(path: &Path, spec: &PlotSpec) -> Result<(), PlotError> {
    draw_png(path, (1400, 600), |root| draw_panels(root, spec)).map_err(|reason| PlotError {
        path: path.display().to_string(),
        reason,
    })
}

/// The two panels of [`draw_run`] on its canvas.
fn draw_panels(root: &Canvas, spec: &PlotSpec) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let root = root.titled(spec.title, ("sans-serif", 26)).map_err(|e| err(&e))?;
    let (left, right) = root.split_horizontally(700);
    let pts = spec.series;
    let load = |p: &Point| p.load_lbf / spec.load_divisor;
    let max_load = pts
        .iter()
        .map(load)
        .fold(0.0f64, f64::max)
        .max(spec.measured_peak.map_or(0.0, |m| m.1))
        * 1.08
        + 1e-9;
    let max_strain = pts
        .iter()
        .map(|p| p.strain)
        .fold(0.0f64, f64::max)
        .max(spec.measured_peak.map_or(0.0, |m| m.0))
        * 1.08
        + 1e-9;
    let t_end = pts.last().map_or(1.0, |p| p.time_s).max(1e-9);

    let mut c = ChartBuilder::on(&left)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .caption("load against strain", ("sans-serif", 20))
        .build_cartesian_2d(0.0..max_strain, 0.0..max_load)
        .map_err(|e| err(&e))?;
    c.configure_mesh()
        .x_desc("strain, EL (in/in)")
        .y_desc(spec.load_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(|e| err(&e))?;
    c.draw_series(LineSeries::new(pts.iter().map(|p| (p.strain, load(p))), &BLUE))
        .map_err(|e| err(&e))?
        .label("model")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    if let Some((s, l)) = spec.measured_peak {
        c.draw_series(std::iter::once(Circle::new((s, l), 6, RED.filled())))
            .map_err(|e| err(&e))?
            .label("measured peak (Table 2)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, RED.filled()));
    }
    // upper left: above the loading curve, which rises from the lower left
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;

    let mut c = ChartBuilder::on(&right)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .caption("load against time", ("sans-serif", 20))
        .build_cartesian_2d(0.0..t_end, 0.0..max_load)
        .map_err(|e| err(&e))?;
    c.configure_mesh()
        .x_desc("time from load rise (s)")
        .y_desc(spec.load_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(|e| err(&e))?;
    c.draw_series(LineSeries::new(pts.iter().map(|p| (p.time_s, load(p))), &BLUE))
        .map_err(|e| err(&e))?;
    if let Some((_, l)) = spec.measured_peak {
        c.draw_series(LineSeries::new(vec![(0.0, l), (t_end, l)], RED.stroke_width(1)))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_load_axis_names_the_quantity_and_its_unit_in_either_system() {
        let cord = Material::builtin("cord").unwrap();
        let warp = Material::builtin("warp").unwrap();
        assert_eq!(
            load_axis(&cord, 1.0, System::British),
            (1.0, "load, FTR (lbf)".to_string())
        );
        assert_eq!(
            load_axis(&warp, 2.17, System::British),
            (2.17, "load per width, FT (lbf/in)".to_string())
        );
        let (d, label) = load_axis(&cord, 1.0, System::Si);
        assert_eq!(label, "load, FTR (N)");
        assert!(
            (100.0 / d - 444.822_161_5).abs() < 1e-6,
            "100 lbf on the axis: {}",
            100.0 / d
        );
        let (d, label) = load_axis(&warp, 2.17, System::Si);
        assert_eq!(label, "load per width, FT (N/cm)");
        // 100 lbf over 2.17 in = 46.08 lbf/in = 80.70 N/cm
        assert!((100.0 / d - 80.703_2).abs() < 1e-3, "{}", 100.0 / d);
    }

    #[test]
    fn a_drop_plot_is_drawn_with_its_title_and_axes() {
        let series: Vec<Point> = (0..200)
            .map(|i| {
                let t = i as f64 * 1e-3;
                Point {
                    time_s: t,
                    strain: 0.1 * (t * 15.0).sin().abs(),
                    load_lbf: 100.0 * (t * 15.0).sin().abs(),
                    velocity_ftps: 0.0,
                    creep_strain: 0.0,
                    residual_strain: 0.0,
                    displacement_ft: 0.0,
                }
            })
            .collect();
        let path = std::env::temp_dir().join(format!("madlot-plot-{}.png", std::process::id()));
        let spec = PlotSpec {
            title: "a test plot",
            series: &series,
            load_divisor: 1.0,
            load_label: "load, FTR (lbf)",
            measured_peak: Some((0.09, 95.0)),
        };
        draw_run(&path, &spec).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        // a PNG of the size drawn, with text and curves (not one colour): well over a blank one's size
        assert_eq!(&bytes[1..4], b"PNG");
        assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 1400);
        assert!(bytes.len() > 20_000, "{} bytes", bytes.len());
    }
}
