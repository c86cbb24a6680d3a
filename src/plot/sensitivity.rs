//! The strongest levers of one mode: a horizontal bar per parameter of the change of Re λ
//! (1/s) for 1 % more of it (`p · dRe λ/dp / 100`), strongest at the top, red where more of
//! the parameter destabilizes (Re λ grows), blue where it stabilizes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{check_finite, perr, render, DrawResult, PlotError, FAMILY};

/// The levers of one mode, strongest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Levers {
    pub title: String,
    /// Parameter labels (`K_rod (lb/in)`).
    pub names: Vec<String>,
    /// Change of Re λ (1/s) for 1 % more of each parameter.
    pub per_percent: Vec<f64>,
}

/// Size of the figure (px).
pub const LEVERS_SIZE: (u32, u32) = (1000, 700);

/// Horizontal bars of `per_percent`, first at the top.
pub fn levers(path: &Path, d: &Levers) -> Result<(), PlotError> {
    let n = d.names.len();
    if n == 0 {
        return Err(perr(path, "no levers to draw"));
    }
    if d.per_percent.len() != n {
        return Err(perr(
            path,
            format!("{} names but {} values", n, d.per_percent.len()),
        ));
    }
    check_finite(path, "per_percent", &d.per_percent)?;
    render!(path, LEVERS_SIZE, |root: &DrawingArea<_, Shift>| draw(
        root, d
    ))
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Levers) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = d.names.len();
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 20).into_font(),
    ))?;
    let m = d
        .per_percent
        .iter()
        .fold(0.0f64, |a, &b| a.max(b.abs()))
        .max(f64::MIN_POSITIVE);
    // row i at y = n − 1 − i: the strongest at the top
    let label = |y: &f64| -> String {
        let r = y.round();
        if (y - r).abs() < 1e-6 && r >= 0.0 && (r as usize) < n {
            d.names[n - 1 - r as usize].clone()
        } else {
            String::new()
        }
    };
    let mut chart = ChartBuilder::on(&body)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(230)
        .build_cartesian_2d(-1.15 * m..1.15 * m, -0.5..(n as f64 - 0.5))?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n + 1)
        .y_label_formatter(&label)
        .x_desc("change of Re λ for +1 % of the parameter (1/s)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    chart.draw_series(d.per_percent.iter().enumerate().map(|(i, &v)| {
        let y = (n - 1 - i) as f64;
        let color = if v > 0.0 {
            RGBColor(178, 24, 43)
        } else {
            RGBColor(33, 102, 172)
        };
        Rectangle::new([(0.0, y - 0.35), (v, y + 0.35)], color.filled())
    }))?;
    chart.draw_series(LineSeries::new(
        [(0.0, -0.5), (0.0, n as f64 - 0.5)],
        BLACK.stroke_width(1),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::*;

    #[test]
    fn levers_png_and_svg() {
        let d = dir("levers");
        let l = Levers {
            title: "mode 1: 212 Hz".into(),
            names: (0..15).map(|i| format!("p{i} (lb/in)")).collect(),
            per_percent: (0..15)
                .map(|i| (15 - i) as f64 * if i % 2 == 0 { 1.0 } else { -1.0 })
                .collect(),
        };
        levers(&d.join("s.png"), &l).unwrap();
        levers(&d.join("s.svg"), &l).unwrap();
        assert_eq!(png_size(&d.join("s.png")), LEVERS_SIZE);
        assert_eq!(svg_size(&d.join("s.svg")), LEVERS_SIZE);
        assert!(std::fs::read_to_string(d.join("s.svg"))
            .unwrap()
            .contains("p3 (lb/in)"));
        let empty = Levers {
            title: String::new(),
            names: vec![],
            per_percent: vec![],
        };
        assert!(levers(&d.join("e.png"), &empty).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
