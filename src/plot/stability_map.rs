//! The stability map (paper Fig. 4): max Re λ over a 2-D parameter grid with the stability
//! boundary of the library's verdict (left, [`crate::contour::verdict_boundary`]), and the
//! unstable mode's frequency (right, blank where not unstable), each with a colour bar; the
//! mode family of the most unstable mode marked for models with an instance pair.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    axis_range, cell_edges, check_finite, diverging_color, finite_range, ordered, padded, perr,
    render, sequential_color, Axis, CenteredNorm, DrawResult, PlotError, FAMILY, MISSING,
};
use crate::contour::{verdict_boundary, verdict_field, Segment};

/// Data of a stability map over a 2-D parameter grid.
///
/// Fields are row-major over the grid: value `k = iy * xs.len() + ix` belongs to
/// `(xs[ix], ys[iy])`. Non-finite entries mean "no result at this point" (drawn grey).
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityMap {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// Largest real part of the eigenvalues at each grid point (1/s).
    pub max_real: Vec<f64>,
    /// The library's verdict at each grid point: `Some(true)` unstable, `Some(false)` stable,
    /// `None` none (no operating point, or eigenvalues too small to classify).
    pub unstable: Vec<Option<bool>>,
    /// Frequency of the least stable mode at each grid point (Hz); drawn only where unstable.
    pub freq_hz: Vec<f64>,
    /// Mode family of the most unstable mode at each grid point for a fore/aft pair model
    /// (`in-phase`, `out-of-phase`, `localized`); empty for single-instance models. Marked on
    /// the frequency panel: `O` out-of-phase, `I` in-phase, `L` localized.
    pub family: Vec<Option<&'static str>>,
}

/// Width and height of the stability-map figure (px).
pub const MAP_SIZE: (u32, u32) = (1500, 640);

/// Draw the stability map: left panel max Re λ on a diverging scale centred at 0 (blue
/// decaying, red growing) with the boundary of the verdict in black; right panel the unstable
/// mode's frequency (Hz), blank where not unstable. Each panel has a colour bar.
pub fn stability_map(path: &Path, d: &StabilityMap) -> Result<(), PlotError> {
    let n = d.xs.len() * d.ys.len();
    if d.xs.is_empty() || d.ys.is_empty() {
        return Err(perr(path, "the grid has no points"));
    }
    check_finite(path, "xs", &d.xs)?;
    check_finite(path, "ys", &d.ys)?;
    for (what, len) in [
        ("max_real", d.max_real.len()),
        ("unstable", d.unstable.len()),
        ("freq_hz", d.freq_hz.len()),
    ] {
        if len != n {
            return Err(perr(
                path,
                format!(
                    "{what} has {} values, expected {} ({} x-values × {} y-values)",
                    len,
                    n,
                    d.xs.len(),
                    d.ys.len()
                ),
            ));
        }
    }
    render!(path, MAP_SIZE, |root: &DrawingArea<_, Shift>| draw_map(
        root, d
    ))
}

struct Heat<'a> {
    title: String,
    bar_title: String,
    values: &'a [f64],
    /// Colour of a finite value; `None` = leave blank (white).
    color: Box<dyn Fn(f64) -> Option<RGBColor> + 'a>,
    bar: (f64, f64),
    bar_color: Box<dyn Fn(f64) -> RGBColor + 'a>,
    note: Option<String>,
    /// Letters drawn at cell centres (mode family), `None` = none.
    marks: Option<Vec<Option<&'static str>>>,
}

/// One-letter mark of a mode family on the map.
fn family_mark(f: &str) -> &'static str {
    match f {
        "out-of-phase" => "O",
        "in-phase" => "I",
        _ => "L",
    }
}

