//! Fuzz harness of the command-line value syntaxes of `src/spec.rs`: ranges
//! `NAME=START:STOP:COUNT` (`--x`, `--y`, `--param`, `--ensemble`: `parse_range`, made into axes
//! by `squeal_analysis::axis`, the counts bounded first), assignments `NAME=VALUE` (`--set`:
//! `parse_set`; `--perturb`: `parse_number_assignment`) and the `--from-state` JSON
//! (`parse_state`).
//!
//! The CLI is a binary crate, so its `src/spec.rs` is compiled into the includer as
//! `crate::spec` (`#[path]`): by the libFuzzer target `fuzz/fuzz_targets/cli_values.rs`, and by
//! the corpus replay in `tests/fuzz_corpus.rs`. Repoint the `crate::spec` calls if the parsers
//! move. Properties checked, whatever the input: no panic; an error has a message of bounded
//! length (input is quoted through `squeal_input::echo`); a parsed range with any count — up to
//! `u64::MAX` — gives an axis only after its count is checked against
//! `squeal_analysis::MAX_GRID_POINTS`, and a map grid of two of them only within the bound on
//! their product, so nothing larger is allocated; an axis made has `count` finite values from
//! `start` to `stop`; a number value is finite and not an underflowed literal.

use crate::spec::{parse_number_assignment, parse_range, parse_set, parse_state};
use squeal_analysis::{Ref, Value, MAX_GRID_POINTS};
use squeal_input::check_float_literal;

/// Longest message a malformed value may give: the flag, at most 80 characters of each piece
/// of input quoted, and the expectation.
const MAX_MESSAGE: usize = 600;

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
            match r.axis(Ref::X) {
                Ok(a) => {
                    assert!(r.count as usize <= MAX_GRID_POINTS, "{r:?}");
                    let v = a.values;
                    assert_eq!(v.len() as u64, r.count);
                    assert!(v.iter().all(|x| x.is_finite()), "{text:?} gives {v:?}");
                    let last = if r.count == 1 { r.start } else { r.stop };
                    assert_eq!((v[0], v[v.len() - 1]), (r.start, last), "{text:?}");
                }
                Err(e) => {
                    assert!(r.count as u128 > MAX_GRID_POINTS as u128, "{r:?}: {e}");
                    has_message(&e.to_string());
                }
            }
            // as a map's both axes: the product is bounded before either is made
            match squeal_analysis::axis::grid(&r, &r) {
                Ok([x, y]) => assert!(x.len() * y.len() <= MAX_GRID_POINTS),
                Err(e) => {
                    assert!(
                        (r.count as u128) * (r.count as u128) > MAX_GRID_POINTS as u128,
                        "{r:?}: {e}"
                    );
                    has_message(&e.to_string());
                }
            }
        }
        Err(e) => has_message(&e.to_string()),
    }
    match parse_set(text) {
        Ok(a) => {
            if let Value::Number(x) = a.value {
                assert!(x.is_finite(), "{text:?}");
                let literal = text.split_once('=').map_or("", |(_, v)| v.trim());
                assert_eq!(
                    check_float_literal(literal, x),
                    Ok(()),
                    "--set {text:?} gives {x}"
                );
            }
            has_message(&a.cite().to_string());
        }
        Err(e) => has_message(&e.to_string()),
    }
    match parse_number_assignment("--perturb", text) {
        Ok((_, x)) => {
            assert!(x.is_finite(), "{text:?}");
            let literal = text.split_once('=').map_or("", |(_, v)| v.trim());
            assert_eq!(
                check_float_literal(literal, x),
                Ok(()),
                "--perturb {text:?} gives {x}"
            );
        }
        Err(e) => has_message(&e.to_string()),
    }
    match parse_state("--from-state `fuzz.json`", text) {
        Ok(values) => assert!(values.iter().all(|(_, x)| x.is_finite()), "{values:?}"),
        Err(e) => has_message(&e),
    }
}

fn has_message(msg: &str) {
    assert!(!msg.trim().is_empty(), "an error without a message");
    assert!(
        msg.chars().count() <= MAX_MESSAGE,
        "a message of {} characters",
        msg.chars().count()
    );
}
