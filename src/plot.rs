//! Plots: PNG and SVG, chosen by the file extension (`.png` / `.svg`).
//!
//! All functions take plain data (vectors, names, units) and return a [`PlotError`] naming the
//! file on failure (bad input lengths, empty data, unwritable path). Text is rendered with the
//! DejaVu Sans font embedded in the binary (`assets/DejaVuSans.ttf`, see
//! `assets/DejaVuSans-LICENSE.txt`), so no system font libraries are needed.
//!
//! * [`stability_map`] — paper Fig. 4: max Re λ over a 2-D parameter grid with the stability
//!   boundary `max Re λ = 0`, and the unstable mode's frequency (blank where stable).
//! * [`root_locus`] — frequency (Hz) and real part (1/s) of every eigenvalue vs a swept parameter.
//! * [`mode_shape`] — normalized amplitude and phase per DOF of one mode.
//! * [`time_history`] — several signals vs time, one panel each.
//! * [`spectrum`] — amplitude spectrum with the dominant peak marked.

use std::error::Error;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::contour::contour_segments;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// A plot could not be drawn or written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError {
    pub path: PathBuf,
    pub message: String,
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cannot draw plot `{}`: {}",
            self.path.display(),
            self.message
        )
    }
}

impl Error for PlotError {}

type DrawResult = Result<(), Box<dyn Error>>;

fn perr(path: &Path, message: impl Into<String>) -> PlotError {
    PlotError {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Register the embedded font for the families plotters asks for (once per process).
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            for family in [FAMILY, "serif", "monospace"] {
                plotters::style::register_font(family, FontStyle::Normal, FONT)
                    .map_err(|_| "embedded font DejaVuSans.ttf is invalid".to_string())?;
            }
            Ok(())
        })
        .clone()
}

/// Draw with `draw` on a backend chosen by the extension of `path`, `size` = (width, height) px.
macro_rules! render {
    ($path:expr, $size:expr, $draw:expr) => {{
        let path: &Path = $path;
        ensure_font().map_err(|m| perr(path, m))?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let result: DrawResult = match ext.as_deref() {
            Some("png") => {
                let root = BitMapBackend::new(path, $size).into_drawing_area();
                (|| -> DrawResult {
                    root.fill(&WHITE)?;
                    $draw(&root)?;
                    root.present()?;
                    Ok(())
                })()
            }
            Some("svg") => {
                let root = SVGBackend::new(path, $size).into_drawing_area();
                (|| -> DrawResult {
                    root.fill(&WHITE)?;
                    $draw(&root)?;
                    root.present()?;
                    Ok(())
                })()
            }
            _ => {
                return Err(perr(
                    path,
                    "unsupported file type (expected a .png or .svg file name)",
                ))
            }
        };
        result.map_err(|e| perr(path, e.to_string()))?;
        // plotters reports some write failures only on drop; make sure the file is there.
        match std::fs::metadata(path) {
            Ok(m) if m.len() > 0 => Ok(()),
            Ok(_) => Err(perr(path, "file was written empty")),
            Err(e) => Err(perr(path, format!("file was not written: {e}"))),
        }
    }};
}

/// Name and unit of a plotted quantity, shown as `name (unit)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    pub name: String,
    pub unit: String,
}

