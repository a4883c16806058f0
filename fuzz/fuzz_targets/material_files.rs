//! Mutated material files: the harness of tests/model/material_files.rs, driven by libFuzzer.
#![no_main]

#[path = "../../tests/model/material_files.rs"]
mod material_files;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Err(why) = material_files::run_bytes(data) {
        panic!("{why}");
    }
});
