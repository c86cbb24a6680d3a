//! End-to-end tests of the `squeal` binary: running it, scratch directories, reading its files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the `squeal` binary of the calling crate's tests (`CARGO_BIN_EXE_squeal`, which Cargo
/// sets for integration tests of the package that has the binary): `squeal!(&["point"])` in
/// the current directory, `squeal!(&["map", "--out", "o"], &dir)` in `dir`.
#[macro_export]
macro_rules! squeal {
    ($args:expr $(,)?) => {
        $crate::cli::run(env!("CARGO_BIN_EXE_squeal"), $args, None)
    };
    ($args:expr, $cwd:expr $(,)?) => {
        $crate::cli::run(
            env!("CARGO_BIN_EXE_squeal"),
            $args,
            Some(::std::path::Path::new($cwd)),
        )
    };
}

/// Run `exe` with `args` (in `cwd`, or the current directory) and collect its output.
pub fn run(exe: &str, args: &[&str], cwd: Option<&Path>) -> Output {
    let mut cmd = Command::new(exe);
    cmd.args(args);
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {exe}: {e}"))
}

/// A fresh, empty scratch directory for one test: `<tmp>/squeal-<test binary>-<pid>-<name>`
/// (names need only be unique within one test binary).
pub fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().ok();
    let binary = exe
        .as_deref()
        .and_then(Path::file_stem)
        .and_then(|s| s.to_str())
        .and_then(|s| s.split('-').next())
        .unwrap_or("test");
    let d = std::env::temp_dir().join(format!("squeal-{binary}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    d
}

/// Output bytes as text (lossy).
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A file's text; panics naming the file.
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The lines of a CSV text that are not `#` comments (header first).
pub fn data_lines(csv: &str) -> Vec<&str> {
    csv.lines().filter(|l| !l.starts_with('#')).collect()
}

/// The rows of a CSV text split at commas, `#` comment lines skipped (header first).
pub fn data_rows(csv: &str) -> Vec<Vec<String>> {
    data_lines(csv)
        .into_iter()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}
