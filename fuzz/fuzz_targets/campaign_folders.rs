//! Mutated campaign folders: the harness of tests/lab/campaign_files.rs, driven by libFuzzer.
#![no_main]

#[path = "../../tests/lab/campaign_files.rs"]
mod campaign_files;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Err(why) = campaign_files::run_bytes(&campaign_files::scratch(), data) {
        panic!("{why}");
    }
});
