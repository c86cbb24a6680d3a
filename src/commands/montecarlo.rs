//! `squeal montecarlo`: squeal propensity under manufacturing and operating scatter
//! (`squeal_analysis::montecarlo`, docs/montecarlo.md): the propensity with its interval, the
//! drivers and the frequency histogram as text, samples.csv, histogram.csv, drivers.csv,
//! convergence.csv, montecarlo.json and the histogram figure.

use std::io::Write;
use std::path::PathBuf;

use squeal_analysis::{AnyStudy, MonteCarloRequest, Sampler};

use crate::cli::{GlobalArgs, MonteCarloArgs};
use crate::commands::{finish, note, open, out_dir, plot_both, stamp, write_out};
use crate::error::CliError;
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::histogram::histogram;
use crate::progress::Bar;
use crate::render::montecarlo::montecarlo_report;
use crate::stamp::json_text;

/// `squeal montecarlo`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &MonteCarloArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let mut req = MonteCarloRequest::new(args.samples, args.seed);
    req.sampler = Sampler::from_word(&args.sampler).ok_or_else(|| {
        CliError::usage(format!(
            "--sampler `{}`: expected `random` or `sobol`",
            args.sampler
        ))
    })?;
    req.check()?;
    limits::check_output(
        global,
        &format!("a Monte Carlo study of {} samples", args.samples),
        limits::montecarlo_bytes(args.samples),
        "samples.csv, one row per sample",
    )?;
    let study = open(model, global)?;
    let bar = Bar::new(global.quiet);
    let mc = study.montecarlo_file(&args.scatter, &req, &bar);
    bar.finish();
    let mc = mc?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "montecarlo"))?;
    let stamp = stamp(&*study);
    let report = montecarlo_report(&mc)?;
    dir.write_csv("samples.csv", &report.samples)?;
    dir.write_csv("histogram.csv", &report.histogram)?;
    dir.write_csv("drivers.csv", &report.drivers)?;
    dir.write_csv("convergence.csv", &report.convergence)?;
    dir.write_json("montecarlo.json", &stamp, &report.json)?;
    match &report.figure {
        Some(f) => plot_both(&mut dir, "frequencies", f, histogram)?,
        None => note(
            global,
            "no sample has an unstable oscillatory mode: no frequency histogram figure",
        ),
    }
    if args.json {
        write_out(out, &json_text(&stamp.document(&report.json)?))?;
    } else {
        write_out(out, &report.text)?;
    }
    finish(
        global,
        args.json,
        out,
        dir,
        &format!("{}: Monte Carlo study", model.model()),
    )
}