impl Axis {
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis {
            name: name.into(),
            unit: unit.into(),
        }
    }
    /// `name (unit)`, or just `name` when the unit is empty or `-`.
    pub fn label(&self) -> String {
        if self.unit.is_empty() || self.unit == "-" {
            self.name.clone()
        } else {
            format!("{} ({})", self.name, self.unit)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Colour scales
// ---------------------------------------------------------------------------------------------

fn lerp_stops(stops: &[(f64, [u8; 3])], t: f64) -> RGBColor {
    let t = t.clamp(stops[0].0, stops[stops.len() - 1].0);
    for w in stops.windows(2) {
        let (t0, c0) = w[0];
        let (t1, c1) = w[1];
        if t <= t1 {
            let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
            let ch = |i: usize| (c0[i] as f64 + s * (c1[i] as f64 - c0[i] as f64)).round() as u8;
            return RGBColor(ch(0), ch(1), ch(2));
        }
    }
    let c = stops[stops.len() - 1].1;
    RGBColor(c[0], c[1], c[2])
}

/// Diverging blue–white–red scale for `t ∈ [−1, 1]`: −1 dark blue (stable), 0 white, +1 dark red
/// (unstable).
pub fn diverging_color(t: f64) -> RGBColor {
    const STOPS: [(f64, [u8; 3]); 5] = [
        (-1.0, [5, 48, 97]),
        (-0.5, [67, 147, 195]),
        (0.0, [247, 247, 247]),
        (0.5, [214, 96, 77]),
        (1.0, [103, 0, 31]),
    ];
    lerp_stops(&STOPS, t)
}

/// Sequential (viridis-like) scale for `t ∈ [0, 1]`.
pub fn sequential_color(t: f64) -> RGBColor {
    const STOPS: [(f64, [u8; 3]); 5] = [
        (0.0, [68, 1, 84]),
        (0.25, [59, 82, 139]),
        (0.5, [33, 145, 140]),
        (0.75, [94, 201, 98]),
        (1.0, [253, 231, 37]),
    ];
    lerp_stops(&STOPS, t)
}

/// Colour of missing values (no operating point found).
pub const MISSING: RGBColor = RGBColor(185, 185, 185);

/// Two-slope normalization centred at 0: maps `[lo, 0]` to `[−1, 0]` and `[0, hi]` to `[0, 1]`,
/// so zero is always white whatever the asymmetry of the range. `lo ≤ 0 ≤ hi` after widening.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenteredNorm {
    pub lo: f64,
    pub hi: f64,
}

impl CenteredNorm {
    /// Range of the finite values of `data`, widened to include 0. `None` if none is finite.
    pub fn from_data(data: &[f64]) -> Option<CenteredNorm> {
        let (lo, hi) = finite_range(data)?;
        Some(CenteredNorm {
            lo: lo.min(0.0),
            hi: hi.max(0.0),
        })
    }
    /// Position of `v` on the diverging scale, in `[−1, 1]`.
    pub fn t(&self, v: f64) -> f64 {
        if v < 0.0 {
            if self.lo < 0.0 {
                -(v / self.lo).min(1.0)
            } else {
                0.0
            }
        } else if self.hi > 0.0 {
            (v / self.hi).min(1.0)
        } else {
            0.0
        }
    }
}

/// `(min, max)` of the finite values, or `None`.
pub fn finite_range(data: &[f64]) -> Option<(f64, f64)> {
    data.iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((a, b)) => Some((a.min(v), b.max(v))),
        })
}

/// Widen a degenerate or tiny range so plotters gets a usable axis.
fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    if hi > lo {
        let p = (hi - lo) * frac;
        (lo - p, hi + p)
    } else {
        let p = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - p, hi + p)
    }
}

/// Cell edges around grid values: midpoints between neighbours, half a spacing beyond the ends.
fn cell_edges(v: &[f64]) -> Vec<f64> {
    let n = v.len();
    if n == 1 {
        let (a, b) = padded(v[0], v[0], 0.0);
        return vec![a, b];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(v[0] - (v[1] - v[0]) / 2.0);
    for i in 0..n - 1 {
        e.push((v[i] + v[i + 1]) / 2.0);
    }
    e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
    e
}

fn ordered(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

fn check_finite(path: &Path, what: &str, v: &[f64]) -> Result<(), PlotError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(perr(path, format!("{what}[{i}] is not finite"))),
        None => Ok(()),
    }
}

// ---------------------------------------------------------------------------------------------
// (a) Stability map — paper Fig. 4
// ---------------------------------------------------------------------------------------------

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
    /// Largest real part of the eigenvalues at each grid point (1/s); > 0 is unstable.
    pub max_real: Vec<f64>,
    /// Frequency of the least stable mode at each grid point (Hz); drawn only where
    /// `max_real > 0`.
    pub freq_hz: Vec<f64>,
    /// Mode family of the most unstable mode at each grid point for a fore/aft pair model
    /// (`in-phase`, `out-of-phase`, `localized`); empty for single-instance models. Marked on
    /// the frequency panel: `O` out-of-phase, `I` in-phase, `L` localized.
    pub family: Vec<Option<&'static str>>,
}

/// Width and height of the stability-map figure (px).
pub const MAP_SIZE: (u32, u32) = (1500, 640);

