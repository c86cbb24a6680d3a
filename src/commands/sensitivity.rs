//! `squeal sensitivity`: eigenvalue sensitivities of the primary operating point's modes in
//! every parameter (`squeal_analysis::sensitivity`): the ranked levers as text,
//! sensitivity.csv, sensitivity.json and the levers figure.

use std::io::Write;
use std::path::PathBuf;

use squeal_analysis::{AnyStudy, ModeSelection};

use crate::cli::{GlobalArgs, SensitivityArgs};
use crate::commands::{finish, note, open, out_dir, plot_both, stamp, write_out};
use crate::error::CliError;
use crate::output_dir::OutputDir;
use crate::plot::sensitivity::levers;
use crate::render::sensitivity::sensitivity_report;
use crate::stamp::json_text;

/// `squeal sensitivity`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &SensitivityArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let modes = match args.modes {
        None => ModeSelection::default(),
        Some(0) => {
            return Err(CliError::usage(
                "--modes `0`: expected a number of modes ≥ 1",
            ))
        }
        Some(k) => ModeSelection::LeastStable(k),
    };
    let study = open(model, global)?;
    let s = study.sensitivities(modes)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "sensitivity"))?;
    let stamp = stamp(&*study);
    let report = sensitivity_report(model.model(), &s)?;
    dir.write_csv("sensitivity.csv", &report.table)?;
    dir.write_json("sensitivity.json", &stamp, &report.json)?;
    match &report.figure {
        Some(f) => plot_both(&mut dir, "sensitivity", f, levers)?,
        None => note(
            global,
            "no mode could be differentiated: no levers figure (see the reasons above)",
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
        &format!("{}: sensitivities", model.model()),
    )
}
