//! The command handlers, generic over the model: each parses and checks its flags, resolves
//! the parameters, calls the analysis ([`squeal_analysis::Study`]), and writes tables, JSON and
//! figures ([`crate::render`], [`crate::plot`]) through an atomic [`OutputDir`]. Human-readable
//! text goes to `out` (stdout in the binary); with `--json` stdout carries only the JSON
//! document and notes go to stderr.

use std::io::Write;
use std::path::{Path, PathBuf};

use squeal_analysis::Study;
use squeal_runtime::{Model, ParamSet};

use crate::cli::{default_out, Cli, Command, GlobalArgs, MapArgs};
use crate::error::CliError;
use crate::output_dir::OutputDir;
use crate::plot::PlotError;
use crate::spec::parse_assignments;
use crate::stamp::{json_text, Stamp};

pub mod map;
pub mod models;
pub mod modes;
pub mod params;
pub mod point;
pub mod sensitivity;
pub mod simulate;
pub mod sweep;

/// Run the parsed command line for model `M` (every command but `models`). No subcommand = the
/// default map.
pub fn run<M: Model>(cli: &Cli, global: &GlobalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match &cli.command {
        None => map::run::<M>(global, &MapArgs::default(), out).map(|_| ()),
        Some(Command::Models) => models::run(out),
        Some(Command::Params(a)) => {
            // `--params`/`--set` do not change the listing, but a bad one is still an error
            open::<M>(global)?;
            params::run::<M>(a, out)
        }
        Some(Command::Point(a)) => point::run::<M>(global, a, out),
        Some(Command::Modes(a)) => modes::run::<M>(global, a, out).map(|_| ()),
        Some(Command::Map(a)) => map::run::<M>(global, a, out).map(|_| ()),
        Some(Command::Sweep(a)) => sweep::run::<M>(global, a, out).map(|_| ()),
        Some(Command::Simulate(a)) => simulate::run::<M>(global, a, out).map(|_| ()),
        Some(Command::Sensitivity(a)) => sensitivity::run::<M>(global, a, out).map(|_| ()),
    }
}

/// The study of `--params` and `--set` on top of the model's embedded defaults.
pub(crate) fn open<M: Model>(global: &GlobalArgs) -> Result<Study<M>, CliError> {
    // named values of a parameter (a contact law: `--set contact_mode=partial`) as numbers
    let texts = global
        .set
        .iter()
        .map(|t| squeal_runtime::params::resolve_named_set::<M::Params>(t))
        .collect::<Result<Vec<String>, _>>()
        .map_err(|e| CliError::usage(e.to_string()))?;
    let sets: Vec<(String, f64)> = parse_assignments("--set", &texts)?
        .into_iter()
        .map(|a| (a.name, a.value))
        .collect();
    let catalog = squeal_models::instance_catalog();
    let catalog = squeal_runtime::params::Catalog { models: &catalog };
    Ok(Study::<M>::resolve_in(
        global.params.as_deref(),
        &sets,
        &catalog,
    )?)
}

/// The provenance stamp of a study's results.
pub(crate) fn stamp<M: Model>(study: &Study<M>) -> Stamp {
    Stamp::new(M::NAME, study.parameter_values())
}

/// Unit of parameter `name` of `P` (a per-instance parameter by its plain name too); `""` if
/// unknown.
pub(crate) fn unit_of<P: ParamSet>(name: &str) -> String {
    let info = P::info();
    info.iter()
        .find(|i| i.name == name)
        .or_else(|| {
            info.iter()
                .find(|i| i.name.split_once('.').is_some_and(|(_, n)| n == name))
        })
        .map_or(String::new(), |i| i.unit.to_string())
}

pub(crate) fn write_out(out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| CliError::output(format!("cannot write to stdout: {e}")))
}

pub(crate) fn note(global: &GlobalArgs, text: &str) {
    if !global.quiet {
        eprintln!("{text}");
    }
}

/// The summary line's note on grid points whose stability cannot be decided (none: empty).
pub(crate) fn undetermined_note(n: usize) -> String {
    match n {
        0 => String::new(),
        n => format!(
            ", {n} undetermined (eigenvalues too small beside the spectral radius to classify: \
             extreme parameter scales?)"
        ),
    }
}

pub(crate) fn out_dir(arg: &Option<PathBuf>, command: &str) -> PathBuf {
    arg.clone().unwrap_or_else(|| default_out(command))
}

/// With `--json`: the command's summary on stdout, `counts` plus `out_dir` and `files`.
pub(crate) fn json_summary(
    json_mode: bool,
    out: &mut dyn Write,
    stamp: &Stamp,
    dir: &OutputDir,
    mut counts: serde_json::Value,
) -> Result<(), CliError> {
    if !json_mode {
        return Ok(());
    }
    counts["out_dir"] = serde_json::json!(dir.target().display().to_string());
    counts["files"] = serde_json::json!(dir.files());
    write_out(out, &json_text(&stamp.document(&counts)?))
}

/// Commit `dir` and report the files written: with `summary` on stdout, or on stderr in JSON
/// mode. Returns the final directory.
pub(crate) fn finish(
    global: &GlobalArgs,
    json_mode: bool,
    out: &mut dyn Write,
    dir: OutputDir,
    summary: &str,
) -> Result<PathBuf, CliError> {
    let files: Vec<String> = dir.files().to_vec();
    let path = dir.commit()?;
    let text = format!(
        "{summary}\nwrote {} files to {}/: {}\n",
        files.len(),
        path.display(),
        files.join(", ")
    );
    if json_mode {
        note(global, text.trim_end());
    } else {
        write_out(out, &text)?;
    }
    Ok(path)
}

/// Draw figure `data` with `f` as `stem.png` and `stem.svg` in `dir`.
pub(crate) fn plot_both<T>(
    dir: &mut OutputDir,
    stem: &str,
    data: &T,
    f: fn(&Path, &T) -> Result<(), PlotError>,
) -> Result<(), CliError> {
    for ext in ["png", "svg"] {
        let path = dir.path_for(&format!("{stem}.{ext}"))?;
        f(&path, data)?;
    }
    Ok(())
}
