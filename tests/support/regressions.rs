//! The inputs that once found a bug, kept in `fuzz/regressions/TARGET/` (each named after the
//! bug), replayed through a harness: one loop for every test binary whose harness a fuzz target
//! runs (tests/fmu/sequences.rs, tests/model/material_files.rs, tests/lab/campaign_files.rs).

/// Runs `run` on every input in `fuzz/regressions/target/`, panicking with the input's path and
/// the broken invariant; returns how many there were (0 without the folder).
pub fn replay<T>(target: &str, mut run: impl FnMut(&[u8]) -> Result<T, String>) -> usize {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return 0;
    };
    let mut n = 0;
    for entry in entries {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        if let Err(why) = run(&data) {
            panic!("{}: {why}", path.display());
        }
        n += 1;
    }
    n
}
