//! The fuzz corpora replayed under `cargo test`: every file of `fuzz/corpus/params_file/` and
//! `fuzz/corpus/cli_values/` goes through the same harness as the libFuzzer targets (fuzz/), so
//! the seeds and every crash input kept there are checked without the fuzzer (fuzz/README.md).
//! The model-text corpus replays in `codegen/tests/model_text_corpus.rs`.

/// The CLI's value parsers (the `squeal` package is a binary, without a library to link).
#[path = "../src/spec.rs"]
#[allow(dead_code)]
mod spec;

#[path = "../fuzz/harness/cli_values.rs"]
mod cli_values;
#[path = "../fuzz/harness/params_file.rs"]
mod params_file;

use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{}: {} files", dir.display(), files.len());
    files
}

#[test]
fn params_file_corpus_replays() {
    let dir = std::env::temp_dir().join(format!("squeal-fuzz-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failed = Vec::new();
    for f in corpus("params_file") {
        let data = std::fs::read(&f).unwrap();
        if std::panic::catch_unwind(|| params_file::run(&data, &dir)).is_err() {
            failed.push(f.display().to_string());
        }
    }
    assert!(
        failed.is_empty(),
        "fail the params_file harness: {failed:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cli_values_corpus_replays() {
    let mut failed = Vec::new();
    for f in corpus("cli_values") {
        let data = std::fs::read(&f).unwrap();
        if std::panic::catch_unwind(|| cli_values::run(&data)).is_err() {
            failed.push(f.display().to_string());
        }
    }
    assert!(failed.is_empty(), "fail the cli_values harness: {failed:?}");
}

/// `.ci/run`'s fuzz smoke run builds fuzz/ with `--locked`: its lock file must follow the
/// workspace crates' dependencies (fuzz/ is its own workspace, so `cargo test` never updates it).
/// The fix, when this fails: `cargo fetch --manifest-path fuzz/Cargo.toml`.
#[test]
fn fuzz_lock_file_is_current() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/Cargo.toml");
    let o = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--locked", "--format-version", "1"])
        .arg("--manifest-path")
        .arg(&manifest)
        .stdout(std::process::Stdio::null())
        .output()
        .expect("run cargo metadata");
    assert!(
        o.status.success(),
        "fuzz/Cargo.lock is out of date (run `cargo fetch --manifest-path fuzz/Cargo.toml`): {}",
        String::from_utf8_lossy(&o.stderr)
    );
}