/// Draw the stability map: left panel max Re λ on a diverging scale centred at 0 (blue stable,
/// red unstable) with the boundary `max Re λ = 0` in black; right panel the unstable mode's
/// frequency (Hz), blank where stable. Each panel has a colour bar.
pub fn stability_map(path: &Path, d: &StabilityMap) -> Result<(), PlotError> {
    let n = d.xs.len() * d.ys.len();
    if d.xs.is_empty() || d.ys.is_empty() {
        return Err(perr(path, "the grid has no points"));
    }
    check_finite(path, "xs", &d.xs)?;
    check_finite(path, "ys", &d.ys)?;
    for (what, v) in [("max_real", &d.max_real), ("freq_hz", &d.freq_hz)] {
        if v.len() != n {
            return Err(perr(
                path,
                format!(
                    "{what} has {} values, expected {} ({} x-values × {} y-values)",
                    v.len(),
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
    let boundary = contour_segments(&d.xs, &d.ys, &d.max_real, 0.0);
    let any_missing = d.max_real.iter().any(|v| !v.is_finite());
    if any_missing {
        title_area.draw(&Text::new(
            "■ grey: no operating point found",
            (MAP_SIZE.0 as i32 - 330, 14),
            (FAMILY, 16).into_font().color(&MISSING),
        ))?;
    }

    let norm = CenteredNorm::from_data(&d.max_real);
    let (lo, hi) = match norm {
        Some(nm) => padded(nm.lo, nm.hi, 0.0),
        None => (-1.0, 1.0),
    };
    let nm = norm.unwrap_or(CenteredNorm { lo: -1.0, hi: 1.0 });
    let real = Heat {
        title: "max Re λ (1/s)   — stability boundary Re λ = 0".into(),
        bar_title: "1/s".into(),
        values: &d.max_real,
        color: Box::new(move |v| Some(diverging_color(nm.t(v)))),
        bar: (lo, hi),
        bar_color: Box::new(move |v| diverging_color(nm.t(v))),
        note: None,
        marks: None,
    };
    draw_heat_panel(&left, d, &real, &boundary)?;

    let unstable_f: Vec<f64> = d
        .max_real
        .iter()
        .zip(&d.freq_hz)
        .filter(|(r, f)| r.is_finite() && **r > 0.0 && f.is_finite())
        .map(|(_, f)| *f)
        .collect();
    let frange = finite_range(&unstable_f);
    let (flo, fhi) = match frange {
        Some((a, b)) => padded(a, b, 0.0),
        None => (0.0, 1.0),
    };
    let scale = move |f: f64| sequential_color(((f - flo) / (fhi - flo)).clamp(0.0, 1.0));
    let freq = Heat {
        title: "unstable mode frequency (Hz), blank where stable".into(),
        bar_title: "Hz".into(),
        values: &d.freq_hz,
        // Stable points are masked to NaN below (`masked`), so every finite value is coloured.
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
    let masked: Vec<f64> = d
        .max_real
        .iter()
        .zip(&d.freq_hz)
        .map(|(r, f)| {
            if r.is_finite() && *r > 0.0 {
                *f
            } else {
                f64::NAN
            }
        })
        .collect();
    let freq = Heat {
        values: &masked,
        ..freq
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
    boundary: &[crate::contour::Segment],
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
        .build_cartesian_2d(x0..x1, y0..y1)?;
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

fn draw_color_bar<DB: DrawingBackend>(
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
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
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

// ---------------------------------------------------------------------------------------------
// (b) Root locus
// ---------------------------------------------------------------------------------------------

/// Eigenvalues along a one-parameter sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RootLocus {
    pub title: String,
    pub param: Axis,
    /// Swept parameter values.
    pub values: Vec<f64>,
    /// For each value, every eigenvalue as `(re (1/s), freq (Hz) = |im|/2π)`.
    pub eigenvalues: Vec<Vec<(f64, f64)>>,
    /// Only modes up to this frequency are drawn (Hz); `None` = all.
    pub max_freq_hz: Option<f64>,
}

/// Size of the root-locus figure (px).
pub const LOCUS_SIZE: (u32, u32) = (1100, 900);

/// Draw the root locus: top panel frequency (Hz), bottom panel real part (1/s) of every mode vs
/// the swept parameter; unstable points (Re λ > 0) red, stable blue, dashed line at Re λ = 0.
pub fn root_locus(path: &Path, d: &RootLocus) -> Result<(), PlotError> {
    if d.values.is_empty() {
        return Err(perr(path, "the sweep has no points"));
    }
    if d.eigenvalues.len() != d.values.len() {
        return Err(perr(
            path,
            format!(
                "{} eigenvalue sets for {} parameter values",
                d.eigenvalues.len(),
                d.values.len()
            ),
        ));
    }
    check_finite(path, "values", &d.values)?;
    render!(path, LOCUS_SIZE, |root: &DrawingArea<_, Shift>| draw_locus(
        root, d
    ))
}

fn draw_locus<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RootLocus) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let fmax = d.max_freq_hz.unwrap_or(f64::INFINITY);
    let pts: Vec<(f64, f64, f64)> = d
        .values
        .iter()
        .zip(&d.eigenvalues)
        .flat_map(|(&p, ev)| ev.iter().map(move |&(re, f)| (p, re, f)))
        .filter(|&(_, re, f)| re.is_finite() && f.is_finite() && f <= fmax)
        .collect();
    let (p0, p1) = padded(
        finite_range(&d.values).map_or(0.0, |r| r.0),
        finite_range(&d.values).map_or(1.0, |r| r.1),
        0.02,
    );
    let fs: Vec<f64> = pts.iter().map(|p| p.2).collect();
    let (f0, f1) = finite_range(&fs).unwrap_or((0.0, 1.0));
    let (f0, f1) = padded(f0.min(0.0), f1, 0.04);
    // The real-part axis spans the oscillatory modes (and anything unstable); heavily damped
    // real eigenvalues far below would flatten the interesting part and are left out (counted
    // in a note).
    let osc: Vec<f64> = pts
        .iter()
        .filter(|p| p.2 > 0.0 || p.1 > 0.0)
        .map(|p| p.1)
        .collect();
    let all: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let (r0, r1) = finite_range(&osc)
        .or_else(|| finite_range(&all))
        .unwrap_or((-1.0, 1.0));
    let (r0, r1) = padded(r0.min(0.0), r1.max(0.0), 0.05);
    let hidden = pts.iter().filter(|p| p.1 < r0).count();

    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let (w, _) = title_area.dim_in_pixel();
    title_area.draw(&Text::new(
        "● unstable (Re λ > 0)",
        (w as i32 - 420, 14),
        (FAMILY, 15).into_font().color(&RED),
    ))?;
    title_area.draw(&Text::new(
        "● stable",
        (w as i32 - 220, 14),
        (FAMILY, 15).into_font().color(&BLUE),
    ))?;
    let panels = body.split_evenly((2, 1));
    let color = |re: f64| if re > 0.0 { RED } else { BLUE };

    let mut top = ChartBuilder::on(&panels[0])
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(p0..p1, f0..f1)?;
    top.configure_mesh()
        .x_desc(d.param.label())
        .y_desc("frequency (Hz)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    top.draw_series(
        pts.iter()
            .map(|&(p, re, f)| Circle::new((p, f), 3, color(re).filled())),
    )?;

    let mut bot = ChartBuilder::on(&panels[1])
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(p0..p1, r0..r1)?;
    bot.configure_mesh()
        .x_desc(d.param.label())
        .y_desc("Re λ (1/s)")
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    bot.draw_series(DashedLineSeries::new(
        [(p0, 0.0), (p1, 0.0)],
        8,
        5,
        BLACK.stroke_width(1),
    ))?;
    bot.draw_series(
        pts.iter()
            .filter(|p| p.1 >= r0)
            .map(|&(p, re, _)| Circle::new((p, re), 3, color(re).filled())),
    )?;
    if hidden > 0 {
        panels[1].draw(&Text::new(
            format!("{hidden} points of non-oscillatory modes below Re λ = {r0:.1} 1/s not shown"),
            (90, 0),
            (FAMILY, 13).into_font(),
        ))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (c) Mode shape
// ---------------------------------------------------------------------------------------------

/// One mode shape: amplitude and phase of each DOF's component of the eigenvector.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    pub title: String,
    /// DOF names (with units if wanted, e.g. `x_s (in)`).
    pub dofs: Vec<String>,
    /// Normalized amplitude per DOF, largest = 1 (see [`normalize_mode`]).
    pub amplitude: Vec<f64>,
    /// Phase per DOF relative to the largest component (degrees, −180..180).
    pub phase_deg: Vec<f64>,
}

/// Normalize a complex mode vector `(re[i], im[i])`: amplitudes relative to the largest
/// component, phases (degrees, in (−180, 180]) relative to that component's phase.
/// Returns `None` if the vector is empty, has a non-finite entry or is all zero.
pub fn normalize_mode(re: &[f64], im: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    if re.is_empty() || re.len() != im.len() || re.iter().chain(im).any(|v| !v.is_finite()) {
        return None;
    }
    let mags: Vec<f64> = re.iter().zip(im).map(|(a, b)| a.hypot(*b)).collect();
    let (kmax, &mmax) = mags.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if mmax == 0.0 {
        return None;
    }
    let ref_phase = im[kmax].atan2(re[kmax]);
    let amp = mags.iter().map(|m| m / mmax).collect();
    let phase = re
        .iter()
        .zip(im)
        .map(|(a, b)| {
            let mut p = (b.atan2(*a) - ref_phase).to_degrees();
            while p <= -180.0 {
                p += 360.0;
            }
            while p > 180.0 {
                p -= 360.0;
            }
            p
        })
        .collect();
    Some((amp, phase))
}

/// Size of the mode-shape figure (px).
pub const MODE_SIZE: (u32, u32) = (1000, 760);

/// Bar charts of normalized amplitude (top) and phase in degrees (bottom) per DOF.
pub fn mode_shape(path: &Path, d: &ModeShape) -> Result<(), PlotError> {
    let n = d.dofs.len();
    if n == 0 {
        return Err(perr(path, "the mode has no DOFs"));
    }
    if d.amplitude.len() != n || d.phase_deg.len() != n {
        return Err(perr(
            path,
            format!(
                "{} DOF names but {} amplitudes and {} phases",
                n,
                d.amplitude.len(),
                d.phase_deg.len()
            ),
        ));
    }
    check_finite(path, "amplitude", &d.amplitude)?;
    check_finite(path, "phase_deg", &d.phase_deg)?;
    render!(path, MODE_SIZE, |root: &DrawingArea<_, Shift>| draw_mode(
        root, d
    ))
}

fn draw_mode<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &ModeShape) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let n = d.dofs.len();
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let panels = body.split_evenly((2, 1));
    let amax = d.amplitude.iter().fold(1.0f64, |a, &b| a.max(b.abs()));
    let label = |x: &f64| -> String {
        let r = x.round();
        if (x - r).abs() < 1e-6 && r >= 0.0 && (r as usize) < n {
            d.dofs[r as usize].clone()
        } else {
            String::new()
        }
    };
    for (k, panel) in panels.iter().enumerate() {
        let (values, y_range, desc) = if k == 0 {
            (&d.amplitude, 0.0..amax * 1.12, "normalized amplitude")
        } else {
            (&d.phase_deg, -200.0..200.0, "phase (deg)")
        };
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), y_range)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n + 1)
            .x_label_formatter(&label)
            .y_desc(desc)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()?;
        let color = if k == 0 {
            RGBColor(33, 102, 172)
        } else {
            RGBColor(214, 96, 77)
        };
        chart.draw_series(values.iter().enumerate().map(|(i, &v)| {
            let x = i as f64;
            Rectangle::new([(x - 0.35, 0.0), (x + 0.35, v)], color.filled())
        }))?;
        chart.draw_series(values.iter().enumerate().map(|(i, &v)| {
            let text = if k == 0 {
                format!("{v:.2}")
            } else {
                format!("{v:.0}°")
            };
            let y = if v >= 0.0 { v } else { 0.0 };
            Text::new(
                text,
                (i as f64 - 0.3, y + if k == 0 { 0.07 * amax } else { 25.0 }),
                (FAMILY, 13).into_font(),
            )
        }))?;
        if k == 1 {
            chart.draw_series(LineSeries::new(
                [(-0.5, 0.0), (n as f64 - 0.5, 0.0)],
                BLACK.stroke_width(1),
            ))?;
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (d) Time history and spectrum
// ---------------------------------------------------------------------------------------------

/// One signal of a time history.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
}

/// Signals sampled at common times `t` (s).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistory {
    pub title: String,
    pub t: Vec<f64>,
    pub series: Vec<Series>,
}

/// Width of the time-history figure and the height of each of its panels (px).
pub const HISTORY_WIDTH: u32 = 1200;
pub const HISTORY_PANEL_HEIGHT: u32 = 230;

/// Pixel size of a time-history figure with `n` series.
pub fn history_size(n: usize) -> (u32, u32) {
    (HISTORY_WIDTH, 40 + HISTORY_PANEL_HEIGHT * n.max(1) as u32)
}

/// Min/max decimation for drawing: splits the samples into `buckets` consecutive runs and keeps
/// each run's minimum and maximum (in time order), so oscillation envelopes survive while a
/// 10⁶-sample signal becomes ≈ 2·`buckets` points. Short signals are returned unchanged.
pub fn decimate_minmax(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if buckets == 0 || n <= 2 * buckets {
        return t.iter().zip(y).map(|(a, b)| (*a, *b)).take(n).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, c) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[a], y[a]));
        if c != a {
            out.push((t[c], y[c]));
        }
    }
    out
}

