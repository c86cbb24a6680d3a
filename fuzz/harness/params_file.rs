//! Fuzz harness of the parameter-file loader with `base` chains
//! (`squeal_runtime::params::apply_toml_file`), for the three shipped models.
//!
//! Shared (by `#[path]`) between the libFuzzer target `fuzz/fuzz_targets/params_file.rs` and the
//! corpus replay in `tests/fuzz_corpus.rs`, so every corpus file also runs under `cargo test`.
//!
//! An input is up to [`MAX_FILES`] files separated by [`SEPARATOR`]: the first is written as
//! `p0.toml` and loaded, the others as `p1.toml`, `p2.toml`, … beside it for its `base` chain
//! (`base = "p1.toml"`). Properties checked, whatever the input:
//! * the loader returns, and never panics;
//! * an error is one line;
//! * a set that loads has finite values, and its stamp (`params::to_toml`) reads back to the
//!   same values bit for bit.

use squeal_runtime::params::{self, Catalog};
use squeal_runtime::{Model, ParamSet};
use std::path::Path;

/// Separates the files of one input.
pub const SEPARATOR: &[u8] = b"\n%%\n";
/// Files per input (the loaded one and its bases).
pub const MAX_FILES: usize = 4;

/// Run one input, writing its files into `dir` (which must exist and belong to the caller).
pub fn run(data: &[u8], dir: &Path) {
    // Paths the loader would read as regular files but that block or are not ours to read.
    if contains(data, b"/proc") || contains(data, b"/sys") {
        return;
    }
    let mut parts: Vec<&[u8]> = Vec::new();
    let mut rest = data;
    while parts.len() + 1 < MAX_FILES {
        match find(rest, SEPARATOR) {
            Some(i) => {
                parts.push(&rest[..i]);
                rest = &rest[i + SEPARATOR.len()..];
            }
            None => break,
        }
    }
    parts.push(rest);
    for i in 0..MAX_FILES {
        let path = dir.join(format!("p{i}.toml"));
        match parts.get(i) {
            Some(bytes) => std::fs::write(&path, bytes).expect("write a fuzz input file"),
            None => {
                let _ = std::fs::remove_file(&path);
            }
        }
    }
    let top = dir.join("p0.toml");
    let models = squeal_models::instance_catalog();
    let catalog = Catalog { models: &models };
    check::<squeal_models::SingleWheel>(&top, &catalog);
    check::<squeal_models::WheelPair>(&top, &catalog);
    check::<squeal_models::NegativeDamping>(&top, &catalog);
}

fn check<M: Model>(top: &Path, catalog: &Catalog) {
    let mut p = M::Params::default();
    match params::apply_toml_file(&mut p, top, catalog) {
        Ok(()) => {
            for info in M::Params::info() {
                let v = p.get(info.name).expect("every declared parameter");
                assert!(v.is_finite(), "{}: loaded {} = {v}", M::NAME, info.name);
            }
            let stamp = params::to_toml(&p);
            let mut q = M::Params::default();
            params::apply_toml_text_in(&mut q, &stamp, "stamp", None, catalog).unwrap_or_else(
                |e| panic!("{}: the stamp does not read back: {e}\n{stamp}", M::NAME),
            );
            for info in M::Params::info() {
                let (a, b) = (p.get(info.name).unwrap(), q.get(info.name).unwrap());
                assert_eq!(
                    a.to_bits(),
                    b.to_bits(),
                    "{}: {} = {a} reads back as {b}",
                    M::NAME,
                    info.name
                );
            }
            let _ = params::validated(p, "fuzz input");
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(
                !msg.contains('\n'),
                "{}: multi-line error: {msg:?}",
                M::NAME
            );
            assert!(!msg.is_empty());
        }
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    find(hay, needle).is_some()
}
