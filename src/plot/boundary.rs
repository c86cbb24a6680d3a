//! The traced stability boundary in the box of two parameters: left, the Hopf curves coloured
//! by the onset (green soft, l₁ < 0; magenta hard, l₁ > 0) over a stability map's max Re λ when
//! one is given; right, the same curves coloured by the critical frequency (Hz) with a colour
//! bar. Edge crossings are circles, codimension-2 points labelled diamonds.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::stability_map::draw_color_bar;
use super::{
    cell_edges, check_finite, diverging_color, finite_range, ordered, padded, perr, render,
    sequential_color, Axis, CenteredNorm, DrawResult, PlotError, FAMILY, MISSING,
};

/// A stability map drawn under the boundary: max Re λ row-major over `xs × ys` (x fastest).
#[derive(Debug, Clone, PartialEq)]
pub struct Background {
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub max_real: Vec<f64>,
}

/// The onset along a curve point, for its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Onset {
    Soft,
    Hard,
    Degenerate,
}

/// One point of a traced curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePt {
    pub x: f64,
    pub y: f64,
    pub freq_hz: f64,
    pub onset: Onset,
}

/// Data of the boundary figure.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryPlot {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    /// The box `(x.start, x.stop, y.start, y.stop)`.
    pub bounds: (f64, f64, f64, f64),
    pub background: Option<Background>,
    pub curves: Vec<Vec<CurvePt>>,
    /// Edge crossings `(x, y)`.
    pub crossings: Vec<(f64, f64)>,
    /// Codimension-2 points `(x, y, label)`.
    pub codim2: Vec<(f64, f64, String)>,
}

/// Size of the boundary figure (px).
pub const BOUNDARY_SIZE: (u32, u32) = (1500, 640);

const SOFT: RGBColor = RGBColor(0, 140, 60);
const HARD: RGBColor = RGBColor(190, 0, 190);
const DEGENERATE: RGBColor = RGBColor(90, 90, 90);

/// Draw the boundary figure (module docs).
pub fn boundary_plot(path: &Path, d: &BoundaryPlot) -> Result<(), PlotError> {
    let (a, b, c, e) = d.bounds;
    check_finite(path, "bounds", &[a, b, c, e])?;
    if a == b || c == e {
        return Err(perr(path, "the box has no area"));
    }
    if let Some(bg) = &d.background {
        if bg.max_real.len() != bg.xs.len() * bg.ys.len() || bg.xs.is_empty() || bg.ys.is_empty() {
            return Err(perr(
                path,
                format!(
                    "the background has {} values for {} × {} grid points",
                    bg.max_real.len(),
                    bg.xs.len(),
                    bg.ys.len()
                ),
            ));
        }
    }
    render!(path, BOUNDARY_SIZE, |root: &DrawingArea<_, Shift>| draw(
        root, d
    ))
}

