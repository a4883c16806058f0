//! Table 2 of the report: the model run on each drop test against its measured peaks
//! ([`crate::campaign::table2`] holds the measurements), the fabric width estimate, and the table
//! as text.

use crate::campaign::table2::{TestRecord, records};
use crate::core::material::Material;
use crate::core::model::{Model, Options, Sample};
use crate::core::units::{Quantity, System, short};
use crate::sim::droptest::{self, RunConfig};
use serde::Serialize;

/// Model against measurement for one dynamic test.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub id: String,
    pub material: String,
    /// The unit of both peak loads: lbf (cord) or lbf/in (fabric), as Table 2 gives them, or
    /// their SI counterparts after [`Comparison::in_units`].
    pub load_unit: &'static str,
    pub measured_peak_load: f64,
    pub model_peak_load: f64,
    pub load_error_pct: f64,
    pub measured_peak_strain: f64,
    pub model_peak_strain: f64,
    pub strain_error_pct: f64,
    pub in_band: bool,
    pub note: String,
}

/// Run one dynamic test; loads per inch for fabric, as Table 2 gives them.
pub fn compare(rec: &TestRecord, material: &Material, width_in: f64, cfg: &RunConfig) -> Option<Comparison> {
    simulate(rec, material, width_in, cfg).map(|(c, _)| c)
}

/// [`compare`], also handing back the run (for plots).
pub fn simulate(
    rec: &TestRecord,
    material: &Material,
    width_in: f64,
    cfg: &RunConfig,
) -> Option<(Comparison, droptest::Run)> {
    let test = rec.drop_test()?;
    let width = if material.is_fabric() { width_in } else { 1.0 };
    let model = Model::new(
        material.clone(),
        Sample {
            length: rec.sample_length_ft,
            width,
        },
        Options::default(),
    );
    let run = droptest::run(&model, &test, cfg);
    let load = run.peak_load_lbf / width;
    let pct = |m: f64, d: f64| 100.0 * (m - d) / d;
    let mut note = Vec::new();
    if rec.ruptured {
        note.push("ruptured in the test; the model has no rupture".to_string());
    }
    if rec.bungee {
        note.push("bungee-assisted: v0 = EDOT*LO, bungee force not given, so omitted".to_string());
    }
    if run.warnings.elo_out_of_range > 0 {
        note.push("strain beyond the loading spline".to_string());
    }
    let c = Comparison {
        id: rec.id.clone(),
        material: rec.material.clone(),
        load_unit: System::British.unit(load_quantity(material)),
        measured_peak_load: rec.peak_load,
        model_peak_load: load,
        load_error_pct: pct(load, rec.peak_load),
        measured_peak_strain: rec.peak_strain,
        model_peak_strain: run.peak_strain,
        strain_error_pct: pct(run.peak_strain, rec.peak_strain),
        in_band: rec.in_acceptance_band(),
        note: note.join("; "),
    };
    Some((c, run))
}

/// What a Table 2 peak load is: a load for a cord, a load per width for a fabric.
fn load_quantity(material: &Material) -> Quantity {
    if material.is_fabric() {
        Quantity::ForcePerWidth
    } else {
        Quantity::Force
    }
}

impl Comparison {
    /// The same comparison with its loads in `units` (the errors are ratios, unchanged).
    pub fn in_units(self, units: System) -> Comparison {
        let q = if self.load_unit == System::British.unit(Quantity::ForcePerWidth) {
            Quantity::ForcePerWidth
        } else {
            Quantity::Force
        };
        Comparison {
            load_unit: units.unit(q),
            measured_peak_load: units.of_core(q, self.measured_peak_load),
            model_peak_load: units.of_core(q, self.model_peak_load),
            ..self
        }
    }
}

/// The fabric sample width found from the data (Figure 12 did not survive).
#[derive(Debug, Clone, Serialize)]
pub struct WidthEstimate {
    /// Mean of the per-test widths, in.
    pub width_in: f64,
    /// Standard error of that mean over tests, in.
    pub std_error_in: f64,
    /// 95 % bootstrap interval of the mean, resampling tests.
    pub ci95_in: (f64, f64),
    pub warp_mean_in: f64,
    pub fill_mean_in: f64,
    /// (test id, material, width that best matches its peak load and strain).
    pub per_test: Vec<(String, String, f64)>,
}

