//! `squeal sweep`: eigenvalues along one parameter (root locus), by default the sweep the model
//! declares.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use squeal_analysis::axis::check_count;
use squeal_analysis::ser::number_text;
use squeal_analysis::{AnyStudy, Ref};
use squeal_input::echo;

use crate::cli::{GlobalArgs, SweepArgs};
use crate::commands::map::axis_or_default;
use crate::commands::{
    finish, json_summary, open_with, out_dir, plot_both, sets, stamp, undetermined_note,
};
use crate::error::{CliError, Names};
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::root_locus::root_locus;
use crate::progress::Bar;
use crate::render::sweep::{eigen_csv, locus_plot, sweep_csv, sweep_json};

/// `squeal sweep`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &SweepArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let param = axis_or_default(
        model,
        "--param",
        args.param.as_deref(),
        model.analysis_info().sweep,
        "sweep",
    )?;
    if let Some(f) = args.max_freq {
        if !(f.is_finite() && f > 0.0) {
            return Err(CliError::usage(format!(
                "--max-freq `{}`: expected a frequency > 0 (Hz)",
                crate::render::number(f)
            )));
        }
    }
    let shown = echo(&param.to_string()).into_owned();
    let names = Names::default().with(Ref::Param, shown.clone());
    // the count bounded before the values are made (and before the output estimate, which
    // needs a count in range); the axis itself is checked once, by the sweep
    let n = check_count(param.count, Ref::Param).map_err(|e| names.error(e))?;
    limits::check_output(
        global,
        &format!("sweep over --param `{shown}`"),
        limits::sweep_bytes(n, model.n_state()),
        &format!("{n} values × {} states", model.n_state()),
    )?;
    let axis = param.axis(Ref::Param).map_err(|e| names.error(e))?;
    let sets = sets(global)?;
    let study = open_with(model, global, &sets)?;
    study
        .check_against(&[(Ref::Param, &axis)], &sets)
        .map_err(|e| names.error(e))?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "sweep"))?;
    let bar = Bar::new(global.quiet);
    let sweep = study.sweep(&axis, &bar);
    bar.finish();
    let sweep = sweep.map_err(|e| names.error(e))?;
    let (n, found, unstable) = sweep.counts();
    let undetermined = sweep.n_undetermined();
    let failures = sweep.failures();
    if found == 0 {
        return Err(CliError::analysis(match failures.first() {
            None => format!(
                "{}: no operating point found at any of the {n} sweep values",
                model.model()
            ),
            Some((v, why)) => format!(
                "{}: no operating point found at any of the {n} sweep values; the analysis \
                 failed at {} of them (first at {}={}: {why})",
                model.model(),
                failures.len(),
                axis.name,
                number_text(*v)
            ),
        }));
    }
    let stamp = stamp(&*study).with_grid(json!({ "param": param }));
    dir.write_csv("sweep.csv", &sweep_csv(&sweep))?;
    dir.write_csv("eigenvalues.csv", &eigen_csv(&sweep))?;
    let unit = model.unit_of(&sweep.param.name);
    dir.write_json("sweep.json", &stamp, &sweep_json(&sweep, &unit))?;
    let locus = locus_plot(model.model(), &sweep, &unit, args.max_freq);
    plot_both(&mut dir, "root_locus", &locus, root_locus)?;
    json_summary(
        args.json,
        out,
        &stamp,
        &dir,
        json!({ "n_values": n, "n_with_operating_point": found, "n_unstable": unstable,
                "n_undetermined": undetermined, "n_failed": failures.len(), }),
    )?;
    let failed_note = match failures.first() {
        None => String::new(),
        Some((v, why)) => format!(
            ", {} failed (marked in sweep.csv, reasons in sweep.json; first at {}={}: {why})",
            failures.len(),
            axis.name,
            number_text(*v)
        ),
    };
    let summary = format!(
        "{}: sweep of {param}: {n} values, {found} with an operating point, {unstable} unstable{}{failed_note}",
        model.model(),
        undetermined_note(undetermined)
    );
    finish(global, args.json, out, dir, &summary)
}
