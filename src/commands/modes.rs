//! `squeal modes`: the modal table, modes.csv, modes.json and a mode-shape figure per mode.

use std::io::Write;
use std::path::PathBuf;

use squeal_analysis::AnyStudy;

use crate::cli::{GlobalArgs, ModesArgs};
use crate::commands::{finish, open, out_dir, plot_both, stamp, write_out};
use crate::error::CliError;
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::mode_shape::mode_shape;
use crate::render::modes::modes_report;
use crate::stamp::json_text;

/// `squeal modes`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &ModesArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    if args.count == 0 {
        return Err(CliError::usage(
            "--count `0`: expected a number of modes ≥ 1",
        ));
    }
    let study = open(model, global)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "modes"))?;
    let sets = study.modes()?;
    let stamp = stamp(&*study);
    let report = modes_report(model.model(), &sets, args.count)?;
    let figures = report.figures.len();
    let tables = report.table.to_text().len() + json_text(&report.json).len() + report.text.len();
    limits::check_output(
        global,
        "modes",
        tables as f64 + limits::mode_figures_bytes(figures, sets[0].dofs.len()),
        &format!("{figures} mode-shape figures and the tables; fewer with a smaller --count"),
    )?;
    for (stem, shape) in &report.figures {
        plot_both(&mut dir, stem, shape, mode_shape)?;
    }
    dir.write_csv("modes.csv", &report.table)?;
    dir.write_json("modes.json", &stamp, &report.json)?;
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
        &format!("{}: modes", model.model()),
    )
}