/// Misfit of one test at width `w`: squared log errors of peak load (per inch) and peak strain.
fn width_misfit(rec: &TestRecord, material: &Material, w: f64, cfg: &RunConfig) -> f64 {
    let c = compare(rec, material, w, cfg).expect("dynamic test");
    (c.model_peak_load / c.measured_peak_load).ln().powi(2)
        + (c.model_peak_strain / c.measured_peak_strain).ln().powi(2)
}

/// Golden-section search for the width minimising one test's misfit, in `[lo, hi]` inches.
fn best_width(rec: &TestRecord, material: &Material, cfg: &RunConfig, lo: f64, hi: f64) -> f64 {
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - phi * (b - a);
    let mut d = a + phi * (b - a);
    let (mut fc, mut fd) = (width_misfit(rec, material, c, cfg), width_misfit(rec, material, d, cfg));
    while b - a > 1e-3 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = width_misfit(rec, material, c, cfg);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = width_misfit(rec, material, d, cfg);
        }
    }
    0.5 * (a + b)
}

/// One width for every fabric sample ("all fabric samples had the same number of longitudinal
/// yarn ends", Section II.3): each non-ruptured dynamic fabric test gives the width at which the
/// model matches its peak load and strain best; the estimate is their mean, with its standard
/// error and a bootstrap interval over tests. `tick` is called once per finished test.
/// The tests the width estimate simulates: the fabric tests in the acceptance band.
pub fn width_tests() -> Vec<TestRecord> {
    records()
        .into_iter()
        .filter(|r| r.in_acceptance_band() && r.material != "cord")
        .collect()
}

