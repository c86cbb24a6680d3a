//! libFuzzer target: see fuzz/harness/model_text.rs.
#![no_main]

#[path = "../harness/model_text.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::run(data));
