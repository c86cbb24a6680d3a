//! The model-text fuzz corpus replayed under `cargo test`: every file of
//! `fuzz/corpus/model_text/` goes through the harness of the libFuzzer target (fuzz/README.md).

#[path = "../../fuzz/harness/model_text.rs"]
mod model_text;

#[test]
fn model_text_corpus_replays() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/model_text");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{} files", files.len());
    let mut failed = Vec::new();
    for f in files {
        let data = std::fs::read(&f).unwrap();
        if std::panic::catch_unwind(|| model_text::run(&data)).is_err() {
            failed.push(f.display().to_string());
        }
    }
    assert!(failed.is_empty(), "fail the model_text harness: {failed:?}");
}
