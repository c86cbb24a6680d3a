//! The `squeal` command-line tool as a library: argument definitions, value parsing, result
//! types, atomic output, CSV/JSON writers, plots and progress. `src/main.rs` only connects the
//! numerical runtime (a [`commands::Catalog`]) and maps errors to exit codes.
//!
//! See `squeal --help` for the user-facing contract.

pub mod cli;
pub mod commands;
pub mod contour;
pub mod error;
pub mod grid;
pub mod output;
pub mod params;
pub mod plot;
pub mod progress;
pub mod report;
pub mod simulation;
pub mod spec;
pub mod stability;

pub use error::{CliError, ErrorKind};

use clap::Parser;

/// Parse `args` (including the program name) and run with `catalog`, writing results to
/// `out`. Returns the process exit code; errors are printed as one `error: ...` line on
/// stderr. `--help` and `--version` print to stdout and return 0.
pub fn main_with(
    args: impl IntoIterator<Item = std::ffi::OsString>,
    catalog: &dyn commands::Catalog,
    out: &mut dyn std::io::Write,
) -> i32 {
    let cli = match cli::Cli::try_parse_from(args) {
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
    match commands::run(&cli, catalog, out) {
        Ok(()) => 0,
        Err(err) => {
            eprintln!("error: {err}");
            err.exit_code()
        }
    }
}
