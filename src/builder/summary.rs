//! The build's report as text: what each stage fitted, with its uncertainty, and the agreement,
//! in the order of the report's chain. The same lines go to the terminal and to `report.md`.

use crate::builder::hyster::RateLaw;
use crate::builder::{BuildReport, Verification};
use crate::core::material::Material;
use std::fmt::Write;

fn pct(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{:+.1}", 100.0 * x))
}

fn peak(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.1}"))
}

/// Mean trace error and the largest first and second peak errors of a verification.
pub fn totals(v: &Verification) -> (f64, f64, f64) {
    let n = v.tests.len().max(1) as f64;
    let mean = v.tests.iter().map(|a| a.trace_error).sum::<f64>() / n;
    let worst = |i: usize| {
        v.tests
            .iter()
            .filter_map(|a| a.peak_error(i))
            .map(f64::abs)
            .fold(0.0, f64::max)
    };
    (mean, worst(0), worst(1))
}

fn agreement(out: &mut String, v: &Verification) {
    let _ = writeln!(out, "\n{}:", v.material);
    let _ = writeln!(
        out,
        "  {:<12} {:>7}  {:>8} {:>8} {:>6}  {:>8} {:>8} {:>6}",
        "test", "trace", "peak 1", "model", "%", "peak 2", "model", "%"
    );
    for a in &v.tests {
        let _ = writeln!(
            out,
            "  {:<12} {:>7.4}  {:>8} {:>8} {:>6}  {:>8} {:>8} {:>6}{}",
            a.id,
            a.trace_error,
            peak(a.peaks_measured[0]),
            peak(a.peaks_simulated[0]),
            pct(a.peak_error(0)),
            peak(a.peaks_measured[1]),
            peak(a.peaks_simulated[1]),
            pct(a.peak_error(1)),
            if a.outside_model {
                "  (outside the material's range)"
            } else {
                ""
            }
        );
    }
    let (mean, p1, p2) = totals(v);
    let _ = writeln!(
        out,
        "  mean trace error {mean:.4}; largest peak errors {:.1} % (first), {:.1} % (second)",
        100.0 * p1,
        100.0 * p2
    );
}

