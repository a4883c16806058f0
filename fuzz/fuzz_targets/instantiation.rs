//! fmi2Instantiate with arbitrary arguments, then the exports the call sequences do not reach:
//! the harness of tests/fmu/instantiation.rs (its invariants are listed there), driven by libFuzzer.
#![no_main]

#[path = "../../tests/fmu/instantiation.rs"]
mod instantiation;
#[path = "../../tests/fmu/support.rs"]
mod support;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Err(why) = instantiation::run_bytes(data) {
        panic!("{why}");
    }
});