fn onset_color(o: Onset) -> RGBColor {
    match o {
        Onset::Soft => SOFT,
        Onset::Hard => HARD,
        Onset::Degenerate => DEGENERATE,
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &BoundaryPlot) -> DrawResult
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
        ("— soft onset (l1 < 0)", SOFT),
        ("— hard onset (l1 > 0)", HARD),
        ("● edge crossing  ◆ codim-2", BLACK),
    ]
    .iter()
    .enumerate()
    {
        title_area.draw(&Text::new(
            text.to_string(),
            (w as i32 - 720 + 220 * k as i32, 14),
            (FAMILY, 15).into_font().color(c),
        ))?;
    }
    let (left, right) = body.split_horizontally(BOUNDARY_SIZE.0 / 2);
    let (x0, x1) = ordered(d.bounds.0, d.bounds.1);
    let (y0, y1) = ordered(d.bounds.2, d.bounds.3);

    // left: onset over the map
    let (lw, _) = left.dim_in_pixel();
    let (lplot, lbar) = left.split_horizontally(lw.saturating_sub(110));
    let caption = if d.background.is_some() {
        "Hopf curves by onset over the map's max Re λ (1/s)"
    } else {
        "Hopf curves by onset"
    };
    let mut chart = ChartBuilder::on(&lplot)
        .caption(caption, (FAMILY, 17))
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(d.x.label())
        .y_desc(d.y.label())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    if let Some(bg) = &d.background {
        let norm =
            CenteredNorm::from_data(&bg.max_real).unwrap_or(CenteredNorm { lo: -1.0, hi: 1.0 });
        let (xe, ye) = (cell_edges(&bg.xs), cell_edges(&bg.ys));
        let nx = bg.xs.len();
        let inside = |a: f64, b: f64, lo: f64, hi: f64| a.max(b) >= lo && a.min(b) <= hi;
        chart.draw_series(bg.max_real.iter().enumerate().filter_map(|(k, &v)| {
            let (ix, iy) = (k % nx, k / nx);
            let (ax, bx) = (xe[ix].clamp(x0, x1), xe[ix + 1].clamp(x0, x1));
            let (ay, by) = (ye[iy].clamp(y0, y1), ye[iy + 1].clamp(y0, y1));
            if !inside(xe[ix], xe[ix + 1], x0, x1) || !inside(ye[iy], ye[iy + 1], y0, y1) {
                return None;
            }
            let c = if v.is_finite() {
                diverging_color(norm.t(v))
            } else {
                MISSING
            };
            Some(Rectangle::new([(ax, ay), (bx, by)], c.filled()))
        }))?;
        let (lo, hi) = padded(norm.lo, norm.hi, 0.0);
        draw_color_bar(&lbar, "1/s", (lo, hi), &move |v| diverging_color(norm.t(v)))?;
    }
    for c in &d.curves {
        // a white halo under the curve, then its segments by onset
        chart.draw_series(std::iter::once(PathElement::new(
            c.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>(),
            WHITE.stroke_width(6),
        )))?;
        for s in c.windows(2) {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(s[0].x, s[0].y), (s[1].x, s[1].y)],
                onset_color(s[1].onset).stroke_width(3),
            )))?;
        }
    }
    draw_marks(&mut chart, d)?;
    chart
        .plotting_area()
        .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;

    // right: frequency along the curves
    let (rw, _) = right.dim_in_pixel();
    let (rplot, rbar) = right.split_horizontally(rw.saturating_sub(110));
    let freqs: Vec<f64> = d.curves.iter().flatten().map(|p| p.freq_hz).collect();
    let (f0, f1) = finite_range(&freqs).unwrap_or((0.0, 1.0));
    let (f0, f1) = padded(f0, f1, 0.0);
    let scale = move |f: f64| sequential_color(((f - f0) / (f1 - f0)).clamp(0.0, 1.0));
    let mut chart = ChartBuilder::on(&rplot)
        .caption(
            "frequency of the critical pair along the curves (Hz)",
            (FAMILY, 17),
        )
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(d.x.label())
        .y_desc(d.y.label())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    for c in &d.curves {
        for s in c.windows(2) {
            let f = 0.5 * (s[0].freq_hz + s[1].freq_hz);
            let col = if f.is_finite() { scale(f) } else { MISSING };
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(s[0].x, s[0].y), (s[1].x, s[1].y)],
                col.stroke_width(4),
            )))?;
        }
    }
    draw_marks(&mut chart, d)?;
    if d.curves.iter().all(Vec::is_empty) {
        chart.draw_series(std::iter::once(Text::new(
            "no Hopf curve crosses the box",
            (x0 + 0.05 * (x1 - x0), y1 - 0.08 * (y1 - y0)),
            (FAMILY, 16).into_font(),
        )))?;
    }
    draw_color_bar(&rbar, "Hz", (f0, f1), &scale)?;
    Ok(())
}

fn draw_marks<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    d: &BoundaryPlot,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart.draw_series(
        d.crossings
            .iter()
            .map(|&(x, y)| Circle::new((x, y), 6, BLACK.stroke_width(2))),
    )?;
    for (x, y, label) in &d.codim2 {
        chart.draw_series(std::iter::once(
            EmptyElement::at((*x, *y))
                + Polygon::new(vec![(0, -8), (8, 0), (0, 8), (-8, 0)], BLACK.filled())
                + Text::new(label.clone(), (10, -18), (FAMILY, 14).into_font()),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::*;

    #[test]
    fn boundary_png_and_svg() {
        let d = dir("boundary");
        let xs = linspace(100.0, 3000.0, 20);
        let ys = linspace(0.1, 0.7, 15);
        let mut max_real = Vec::new();
        for &y in &ys {
            for &x in &xs {
                max_real.push(40.0 * (y - 0.1 - x / 5000.0));
            }
        }
        let curve: Vec<CurvePt> = linspace(0.0, 1.0, 30)
            .iter()
            .map(|t| CurvePt {
                x: 100.0 + 2900.0 * t,
                y: 0.12 + 0.58 * t,
                freq_hz: 170.0 + 80.0 * t,
                onset: if *t < 0.4 { Onset::Soft } else { Onset::Hard },
            })
            .collect();
        let b = BoundaryPlot {
            title: "boundary".into(),
            x: Axis::new("P_net", "psi"),
            y: Axis::new("mu_brk", "-"),
            bounds: (100.0, 3000.0, 0.1, 0.7),
            background: Some(Background { xs, ys, max_real }),
            curves: vec![curve],
            crossings: vec![(100.0, 0.12), (3000.0, 0.7)],
            codim2: vec![(1260.0, 0.35, "GH".into())],
        };
        boundary_plot(&d.join("b.png"), &b).unwrap();
        boundary_plot(&d.join("b.svg"), &b).unwrap();
        assert_eq!(png_size(&d.join("b.png")), BOUNDARY_SIZE);
        let svg = std::fs::read_to_string(d.join("b.svg")).unwrap();
        assert!(svg.contains("GH") && svg.contains("P_net (psi)"));
        let bare = BoundaryPlot {
            background: None,
            curves: vec![],
            ..b.clone()
        };
        boundary_plot(&d.join("c.png"), &bare).unwrap();
        let bad = BoundaryPlot {
            bounds: (1.0, 1.0, 0.0, 1.0),
            ..b
        };
        assert!(boundary_plot(&d.join("x.png"), &bad).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
