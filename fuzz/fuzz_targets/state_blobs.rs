//! Edited serialized FMU states: the harness of tests/fmu/blobs.rs, driven by libFuzzer.
#![no_main]

#[path = "../../tests/fmu/blobs.rs"]
mod blobs;
#[path = "../../tests/fmu/support.rs"]
mod support;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Err(why) = blobs::run_bytes(data) {
        panic!("{why}");
    }
});
