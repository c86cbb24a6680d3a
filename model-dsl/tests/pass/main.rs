//! Models that must compile and run: each `tests/pass/NAME.rs` is a module of this test crate,
//! compiled by rustc with the workspace's dependencies, holding the model and `#[test]`s that
//! use it. A new case is a file here plus its `mod NAME;` line below.

mod beams;
mod components;
mod composition;
mod fallback_stubs;
mod families;
mod minimal;
mod nested;
mod port_forces;
mod shapes;

/// Every case file is compiled: a file without its `mod` line would silently not be.
#[test]
fn every_case_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pass");
    let main = std::fs::read_to_string(dir.join("main.rs")).unwrap();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.extension().is_some_and(|x| x == "rs") && stem != "main" {
            assert!(
                main.lines().any(|l| l.trim() == format!("mod {stem};")),
                "tests/pass/{stem}.rs is not compiled: add `mod {stem};` to tests/pass/main.rs"
            );
        }
    }
}
