//! `squeal point`: the operating points and their eigenvalues.

use std::io::Write;

use serde_json::json;
use squeal_runtime::Model;

use crate::cli::{GlobalArgs, PointArgs};
use crate::commands::{open, stamp, write_out};
use crate::error::CliError;
use crate::render::point::{operating_point_json, operating_points_text};
use crate::stamp::json_text;

/// `squeal point`.
pub fn run<M: Model>(
    global: &GlobalArgs,
    args: &PointArgs,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let study = open::<M>(global)?;
    let points = study.operating_points()?;
    if args.json {
        let body = json!({
            "operating_points": points.iter().map(operating_point_json).collect::<Vec<_>>()
        });
        write_out(out, &json_text(&stamp(&study).document(&body)?))
    } else {
        write_out(out, &operating_points_text(M::NAME, &points))
    }
}
