//! Writes the shipped Table 2 campaigns, `src/data/campaigns/table2-{cord,warp,fill}/`, from
//! `src/data/table2.json` (`madlot::campaign::table2_campaign`). Re-run after changing either:
//!
//!     cargo run --example table2_campaigns
//!
//! `cargo test --test lab campaign` fails if the shipped folders differ from what this writes.

use madlot::campaign::table2_campaign;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/data/campaigns");
    for m in ["cord", "warp", "fill"] {
        let c = table2_campaign(m)?;
        let dir = root.join(format!("table2-{m}"));
        c.write(&dir)?;
        println!("{}: {} peaks tests", dir.display(), c.tests.len());
    }
    Ok(())
}
