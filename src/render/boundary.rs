//! The traced stability boundary: boundary.csv, the boundary.json body, the summary text, the
//! data of the boundary figure, and the stability map read back from a finished `squeal map`
//! directory to draw it over.

use std::path::Path;

use serde_json::{json, Value};
use squeal_analysis::{Boundary, Codim2Kind, Onset};

use crate::csv::{Cell, CsvTable};
use crate::error::CliError;
use crate::plot::boundary::{self as fig, Background, BoundaryPlot, CurvePt};
use crate::plot::Axis;
use crate::stamp::finite_or_null;

/// boundary.csv: `curve` (index of the traced curve), `<x name>`, `<y name>`, `freq_hz`,
/// `omega`, `l1`, `onset`; one row per curve point, curves in order.
pub fn boundary_csv(b: &Boundary) -> CsvTable {
    let mut t = CsvTable::new([
        "curve",
        b.x.name.as_str(),
        b.y.name.as_str(),
        "freq_hz",
        "omega",
        "l1",
        "onset",
    ]);
    for (i, c) in b.curves.iter().enumerate() {
        for p in &c.points {
            t.push(vec![
                Cell::from(i),
                p.x.into(),
                p.y.into(),
                p.freq_hz.into(),
                p.omega.into(),
                p.l1.into(),
                p.onset.word().into(),
            ])
            .expect("row matches header");
        }
    }
    t
}

/// Short name of a codimension-2 kind: GH, DH, ZH, BT.
pub fn codim2_label(k: Codim2Kind) -> &'static str {
    match k {
        Codim2Kind::GeneralizedHopf => "GH",
        Codim2Kind::DoubleHopf => "DH",
        Codim2Kind::FoldHopf => "ZH",
        Codim2Kind::BogdanovTakens => "BT",
    }
}

/// The (x, y) of an edge crossing's Hopf point.
fn crossing_xy(b: &Boundary, c: &squeal_analysis::EdgeCrossing) -> (f64, f64) {
    let get = |name: &str| {
        c.hopf
            .params
            .iter()
            .find(|(n, _)| n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    };
    (get(&b.x.name), get(&b.y.name))
}

/// The boundary.json body: the box with units, the edge crossings, the curves (without their
/// points: boundary.csv has them), the codimension-2 points, the notes, the map drawn under it.
pub fn boundary_json(b: &Boundary, units: (&str, &str), map_from: Option<&Path>) -> Value {
    json!({
        "x": { "name": b.x.name, "unit": units.0, "start": b.x.start, "stop": b.x.stop },
        "y": { "name": b.y.name, "unit": units.1, "start": b.y.start, "stop": b.y.stop },
        "edge_crossings": b.edge_crossings.iter().map(|c| {
            let (x, y) = crossing_xy(b, c);
            json!({
                "edge": c.edge,
                "x": finite_or_null(x),
                "y": finite_or_null(y),
                "freq_hz": finite_or_null(c.hopf.freq_hz),
                "l1": finite_or_null(c.hopf.l1),
                "onset": c.hopf.onset.word(),
                "found_by_trace": c.found_by_trace,
            })
        }).collect::<Vec<_>>(),
        "curves": b.curves.iter().map(|c| json!({
            "start_crossing": c.start,
            "end_crossing": c.end_crossing,
            "n_points": c.points.len(),
            "end": c.end,
            "message": c.message,
            "n_soft": c.points.iter().filter(|p| p.onset == Onset::Soft).count(),
            "n_hard": c.points.iter().filter(|p| p.onset == Onset::Hard).count(),
        })).collect::<Vec<_>>(),
        "codim2_points": b.codim2.iter().map(|c| json!({
            "kind": c.kind,
            "label": codim2_label(c.kind),
            "curve": c.curve,
            "x": finite_or_null(c.x),
            "y": finite_or_null(c.y),
            "freq_hz": finite_or_null(c.freq_hz),
            "second_freq_hz": finite_or_null(c.second_freq_hz),
        })).collect::<Vec<_>>(),
        "notes": b.notes,
        "map_from": map_from.map(|p| p.display().to_string()),
    })
}

/// The summary lines.
pub fn summary(model: &str, b: &Boundary) -> String {
    let pts: usize = b.curves.iter().map(|c| c.points.len()).sum();
    let mut s = format!(
        "{model}: boundary in {}={}:{} × {}={}:{}: {} edge crossing(s), {} Hopf curve(s) of {pts} \
         points",
        b.x.name,
        crate::csv::format_number(b.x.start),
        crate::csv::format_number(b.x.stop),
        b.y.name,
        crate::csv::format_number(b.y.start),
        crate::csv::format_number(b.y.stop),
        b.edge_crossings.len(),
        b.curves.len()
    );
    for (i, c) in b.curves.iter().enumerate() {
        let soft = c.points.iter().filter(|p| p.onset == Onset::Soft).count();
        let hard = c.points.iter().filter(|p| p.onset == Onset::Hard).count();
        let (f0, f1) = c
            .points
            .iter()
            .map(|p| p.freq_hz)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| {
                (a.min(f), b.max(f))
            });
        s.push_str(&format!(
            "\n  curve {i}: {} points, {f0:.1}–{f1:.1} Hz, {soft} soft / {hard} hard; {}",
            c.points.len(),
            c.message
        ));
    }
    for c in &b.codim2 {
        s.push_str(&format!(
            "\n  {} ({:?}) at {}={:.6}, {}={:.6}, {:.2} Hz",
            codim2_label(c.kind),
            c.kind,
            b.x.name,
            c.x,
            b.y.name,
            c.y,
            c.freq_hz
        ));
    }
    for n in &b.notes {
        s.push_str(&format!("\n  note: {n}"));
    }
    s
}

