//! `diagnose --report DIR`: report.md with its PNG figures.

use crate::campaign::{Campaign, TestData};
use crate::core::units::{Quantity, System};
use crate::diagnose::Diagnosis;
use crate::diagnose::features::{self, FeatureKind};
use crate::lab::png_file::draw_png;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A number for a table cell: `-` where there is none (a bound at infinity, a failed fit).
fn num(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "-".to_string()
    }
}

/// An interval for a table cell: "a to b", "a and above" for an open upper end, `-` for none.
fn range((a, b): (f64, f64), digits: usize) -> String {
    match (a.is_finite(), b.is_finite()) {
        (true, true) => format!("{a:.digits$} to {b:.digits$}"),
        (true, false) => format!("{a:.digits$} and above"),
        (false, true) => format!("up to {b:.digits$}"),
        (false, false) => "-".to_string(),
    }
}

/// The verdict in one sentence, as an engineer would say it.
fn verdict_sentence(d: &Diagnosis) -> String {
    use crate::diagnose::Status;
    match d.verdict.status {
        Status::Found => {
            let what = if d.features.iter().any(|r| r.kind != FeatureKind::Drop) {
                "tests"
            } else {
                "drops"
            };
            let causes: Vec<String> = d
                .verdict
                .causes
                .iter()
                .map(|id| match d.candidates.iter().find(|k| k.id == *id) {
                    Some(k) => format!(
                        "{}, {} {} ({})",
                        id.replace('_', " "),
                        k.parameter,
                        num(k.estimate, 3),
                        range(k.interval, 3).replace(" to ", "-")
                    ),
                    None => id.replace('_', " "),
                })
                .collect();
            format!(
                "The {what} show {}: held-out error down {} % ({} %).",
                causes.join(" and "),
                num(d.heldout_gain_pct, 0),
                range(d.heldout_gain_interval_pct, 0)
            )
        }
        Status::Unexplained => {
            let misses: Vec<String> = d
                .misses
                .iter()
                .take(2)
                .map(|m| {
                    let name = m.feature.strip_prefix("log ").unwrap_or(m.feature);
                    format!("{name} {} the model", m.direction)
                })
                .collect();
            let best = d.verdict.partial.first().map_or(String::new(), |p| {
                format!(
                    "; the best candidate, {}, explains only {} % of the held-out error",
                    p.id.replace('_', " "),
                    num(p.heldout_gain_pct, 0)
                )
            });
            format!(
                "No cause in the catalog explains these tests: the model misses systematically ({}){best}. The model needs a term the catalog does not hold; see \"Where the model misses\".",
                if misses.is_empty() {
                    "no single feature stands out".to_string()
                } else {
                    misses.join(", ")
                }
            )
        }
        _ => {
            let mut r = d.verdict.reason.clone();
            if let Some(first) = r.get(0..1) {
                r.replace_range(0..1, &first.to_uppercase());
            }
            format!("{r}.")
        }
    }
}

/// One record: time s, load lbf, displacement ft.
type Record<'a> = (&'a [f64], &'a [f64], &'a [f64]);

