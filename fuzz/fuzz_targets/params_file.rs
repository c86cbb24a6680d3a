//! libFuzzer target: see fuzz/harness/params_file.rs.
#![no_main]

#[path = "../harness/params_file.rs"]
mod harness;

fn dir() -> &'static std::path::Path {
    static DIR: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d =
            std::env::temp_dir().join(format!("squeal-fuzz-params_file-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("create the fuzz input directory");
        d
    })
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::run(data, dir()));
