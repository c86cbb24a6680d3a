//! The command handlers: each parses and checks its flags, resolves the parameters, calls the
//! analysis through the model's trait object ([`squeal_analysis::AnyStudy`], opened by the
//! registry, `squeal_registry::open`), and writes tables, JSON and figures ([`crate::render`],
//! [`crate::plot`]) through an atomic [`OutputDir`]. Human-readable text goes to `out` (stdout
//! in the binary); with `--json` stdout carries only the JSON document and notes go to stderr.
//!
//! Each handler takes the model as `model`: the study of its embedded defaults, for what the
//! model declares (name, sizes, default axes, parameters) before `--params` and `--set` are
//! resolved ([`open`]), so that a flag's error comes before a parameter's as the handler
//! checks them.

use std::io::Write;
use std::path::{Path, PathBuf};

use squeal_analysis::suggest::did_you_mean;
use squeal_analysis::{AnyStudy, Assignment};
use squeal_registry::MODELS;

use crate::cli::{default_out, Cli, Command, GlobalArgs, MapArgs};
use crate::error::CliError;
use crate::output_dir::OutputDir;
use crate::plot::PlotError;
use crate::spec::parse_sets;
use crate::stamp::{json_text, Stamp};

pub mod boundary;
pub mod continuation;
pub mod cycles;
pub mod map;
pub mod models;
pub mod modes;
pub mod montecarlo;
pub mod params;
pub mod point;
pub mod sensitivity;
pub mod simulate;
pub mod sweep;

/// Run the parsed command line for `model` (every command but `models`). No subcommand = the
/// default map.
pub fn run(
    model: &dyn AnyStudy,
    cli: &Cli,
    global: &GlobalArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    match &cli.command {
        None => map::run(model, global, &MapArgs::default(), out).map(|_| ()),
        Some(Command::Models) => models::run(out),
        Some(Command::Params(a)) => {
            // `--params`/`--set` do not change the listing, but a bad one is still an error
            open(model, global)?;
            params::run(model, a, out)
        }
        Some(Command::Point(a)) => point::run(model, global, a, out),
        Some(Command::Modes(a)) => modes::run(model, global, a, out).map(|_| ()),
        Some(Command::Map(a)) => map::run(model, global, a, out).map(|_| ()),
        Some(Command::Sweep(a)) => sweep::run(model, global, a, out).map(|_| ()),
        Some(Command::Simulate(a)) => simulate::run(model, global, a, out).map(|_| ()),
        Some(Command::Continue(a)) => continuation::run(model, global, a, out).map(|_| ()),
        Some(Command::Boundary(a)) => boundary::run(model, global, a, out).map(|_| ()),
        Some(Command::Cycles(a)) => cycles::run(model, global, a, out).map(|_| ()),
        Some(Command::Sensitivity(a)) => sensitivity::run(model, global, a, out).map(|_| ()),
        Some(Command::Montecarlo(a)) => montecarlo::run(model, global, a, out).map(|_| ()),
    }
}

/// `--model NAME` is not in the registry: the error lists the models and suggests close names.
pub(crate) fn unknown_model(name: &str) -> CliError {
    let names: Vec<&str> = MODELS.iter().map(|(n, _)| *n).collect();
    let list = if names.is_empty() {
        "none are available in this build".to_string()
    } else {
        format!("available: {}", names.join(", "))
    };
    let hint = did_you_mean(name, &names).unwrap_or_default();
    CliError::input(format!(
        "--model `{}`: no such model{hint} ({list})",
        squeal_input::echo(name)
    ))
}

/// Model `name` with its embedded defaults: the `model` every handler takes ([`run`]).
pub(crate) fn model(name: &str) -> Result<Box<dyn AnyStudy>, CliError> {
    match squeal_registry::open(name, None, &[]) {
        Some(study) => Ok(study?),
        None => Err(unknown_model(name)),
    }
}

/// The `--set` values, each read once into a name and a typed value ([`parse_sets`]).
pub(crate) fn sets(global: &GlobalArgs) -> Result<Vec<Assignment>, CliError> {
    Ok(parse_sets(&global.set)?)
}

/// The study of `--params` and `--set` on top of the model's embedded defaults.
pub(crate) fn open(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
) -> Result<Box<dyn AnyStudy>, CliError> {
    open_with(model, global, &sets(global)?)
}

/// The study of `--params` and the assignments `sets` (the `--set` values, [`sets`]) on top of
/// the model's embedded defaults: `squeal_registry::open`, the resolution every front end
/// takes (names checked before values, a file for another model recognized by the registry's
/// catalog of instance names).
pub(crate) fn open_with(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    sets: &[Assignment],
) -> Result<Box<dyn AnyStudy>, CliError> {
    match squeal_registry::open(model.model(), global.params.as_deref(), sets) {
        Some(study) => Ok(study?),
        None => Err(unknown_model(model.model())),
    }
}

/// The provenance stamp of a study's results.
pub(crate) fn stamp(study: &dyn AnyStudy) -> Stamp {
    Stamp::new(study.model(), study.parameter_values())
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

/// Draw figure `data` with `f` as `stem.png` and `stem.svg` in `dir`. A figure whose data span
/// an axis no figure can draw ([`PlotError::undrawable`]) is left out with a warning on stderr:
/// its numbers are in the command's CSV and JSON files, and the run goes on.
pub(crate) fn plot_both<T>(
    dir: &mut OutputDir,
    stem: &str,
    data: &T,
    f: fn(&Path, &T) -> Result<(), PlotError>,
) -> Result<(), CliError> {
    for ext in ["png", "svg"] {
        let path = dir.path_for(&format!("{stem}.{ext}"))?;
        if let Err(e) = f(&path, data) {
            if !e.undrawable {
                return Err(e.into());
            }
            dir.forget(&format!("{stem}.png"));
            dir.forget(&format!("{stem}.svg"));
            eprintln!(
                "warning: {stem}.png and {stem}.svg not drawn: {}; the results are in the other files",
                e.message
            );
            return Ok(());
        }
    }
    Ok(())
}
