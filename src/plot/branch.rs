//! A branch of operating points against its parameter: the chosen quantity (top) and the
//! largest real part of the eigenvalues (bottom), stable segments solid blue, unstable dashed
//! red, undetermined grey; Hopf points (circles: blue soft onset, red hard, grey degenerate) and
//! folds (black triangles) marked and labelled.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    check_finite, finite_range, padded, perr, render, Axis, DrawResult, PlotError, FAMILY,
};

/// The kind of a marked special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkKind {
    HopfSoft,
    HopfHard,
    HopfDegenerate,
    Fold,
}

/// A special point on the branch.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The parameter's value.
    pub value: f64,
    /// The quantity's value there.
    pub quantity: f64,
    pub label: String,
    pub kind: MarkKind,
}

/// Data of the branch figure.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchPlot {
    pub title: String,
    pub param: Axis,
    pub quantity: Axis,
    /// The parameter at each branch point, in branch order (it may turn back at folds).
    pub values: Vec<f64>,
    pub quantity_values: Vec<f64>,
    /// max Re λ at each point (1/s).
    pub max_real: Vec<f64>,
    /// `Some(true)` stable, `Some(false)` unstable, `None` undetermined, per point.
    pub stable: Vec<Option<bool>>,
    pub marks: Vec<Mark>,
}

/// Size of the branch figure (px).
pub const BRANCH_SIZE: (u32, u32) = (1100, 900);

const STABLE: RGBColor = RGBColor(31, 119, 180);
const UNSTABLE: RGBColor = RGBColor(214, 39, 40);
const UNDECIDED: RGBColor = RGBColor(150, 150, 150);

/// Draw the branch figure (module docs).
pub fn branch_plot(path: &Path, d: &BranchPlot) -> Result<(), PlotError> {
    let n = d.values.len();
    if n == 0 {
        return Err(perr(path, "the branch has no points"));
    }
    for (what, len) in [
        ("quantity_values", d.quantity_values.len()),
        ("max_real", d.max_real.len()),
        ("stable", d.stable.len()),
    ] {
        if len != n {
            return Err(perr(
                path,
                format!("{what} has {len} values for {n} branch points"),
            ));
        }
    }
    check_finite(path, "values", &d.values)?;
    render!(path, BRANCH_SIZE, |root: &DrawingArea<_, Shift>| draw(
        root, d
    ))
}

fn color(s: Option<bool>) -> RGBColor {
    match s {
        Some(true) => STABLE,
        Some(false) => UNSTABLE,
        None => UNDECIDED,
    }
}

/// Runs of consecutive points of equal stability, each with the point after it (so the
/// segments join).
fn runs(d: &BranchPlot) -> Vec<(Option<bool>, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=d.stable.len() {
        if i == d.stable.len() || d.stable[i] != d.stable[start] {
            out.push((d.stable[start], start..(i + 1).min(d.stable.len())));
            start = i;
        }
    }
    out
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &BranchPlot) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let (w, _) = title_area.dim_in_pixel();
    for (k, (text, c)) in [
        ("— stable", STABLE),
        ("- - unstable", UNSTABLE),
        ("● Hopf soft", STABLE),
        ("● Hopf hard", UNSTABLE),
        ("▲ fold", BLACK),
    ]
    .iter()
    .enumerate()
    {
        title_area.draw(&Text::new(
            text.to_string(),
            (w as i32 - 560 + 112 * k as i32, 14),
            (FAMILY, 14).into_font().color(c),
        ))?;
    }
    let panels = body.split_evenly((2, 1));
    let (p0, p1) = finite_range(&d.values).unwrap_or((0.0, 1.0));
    let (p0, p1) = padded(p0, p1, 0.02);
    let segments = runs(d);
    for (panel, ys, desc, zero) in [
        (&panels[0], &d.quantity_values, d.quantity.label(), false),
        (&panels[1], &d.max_real, "max Re λ (1/s)".to_string(), true),
    ] {
        let (y0, y1) = finite_range(ys).unwrap_or((-1.0, 1.0));
        let (y0, y1) = if zero {
            padded(y0.min(0.0), y1.max(0.0), 0.05)
        } else {
            padded(y0, y1, 0.05)
        };
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(85)
            .build_cartesian_2d(p0..p1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(d.param.label())
            .y_desc(desc)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()?;
        if zero {
            chart.draw_series(DashedLineSeries::new(
                [(p0, 0.0), (p1, 0.0)],
                6,
                4,
                BLACK.stroke_width(1),
            ))?;
        }
        for (s, r) in &segments {
            let pts: Vec<(f64, f64)> = r
                .clone()
                .filter(|&i| ys[i].is_finite())
                .map(|i| (d.values[i], ys[i]))
                .collect();
            let c = color(*s);
            if *s == Some(true) {
                chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(pts, 10, 6, c.stroke_width(2)))?;
            }
        }
        for m in &d.marks {
            let y = if zero { 0.0 } else { m.quantity };
            if !y.is_finite() {
                continue;
            }
            match m.kind {
                MarkKind::Fold => {
                    chart.draw_series(std::iter::once(TriangleMarker::new(
                        (m.value, y),
                        8,
                        BLACK.filled(),
                    )))?;
                }
                k => {
                    let c = match k {
                        MarkKind::HopfSoft => STABLE,
                        MarkKind::HopfHard => UNSTABLE,
                        _ => UNDECIDED,
                    };
                    chart.draw_series(std::iter::once(Circle::new((m.value, y), 7, c.filled())))?;
                    chart.draw_series(std::iter::once(Circle::new(
                        (m.value, y),
                        7,
                        BLACK.stroke_width(1),
                    )))?;
                }
            }
            if !zero {
                chart.draw_series(std::iter::once(
                    EmptyElement::at((m.value, y))
                        + Text::new(m.label.clone(), (10, -20), (FAMILY, 14).into_font()),
                ))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::*;

    #[test]
    fn branch_png_and_svg() {
        let d = dir("branch");
        let values = linspace(100.0, 3000.0, 40);
        let stable: Vec<Option<bool>> = values.iter().map(|v| Some(*v > 320.0)).collect();
        let b = BranchPlot {
            title: "branch".into(),
            param: Axis::new("P_net", "psi"),
            quantity: Axis::new("F_rod", "lb"),
            quantity_values: values.iter().map(|v| 3.0 * v).collect(),
            max_real: values.iter().map(|v| 20.0 - v / 16.0).collect(),
            values,
            stable,
            marks: vec![Mark {
                value: 320.0,
                quantity: 960.0,
                label: "H 219 Hz".into(),
                kind: MarkKind::HopfHard,
            }],
        };
        branch_plot(&d.join("b.png"), &b).unwrap();
        branch_plot(&d.join("b.svg"), &b).unwrap();
        assert_eq!(png_size(&d.join("b.png")), BRANCH_SIZE);
        let svg = std::fs::read_to_string(d.join("b.svg")).unwrap();
        assert!(svg.contains("F_rod (lb)") && svg.contains("H 219 Hz"));
        let bad = BranchPlot {
            stable: vec![],
            ..b
        };
        let e = branch_plot(&d.join("x.png"), &bad).unwrap_err();
        assert!(e.to_string().contains("stable has 0 values"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
