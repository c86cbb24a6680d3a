//! The bifurcation diagram of a limit-cycle branch: the amplitude of the analysed signal (top)
//! and the cycle's frequency (bottom) against the continued parameter; stable cycles solid,
//! unstable ones dashed, the operating-point branch on the amplitude axis (amplitude 0, solid
//! where it is stable, dashed where not), the special points marked and named.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    check_finite, finite_range, padded, perr, render, Axis, DrawResult, PlotError, FAMILY,
};

/// One cycle of the branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiagramPoint {
    pub value: f64,
    pub amplitude: f64,
    pub freq_hz: f64,
    /// `Some(true)` stable, `Some(false)` unstable, `None` undetermined.
    pub stable: Option<bool>,
}

/// A limit-cycle branch with its operating points and special points.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleDiagram {
    pub title: String,
    pub param: Axis,
    /// The amplitude's quantity, e.g. `F_rod amplitude (lb)`.
    pub amplitude: Axis,
    /// The branch in continuation order (a Hopf start begins with its zero-amplitude point).
    pub points: Vec<DiagramPoint>,
    /// The operating points `(value, stable)`, in parameter order.
    pub equilibria: Vec<(f64, Option<bool>)>,
    /// Special points: name, value, amplitude, frequency.
    pub special: Vec<(String, f64, f64, f64)>,
}

/// Size of the figure (px).
pub const DIAGRAM_SIZE: (u32, u32) = (1100, 900);

const STABLE: RGBColor = RGBColor(31, 119, 180);
const UNSTABLE: RGBColor = RGBColor(214, 39, 40);

/// Draw the diagram (module docs).
pub fn cycle_diagram(path: &Path, d: &CycleDiagram) -> Result<(), PlotError> {
    if d.points.is_empty() {
        return Err(perr(path, "the branch has no points"));
    }
    let values: Vec<f64> = d.points.iter().map(|p| p.value).collect();
    check_finite(path, "values", &values)?;
    render!(path, DIAGRAM_SIZE, |root: &DrawingArea<_, Shift>| draw(
        root, d
    ))
}

