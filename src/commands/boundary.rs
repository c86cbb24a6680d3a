//! `squeal boundary`: the stability boundary (Hopf curves) in a box of two parameters traced
//! directly, by default over the ends of the map axes the model declares.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use squeal_analysis::{AnyStudy, BoundaryOptions, Ref};

use crate::cli::{BoundaryArgs, GlobalArgs};
use crate::commands::continuation::interval_or_default;
use crate::commands::{finish, json_summary, open, out_dir, plot_both, stamp};
use crate::error::{CliError, Names};
use crate::output_dir::OutputDir;
use crate::plot::boundary::boundary_plot;
use crate::progress::Bar;
use crate::render::boundary::{
    boundary_csv, boundary_json, boundary_plot as boundary_plot_data, read_map, summary,
};

/// `squeal boundary`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &BoundaryArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let declared = model.analysis_info().map;
    let x = interval_or_default(
        model,
        "--x",
        args.x.as_deref(),
        declared.map(|a| a[0]),
        "map axes",
    )?;
    let y = interval_or_default(
        model,
        "--y",
        args.y.as_deref(),
        declared.map(|a| a[1]),
        "map axes",
    )?;
    let names = Names::default()
        .with(Ref::X, x.to_string())
        .with(Ref::Y, y.to_string());
    let (xr, yr) = (x.to_range(), y.to_range());
    model.check_box(&xr, &yr).map_err(|e| names.error(e))?;
    // the map to draw under it, read (and checked) before the work
    let background = match &args.map_from {
        Some(dir) => Some(read_map(dir, &xr.name, &yr.name)?),
        None => None,
    };
    let study = open(model, global)?;
    let opts = BoundaryOptions {
        max_points: args.max_points,
        curve_resolution: args.resolution,
        edge_resolution: args.edge_resolution,
    };
    let mut dir = OutputDir::create(&out_dir(&args.out, "boundary"))?;
    let bar = Bar::new(global.quiet);
    let b = study.boundary(&xr, &yr, &opts, &bar);
    bar.finish();
    let b = b.map_err(|e| names.error(e))?;
    let (ux, uy) = (model.unit_of(&xr.name), model.unit_of(&yr.name));
    let stamp = stamp(&*study).with_grid(json!({
        "x": x.to_json(),
        "y": y.to_json(),
        "max_points": args.max_points,
        "resolution": args.resolution,
        "edge_resolution": args.edge_resolution,
    }));
    dir.write_csv("boundary.csv", &boundary_csv(&b))?;
    let body = boundary_json(&b, (&ux, &uy), args.map_from.as_deref());
    dir.write_json("boundary.json", &stamp, &body)?;
    let plot = boundary_plot_data(model.model(), &b, (&ux, &uy), background);
    plot_both(&mut dir, "boundary", &plot, boundary_plot)?;
    json_summary(
        args.json,
        out,
        &stamp,
        &dir,
        json!({
            "n_edge_crossings": b.edge_crossings.len(),
            "n_curves": b.curves.len(),
            "n_curve_points": b.curves.iter().map(|c| c.points.len()).sum::<usize>(),
            "codim2_points": body["codim2_points"],
            "notes": b.notes,
        }),
    )?;
    finish(global, args.json, out, dir, &summary(model.model(), &b))
}