/// One panel per series, common time axis (s).
pub fn time_history(path: &Path, d: &TimeHistory) -> Result<(), PlotError> {
    if d.t.len() < 2 {
        return Err(perr(path, "a time history needs at least 2 samples"));
    }
    if d.series.is_empty() {
        return Err(perr(path, "no series to plot"));
    }
    check_finite(path, "t", &d.t)?;
    for s in &d.series {
        if s.values.len() != d.t.len() {
            return Err(perr(
                path,
                format!(
                    "series `{}` has {} samples, t has {}",
                    s.name,
                    s.values.len(),
                    d.t.len()
                ),
            ));
        }
        check_finite(path, &s.name, &s.values)?;
    }
    render!(path, history_size(d.series.len()), |root: &DrawingArea<
        _,
        Shift,
    >| {
        draw_history(root, d)
    })
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn draw_history<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &TimeHistory) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (title_area, body) = root.split_vertically(40);
    title_area.draw(&Text::new(
        d.title.clone(),
        (20, 10),
        (FAMILY, 22).into_font(),
    ))?;
    let panels = body.split_evenly((d.series.len(), 1));
    let (t0, t1) = finite_range(&d.t).unwrap_or((0.0, 1.0));
    let (t0, t1) = if t1 > t0 {
        (t0, t1)
    } else {
        padded(t0, t1, 0.0)
    };
    for (k, (s, panel)) in d.series.iter().zip(panels.iter()).enumerate() {
        let (y0, y1) = finite_range(&s.values).unwrap_or((-1.0, 1.0));
        let (y0, y1) = padded(y0, y1, 0.06);
        let mut chart = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(85)
            .build_cartesian_2d(t0..t1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(Axis::new(s.name.clone(), s.unit.clone()).label())
            .label_style((FAMILY, 13))
            .axis_desc_style((FAMILY, 15))
            .draw()?;
        let pts = decimate_minmax(&d.t, &s.values, HISTORY_WIDTH as usize);
        chart.draw_series(LineSeries::new(
            pts,
            PALETTE[k % PALETTE.len()].stroke_width(1),
        ))?;
    }
    Ok(())
}