/// Consecutive pairs of the branch, each with whether it is drawn as stable: dashed when
/// either end is unstable.
fn segments(points: &[DiagramPoint], y: fn(&DiagramPoint) -> f64) -> Vec<([(f64, f64); 2], bool)> {
    points
        .windows(2)
        .filter(|w| y(&w[0]).is_finite() && y(&w[1]).is_finite())
        .map(|w| {
            let stable = w[0].stable != Some(false) && w[1].stable != Some(false);
            ([(w[0].value, y(&w[0])), (w[1].value, y(&w[1]))], stable)
        })
        .collect()
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &CycleDiagram) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let xs: Vec<f64> = d
        .points
        .iter()
        .map(|p| p.value)
        .chain(d.equilibria.iter().map(|e| e.0))
        .collect();
    let (x0, x1) = finite_range(&xs).unwrap_or((0.0, 1.0));
    let (x0, x1) = padded(x0, x1, 0.03);
    let amps: Vec<f64> = d.points.iter().map(|p| p.amplitude).collect();
    let (_, a1) = finite_range(&amps).unwrap_or((0.0, 1.0));
    let (a0, a1) = padded(0.0, a1.max(0.0), 0.05);
    let fs: Vec<f64> = d.points.iter().map(|p| p.freq_hz).collect();
    let (f0, f1) = finite_range(&fs).unwrap_or((0.0, 1.0));
    let (f0, f1) = padded(f0, f1, 0.05);

    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let (w, _) = title_area.dim_in_pixel();
    title_area.draw(&Text::new(
        "── stable",
        (w as i32 - 330, 14),
        (FAMILY, 15).into_font().color(&STABLE),
    ))?;
    title_area.draw(&Text::new(
        "- - unstable",
        (w as i32 - 230, 14),
        (FAMILY, 15).into_font().color(&UNSTABLE),
    ))?;
    title_area.draw(&Text::new(
        "black: operating point",
        (w as i32 - 120, 30),
        (FAMILY, 11).into_font(),
    ))?;
    let panels = body.split_evenly((2, 1));

    let mut top = ChartBuilder::on(&panels[0])
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(85)
        .build_cartesian_2d(x0..x1, a0..a1)?;
    top.configure_mesh()
        .x_desc(d.param.label())
        .y_desc(d.amplitude.label())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    // the operating-point branch on the axis
    for w in d.equilibria.windows(2) {
        let seg = [(w[0].0, 0.0), (w[1].0, 0.0)];
        if w[0].1 == Some(false) || w[1].1 == Some(false) {
            top.draw_series(DashedLineSeries::new(seg, 6, 4, BLACK.stroke_width(2)))?;
        } else {
            top.draw_series(LineSeries::new(seg, BLACK.stroke_width(2)))?;
        }
    }
    for (seg, stable) in segments(&d.points, |p| p.amplitude) {
        if stable {
            top.draw_series(LineSeries::new(seg, STABLE.stroke_width(2)))?;
        } else {
            top.draw_series(DashedLineSeries::new(seg, 8, 5, UNSTABLE.stroke_width(2)))?;
        }
    }
    for (name, v, a, _) in &d.special {
        if v.is_finite() && a.is_finite() {
            // the name beside the marker, above and to the right of it
            top.draw_series(std::iter::once(
                EmptyElement::at((*v, *a))
                    + Circle::new((0, 0), 5, BLACK.filled())
                    + Text::new(name.clone(), (8, -20), (FAMILY, 14).into_font()),
            ))?;
        }
    }

    let mut bot = ChartBuilder::on(&panels[1])
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(85)
        .build_cartesian_2d(x0..x1, f0..f1)?;
    bot.configure_mesh()
        .x_desc(d.param.label())
        .y_desc("cycle frequency (Hz)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    for (seg, stable) in segments(&d.points, |p| p.freq_hz) {
        if stable {
            bot.draw_series(LineSeries::new(seg, STABLE.stroke_width(2)))?;
        } else {
            bot.draw_series(DashedLineSeries::new(seg, 8, 5, UNSTABLE.stroke_width(2)))?;
        }
    }
    for (_, v, _, f) in &d.special {
        if v.is_finite() && f.is_finite() {
            bot.draw_series(std::iter::once(Circle::new((*v, *f), 5, BLACK.filled())))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::*;

    #[test]
    fn cycle_diagram_png_and_svg() {
        let d = dir("cycles");
        // a subcritical branch: unstable from the Hopf point to the fold, then stable
        let mut points = Vec::new();
        for k in 0..=20 {
            let a = 100.0 * k as f64;
            let v = 0.37 - 1e-8 * a * a + 2e-5 * a.max(1000.0) - 0.02;
            points.push(DiagramPoint {
                value: v,
                amplitude: a,
                freq_hz: 215.0 + a / 1000.0,
                stable: Some(k > 10),
            });
        }
        let c = CycleDiagram {
            title: "cycles".into(),
            param: Axis::new("mu_brk", "-"),
            amplitude: Axis::new("F_rod amplitude", "lb"),
            equilibria: linspace(0.3, 0.4, 11)
                .into_iter()
                .map(|v| (v, Some(v < 0.37)))
                .collect(),
            special: vec![("fold".into(), 0.35, 1000.0, 216.0)],
            points,
        };
        cycle_diagram(&d.join("c.png"), &c).unwrap();
        cycle_diagram(&d.join("c.svg"), &c).unwrap();
        assert_eq!(png_size(&d.join("c.png")), DIAGRAM_SIZE);
        assert_eq!(svg_size(&d.join("c.svg")), DIAGRAM_SIZE);
        let svg = std::fs::read_to_string(d.join("c.svg")).unwrap();
        assert!(svg.contains("fold") && svg.contains("mu_brk"));
        let empty = CycleDiagram {
            points: vec![],
            ..c
        };
        assert!(cycle_diagram(&d.join("e.png"), &empty).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn segments_are_dashed_where_an_end_is_unstable() {
        let p = |v: f64, s: Option<bool>| DiagramPoint {
            value: v,
            amplitude: v,
            freq_hz: 1.0,
            stable: s,
        };
        let s = segments(
            &[
                p(0.0, None),
                p(1.0, Some(false)),
                p(2.0, Some(true)),
                p(3.0, Some(true)),
            ],
            |p| p.amplitude,
        );
        assert_eq!(
            s.iter().map(|x| x.1).collect::<Vec<_>>(),
            [false, false, true]
        );
    }
}