/// Per-test figure: data over the baseline model (and the extended one, if any), load-time and
/// load-strain.
fn test_figure(
    path: &Path,
    title: &str,
    data: Record,
    model: Record,
    extended: Option<Record>,
    lo: f64,
    units: System,
) -> Result<(), String> {
    // loads in lbf times k: in the units asked for (British: times 1, unchanged)
    let k = units.of_core(Quantity::Force, 1.0);
    let load_desc = format!("load ({})", units.unit(Quantity::Force));
    draw_png(path, (1200, 450), |root| {
        let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
        let (l, r) = root.split_horizontally(600);
        let tmax = data.0.last().copied().unwrap_or(1.0);
        let fmax = data.1.iter().chain(model.1).cloned().fold(0.0, f64::max) * k * 1.1 + 1e-9;
        let smax = data.2.iter().chain(model.2).map(|x| x / lo).fold(0.0, f64::max) * 1.1 + 1e-9;
        let smin = data.2.iter().chain(model.2).map(|x| x / lo).fold(0.0, f64::min);
        let mut c = ChartBuilder::on(&l)
            .margin(15)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..tmax, 0.0..fmax)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("time (s)")
            .y_desc(&load_desc)
            .draw()
            .map_err(err)?;
        c.draw_series(LineSeries::new(
            data.0.iter().zip(data.1).map(|(t, f)| (*t, *f * k)),
            &BLACK,
        ))
        .map_err(err)?
        .label("data")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        c.draw_series(LineSeries::new(
            model.0.iter().zip(model.1).map(|(t, f)| (*t, *f * k)),
            &BLUE,
        ))
        .map_err(err)?
        .label("baseline model")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        if let Some(e) = extended {
            c.draw_series(LineSeries::new(e.0.iter().zip(e.1).map(|(t, f)| (*t, *f * k)), &RED))
                .map_err(err)?
                .label("extended model")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        let mut c = ChartBuilder::on(&r)
            .margin(15)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(smin..smax, 0.0..fmax)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("strain (displacement / LO)")
            .y_desc(&load_desc)
            .draw()
            .map_err(err)?;
        c.draw_series(LineSeries::new(
            data.2.iter().zip(data.1).map(|(x, f)| (*x / lo, *f * k)),
            &BLACK,
        ))
        .map_err(err)?;
        c.draw_series(LineSeries::new(
            model.2.iter().zip(model.1).map(|(x, f)| (*x / lo, *f * k)),
            &BLUE,
        ))
        .map_err(err)?;
        if let Some(e) = extended {
            c.draw_series(LineSeries::new(
                e.2.iter().zip(e.1).map(|(x, f)| (*x / lo, *f * k)),
                &RED,
            ))
            .map_err(err)?;
        }
        Ok(())
    })
}

/// Mean scaled feature residual (data - model) over tests, baseline and extended, as bars.
fn residual_figure(path: &Path, d: &Diagnosis) -> Result<(), String> {
    let k = features::NAMES.len();
    let mean = |pick: &dyn Fn(&crate::diagnose::FeatureRow) -> &Vec<Option<f64>>| -> Vec<f64> {
        (0..k)
            .map(|j| {
                let v: Vec<f64> = d
                    .features
                    .iter()
                    .filter(|r| r.kind == FeatureKind::Drop)
                    .filter_map(|r| Some((r.data[j]? - pick(r)[j]?) / features::SCALES[j]))
                    .collect();
                if v.is_empty() {
                    0.0
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                }
            })
            .collect()
    };
    let b = mean(&|r| &r.baseline);
    let e = mean(&|r| &r.extended);
    let ymax = b.iter().chain(&e).map(|x| x.abs()).fold(1.0, f64::max) * 1.1;
    draw_png(path, (1200, 500), |root| {
        let mut c = ChartBuilder::on(root)
            .margin(15)
            .caption(
                "mean residual of each drop feature (data - model) over its scatter",
                ("sans-serif", 20),
            )
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..k as f64, -ymax..ymax)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("drop feature: its number in the features table, from 0")
            .y_desc("residual / scatter")
            .draw()
            .map_err(err)?;
        c.draw_series((0..k).map(|j| Rectangle::new([(j as f64 + 0.1, 0.0), (j as f64 + 0.45, b[j])], BLUE.filled())))
            .map_err(err)?
            .label("baseline")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], BLUE.filled()));
        c.draw_series((0..k).map(|j| Rectangle::new([(j as f64 + 0.5, 0.0), (j as f64 + 0.85, e[j])], RED.filled())))
            .map_err(err)?
            .label("extended")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], RED.filled()));
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        Ok(())
    })
}

