//! The frequencies of the unstable modes of a Monte Carlo study (the picture of the paper's
//! Fig. 2, the flight tests' squeal-frequency distribution): one bar per frequency bin and
//! mode family, the families side by side within each bin, with the squeal propensity and its
//! interval in the title.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{axis_range, check_finite, perr, render, DrawResult, PlotError, FAMILY, PALETTE};

/// Counts per frequency bin, one series per mode family.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    pub title: String,
    /// Bin edges (Hz): one more than the counts of each family.
    pub edges_hz: Vec<f64>,
    /// `(family, counts per bin)`.
    pub families: Vec<(String, Vec<u64>)>,
}

/// Size of the figure (px).
pub const HISTOGRAM_SIZE: (u32, u32) = (1000, 600);

/// Bars of `d` as a PNG or SVG (by extension).
pub fn histogram(path: &Path, d: &Histogram) -> Result<(), PlotError> {
    let bins = d.edges_hz.len().saturating_sub(1);
    if bins == 0 || d.families.is_empty() {
        return Err(perr(path, "no frequency bins to draw"));
    }
    if let Some((name, c)) = d.families.iter().find(|(_, c)| c.len() != bins) {
        return Err(perr(
            path,
            format!("{bins} bins but {} counts for `{name}`", c.len()),
        ));
    }
    check_finite(path, "edges_hz", &d.edges_hz)?;
    render!(path, HISTOGRAM_SIZE, |root: &DrawingArea<_, Shift>| draw(
        root, d
    ))
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Histogram) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 20).into_font(),
    ))?;
    let lo = d.edges_hz[0];
    let hi = d.edges_hz[d.edges_hz.len() - 1];
    let x = axis_range("frequency", lo, hi)?;
    let top = d
        .families
        .iter()
        .flat_map(|(_, c)| c.iter().copied())
        .max()
        .unwrap_or(0)
        .max(1) as f64;
    let mut chart = ChartBuilder::on(&body)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x, 0.0..1.08 * top)?;
    chart
        .configure_mesh()
        .x_desc("frequency of the unstable mode (Hz)")
        .y_desc("unstable modes (count)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    let n = d.families.len() as f64;
    for (k, (name, counts)) in d.families.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let bars = counts
            .iter()
            .enumerate()
            .filter(|(_, &v)| v > 0)
            .map(|(b, &v)| {
                let (a, z) = (d.edges_hz[b], d.edges_hz[b + 1]);
                let w = (z - a) / n;
                let left = a + w * k as f64;
                Rectangle::new([(left, 0.0), (left + 0.9 * w, v as f64)], c.filled())
            });
        chart
            .draw_series(bars)?
            .label(name.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FAMILY, 14))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::*;

    #[test]
    fn histogram_png_and_svg() {
        let d = dir("histogram");
        let h = Histogram {
            title: "propensity 0.21 [0.16, 0.26]".into(),
            edges_hz: (0..=10).map(|i| 140.0 + 10.0 * i as f64).collect(),
            families: vec![
                ("in-phase".into(), vec![0, 1, 3, 2, 0, 0, 0, 0, 0, 0]),
                ("out-of-phase".into(), vec![0, 0, 0, 0, 1, 4, 7, 5, 2, 1]),
            ],
        };
        histogram(&d.join("h.png"), &h).unwrap();
        histogram(&d.join("h.svg"), &h).unwrap();
        assert_eq!(png_size(&d.join("h.png")), HISTOGRAM_SIZE);
        assert_eq!(svg_size(&d.join("h.svg")), HISTOGRAM_SIZE);
        assert!(std::fs::read_to_string(d.join("h.svg"))
            .unwrap()
            .contains("out-of-phase"));
        let uneven = Histogram {
            families: vec![("all".into(), vec![1, 2])],
            ..h.clone()
        };
        assert!(histogram(&d.join("u.png"), &uneven).is_err());
        let empty = Histogram {
            edges_hz: vec![],
            ..h
        };
        assert!(histogram(&d.join("e.png"), &empty).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
