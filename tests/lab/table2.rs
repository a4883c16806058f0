//! The report's accuracy claim, checked: every dynamic Table 2 test without rupture and without
//! the bungee is within 10 % in peak load and peak strain, and most are within 5 %.

use madlot::campaign::table2::records;
use madlot::core::units::DEFAULT_FABRIC_WIDTH_IN;
use madlot::lab::table2::{self, PEAK_WINDOW_S};
use madlot::sim::droptest::RunConfig;

fn cfg() -> RunConfig {
    RunConfig {
        duration: PEAK_WINDOW_S,
        ..Default::default()
    }
}

#[test]
fn table2_file_is_complete() {
    let r = records();
    assert_eq!(r.len(), 35, "Table 2 has 35 rows");
    assert_eq!(r.iter().filter(|t| t.is_dynamic()).count(), 29);
    assert_eq!(r.iter().filter(|t| t.in_acceptance_band()).count(), 26);
    // Table 3 gives calibration errors for every dynamic test.
    assert!(
        r.iter()
            .filter(|t| t.is_dynamic())
            .all(|t| t.load_cal_error_pct.is_some())
    );
}

#[test]
fn dynamic_peaks_within_the_reports_band() {
    let rows = table2::compare_all(DEFAULT_FABRIC_WIDTH_IN, &cfg(), &|| {});
    assert_eq!(rows.len(), 29);
    let mut within5 = 0;
    let mut band = 0;
    for c in rows.iter().filter(|c| c.in_band) {
        band += 1;
        let worst = c.load_error_pct.abs().max(c.strain_error_pct.abs());
        assert!(
            worst <= 10.0,
            "{} ({}): load {:+.1} %, strain {:+.1} %",
            c.id,
            c.material,
            c.load_error_pct,
            c.strain_error_pct
        );
        if worst <= 5.0 {
            within5 += 1;
        }
    }
    assert_eq!(band, 26);
    assert!(2 * within5 > band, "only {within5} of {band} tests within 5 %");
}

#[test]
fn the_default_width_is_inside_the_estimates_interval() {
    let w = table2::estimate_width(&cfg(), &|| {});
    assert_eq!(w.per_test.len(), 16);
    assert!(
        w.ci95_in.0 <= DEFAULT_FABRIC_WIDTH_IN && DEFAULT_FABRIC_WIDTH_IN <= w.ci95_in.1,
        "default {DEFAULT_FABRIC_WIDTH_IN} in outside the estimate {:?}",
        w.ci95_in
    );
    assert!(
        (w.width_in - DEFAULT_FABRIC_WIDTH_IN).abs() < 0.01,
        "estimate moved to {}",
        w.width_in
    );
    // Warp and fill alone agree within 3 standard errors of their difference: one width fits
    // both, as the report's "same number of yarn ends" implies.
    let group = |m: &str| -> (f64, f64) {
        let v: Vec<f64> = w.per_test.iter().filter(|p| p.1 == m).map(|p| p.2).collect();
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        (mean, v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) / n)
    };
    let (wm, wv) = group("warp");
    let (fm, fv) = group("fill");
    assert!(
        (wm - fm).abs() < 3.0 * (wv + fv).sqrt(),
        "warp {wm:.3} in vs fill {fm:.3} in"
    );
}

/// Table 2's own consistency: for a free drop, EDOT = sqrt(2 g h) / LO with the listings'
/// g = 32.155 ft/s^2. This checks the transcription of four columns of 28 rows at once.
#[test]
fn initial_strain_rates_follow_from_height_and_length() {
    let mut n = 0;
    for r in records() {
        if let (Some(h), false) = (r.drop_height_ft, r.is_static) {
            let edot = (2.0 * madlot::core::units::G * h).sqrt() / r.sample_length_ft;
            let rel = (edot - r.initial_strain_rate).abs() / r.initial_strain_rate;
            assert!(
                rel < 0.015,
                "{}: EDOT {:.3} from h and LO, {} in Table 2",
                r.id,
                edot,
                r.initial_strain_rate
            );
            n += 1;
        }
    }
    assert_eq!(n, 28);
}
