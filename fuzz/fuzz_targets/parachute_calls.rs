//! Random FMI call sequences on a 4-line Parachute through the C ABI: the harness of
//! tests/fmu/sequences.rs (its invariants are listed there), driven by libFuzzer.
#![no_main]

#[path = "../../tests/fmu/sequences.rs"]
mod sequences;
#[path = "../../tests/fmu/support.rs"]
mod support;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Err(why) = sequences::run_bytes(sequences::Target::Parachute, data) {
        panic!("{why}");
    }
});