/// An amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub title: String,
    pub freq_hz: Vec<f64>,
    pub amplitude: Vec<f64>,
    /// Quantity and unit of the amplitude axis, e.g. `F_rod amplitude (lb)`.
    pub amplitude_label: String,
    /// Frequency to mark as the dominant peak (Hz); `None` = the largest amplitude above 0 Hz.
    pub peak_hz: Option<f64>,
}

/// Size of the spectrum figure (px).
pub const SPECTRUM_SIZE: (u32, u32) = (1100, 560);

/// Index of the largest amplitude at a frequency > 0 (the DC bin is not a vibration), or `None`.
pub fn dominant_peak(freq_hz: &[f64], amplitude: &[f64]) -> Option<usize> {
    freq_hz
        .iter()
        .zip(amplitude)
        .enumerate()
        .filter(|(_, (f, a))| **f > 0.0 && a.is_finite())
        .max_by(|a, b| (a.1).1.total_cmp((b.1).1))
        .map(|(i, _)| i)
}

/// Spectrum line plot with the dominant peak marked and labelled with its frequency.
pub fn spectrum(path: &Path, d: &Spectrum) -> Result<(), PlotError> {
    if d.freq_hz.len() < 2 {
        return Err(perr(path, "a spectrum needs at least 2 frequency bins"));
    }
    if d.amplitude.len() != d.freq_hz.len() {
        return Err(perr(
            path,
            format!(
                "{} amplitudes for {} frequencies",
                d.amplitude.len(),
                d.freq_hz.len()
            ),
        ));
    }
    check_finite(path, "freq_hz", &d.freq_hz)?;
    check_finite(path, "amplitude", &d.amplitude)?;
    render!(path, SPECTRUM_SIZE, |root: &DrawingArea<_, Shift>| {
        draw_spectrum(root, d)
    })
}

