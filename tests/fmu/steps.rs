//! Results do not depend on how a master chops time: a stretch-and-release cycle to 15 %
//! strain and back, three times, gives the same tension at common instants for h = 1 ms and
//! h = 10 us (within 0.5 % of the local tension, or of 0.5 % of the peak near zero load).

use crate::support::*;
use madlot::fmi::variables::vr;

fn run(material: &str, h: f64, duration: f64) -> Vec<Vec<f64>> {
    let s = Slave::new(material);
    assert_eq!(s.set_string(&[vr::MATERIAL], &[material]), 0);
    s.init();
    let n = (duration / h).round() as usize;
    drive(&s, n, h, 0.15, 1.5)
}

fn compare(material: &str) {
    let duration = 0.6; // three cycles of 0.2 s
    let coarse = run(material, 1e-3, duration);
    let fine = run(material, 1e-5, duration);
    let ratio = 100;
    let peak = coarse.iter().map(|o| o[0]).fold(0.0, f64::max);
    assert!(peak > 0.0);
    let mut worst = 0.0f64;
    for (i, c) in coarse.iter().enumerate() {
        let f = &fine[(i + 1) * ratio - 1];
        let scale = c[0].abs().max(f[0].abs()).max(0.01 * peak);
        let rel = (c[0] - f[0]).abs() / scale;
        worst = worst.max(rel);
        assert!(
            rel <= 0.005,
            "{material}: t = {} ms: tension {} N (h = 1 ms) vs {} N (h = 10 us)",
            i + 1,
            c[0],
            f[0]
        );
        // maxStrain (ELM = max of EL - EC) to 1e-6 strain: the creep strain near zero load is
        // sensitive to rounding (the reloading branch switches on ELO == ELM exactly).
        assert!(
            (c[4] - f[4]).abs() <= 1e-6,
            "maxStrain differs at {} ms: {:?} vs {:?}",
            i + 1,
            c,
            f
        );
    }
    eprintln!("{material}: largest relative tension difference {worst:.2e} (peak {peak:.1} N)");
}

#[test]
fn cord_tension_is_independent_of_the_communication_step() {
    compare("cord");
}

#[test]
fn fabric_tension_is_independent_of_the_communication_step() {
    compare("warp");
}
