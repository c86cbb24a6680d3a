//! `squeal point`: the operating points and their eigenvalues.

use std::io::Write;

use serde_json::{json, Value};
use squeal_analysis::AnyStudy;

use crate::cli::{GlobalArgs, PointArgs};
use crate::commands::{open, stamp, write_out};
use crate::error::CliError;
use crate::limits;
use crate::render::point::{operating_point_json, operating_points_text};
use crate::stamp::json_text;

/// `squeal point`.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &PointArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let study = open(model, global)?;
    if args.json {
        // each eigenvalue with its mode's family (`null` for a model without an instance pair,
        // whose modes are not classified; the mode shapes are computed only for those with one)
        let points: Vec<Value> = if model.analysis_info().pair.is_some() {
            study
                .modes()?
                .iter()
                .map(|set| {
                    let families = set
                        .modes
                        .iter()
                        .map(|m| m.family.as_ref().map(|f| f.label.as_str()));
                    with_families(operating_point_json(&set.point), families)
                })
                .collect()
        } else {
            study
                .operating_points()?
                .iter()
                .map(|p| with_families(operating_point_json(p), std::iter::repeat(None)))
                .collect()
        };
        let body = json!({ "operating_points": points });
        bounded_out(global, out, &json_text(&stamp(&*study).document(&body)?))
    } else {
        let points = study.operating_points()?;
        bounded_out(global, out, &operating_points_text(model.model(), &points))
    }
}

/// Write `text` to stdout within `--max-output-mb` (its size is exact here).
fn bounded_out(global: &GlobalArgs, out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    limits::check_output(global, "point", text.len() as f64, "the listing on stdout")?;
    write_out(out, text)
}

/// `families[j]` as the `family` key of eigenvalue `j` of an operating point's JSON.
fn with_families<'a>(mut p: Value, families: impl Iterator<Item = Option<&'a str>>) -> Value {
    if let Some(eigs) = p["eigenvalues"].as_array_mut() {
        for (e, f) in eigs.iter_mut().zip(families) {
            e["family"] = json!(f);
        }
    }
    p
}