fn draw_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &StabilityMap) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let (left, right) = body.split_horizontally(MAP_SIZE.0 / 2);
    let boundary = verdict_boundary(&d.xs, &d.ys, &d.max_real, &d.unstable);
    let any_missing = d.max_real.iter().any(|v| !v.is_finite());
    if any_missing {
        title_area.draw(&Text::new(
            "■ grey: no operating point found",
            (MAP_SIZE.0 as i32 - 330, 14),
            (FAMILY, 16).into_font().color(&MISSING),
        ))?;
    }

    // coloured by the verdict too: a stable point's real part within the tolerance above 0
    // (round-off of an undamped mode) is white, not red; no verdict: the value as it is
    let shown: Vec<f64> = verdict_field(&d.max_real, &d.unstable)
        .into_iter()
        .zip(&d.max_real)
        .map(|(f, r)| if f.is_nan() { *r } else { f })
        .collect();
    let norm = CenteredNorm::from_data(&shown);
    let (lo, hi) = match norm {
        Some(nm) => padded(nm.lo, nm.hi, 0.0),
        None => (-1.0, 1.0),
    };
    let nm = norm.unwrap_or(CenteredNorm { lo: -1.0, hi: 1.0 });
    let real = Heat {
        title: "max Re λ (1/s)   — stability boundary".into(),
        bar_title: "1/s".into(),
        values: &shown,
        color: Box::new(move |v| Some(diverging_color(nm.t(v)))),
        bar: (lo, hi),
        bar_color: Box::new(move |v| diverging_color(nm.t(v))),
        note: None,
        marks: None,
    };
    draw_heat_panel(&left, d, &real, &boundary)?;

    // the frequency where the verdict is "unstable", else masked (blank)
    let masked: Vec<f64> = d
        .unstable
        .iter()
        .zip(&d.freq_hz)
        .map(|(u, f)| if *u == Some(true) { *f } else { f64::NAN })
        .collect();
    let unstable_f: Vec<f64> = masked.iter().copied().filter(|f| f.is_finite()).collect();
    let frange = finite_range(&unstable_f);
    let (flo, fhi) = match frange {
        Some((a, b)) => padded(a, b, 0.0),
        None => (0.0, 1.0),
    };
    let scale = move |f: f64| sequential_color(((f - flo) / (fhi - flo)).clamp(0.0, 1.0));
    let freq = Heat {
        title: "unstable mode frequency (Hz), blank where not unstable".into(),
        bar_title: "Hz".into(),
        values: &masked,
        // Points not unstable are masked to NaN above, so every finite value is coloured.
        color: Box::new(move |f| Some(scale(f))),
        bar: (flo, fhi),
        bar_color: Box::new(scale),
        note: if frange.is_none() {
            Some("no unstable grid point".to_string())
        } else if d.family.iter().any(Option::is_some) {
            Some("mode family: O out-of-phase, I in-phase, L localized".to_string())
        } else {
            None
        },
        marks: (d.family.len() == n_cells(d)).then(|| {
            d.family
                .iter()
                .map(|f| f.map(family_mark))
                .collect::<Vec<_>>()
        }),
    };
    draw_heat_panel(&right, d, &freq, &boundary)?;
    Ok(())
}

fn n_cells(d: &StabilityMap) -> usize {
    d.xs.len() * d.ys.len()
}

fn draw_heat_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    d: &StabilityMap,
    h: &Heat<'_>,
    boundary: &[Segment],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let (plot_area, bar_area) = area.split_horizontally(w.saturating_sub(110));
    let xe = cell_edges(&d.xs);
    let ye = cell_edges(&d.ys);
    let (x0, x1) = ordered(xe[0], xe[xe.len() - 1]);
    let (y0, y1) = ordered(ye[0], ye[ye.len() - 1]);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(h.title.clone(), (FAMILY, 17))
        .margin(10)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(
            axis_range(&d.x.name, x0, x1)?,
            axis_range(&d.y.name, y0, y1)?,
        )?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(d.x.label())
        .y_desc(d.y.label())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    let nx = d.xs.len();
    let mut cells = Vec::with_capacity(h.values.len());
    for (k, &v) in h.values.iter().enumerate() {
        let (ix, iy) = (k % nx, k / nx);
        let color = if v.is_finite() {
            match (h.color)(v) {
                Some(c) => c,
                None => continue,
            }
        } else if d.max_real[k].is_finite() {
            continue; // defined but masked (e.g. stable in the frequency panel): blank
        } else {
            MISSING
        };
        cells.push(Rectangle::new(
            [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
            color.filled(),
        ));
    }
    chart.draw_series(cells)?;
    if let Some(marks) = &h.marks {
        let mut texts = Vec::new();
        for (k, m) in marks.iter().enumerate() {
            if let Some(m) = m {
                let (ix, iy) = (k % nx, k / nx);
                texts.push(Text::new(
                    m.to_string(),
                    (d.xs[ix], d.ys[iy]),
                    TextStyle::from((FAMILY, 12).into_font())
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ));
            }
        }
        chart.draw_series(texts)?;
    }
    chart.draw_series(
        boundary
            .iter()
            .map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(2))),
    )?;
    // Redraw the frame over the cells.
    chart
        .plotting_area()
        .draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.stroke_width(1)))?;
    if let Some(note) = &h.note {
        chart.draw_series(std::iter::once(Text::new(
            note.clone(),
            (x0 + 0.03 * (x1 - x0), y1 - 0.05 * (y1 - y0)),
            (FAMILY, 15).into_font(),
        )))?;
    }
    draw_color_bar(&bar_area, &h.bar_title, h.bar, &h.bar_color)?;
    Ok(())
}

