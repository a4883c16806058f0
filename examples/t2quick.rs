use madlot::{Material, droptest::RunConfig, table2};
fn main() {
    let w: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let cfg = RunConfig {
        duration: 1.0,
        ..Default::default()
    };
    for r in table2::records() {
        if r.is_static {
            continue;
        }
        let m = Material::builtin(&r.material).unwrap();
        let c = table2::compare(&r, &m, w, &cfg).unwrap();
        println!(
            "{:6} {:5} load {:7.2} vs {:7.2} ({:+6.1}%)  strain {:.4} vs {:.4} ({:+6.1}%) {}",
            c.id,
            c.material,
            c.model_peak_load,
            c.measured_peak_load,
            c.load_error_pct,
            c.model_peak_strain,
            c.measured_peak_strain,
            c.strain_error_pct,
            c.note
        );
    }
}
