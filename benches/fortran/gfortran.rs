//! Builds `benches/fortran/` with `build.sh` into `target/fortran/` (under `CARGO_TARGET_DIR`
//! when that is set): one place for the bench (`benches/fortran.rs`) and the bit-for-bit test
//! (`tests/model/fortran_build.rs`), which both include this file.

use std::path::PathBuf;
use std::process::Command;

/// The directory of the executables, once built; else why not (build.sh says how to install
/// gfortran when it is missing).
pub fn build() -> Result<PathBuf, String> {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| repo.join("target"), PathBuf::from);
    let out = repo.join(target).join("fortran"); // (join keeps an absolute target as it is)
    let r = Command::new("sh")
        .arg(repo.join("benches/fortran/build.sh"))
        .arg(&out)
        .output()
        .map_err(|e| format!("cannot run benches/fortran/build.sh: {e}"))?;
    if !r.status.success() {
        return Err(format!(
            "benches/fortran/build.sh failed ({}):\n{}{}",
            r.status,
            String::from_utf8_lossy(&r.stdout),
            String::from_utf8_lossy(&r.stderr)
        ));
    }
    Ok(out)
}