pub(crate) fn draw_color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    (lo, hi): (f64, f64),
    color: &dyn Fn(f64) -> RGBColor,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let mut bar = ChartBuilder::on(area)
        .caption(title, (FAMILY, 15))
        .margin_top(22)
        .margin_bottom(60)
        .margin_left(6)
        .margin_right(4)
        .y_label_area_size(0)
        .right_y_label_area_size(68)
        .build_cartesian_2d(
            0.0..1.0,
            axis_range(&format!("colour bar ({title})"), lo, hi)?,
        )?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .label_style((FAMILY, 13))
        .draw()?;
    const STEPS: usize = 200;
    let step = (hi - lo) / STEPS as f64;
    bar.draw_series((0..STEPS).map(|i| {
        let a = lo + i as f64 * step;
        Rectangle::new([(0.0, a), (1.0, a + step)], color(a + step / 2.0).filled())
    }))?;
    bar.plotting_area().draw(&Rectangle::new(
        [(0.0, lo), (1.0, hi)],
        BLACK.stroke_width(1),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::ensure_font;
    use crate::plot::test_util::*;

    /// RGB pixels of the stability map drawn into memory (the same drawing code as the files).
    fn map_pixels(m: &StabilityMap) -> Vec<[u8; 3]> {
        ensure_font().unwrap();
        let (w, h) = MAP_SIZE;
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, MAP_SIZE).into_drawing_area();
            root.fill(&WHITE).unwrap();
            draw_map(&root, m).unwrap();
            root.present().unwrap();
        }
        buf.chunks(3).map(|p| [p[0], p[1], p[2]]).collect()
    }

    fn sample_map() -> StabilityMap {
        // Analytic field: unstable (positive) above the line mu = 0.1 + P/5000, like Fig. 4.
        let xs = linspace(100.0, 3000.0, 30);
        let ys = linspace(0.1, 0.7, 25);
        let mut max_real = Vec::new();
        let mut freq = Vec::new();
        for &y in &ys {
            for &x in &xs {
                max_real.push(40.0 * (y - 0.1 - x / 5000.0));
                freq.push(150.0 + x / 30.0 + 50.0 * y);
            }
        }
        max_real[7] = f64::NAN; // one point without operating point
        let unstable = max_real
            .iter()
            .map(|r: &f64| r.is_finite().then_some(*r > 0.0))
            .collect();
        StabilityMap {
            title: "single_wheel: stability map".into(),
            x: Axis::new("P_net", "psi"),
            y: Axis::new("mu_brk", "-"),
            xs,
            ys,
            max_real,
            unstable,
            freq_hz: freq,
            family: Vec::new(),
        }
    }

    fn black(px: &[[u8; 3]]) -> usize {
        px.iter()
            .filter(|[r, g, b]| *r < 30 && *g < 30 && *b < 30)
            .count()
    }

    /// An undamped model's map: max Re λ is round-off (±3e-16) and every point stable by the
    /// library's verdict. No boundary is drawn and nothing is red (the contour of
    /// max Re λ = 0 would be a staircase of closed loops).
    #[test]
    fn an_undamped_map_has_no_boundary_and_no_red() {
        let mut m = sample_map();
        let n = m.max_real.len();
        m.max_real = (0..n)
            .map(|k| {
                if (k * 7919).is_multiple_of(3) {
                    3e-16
                } else {
                    -2e-16
                }
            })
            .collect();
        m.unstable = vec![Some(false); n];
        let px = map_pixels(&m);
        let red = px
            .iter()
            .filter(|[r, g, b]| *r > 150 && *g < 110 && *b < 110)
            .count();
        assert_eq!(red, 0, "stable points drawn red");
        // the black of the frames and tick labels only: less than with a boundary
        let with_boundary = black(&map_pixels(&sample_map()));
        let frames_only = {
            let mut all_blue = sample_map();
            all_blue.max_real.iter_mut().for_each(|r| *r = -1.0);
            all_blue.unstable = vec![Some(false); n];
            black(&map_pixels(&all_blue))
        };
        assert!(
            with_boundary > frames_only + 300,
            "{with_boundary} vs {frames_only}"
        );
        assert!(
            black(&px) <= frames_only + 50,
            "{} vs {frames_only}",
            black(&px)
        );
    }

    /// Axes and values at the ends of f64 (a span beyond f64::MAX) never hang the figure: it
    /// is drawn or refused as undrawable, under a watchdog.
    #[test]
    fn extreme_axes_never_hang_the_map() {
        let d = dir("map-extreme");
        let cases: Vec<(Vec<f64>, Vec<f64>, f64)> = vec![
            (vec![-1e308, 0.0, 1e308], vec![0.1, 0.2], 1.0),
            (vec![8.0, 1e308], vec![0.1, 0.2, 0.3], 1.0),
            (vec![100.0, 200.0], vec![1.7e308, f64::MAX], -1.0),
            (vec![100.0, 200.0], vec![0.1, 0.2], 1.7e308),
            (
                vec![5e-324, 1e-323],
                vec![1e300, 1e300 * (1.0 + 1e-15)],
                1e-300,
            ),
        ];
        for (i, (xs, ys, scale)) in cases.into_iter().enumerate() {
            let n = xs.len() * ys.len();
            let max_real: Vec<f64> = (0..n)
                .map(|k| if k.is_multiple_of(2) { scale } else { -scale })
                .collect();
            let m = StabilityMap {
                unstable: max_real.iter().map(|r| Some(*r > 0.0)).collect(),
                freq_hz: vec![scale.abs(); n],
                max_real,
                xs,
                ys,
                ..sample_map()
            };
            for ext in ["png", "svg"] {
                let path = d.join(format!("m{i}.{ext}"));
                let m = m.clone();
                let r = within_time_limit(&format!("map case {i} .{ext}"), move || {
                    stability_map(&path, &m)
                });
                if let Err(e) = r {
                    assert!(e.undrawable, "case {i}: {e}");
                }
            }
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn stability_map_png_and_svg() {
        let d = dir("map");
        let m = sample_map();
        stability_map(&d.join("map.png"), &m).unwrap();
        stability_map(&d.join("map.svg"), &m).unwrap();
        assert_eq!(png_size(&d.join("map.png")), MAP_SIZE);
        assert_eq!(svg_size(&d.join("map.svg")), MAP_SIZE);
        let svg = std::fs::read_to_string(d.join("map.svg")).unwrap();
        assert!(svg.contains("P_net (psi)") && svg.contains("mu_brk"));
        // Both sides of the boundary are coloured: reds (unstable), blues (stable), the black
        // boundary and the grey missing point.
        let px = map_pixels(&m);
        let count = |f: &dyn Fn([u8; 3]) -> bool| px.iter().filter(|p| f(**p)).count();
        assert!(
            count(&|[r, g, b]| r > 150 && g < 110 && b < 110) > 1000,
            "no red"
        );
        assert!(count(&|[r, _, b]| b > 150 && r < 110) > 1000, "no blue");
        assert!(
            count(&|[r, g, b]| r < 30 && g < 30 && b < 30) > 500,
            "no black"
        );
        assert!(count(&|p| p == [185, 185, 185]) > 50, "no grey");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn plot_errors_name_the_file() {
        let d = dir("err");
        let mut m = sample_map();
        m.freq_hz.pop();
        let e = stability_map(&d.join("m.png"), &m).unwrap_err();
        assert!(
            e.to_string().contains("m.png") && e.to_string().contains("freq_hz has 749"),
            "{e}"
        );
        let e = stability_map(&d.join("m.pdf"), &sample_map()).unwrap_err();
        assert!(e.to_string().contains("expected a .png or .svg"), "{e}");
        let e = stability_map(&d.join("no/such/dir/m.png"), &sample_map()).unwrap_err();
        assert!(e.to_string().contains("no/such/dir/m.png"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
