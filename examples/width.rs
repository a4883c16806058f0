use madlot::{droptest::RunConfig, table2};
fn main() {
    let cfg = RunConfig {
        duration: 1.0,
        ..Default::default()
    };
    let w = table2::estimate_width(&cfg, &|| {});
    println!("{:#?}", w);
}