/// Write `report.md` and its figures into `dir`, the figures' loads in `units`.
pub fn write(dir: &Path, c: &Campaign, d: &Diagnosis, units: System) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut s = String::new();
    verdict_section(&mut s, d);
    if let Some(e) = c.material_model.extensions.describe() {
        let _ = writeln!(s, "The baseline is an extended model, not the report's: {e}.\n");
    }
    feature_gain_section(&mut s, d);
    if let Some(m) = d.misfit_ratio {
        let _ = writeln!(
            s,
            "Baseline misfit of condition means over replicate scatter: {m:.2} (about 1 when the model is right; above {} it is systematic).\n",
            crate::diagnose::MISFIT_RATIO
        );
    }
    if let Some(r) = d.residual_misfit_ratio {
        let _ = writeln!(
            s,
            "What the verdict's causes leave, each condition predicted by the causes fitted without it: misfit ratio {r:.2}.\n"
        );
    }
    misses_section(&mut s, d);
    candidate_section(&mut s, d);
    pair_section(&mut s, d);
    audit_section(&mut s, d);
    residual_section(&mut s, dir, d)?;
    feature_section(&mut s, d);
    model_over_data_section(&mut s, dir, c, d, units)?;
    std::fs::write(dir.join("report.md"), s).map_err(|e| format!("cannot write report.md: {e}"))?;
    Ok(())
}

/// The title, the verdict and the held-out error before and after.
fn verdict_section(s: &mut String, d: &Diagnosis) {
    let _ = writeln!(s, "# Diagnosis of a {} campaign\n", d.material);
    let _ = writeln!(s, "{} tests in {} conditions.\n", d.tests, d.conditions);
    if !d.left_out.is_empty() {
        let _ = writeln!(s, "Left out of the diagnosis ({} tests):\n", d.left_out.len());
        for l in &d.left_out {
            let _ = writeln!(s, "- {}: {}", l.id, l.reason);
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "**{}**\n", verdict_sentence(d));
    let _ = writeln!(
        s,
        "Verdict `{}` {:?}: {}.\n",
        d.verdict.status, d.verdict.causes, d.verdict.reason
    );
    if let Some(x) = &d.verdict.separating_experiment {
        let _ = writeln!(s, "Experiment that would separate or reveal: {x}.\n");
    }
    let _ = writeln!(
        s,
        "Held-out error (leave one condition out, scaled squared feature residuals): {:.1} before, {:.1} after; gain {:.1} % (95 % bootstrap interval over tests {:.1} to {:.1} %).\n",
        d.heldout_error_before,
        d.heldout_error_after,
        d.heldout_gain_pct,
        d.heldout_gain_interval_pct.0,
        d.heldout_gain_interval_pct.1
    );
}

/// Where the baseline misses, feature by feature, with the departure in every condition.
fn misses_section(s: &mut String, d: &Diagnosis) {
    let _ = writeln!(s, "## Where the model misses\n");
    if d.misses.is_empty() {
        let _ = writeln!(
            s,
            "No feature's condition means depart from the baseline by more than {} times its replicate scatter.\n",
            crate::diagnose::MISFIT_RATIO
        );
        return;
    }
    let _ = writeln!(
        s,
        "Features whose condition means depart from the baseline model beyond {} times their replicate scatter, the largest first (data against model, % of the model's value; for a logged feature, of the quantity). The residual figure below shows the same per test.\n",
        crate::diagnose::MISFIT_RATIO
    );
    for m in &d.misses {
        let _ = writeln!(s, "- {}", m.sentence());
    }
    let mut conds: Vec<&str> = Vec::new();
    for c in d.misses.iter().flat_map(|m| &m.per_condition) {
        if !conds.contains(&c.0.as_str()) {
            conds.push(&c.0);
        }
    }
    let _ = writeln!(
        s,
        "\n| feature | misfit ratio | {} |\n|---|---:|{}",
        conds.iter().map(|c| format!("{c} (%)")).collect::<Vec<_>>().join(" | "),
        "---:|".repeat(conds.len())
    );
    for m in &d.misses {
        let cells: Vec<String> = conds
            .iter()
            .map(|c| {
                m.per_condition
                    .iter()
                    .find(|p| p.0 == *c)
                    .map_or("-".to_string(), |p| format!("{:+.1}", p.1))
            })
            .collect();
        let _ = writeln!(s, "| {} | {:.1} | {} |", m.feature, m.misfit_ratio, cells.join(" | "));
    }
    let _ = writeln!(s);
}

/// The held-out error per feature, when the extension changed any.
fn feature_gain_section(s: &mut String, d: &Diagnosis) {
    if !d.feature_gains.iter().any(|g| g.before != g.after) {
        return;
    }
    let _ = writeln!(
        s,
        "Held-out error per feature (squared scaled residuals with the calibration nuisances removed, summed over tests; each condition's tests simulated with the causes fitted without it):\n\n| kind | feature | tests | before | after | gain % | 95 % interval |\n|---|---|---:|---:|---:|---:|---|"
    );
    for g in &d.feature_gains {
        let _ = writeln!(
            s,
            "| {:?} | {} | {} | {:.1} | {:.1} | {} | {} |",
            g.kind,
            g.feature,
            g.tests,
            g.before,
            g.after,
            num(g.gain_pct, 1),
            range(g.gain_interval_pct, 1)
        );
    }
    let _ = writeln!(s);
}

fn candidate_section(s: &mut String, d: &Diagnosis) {
    let _ = writeln!(
        s,
        "## Candidates\n\n| candidate | parameter (unit) | estimate | 95 % interval | held-out gain (%) | gain interval (%) | decision | reason |\n|---|---|---:|---|---:|---|---|---|"
    );
    for k in &d.candidates {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            k.id,
            k.parameter,
            num(k.estimate, 4),
            range(k.interval, 4),
            num(k.heldout_gain_pct, 1),
            range(k.gain_interval_pct, 1),
            k.decision,
            k.reason
        );
    }
}

