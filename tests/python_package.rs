//! The Python package's tests (`python/tests/`, pytest) as part of the README's one test
//! command, so that a fresh machine with Python ≥ 3.10 needs nothing more.
//!
//! Creates a virtual environment under the target directory (once: `target/python-venv`),
//! installs the build and test requirements into it from PyPI, builds and installs the package
//! with the user's install command (`pip install ./python`), and runs pytest on `python/tests`
//! against the CLI binary of this build (the numbers must agree to the last bit).
//!
//! The wheel is compiled into this target directory with the `dev` profile, whose settings are
//! the `test` profile's (the workspace manifest), so that it reuses the dependencies
//! `cargo test` has compiled: only pyo3 and the binding crate are new. (`--profile test` itself
//! would not do: maturin builds with `cargo rustc`, which makes a test harness of it.)
//! `cargo test` releases the target directory's lock before it runs the test binaries, so the
//! nested build does not wait for it.
//!
//! The interpreter is `$SQUEAL_PYTHON` if set, else `python3` on `PATH`.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// What the venv needs besides the package: its build backend, its one dependency, pytest.
const REQUIREMENTS: &[&str] = &["maturin>=1.9.4,<2", "numpy>=1.23", "pytest>=7"];

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The target directory of this build (the CLI binary is `<target>/<profile>/squeal`).
fn target_dir() -> PathBuf {
    let exe = Path::new(env!("CARGO_BIN_EXE_squeal"));
    exe.parent()
        .and_then(Path::parent)
        .expect("the CLI binary lies in <target>/<profile>/")
        .to_path_buf()
}

/// Run `cmd`; on failure panic with what was run and its whole output.
fn run(what: &str, cmd: &mut Command) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run {:?}: {e}", cmd.get_program()));
    if !out.status.success() {
        panic!(
            "{what} failed ({}): {:?}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            out.status,
            cmd,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    out
}

/// The venv's interpreter, creating the venv and installing [`REQUIREMENTS`] if needed.
fn venv(target: &Path) -> PathBuf {
    let dir = target.join("python-venv");
    let python = dir.join("bin").join("python");
    let stamp = dir.join("squeal-requirements.txt");
    let wanted = REQUIREMENTS.join("\n");
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return python;
    }
    let host = std::env::var_os("SQUEAL_PYTHON").unwrap_or_else(|| "python3".into());
    run(
        "a Python ≥ 3.10 (set SQUEAL_PYTHON to choose one)",
        Command::new(&host).args([
            "-c",
            "import sys; assert sys.version_info >= (3, 10), sys.version",
        ]),
    );
    run(
        "creating the test venv",
        Command::new(&host)
            .arg("-m")
            .arg("venv")
            .arg("--clear")
            .arg(&dir),
    );
    run(
        "installing the test requirements from PyPI",
        pip(&python).args(REQUIREMENTS),
    );
    std::fs::write(&stamp, wanted).expect("write the venv's requirements stamp");
    python
}

/// `python -m pip install` quietly.
fn pip(python: &Path) -> Command {
    let mut cmd = Command::new(python);
    cmd.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    cmd
}

/// `cmd` without the variables `cargo test` sets for this test binary (a nested cargo must
/// see its own), with the venv's executables first on `PATH` and the target directory and
/// profile of the wheel build pinned (see the module docs).
fn clean_env<'a>(cmd: &'a mut Command, target: &Path, python: &Path) -> &'a mut Command {
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy();
        if k.starts_with("CARGO_PKG_")
            || k.starts_with("CARGO_BIN_EXE_")
            || [
                "CARGO_MANIFEST_DIR",
                "CARGO_MANIFEST_PATH",
                "CARGO_CRATE_NAME",
            ]
            .contains(&&*k)
        {
            cmd.env_remove(OsStr::new(&*k));
        }
    }
    // pip runs the build backend's `maturin` executable from the venv
    let bin = python.parent().expect("the venv's bin/");
    let path = std::env::var_os("PATH").unwrap_or_default();
    let path = std::env::join_paths(
        std::iter::once(bin.to_path_buf()).chain(std::env::split_paths(&path)),
    )
    .expect("PATH entries");
    cmd.env("PATH", path)
        .env("CARGO_TARGET_DIR", target)
        .env("MATURIN_PEP517_ARGS", "--profile dev")
        .env("PYTHONDONTWRITEBYTECODE", "1")
}

#[test]
fn pytest_suite_of_the_python_package_passes() {
    let target = target_dir();
    let python = venv(&target);
    run(
        "pip install ./python",
        clean_env(
            pip(&python)
                .current_dir(repo())
                .args(["--no-build-isolation", "--force-reinstall", "--no-deps"])
                .arg("./python"),
            &target,
            &python,
        ),
    );
    let out = run(
        "pytest python/tests",
        clean_env(
            Command::new(&python)
                .current_dir(repo())
                .args([
                    "-m",
                    "pytest",
                    "-q",
                    "-p",
                    "no:cacheprovider",
                    "python/tests",
                ])
                .env("SQUEAL_CLI", env!("CARGO_BIN_EXE_squeal")),
            &target,
            &python,
        ),
    );
    println!("{}", String::from_utf8_lossy(&out.stdout));
}
