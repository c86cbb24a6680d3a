//! `squeal map` (and `squeal` with no arguments): a stability map over two parameters, by
//! default the axes the model declares.

use std::io::Write;
use std::path::PathBuf;

use serde_json::{json, Value};
use squeal_analysis::ser::number_text;
use squeal_analysis::{AnyStudy, Count, Linspace, Ref, MAP_METHOD};
use squeal_input::echo;
use squeal_runtime::AxisDefault;

use crate::cli::{GlobalArgs, MapArgs};
use crate::commands::{
    finish, json_summary, open_with, out_dir, plot_both, sets, stamp, undetermined_note,
};
use crate::error::{CliError, Names};
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::stability_map::stability_map;
use crate::progress::Bar;
use crate::render::map::{failed_points, map_csv, map_json, map_plot};
use crate::spec::parse_range;

/// The axis given to `flag`, else the one `model` declares (`what` names it in the error).
pub(crate) fn axis_or_default(
    model: &dyn AnyStudy,
    flag: &str,
    given: Option<&str>,
    default: Option<AxisDefault>,
    what: &str,
) -> Result<Linspace, CliError> {
    match (given, default) {
        (Some(text), _) => Ok(parse_range(flag, text)?),
        (None, Some(d)) => Ok(Linspace::from_default(&d)),
        (None, None) => Err(CliError::usage(format!(
            "{flag}: model `{}` declares no default {what}; give {flag} NAME=START:STOP:COUNT",
            model.model()
        ))),
    }
}

/// `squeal map`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &MapArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let declared = model.analysis_info().map;
    let x = axis_or_default(
        model,
        "--x",
        args.x.as_deref(),
        declared.map(|a| a[0]),
        "map axes",
    )?;
    let y = axis_or_default(
        model,
        "--y",
        args.y.as_deref(),
        declared.map(|a| a[1]),
        "map axes",
    )?;
    let names = Names::default()
        .with(Ref::X, echo(&x.to_string()))
        .with(Ref::Y, echo(&y.to_string()));
    // the counts and the grid bounded before the values are made; the axes themselves are
    // checked once, by the map
    let [xa, ya] = squeal_analysis::axis::grid(&x, &y).map_err(|e| names.error(e))?;
    let points = xa.len() * ya.len();
    limits::check_output(
        global,
        &format!("map of {} × {}", echo(&x.to_string()), echo(&y.to_string())),
        limits::map_bytes(points, model.n2(), model.n1()),
        &format!(
            "{points} grid points × {} eigenvalues, results in memory and files",
            model.n2() + model.n1()
        ),
    )?;
    let sets = sets(global)?;
    let study = open_with(model, global, &sets)?;
    study
        .check_against(&[(Ref::X, &xa), (Ref::Y, &ya)], &sets)
        .map_err(|e| names.error(e))?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "map"))?;
    let bar = Bar::new(global.quiet);
    let map = study.map(&xa, &ya, Count::Reduced, &bar);
    bar.finish();
    let map = map.map_err(|e| names.error(e))?;
    let counts = map.counts();
    let (total, found, unstable) = counts;
    let undetermined = map.n_undetermined();
    let failures = map.failures();
    if found == 0 {
        return Err(CliError::analysis(match failures.first() {
            None => format!(
                "{}: no operating point found at any of the {total} grid points",
                model.model()
            ),
            Some((fx, fy, why)) => format!(
                "{}: no operating point found at any of the {total} grid points; the analysis \
                 failed at {} of them (first at {}={}, {}={}: {why})",
                model.model(),
                failures.len(),
                xa.name,
                number_text(*fx),
                ya.name,
                number_text(*fy)
            ),
        }));
    }
    let mut grid = json!({ "x": x, "y": y });
    grid["method"] = Value::String(MAP_METHOD.to_string());
    let stamp = stamp(&*study).with_grid(grid);
    dir.write_csv("map.csv", &map_csv(&map))?;
    let pd = map_plot(model.model(), &map, &|name| model.unit_of(name));
    dir.write_json(
        "map.json",
        &stamp,
        &map_json(&pd, counts, failed_points(&map)),
    )?;
    plot_both(&mut dir, "map", &pd, stability_map)?;
    json_summary(
        args.json,
        out,
        &stamp,
        &dir,
        json!({ "n_points": total, "n_with_operating_point": found, "n_unstable": unstable,
                "n_undetermined": undetermined, "n_failed": failures.len(), }),
    )?;
    let failed_note = match failures.first() {
        None => String::new(),
        Some((fx, fy, why)) => format!(
            ", {} failed (marked in map.csv, reasons in map.json; first at {}={}, {}={}: {why})",
            failures.len(),
            xa.name,
            number_text(*fx),
            ya.name,
            number_text(*fy)
        ),
    };
    let summary = format!(
        "{}: map of {x} × {y}: {total} grid points, {found} with an operating point, {unstable} unstable{}{failed_note}",
        model.model(),
        undetermined_note(undetermined)
    );
    finish(global, args.json, out, dir, &summary)
}