/// The pairs fitted jointly (only when the diagnosis tried any).
fn pair_section(s: &mut String, d: &Diagnosis) {
    if d.pairs.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n## Pairs fitted jointly\n\nThe misfit was systematic and no single cause passed (or the one that passed left it systematic), so the leading candidates were fitted in pairs. Member gain: what each cuts from the held-out error the other alone leaves.\n\n| pair | estimates | 95 % intervals | held-out gain % | gain interval % | member gains % | decision |\n|---|---|---|---:|---|---|---|"
    );
    for p in &d.pairs {
        let _ = writeln!(
            s,
            "| {} + {} | {}, {} | {}; {} | {} | {} | {}, {} | {} |",
            p.ids[0],
            p.ids[1],
            num(p.estimates[0], 4),
            num(p.estimates[1], 4),
            range(p.intervals[0], 4),
            range(p.intervals[1], 4),
            num(p.heldout_gain_pct, 1),
            range(p.gain_interval_pct, 1),
            num(p.member_gain_pct[0], 1),
            num(p.member_gain_pct[1], 1),
            p.decision
        );
    }
}

/// The measurement-chain audit: campaign means, then per test.
fn audit_section(s: &mut String, d: &Diagnosis) {
    let _ = writeln!(
        s,
        "\n## Measurement-chain audit\n\nCampaign means (a calibration error is systematic when its mean departs by more than {:.0} % for a gain or {:.0} ms for the lag, with its bootstrap interval over tests excluding neutral; it is then corrected first, as OKDATA did):\n\n| candidate | campaign mean | 95 % interval | tests | systematic |\n|---|---:|---|---:|---|",
        100.0 * crate::diagnose::audit::AUDIT_GAIN_FLOOR,
        1000.0 * crate::diagnose::audit::AUDIT_LAG_FLOOR
    );
    for a in &d.audit_summary {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            a.candidate,
            num(a.mean, 4),
            range(a.interval, 4),
            a.tests,
            a.systematic
        );
    }
    let _ = writeln!(
        s,
        "\nPer test, data estimate over the same estimate on the baseline record (1 = consistent). Nuisances, not causes, unless systematic.\n\n| test | load gain (impulse) | displacement gain | lag (ms) |\n|---|---:|---:|---:|"
    );
    let f = |x: Option<f64>, k: f64| x.map_or("-".to_string(), |v| format!("{:.3}", v * k));
    for a in &d.audit {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            a.id,
            f(a.load_gain_impulse, 1.0),
            f(a.displacement_gain, 1.0),
            f(a.lag_s, 1000.0)
        );
    }
}

