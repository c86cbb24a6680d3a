//! `squeal`, the command-line front end of the analyses (`squeal-analysis`): argument parsing
//! ([`cli`], [`spec`]), the model opened by name through the registry (`squeal_registry::open`)
//! as a trait object that the handlers take ([`commands`]; none of them is generic over the
//! model), rendering ([`render`]), figures ([`plot`]), output files ([`output_dir`], [`csv`],
//! [`stamp`]) and progress bars ([`progress`]).
//!
//! Exit codes: 0 success, 1 analysis/output failure, 2 usage/input error ([`error`]). See
//! `squeal --help` for the user-facing contract.

mod cli;
mod commands;
mod contour;
mod csv;
mod error;
mod limits;
mod output_dir;
mod plot;
mod progress;
mod render;
mod spec;
mod stamp;
#[cfg(test)]
mod tests;

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::error::CliError;

/// Largest `--jobs`: more threads than this only cost memory and scheduling on any machine the
/// tool targets (documented in `--help`).
pub const MAX_JOBS: usize = 256;

/// Set the size of rayon's global pool (`--jobs`); `None` keeps rayon's default (all cores).
fn configure_threads(jobs: Option<usize>) -> Result<(), CliError> {
    if let Some(n) = jobs {
        if n == 0 || n > MAX_JOBS {
            return Err(CliError::usage(format!(
                "--jobs `{n}`: expected a number of threads from 1 to {MAX_JOBS}"
            )));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| CliError::usage(format!("--jobs `{n}`: {e}")))?;
    }
    Ok(())
}

/// Run the parsed command line.
fn run(cli: &Cli, out: &mut dyn Write) -> Result<(), CliError> {
    let global = cli.effective_global();
    configure_threads(global.jobs)?;
    limits::validate(&global)?;
    if let Some(Command::Models) = cli.command {
        return commands::models::run(out);
    }
    let model = match &cli.command {
        Some(Command::Params(a)) => a.model.as_deref().unwrap_or(global.model_name()),
        _ => global.model_name(),
    };
    let model = commands::model(model)?;
    commands::run(&*model, cli, &global, out)
}

/// Parse `args` (including the program name) and run, writing results to `out`. Returns the
/// process exit code; errors are printed as one `error: ...` line on stderr. `--help` and
/// `--version` print to `out` and return 0.
fn main_with(args: impl IntoIterator<Item = std::ffi::OsString>, out: &mut dyn Write) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind as K;
            if matches!(e.kind(), K::DisplayHelp | K::DisplayVersion) {
                let _ = write!(out, "{}", e.render());
                return 0;
            }
            let err = error::from_clap(&e);
            eprintln!("error: {err}");
            return err.exit_code();
        }
    };
    match run(&cli, out) {
        Ok(()) => 0,
        Err(err) => {
            eprintln!("error: {err}");
            err.exit_code()
        }
    }
}

/// Whether file descriptor 1 was closed when the process started, recorded by
/// [`probe_stdout`] before the Rust runtime replaces a closed standard descriptor by
/// `/dev/null` (which would lose the results with exit code 0: `squeal point >&-`).
static STDOUT_CLOSED_AT_START: AtomicBool = AtomicBool::new(false);

/// Runs from `.init_array`, before `main` and before the Rust runtime's own start-up code:
/// `fcntl(1, F_GETFD)` fails exactly when descriptor 1 is closed. (A `/dev/null` the caller
/// opened — `>/dev/null`, `1<>/dev/null`, Python's `subprocess.DEVNULL` — is open.)
#[cfg(target_os = "linux")]
extern "C" fn probe_stdout() {
    // SAFETY: F_GETFD only reads the descriptor's flags.
    let closed = unsafe { libc::fcntl(1, libc::F_GETFD) } == -1;
    STDOUT_CLOSED_AT_START.store(closed, Ordering::Relaxed);
}

#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static PROBE_STDOUT: extern "C" fn() = probe_stdout;

/// An error if descriptor 1 was closed when the process started ([`STDOUT_CLOSED_AT_START`]).
fn stdout_is_open() -> std::io::Result<()> {
    if STDOUT_CLOSED_AT_START.load(Ordering::Relaxed) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::BrokenPipe,
            "it is closed (results would be lost)",
        ));
    }
    Ok(())
}

fn main() {
    // A panic is a bug, never the user's fault: report it on one line, no backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (please report): {info}");
    }));
    // SIGINT/SIGTERM/SIGHUP remove the partial output of the run before exiting.
    output_dir::install_signal_cleanup();
    if let Err(e) = stdout_is_open() {
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(error::EXIT_FAILURE);
    }
    let code = main_with(std::env::args_os(), &mut std::io::stdout());
    std::process::exit(code);
}