/// The whole report.
pub fn text(r: &BuildReport, m: &Material) -> String {
    let mut o = String::new();
    let unit = if m.is_fabric() { "lbf/in" } else { "lbf" };
    let _ = writeln!(
        o,
        "material {} from {} ({} tests), built in {:.1} s",
        r.name,
        r.origin,
        r.tests.len(),
        r.seconds
    );
    let _ = writeln!(o, "breaking strength {} {unit}", r.breaking_strength);
    let _ = writeln!(
        o,
        "\nOKDATA: calibration errors per drop (Table 3's columns), from the sled's own motion"
    );
    let _ = writeln!(
        o,
        "  {:<12} {:>8} {:>8} {:>10}",
        "test", "load %", "disp. %", "resid. ft"
    );
    for c in &r.calibration {
        let _ = writeln!(
            o,
            "  {:<12} {:>8.2} {:>8.2} {:>10.4}",
            c.id,
            100.0 * c.load_error,
            100.0 * c.displacement_error,
            c.residual_ft
        );
    }
    for x in &r.rejected {
        let _ = writeln!(o, "  left out: {x}");
    }
    let _ = writeln!(
        o,
        "\nCREEP: {}",
        match r.creep.origin {
            "report" =>
                "no creep tests: the report's material-independent table, its loads scaled to the breaking strength"
                    .to_string(),
            _ => format!(
                "fitted from {} load level(s) of creep tests together (one time shape, one amplitude per level)",
                r.creep.levels.len()
            ),
        }
    );
    for l in &r.creep.levels {
        let _ = writeln!(
            o,
            "  load {:.2} {unit} ({}): rates {:?} 1/s, RMS strain residual {:.5}",
            l.load,
            l.tests.join(", "),
            l.rates.iter().map(|v| (v * 1e5).round() / 1e5).collect::<Vec<_>>(),
            l.rms_strain
        );
    }
    if let Some(s) = &r.stages {
        let _ = writeln!(
            o,
            "\nEXTEND: loading spline from {} points of {} first loadings, strains 0 to {:.4} (knots placed by the fit: {:?})",
            s.loading_points,
            r.drops.len(),
            s.strain_range,
            m.loading
                .knots
                .iter()
                .map(|k| (k * 1e5).round() / 1e5)
                .collect::<Vec<_>>()
        );
        if !r.uncertainty.loading.is_empty() {
            let _ = writeln!(o, "  strain   load {unit} (95 % bootstrap interval over tests)");
            for (e, v, lo, hi) in &r.uncertainty.loading {
                let _ = writeln!(o, "  {e:.4}   {v:8.3} ({lo:.3} .. {hi:.3})");
            }
        }
        let _ = writeln!(
            o,
            "\nBOUNCE/POLYFIT: residual strain from {} reloadings; bounds: {}",
            s.readings.len(),
            s.bounds.determined
        );
        // BOUNCE's own bounds: the material's are these times the refinement's factor (below)
        let _ = writeln!(o, "  upper ELRL {:?}, lower ELRR {:?}", s.bounds.upper, s.bounds.lower);
        match &s.hysteresis {
            Some(h) => {
                let _ = writeln!(
                    o,
                    "\nHYSTER: decrement from {} unloadings, power p = {} on DELO/RMAXD2, RMS {:.3} {unit}",
                    h.unloadings.len(),
                    h.rate_exponent,
                    h.rms
                );
                let law = law_text(&h.law);
                let (lin, cub) = h.law_aicc;
                let _ = writeln!(
                    o,
                    "  RATIO {:?} (cubic in ELM1); VSFD: {law} before refinement (AICc linear {lin:.1}, cubic {cub:.1})",
                    h.ratio
                );
                let u = &r.uncertainty;
                if !u.damping.is_empty() {
                    let (nl, nc) = u.damping_laws;
                    let band: Vec<String> = u
                        .damping
                        .iter()
                        .map(|&(x, v, lo, hi)| format!("{x:.2}: {v:.3} ({lo:.3} .. {hi:.3})"))
                        .collect();
                    let _ = writeln!(
                        o,
                        "  VSFD over the median rate's, DELOMAX: value (95 %), resamples choosing linear {nl}, cubic {nc}:\n    {}",
                        band.join(", ")
                    );
                }
            }
            None => {
                let _ = writeln!(o, "\nHYSTER: not fitted (see the base material)");
            }
        }
        for n in &s.notes {
            let _ = writeln!(o, "  note: {n}");
        }
        for b in &s.from_base {
            let _ = writeln!(o, "  from the base material: {b}");
        }
    }
    if let Some(f) = &r.refinement {
        let _ = writeln!(
            o,
            "\nMADLOT in the loop: RMS load residual over the first two cycles {:.4} -> {:.4} of the first peak, {} iterations; residual-strain factor {:.3}",
            f.rms_before, f.rms_after, f.iterations, f.residual_factor
        );
        if let Some(sd) = r.creep.early_rate_sd {
            let _ = writeln!(
                o,
                "  creep table's first two rates (TC = 0, 0.2 s) times {:.3} and {:.3}, read from the drops' first pulses within CREEP's standard errors ({:.0} and {:.0} %): {:?} and {:?} 1/s",
                f.creep_factors[0],
                f.creep_factors[1],
                100.0 * sd[0],
                100.0 * sd[1],
                m.creep
                    .rates
                    .iter()
                    .map(|r| (r[0] * 1e5).round() / 1e5)
                    .collect::<Vec<_>>(),
                m.creep
                    .rates
                    .iter()
                    .map(|r| (r[1] * 1e5).round() / 1e5)
                    .collect::<Vec<_>>()
            );
            if f.creep_factors.iter().zip(sd).any(|(f, sd)| (f - 1.0).abs() > 2.0 * sd) {
                let _ = writeln!(
                    o,
                    "  note: the drops pull a rate beyond twice CREEP's standard error: another part of the model may misfit the drops, and the creep rate take it up"
                );
            }
        }
        if let Some(law) = &f.law {
            let _ = writeln!(o, "  VSFD refined: {}", law_text(law));
        }
        let _ = writeln!(
            o,
            "  RATIO refined {:?}; residual strain refined: upper ELRL {:?}, lower ELRR {:?}",
            m.ratio, m.residual_strain.upper, m.residual_strain.lower
        );
    }
    if let Some(p) = &r.peaks {
        let _ = writeln!(
            o,
            "\nEXTEND from peaks: {} peaks, a curve of four coefficients (a cubic through the origin and, from six peaks up, one knot placed by the fit) over strains 0 to {:.4}, RMS {:.2} {unit}",
            p.points.len(),
            p.strain_range,
            p.rms_load
        );
        let _ = writeln!(
            o,
            "  from peaks the chain fits the loading curve at the peaks only: no calibration check (no traces), nothing \
             of unloading, residual strain or damping (taken from the base material), and no toe below the lowest peak"
        );
        for pt in &p.points {
            let _ = writeln!(
                o,
                "  {:<8} strain {:.4} (creep {:.4}) load {:.2} fitted {:.2}",
                pt.id,
                pt.strain,
                pt.creep_strain,
                pt.load,
                p.loading.value(pt.strain - pt.creep_strain)
            );
        }
    }
    let _ = writeln!(
        o,
        "\nMADLOT: every drop simulated with the material, through the rig's chain with its own calibration errors"
    );
    for v in &r.verification {
        agreement(&mut o, v);
    }
    if let Some(h) = &r.heldout {
        let _ = writeln!(o, "\nheld out: each condition predicted by a material built without it");
        agreement(&mut o, h);
    }
    o
}

/// A damping law as the report names it.
fn law_text(law: &RateLaw) -> String {
    let name = law.name();
    match *law {
        RateLaw::Linear { beta } => format!("{name} law 1 + beta DELOMAX, beta {beta:.4}"),
        RateLaw::Cubic { a, b } => format!("{name} law DELOMAX (1 + a DELOMAX + b DELOMAX^2), a {a:.4}, b {b:.5}"),
    }
}
