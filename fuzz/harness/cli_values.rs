//! Fuzz harness of the command-line value syntaxes of `src/spec.rs`: ranges
//! `NAME=START:STOP:COUNT` (`--x`, `--y`, `--param`, `--ensemble`: `parse_range`, expanded by
//! `squeal_analysis::Axis`), assignments `NAME=VALUE` (`--set`, `--perturb`: `parse_assignment`)
//! and the `--from-state` JSON (`parse_state`).
//!
//! The CLI is a binary crate, so its `src/spec.rs` is compiled into the includer as
//! `crate::spec` (`#[path]`): by the libFuzzer target `fuzz/fuzz_targets/cli_values.rs`, and by
//! the corpus replay in `tests/fuzz_corpus.rs`. Repoint the `crate::spec` calls if the parsers
//! move. Properties checked, whatever the input: no panic; an error has a message (the CLI folds
//! it to one line when it prints it, `CliError`); a parsed range has `count` finite values from
//! `start` to `stop`; a parsed value is finite and not an underflowed literal.

use crate::spec::{parse_assignment, parse_range, parse_state};
use squeal_runtime::params::check_float_literal;

/// Largest range whose values the harness expands (the CLI refuses larger grids before).
pub const MAX_VALUES: usize = 100_000;

/// Run one input.
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match parse_range("--x", text) {
        Ok(r) => {
            assert!(
                r.count >= 1 && r.start.is_finite() && r.stop.is_finite(),
                "{r:?}"
            );
            if r.count <= MAX_VALUES {
                let v = r.to_axis().values;
                assert_eq!(v.len(), r.count);
                assert!(v.iter().all(|x| x.is_finite()), "{text:?} gives {v:?}");
                let last = if r.count == 1 { r.start } else { r.stop };
                assert_eq!((v[0], v[v.len() - 1]), (r.start, last), "{text:?}");
            }
        }
        Err(e) => has_message(&e.to_string()),
    }
    for flag in ["--set", "--perturb"] {
        match parse_assignment(flag, text) {
            Ok(a) => {
                assert!(a.value.is_finite(), "{text:?}");
                let literal = text.split_once('=').map_or("", |(_, v)| v.trim());
                assert_eq!(
                    check_float_literal(literal, a.value),
                    Ok(()),
                    "{flag} {text:?} gives {}",
                    a.value
                );
            }
            Err(e) => has_message(&e.to_string()),
        }
    }
    match parse_state("--from-state `fuzz.json`", text) {
        Ok(values) => assert!(values.iter().all(|(_, x)| x.is_finite()), "{values:?}"),
        Err(e) => has_message(&e),
    }
}

fn has_message(msg: &str) {
    assert!(!msg.trim().is_empty(), "an error without a message");
}