fn draw_spectrum<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &Spectrum) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (f0, f1) = finite_range(&d.freq_hz).unwrap_or((0.0, 1.0));
    let (f0, f1) = if f1 > f0 {
        (f0, f1)
    } else {
        padded(f0, f1, 0.0)
    };
    // Scale to the vibration content: the DC bin (mean value) is not part of it.
    let ac: Vec<f64> = d
        .freq_hz
        .iter()
        .zip(&d.amplitude)
        .filter(|(f, _)| **f > 0.0)
        .map(|(_, a)| *a)
        .collect();
    let (_, a1) = finite_range(&ac).unwrap_or((0.0, 1.0));
    let a1 = if a1 > 0.0 { a1 * 1.15 } else { 1.0 };
    let mut chart = ChartBuilder::on(root)
        .caption(d.title.clone(), (FAMILY, 22))
        .margin(14)
        .x_label_area_size(45)
        .y_label_area_size(85)
        .build_cartesian_2d(f0..f1, 0.0..a1)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc(d.amplitude_label.clone())
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 16))
        .draw()?;
    let pts: Vec<(f64, f64)> = decimate_minmax(&d.freq_hz, &d.amplitude, SPECTRUM_SIZE.0 as usize)
        .into_iter()
        .map(|(f, a)| (f, a.min(a1)))
        .collect();
    chart.draw_series(LineSeries::new(pts, PALETTE[0].stroke_width(1)))?;
    let peak = match d.peak_hz {
        Some(fp) if fp.is_finite() => d
            .freq_hz
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - fp).abs().total_cmp(&(b.1 - fp).abs()))
            .map(|(i, _)| (fp, d.amplitude[i])),
        _ => dominant_peak(&d.freq_hz, &d.amplitude).map(|i| (d.freq_hz[i], d.amplitude[i])),
    };
    if let Some((fp, ap)) = peak {
        chart.draw_series(std::iter::once(Circle::new(
            (fp, ap),
            6,
            RED.stroke_width(2),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("dominant {fp:.1} Hz"),
            (fp + 0.01 * (f1 - f0), ap + 0.04 * a1),
            (FAMILY, 16).into_font().color(&RED),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("squeal-plot-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Width and height from a PNG's IHDR chunk.
    fn png_size(path: &Path) -> (u32, u32) {
        let b = std::fs::read(path).unwrap();
        assert_eq!(
            &b[..8],
            b"\x89PNG\r\n\x1a\n",
            "not a PNG: {}",
            path.display()
        );
        assert_eq!(&b[12..16], b"IHDR");
        let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        (be(16), be(20))
    }

    fn svg_size(path: &Path) -> (u32, u32) {
        let s = std::fs::read_to_string(path).unwrap();
        let head = &s[s.find("<svg").expect("svg root")..];
        let attr = |name: &str| -> u32 {
            let k = head.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
            head[k..head[k..].find('"').unwrap() + k].parse().unwrap()
        };
        (attr("width"), attr("height"))
    }

    fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect()
    }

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
        StabilityMap {
            title: "single_wheel: stability map".into(),
            x: Axis::new("P_net", "psi"),
            y: Axis::new("mu_brk", "-"),
            xs,
            ys,
            max_real,
            freq_hz: freq,
            family: Vec::new(),
        }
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
        let e = spectrum(
            &d.join("s.svg"),
            &Spectrum {
                title: "x".into(),
                freq_hz: vec![0.0, 1.0],
                amplitude: vec![1.0, f64::NAN],
                amplitude_label: "a".into(),
                peak_hz: None,
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("amplitude[1] is not finite"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn root_locus_png_and_svg() {
        let d = dir("locus");
        let values = linspace(100.0, 3000.0, 40);
        let eigenvalues = values
            .iter()
            .map(|&p| {
                vec![
                    (-5.0 + p / 200.0, 170.0 + p / 20.0),
                    (-30.0, 420.0 - p / 50.0),
                    (-800.0, 0.0),
                ]
            })
            .collect();
        let r = RootLocus {
            title: "root locus".into(),
            param: Axis::new("P_net", "psi"),
            values,
            eigenvalues,
            max_freq_hz: Some(1000.0),
        };
        root_locus(&d.join("l.png"), &r).unwrap();
        root_locus(&d.join("l.svg"), &r).unwrap();
        assert_eq!(png_size(&d.join("l.png")), LOCUS_SIZE);
        assert_eq!(svg_size(&d.join("l.svg")), LOCUS_SIZE);
        let bad = RootLocus {
            eigenvalues: vec![],
            ..r
        };
        assert!(root_locus(&d.join("b.png"), &bad).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn mode_shape_png_and_svg_and_normalization() {
        let (amp, phase) = normalize_mode(&[0.0, 2.0, -1.0], &[1.0, 0.0, 0.0]).unwrap();
        assert_eq!(amp, vec![0.5, 1.0, 0.5]);
        assert!((phase[0] - 90.0).abs() < 1e-12 && phase[1] == 0.0 && phase[2] == 180.0);
        assert!(normalize_mode(&[0.0], &[0.0]).is_none());
        assert!(normalize_mode(&[1.0], &[f64::NAN]).is_none());
        let d = dir("mode");
        let dofs: Vec<String> = [
            "x_s", "phi_s", "theta_s", "x_r", "phi_r", "y_axle", "phi_axle", "y_lug", "omega_w",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let m = ModeShape {
            title: "mode 1: 183.2 Hz, ζ = -0.012".into(),
            amplitude: (0..9).map(|i| 1.0 / (1.0 + i as f64)).collect(),
            phase_deg: (0..9).map(|i| -160.0 + 40.0 * i as f64).collect(),
            dofs,
        };
        mode_shape(&d.join("m.png"), &m).unwrap();
        mode_shape(&d.join("m.svg"), &m).unwrap();
        assert_eq!(png_size(&d.join("m.png")), MODE_SIZE);
        assert_eq!(svg_size(&d.join("m.svg")), MODE_SIZE);
        assert!(std::fs::read_to_string(d.join("m.svg"))
            .unwrap()
            .contains("theta_s"));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn time_history_and_spectrum_png_and_svg() {
        let d = dir("hist");
        let n = 20_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-4).collect();
        let s1: Vec<f64> = t
            .iter()
            .map(|&t| (t * 3.0).exp() * (2.0 * std::f64::consts::PI * 180.0 * t).sin())
            .collect();
        let s2: Vec<f64> = t
            .iter()
            .map(|&t| 1000.0 + 50.0 * (2.0 * std::f64::consts::PI * 180.0 * t).cos())
            .collect();
        let h = TimeHistory {
            title: "time history".into(),
            t: t.clone(),
            series: vec![
                Series {
                    name: "x_s".into(),
                    unit: "in".into(),
                    values: s1,
                },
                Series {
                    name: "F_rod".into(),
                    unit: "lb".into(),
                    values: s2,
                },
            ],
        };
        time_history(&d.join("h.png"), &h).unwrap();
        time_history(&d.join("h.svg"), &h).unwrap();
        assert_eq!(png_size(&d.join("h.png")), history_size(2));
        assert_eq!(svg_size(&d.join("h.svg")), history_size(2));
        // decimation keeps the SVG small
        assert!(std::fs::metadata(d.join("h.svg")).unwrap().len() < 400_000);

        let freq: Vec<f64> = (0..500).map(|i| i as f64).collect();
        let amplitude: Vec<f64> = freq
            .iter()
            .map(|&f| 5.0 / (1.0 + (f - 183.0).powi(2) / 20.0) + if f == 0.0 { 50.0 } else { 0.0 })
            .collect();
        assert_eq!(dominant_peak(&freq, &amplitude), Some(183));
        let s = Spectrum {
            title: "spectrum of F_rod".into(),
            freq_hz: freq,
            amplitude,
            amplitude_label: "F_rod amplitude (lb)".into(),
            peak_hz: None,
        };
        spectrum(&d.join("s.png"), &s).unwrap();
        spectrum(&d.join("s.svg"), &s).unwrap();
        assert_eq!(png_size(&d.join("s.png")), SPECTRUM_SIZE);
        assert_eq!(svg_size(&d.join("s.svg")), SPECTRUM_SIZE);
        assert!(std::fs::read_to_string(d.join("s.svg"))
            .unwrap()
            .contains("dominant 183.0 Hz"));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn decimation_keeps_extremes_and_order() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| (t * 0.37).sin() * (1.0 + t / 1000.0))
            .collect();
        let d = decimate_minmax(&t, &y, 100);
        assert!(d.len() <= 200 && d.len() >= 100);
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        let ymax = y.iter().cloned().fold(f64::MIN, f64::max);
        let ymin = y.iter().cloned().fold(f64::MAX, f64::min);
        assert!(d.iter().any(|p| p.1 == ymax) && d.iter().any(|p| p.1 == ymin));
        assert_eq!(decimate_minmax(&t[..10], &y[..10], 100).len(), 10);
    }

    #[test]
    fn centered_norm_puts_zero_at_white() {
        let n = CenteredNorm::from_data(&[-50.0, 5.0, f64::NAN]).unwrap();
        assert_eq!(n.t(0.0), 0.0);
        assert_eq!(n.t(-50.0), -1.0);
        assert_eq!(n.t(5.0), 1.0);
        assert_eq!(n.t(2.5), 0.5);
        assert_eq!(diverging_color(0.0), RGBColor(247, 247, 247));
        let blue = diverging_color(-1.0);
        let red = diverging_color(1.0);
        assert!(blue.2 > blue.0 && red.0 > red.2);
        let all_pos = CenteredNorm::from_data(&[1.0, 2.0]).unwrap();
        assert_eq!(all_pos.lo, 0.0);
        assert!(CenteredNorm::from_data(&[f64::NAN]).is_none());
    }
}
