//! libFuzzer target: see fuzz/harness/cli_values.rs.
#![no_main]

/// The CLI's value parsers (the `squeal` package is a binary, without a library to link).
#[path = "../../src/spec.rs"]
#[allow(dead_code)]
mod spec;

#[path = "../harness/cli_values.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::run(data));