/// Data of the boundary figure.
pub fn boundary_plot(
    model: &str,
    b: &Boundary,
    units: (&str, &str),
    background: Option<Background>,
) -> BoundaryPlot {
    let onset = |o: Onset| match o {
        Onset::Soft => fig::Onset::Soft,
        Onset::Hard => fig::Onset::Hard,
        Onset::Degenerate => fig::Onset::Degenerate,
    };
    BoundaryPlot {
        title: format!(
            "{model}: stability boundary (Hopf curves) over {} × {}",
            b.x.name, b.y.name
        ),
        x: Axis::new(b.x.name.clone(), units.0),
        y: Axis::new(b.y.name.clone(), units.1),
        bounds: (b.x.start, b.x.stop, b.y.start, b.y.stop),
        background,
        curves: b
            .curves
            .iter()
            .map(|c| {
                c.points
                    .iter()
                    .map(|p| CurvePt {
                        x: p.x,
                        y: p.y,
                        freq_hz: p.freq_hz,
                        onset: onset(p.onset),
                    })
                    .collect()
            })
            .collect(),
        crossings: b.edge_crossings.iter().map(|c| crossing_xy(b, c)).collect(),
        codim2: b
            .codim2
            .iter()
            .map(|c| (c.x, c.y, codim2_label(c.kind).to_string()))
            .collect(),
    }
}

/// The max Re λ of the finished map in `dir` (its map.csv, at most the runtime's file-size
/// limit), which must be over `x` × `y`. Errors name `--map-from` and the file.
pub fn read_map(dir: &Path, x: &str, y: &str) -> Result<Background, CliError> {
    let path = dir.join("map.csv");
    let shown = path.display().to_string();
    let text = squeal_input::read_text_file(&path, "map file")
        .map_err(|e| CliError::input(format!("--map-from `{}`: {}", dir.display(), e.reason())))?;
    let bad =
        |why: String| CliError::input(format!("--map-from `{}`: {shown}: {why}", dir.display()));
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| bad("the file is empty".into()))?
        .split(',')
        .collect();
    if header.len() < 2 || header[0] != x || header[1] != y {
        return Err(bad(format!(
            "a map over {} × {}, not over {x} × {y}",
            header.first().unwrap_or(&"?"),
            header.get(1).unwrap_or(&"?")
        )));
    }
    let col = header
        .iter()
        .position(|h| *h == "max_real")
        .ok_or_else(|| bad("no `max_real` column".into()))?;
    let num = |s: &str, line: usize| -> Result<f64, CliError> {
        if s.is_empty() {
            return Ok(f64::NAN);
        }
        s.parse::<f64>()
            .map_err(|_| bad(format!("line {line}: `{s}` is not a number")))
    };
    let (mut xs, mut ys, mut values) = (Vec::new(), Vec::new(), Vec::new());
    for (i, l) in lines.enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() != header.len() {
            return Err(bad(format!(
                "line {}: {} fields, the header has {}",
                i + 2,
                f.len(),
                header.len()
            )));
        }
        let (xv, yv) = (num(f[0], i + 2)?, num(f[1], i + 2)?);
        if ys.last() != Some(&yv) {
            ys.push(yv);
        }
        if ys.len() == 1 {
            xs.push(xv);
        }
        values.push(num(f[col], i + 2)?);
    }
    if xs.is_empty() || values.len() != xs.len() * ys.len() {
        return Err(bad(format!(
            "{} rows are not a grid of {} x-values × {} y-values",
            values.len(),
            xs.len(),
            ys.len()
        )));
    }
    Ok(Background {
        xs,
        ys,
        max_real: values,
    })
}
