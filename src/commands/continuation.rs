//! `squeal continue`: the branch of operating points along one parameter, by default over the
//! ends of the sweep the model declares, with its folds and Hopf points.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use squeal_analysis::{AnyStudy, ContinuationOptions, Ref};
use squeal_runtime::AxisDefault;

use crate::cli::{ContinueArgs, GlobalArgs};
use crate::commands::{finish, json_summary, open, out_dir, plot_both, stamp};
use crate::error::{CliError, Names};
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::branch::branch_plot;
use crate::progress::Bar;
use crate::render::continuation::{
    branch_plot as branch_plot_data, continuation_csv, continuation_json, special_json, summary,
};
use crate::spec::{parse_interval, IntervalSpec};

/// The interval given to `flag`, else the ends of the axis `model` declares (`what` names it
/// in the error).
pub(crate) fn interval_or_default(
    model: &dyn AnyStudy,
    flag: &str,
    given: Option<&str>,
    default: Option<AxisDefault>,
    what: &str,
) -> Result<IntervalSpec, CliError> {
    match (given, default) {
        (Some(text), _) => Ok(parse_interval(flag, text)?),
        (None, Some(d)) => Ok(IntervalSpec::from_default(&d)),
        (None, None) => Err(CliError::usage(format!(
            "{flag}: model `{}` declares no default {what}; give {flag} NAME=START:STOP",
            model.model()
        ))),
    }
}

/// `squeal continue`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &ContinueArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let param = interval_or_default(
        model,
        "--param",
        args.param.as_deref(),
        model.analysis_info().sweep,
        "sweep",
    )?;
    let names = Names::default().with(Ref::Param, param.to_string());
    let range = param.to_range();
    model
        .check_range(&range, Ref::Param)
        .map_err(|e| names.error(e))?;
    limits::check_output(
        global,
        &format!("continuation over --param `{param}`"),
        args.max_points as f64 * (model.n2() + model.n1() + 8) as f64 * limits::CSV_BYTES_PER_VALUE,
        &format!(
            "{} steps × {} columns; lower --max-points",
            args.max_points,
            model.n2() + model.n1() + 8
        ),
    )?;
    let study = open(model, global)?;
    let opts = ContinuationOptions {
        max_steps: args.max_points,
        resolution: args.resolution,
    };
    let mut dir = OutputDir::create(&out_dir(&args.out, "continue"))?;
    let bar = Bar::new(global.quiet);
    let branch = study.continuation(&range, &opts, &bar);
    bar.finish();
    let branch = branch.map_err(|e| names.error(e))?;
    let (qname, qunit, qvalues) = study
        .branch_quantity(&branch, args.output.as_deref())
        .map_err(|e| names.error(e))?;
    let unit = model.unit_of(&range.name);
    let stamp = stamp(&*study).with_grid(json!({
        "param": param.to_json(),
        "max_points": args.max_points,
        "resolution": args.resolution,
    }));
    dir.write_csv(
        "continuation.csv",
        &continuation_csv(&branch, &qname, &qvalues),
    )?;
    dir.write_json(
        "continuation.json",
        &stamp,
        &continuation_json(&branch, &unit, (&qname, &qunit)),
    )?;
    let plot = branch_plot_data(model.model(), &branch, &unit, (&qname, &qunit), &qvalues);
    plot_both(&mut dir, "continuation", &plot, branch_plot)?;
    json_summary(
        args.json,
        out,
        &stamp,
        &dir,
        json!({
            "n_points": branch.points.len(),
            "end": { "reason": branch.end.reason, "message": branch.end.message },
            "special_points": branch.special.iter()
                .map(|s| {
                    let mut v = special_json(&branch.param.name, s);
                    // the summary keeps the scalars; continuation.json has the vectors
                    if let Some(o) = v.as_object_mut() {
                        for k in ["state", "eigenvector", "null_vector", "params"] {
                            o.remove(k);
                        }
                    }
                    v
                })
                .collect::<Vec<_>>(),
            "notes": branch.notes,
        }),
    )?;
    finish(
        global,
        args.json,
        out,
        dir,
        &summary(model.model(), &branch, &unit),
    )
}