/// The residual figure (`residuals.png`) and the names of its features.
fn residual_section(s: &mut String, dir: &Path, d: &Diagnosis) -> Result<(), String> {
    residual_figure(&dir.join("residuals.png"), d)?;
    let _ = writeln!(
        s,
        "\n## Residual by phase\n\n![residuals](residuals.png)\n\nFeatures (x axis, in order): {}.\n",
        features::NAMES
            .iter()
            .enumerate()
            .map(|(i, n)| format!("{i}: {n}"))
            .collect::<Vec<_>>()
            .join("; ")
    );
    Ok(())
}

/// Per kind of test, a table of each test's features: data / baseline / extended.
fn feature_section(s: &mut String, d: &Diagnosis) {
    let _ = writeln!(s, "## Features per test (data / baseline / extended)\n");
    for kind in [FeatureKind::Drop, FeatureKind::Static, FeatureKind::Creep] {
        let rows: Vec<&crate::diagnose::FeatureRow> = d.features.iter().filter(|r| r.kind == kind).collect();
        if rows.is_empty() {
            continue;
        }
        let names = kind.names();
        let _ = writeln!(
            s,
            "{:?} tests:\n\n| test | {} |\n|---|{}",
            kind,
            names.join(" | "),
            "---|".repeat(names.len())
        );
        for r in rows {
            let cell = |j: usize| {
                let v = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
                format!("{} / {} / {}", v(r.data[j]), v(r.baseline[j]), v(r.extended[j]))
            };
            let _ = writeln!(
                s,
                "| {} | {} |",
                r.id,
                (0..names.len()).map(cell).collect::<Vec<_>>().join(" | ")
            );
        }
        let _ = writeln!(s);
    }
}

/// A figure of data over the baseline model, and the extended one when a cause was found, for
/// every drop with a trace.
fn model_over_data_section(
    s: &mut String,
    dir: &Path,
    c: &Campaign,
    d: &Diagnosis,
    units: System,
) -> Result<(), String> {
    let _ = writeln!(s, "\n## Model over data\n");
    let drops = c
        .tests
        .iter()
        .filter(|t| matches!(t.data, TestData::Drop { .. }))
        .count();
    let _ = writeln!(
        s,
        "Every drop with a trace ({drops}): data in black, the baseline model in blue{}.\n",
        if d.extended_material.is_some() {
            ", the extended model in red"
        } else {
            ""
        }
    );
    for t in &c.tests {
        if let (TestData::Drop { trace, .. }, Some(drop)) = (&t.data, t.drop_test()) {
            let setup = crate::diagnose::recorded::Setup {
                sample_length_ft: t.sample_length_ft,
                width_in: t.width_in.unwrap_or(1.0),
                temperature_degf: t.temperature_degf,
                drop,
            };
            // as the diagnosis simulated it
            let rec = crate::diagnose::recorded::Recording::like(&trace.time_s, d.step_s);
            let m = crate::diagnose::recorded::record(&c.material_model, &setup, &Default::default(), &rec);
            let x = d
                .extended_material
                .as_ref()
                .map(|e| crate::diagnose::recorded::record(e, &setup, &Default::default(), &rec));
            let name = format!("test-{}.png", t.id.replace(['/', ' '], "_"));
            test_figure(
                &dir.join(&name),
                &format!("test {}", t.id),
                (&trace.time_s, &trace.load_lbf, &trace.displacement_ft),
                (&m.time_s, &m.load_lbf, &m.displacement_ft),
                x.as_ref()
                    .map(|x| (&x.time_s[..], &x.load_lbf[..], &x.displacement_ft[..])),
                t.sample_length_ft,
                units,
            )?;
            let _ = writeln!(s, "![{}]({name})\n", t.id);
        }
    }
    Ok(())
}
