//! Fuzz harness of the parameter-file rules (`squeal_input::load_file`) with `base` chains, read
//! as the analyses read a user's file (the registry's catalog and, in a composite, the model's
//! grouping tables), and for a file that loads the whole resolution of the front ends
//! (`squeal_analysis::params::resolve_in`: embedded defaults, the file, the constraints), for
//! plain models (single_wheel, negative_damping), a model with families
//! (multi_stage: `K1 = 9000.0`, `K1 = [..]`, `"K1[3]" = ..`) and composites with instances and
//! per-instance families (wheel_pair, multi_stage_pair: `[fore]`, `[aft]`, `aft.L_tt`).
//!
//! Shared (by `#[path]`) between the libFuzzer target `fuzz/fuzz_targets/params_file.rs` and the
//! corpus replay in `tests/fuzz_corpus.rs`, so every corpus file also runs under `cargo test`.
//!
//! An input is up to [`MAX_FILES`] files separated by [`SEPARATOR`]: the first is written as
//! `p0.toml` and loaded, the others as `p1.toml`, `p2.toml`, … beside it for its `base` chain
//! (`base = "p1.toml"`). Properties checked, whatever the input:
//! * loading and resolving return, and never panic;
//! * an error is one line, of bounded length (input is quoted through `squeal_input::echo`);
//! * the file sets parameters of the model only, and its settings are idempotent (applied twice
//!   they give the set applied once);
//! * a set that resolves has finite values, and its stamp (`squeal_input::params::to_toml`)
//!   reads back to the same values bit for bit.

use squeal_analysis::params::resolve_in;
use squeal_analysis::Catalog;
use squeal_input::params::{apply, schema, to_toml};
use squeal_runtime::{Model, ParamSet};
use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, OnceLock};

/// Separates the files of one input.
pub const SEPARATOR: &[u8] = b"\n%%\n";
/// Files per input (the loaded one and its bases).
pub const MAX_FILES: usize = 4;
/// Longest error message: the file and line, at most 80 characters of each piece of input
/// quoted, and the reason (with lists of a model's instances and grouping tables).
const MAX_MESSAGE: usize = 1200;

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
    check::<squeal_models::MultiStage>(&top, &catalog);
    check::<squeal_models::MultiStagePair>(&top, &catalog);
}

/// The grouping tables of model `M`: those of its embedded defaults (what
/// `squeal_analysis::params::resolve_in` reads a composite's files with), read once per model.
fn groups<M: Model>() -> Vec<String> {
    static CACHE: OnceLock<Mutex<HashMap<&'static str, Vec<String>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    let mut cache = cache.lock().unwrap_or_else(|e| e.into_inner());
    cache
        .entry(M::NAME)
        .or_insert_with(|| {
            M::default_toml().map_or_else(Vec::new, |text| {
                squeal_input::load_text(
                    &schema::<M::Params>(),
                    text,
                    "embedded",
                    None,
                    &Catalog::EMPTY,
                )
                .expect("the embedded defaults load")
                .tables
            })
        })
        .clone()
}

fn check<M: Model>(top: &Path, catalog: &Catalog) {
    // the file's own settings, read as the analyses read it: parameters of the model only,
    // idempotent (the embedded defaults are read once per model, not per input)
    let schema = schema::<M::Params>().with_groups(Some(groups::<M>()));
    match squeal_input::load_file(&schema, top, catalog) {
        Ok(loaded) => {
            let names: Vec<&str> = M::Params::info().iter().map(|i| i.name).collect();
            for s in &loaded.settings {
                assert!(
                    names.contains(&s.name.as_str()),
                    "{}: sets {}",
                    M::NAME,
                    s.name
                );
            }
            let mut once = M::Params::default();
            apply(&mut once, &loaded.settings);
            let mut twice = once.clone();
            apply(&mut twice, &loaded.settings);
            for n in &names {
                assert_eq!(
                    once.get(n).map(f64::to_bits),
                    twice.get(n).map(f64::to_bits)
                );
            }
        }
        Err(e) => {
            one_line(M::NAME, &e.to_string());
            return;
        }
    }
    // a file that loads: the whole path of the front ends (embedded defaults, the file,
    // the model's constraints), and the stamp of what it resolves to
    match resolve_in::<M>(Some(top), &[], catalog) {
        Ok(p) => {
            for info in M::Params::info() {
                let v = p.get(info.name).expect("every declared parameter");
                assert!(v.is_finite(), "{}: loaded {} = {v}", M::NAME, info.name);
            }
            let stamp = to_toml(&p);
            let mut q = M::Params::default();
            squeal_input::params::apply_toml_text_in(&mut q, &stamp, "stamp", None, catalog)
                .unwrap_or_else(|e| {
                    panic!("{}: the stamp does not read back: {e}\n{stamp}", M::NAME)
                });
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
        }
        Err(e) => one_line(M::NAME, &e.to_string()),
    }
}

fn one_line(model: &str, msg: &str) {
    assert!(!msg.contains('\n'), "{model}: multi-line error: {msg:?}");
    assert!(!msg.is_empty());
    assert!(
        msg.chars().count() <= MAX_MESSAGE,
        "{model}: a message of {} characters",
        msg.chars().count()
    );
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    find(hay, needle).is_some()
}