/// The largest integration step that resolves every dynamic test at fabric width `width_in`
/// ([`droptest::max_step`]).
pub fn max_step(width_in: f64) -> f64 {
    dynamic_tests()
        .iter()
        .filter_map(|r| {
            let m = Material::builtin(&r.material).ok()?;
            let width = if m.is_fabric() { width_in } else { 1.0 };
            let sample = Sample {
                length: r.sample_length_ft,
                width,
            };
            Some(droptest::max_step(&m, &sample, r.drop_test()?.mass))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The dynamic tests of Table 2, the ones `compare_all` simulates.
pub fn dynamic_tests() -> Vec<TestRecord> {
    records().into_iter().filter(|r| r.is_dynamic()).collect()
}

pub fn estimate_width(cfg: &RunConfig, tick: &(dyn Fn() + Sync)) -> WidthEstimate {
    use rand::Rng;
    use rand::SeedableRng;
    use rayon::prelude::*;
    let recs = width_tests();
    let per_test: Vec<(String, String, f64)> = recs
        .par_iter()
        .map(|r| {
            let m = Material::builtin(&r.material).expect("built-in material");
            let w = best_width(r, &m, cfg, 0.5, 6.0);
            tick();
            (r.id.clone(), r.material.clone(), w)
        })
        .collect();
    let ws: Vec<f64> = per_test.iter().map(|p| p.2).collect();
    let n = ws.len() as f64;
    let mean = ws.iter().sum::<f64>() / n;
    let var = ws.iter().map(|w| (w - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1978);
    let mut boot: Vec<f64> = (0..4000)
        .map(|_| (0..ws.len()).map(|_| ws[rng.gen_range(0..ws.len())]).sum::<f64>() / n)
        .collect();
    boot.sort_by(|a, b| a.total_cmp(b));
    let group_mean = |mat: &str| {
        let v: Vec<f64> = per_test.iter().filter(|p| p.1 == mat).map(|p| p.2).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    WidthEstimate {
        width_in: mean,
        std_error_in: (var / n).sqrt(),
        ci95_in: (
            boot[(0.025 * boot.len() as f64) as usize],
            boot[(0.975 * boot.len() as f64) as usize],
        ),
        warp_mean_in: group_mean("warp"),
        fill_mean_in: group_mean("fill"),
        per_test,
    }
}

/// Run every dynamic test of Table 2 (in parallel); `tick` after each.
pub fn compare_all(width_in: f64, cfg: &RunConfig, tick: &(dyn Fn() + Sync)) -> Vec<Comparison> {
    use rayon::prelude::*;
    dynamic_tests()
        .into_par_iter()
        .map(|r| {
            let m = Material::builtin(&r.material).expect("built-in material");
            let c = compare(&r, &m, width_in, cfg).expect("dynamic test");
            tick();
            c
        })
        .collect()
}

/// Summary counts over the tests inside the acceptance band.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Summary {
    pub in_band: usize,
    pub within_5pct: usize,
    pub within_10pct: usize,
    pub worst_abs_pct: f64,
}

pub fn summarize(rows: &[Comparison]) -> Summary {
    let band: Vec<&Comparison> = rows.iter().filter(|c| c.in_band).collect();
    let worst = |c: &&Comparison| c.load_error_pct.abs().max(c.strain_error_pct.abs());
    Summary {
        in_band: band.len(),
        within_5pct: band.iter().filter(|c| worst(c) <= 5.0).count(),
        within_10pct: band.iter().filter(|c| worst(c) <= 10.0).count(),
        worst_abs_pct: band.iter().map(worst).fold(0.0, f64::max),
    }
}

/// The table as Markdown (what `docs/table2.md` holds) or as aligned text; the loads in the
/// rows' `load_unit`, the width in the footer in `units`.
pub fn render(rows: &[Comparison], width_in: f64, markdown: bool, units: System) -> String {
    let mut s = String::new();
    let s_ = summarize(rows);
    if markdown {
        s.push_str("| test | material | load unit | peak load, measured | model | error % | peak strain, measured | model | error % | in band | note |\n");
        s.push_str("|---|---|---|---:|---:|---:|---:|---:|---:|:-:|---|\n");
    } else {
        s.push_str(&format!(
            "{:<6} {:<5} {:<6} {:>9} {:>9} {:>7} {:>8} {:>8} {:>7}  note\n",
            "test", "mat", "unit", "load", "model", "err%", "strain", "model", "err%"
        ));
    }
    for c in rows {
        let band = if c.in_band { "yes" } else { "no" };
        if markdown {
            s.push_str(&format!(
                "| {} | {} | {} | {:.1} | {:.2} | {:+.1} | {:.3} | {:.4} | {:+.1} | {} | {} |\n",
                c.id,
                c.material,
                c.load_unit,
                c.measured_peak_load,
                c.model_peak_load,
                c.load_error_pct,
                c.measured_peak_strain,
                c.model_peak_strain,
                c.strain_error_pct,
                band,
                c.note
            ));
        } else {
            s.push_str(&format!(
                "{:<6} {:<5} {:<6} {:>9.1} {:>9.2} {:>+7.1} {:>8.3} {:>8.4} {:>+7.1}  {}{}\n",
                c.id,
                c.material,
                c.load_unit,
                c.measured_peak_load,
                c.model_peak_load,
                c.load_error_pct,
                c.measured_peak_strain,
                c.model_peak_strain,
                c.strain_error_pct,
                if c.in_band { "" } else { "(outside band) " },
                c.note
            ));
        }
    }
    s.push_str(&format!(
        "\nFabric loads in {} at a sample width of {} {}. Tests in the band (dynamic, no rupture, no bungee): {}; \
         both peaks within 5 %: {}; within 10 %: {}; worst error {:.1} %.\n",
        units.unit(Quantity::ForcePerWidth),
        match units {
            System::British => format!("{width_in}"),
            System::Si => short(units.of_core(Quantity::Width, width_in)),
        },
        units.unit(Quantity::Width),
        s_.in_band,
        s_.within_5pct,
        s_.within_10pct,
        s_.worst_abs_pct
    ));
    s
}

/// Simulated time for the Table 2 peaks: every first peak falls well inside it (see `cycles`).
pub const PEAK_WINDOW_S: f64 = 1.0;

/// The width estimate as text (Markdown-friendly).
pub fn render_width(w: &WidthEstimate) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "Fabric sample width: {:.3} in (standard error {:.3} in; 95 % bootstrap interval over tests {:.3} to {:.3} in).\n",
        w.width_in, w.std_error_in, w.ci95_in.0, w.ci95_in.1
    ));
    s.push_str(&format!(
        "Warp tests alone: {:.3} in; fill tests alone: {:.3} in.\n\n",
        w.warp_mean_in, w.fill_mean_in
    ));
    s.push_str("| test | material | best width (in) |\n|---|---|---:|\n");
    for (id, m, x) in &w.per_test {
        s.push_str(&format!("| {id} | {m} | {x:.3} |\n"));
    }
    s
}
