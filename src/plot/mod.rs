//! Plots: PNG and SVG, chosen by the file extension (`.png` / `.svg`).
//!
//! All functions take plain data (vectors, names, units) and return a [`PlotError`] naming the
//! file on failure (bad input lengths, empty data, unwritable path). Text is rendered with the
//! DejaVu Sans font embedded in the binary (`assets/DejaVuSans.ttf`, see
//! `assets/DejaVuSans-LICENSE.txt`), so no system font libraries are needed.
//!
//! One module per figure:
//!
//! * [`stability_map`] — paper Fig. 4: max Re λ over a 2-D parameter grid with the boundary of
//!   the stability verdict, and the unstable mode's frequency (blank where not unstable);
//! * [`root_locus`] — frequency (Hz) and real part (1/s) of every eigenvalue vs a swept parameter;
//! * [`mode_shape`] — normalized amplitude and phase per DOF of one mode;
//! * [`time_history`] — several signals vs time, one panel each;
//! * [`spectrum`] — amplitude spectrum with the dominant peak marked;
//! * [`ensemble`] — summaries of an ensemble of time histories against its parameter;
//! * [`branch`] — a branch of operating points against its parameter, stability and special
//!   points;
//! * [`boundary`] — the traced stability boundary, by onset and by frequency;
//! * [`cycle_diagram`] — a limit-cycle branch: amplitude and frequency against its parameter.
//! * [`histogram`] — the unstable frequencies of a Monte Carlo study per mode family (the
//!   picture of the paper's Fig. 2);
//! * [`sensitivity`] — the strongest levers of a mode (change of Re λ per +1 % of each
//!   parameter).
//!
//! This module holds what they share: the one embedded font, the backend choice by extension,
//! errors, axis labels, colour scales, ranges and decimation. Every axis range goes through
//! [`axis_range`]: the plotting library's tick computation does not end on a range whose span
//! overflows (data of ±1e308), so such a figure is refused as [`Undrawable`] and left out.

use std::error::Error;
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::*;

pub mod boundary;
pub mod branch;
pub mod cycle_diagram;
pub mod ensemble;
pub mod histogram;
pub mod mode_shape;
pub mod root_locus;
pub mod sensitivity;
pub mod spectrum;
pub mod stability_map;
pub mod time_history;

/// The one font of every figure: DejaVu Sans, embedded in the binary.
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
/// The family name every figure draws its text in (the embedded font is registered for it).
pub(crate) const FAMILY: &str = "sans-serif";

/// A plot could not be drawn or written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError {
    pub path: PathBuf,
    pub message: String,
    /// The data span an axis no figure can draw ([`Undrawable`]): the figure is skipped with a
    /// warning rather than the command failing (its numbers are in the CSV and JSON files).
    pub undrawable: bool,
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

pub(crate) type DrawResult = Result<(), Box<dyn Error>>;

pub(crate) fn perr(path: &Path, message: impl Into<String>) -> PlotError {
    PlotError {
        path: path.to_path_buf(),
        message: message.into(),
        undrawable: false,
    }
}

/// An axis range a figure cannot draw: an end that is not finite, or a span wider than the
/// largest `f64` (values of ±1e308). The plotting library's tick computation does not end on
/// such a range, so every axis of every figure goes through [`axis_range`] first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Undrawable(pub String);

impl fmt::Display for Undrawable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Error for Undrawable {}

/// The axis `lo..hi` of a figure, named `what` in the error: both ends finite, `lo < hi`, and
/// the span `hi − lo` finite.
pub(crate) fn axis_range(what: &str, lo: f64, hi: f64) -> Result<Range<f64>, Undrawable> {
    if lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite() {
        return Ok(lo..hi);
    }
    let ends = if lo.is_finite() && hi.is_finite() {
        format!(
            " from {} to {}",
            crate::render::number(lo),
            crate::render::number(hi)
        )
    } else {
        String::new()
    };
    Err(Undrawable(format!(
        "its {what} axis{ends} spans more than the largest number ({}), which no figure can draw",
        crate::render::number(f64::MAX)
    )))
}

/// Register the embedded font for the families plotters asks for (once per process).
pub(crate) fn ensure_font() -> Result<(), String> {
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
        use plotters::prelude::{BitMapBackend, IntoDrawingArea, SVGBackend, WHITE};
        use $crate::plot::{ensure_font, perr, DrawResult};
        let path: &std::path::Path = $path;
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
        result.map_err(|e| {
            let mut pe = perr(path, e.to_string());
            pe.undrawable = e.downcast_ref::<$crate::plot::Undrawable>().is_some();
            pe
        })?;
        // plotters reports some write failures only on drop; make sure the file is there.
        match std::fs::metadata(path) {
            Ok(m) if m.len() > 0 => Ok(()),
            Ok(_) => Err(perr(path, "file was written empty")),
            Err(e) => Err(perr(path, format!("file was not written: {e}"))),
        }
    }};
}
pub(crate) use render;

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

/// Relative span below which a range is drawn as one value ([`padded`]): narrower than this
/// beside its magnitude, the ticks of an axis would not differ in their printed digits.
const MIN_RELATIVE_SPAN: f64 = 1e-9;

/// `lo..hi` widened by `frac` of its span on each side, so plotters gets a usable axis; a
/// degenerate or tiny range (span ≤ [`MIN_RELATIVE_SPAN`] of its magnitude) is centred on its
/// midpoint with ±10 % of its magnitude (±1 at 0). A range whose span overflows is returned as
/// it is, for [`axis_range`] to refuse.
pub(crate) fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let mag = lo.abs().max(hi.abs());
    if !(hi - lo).is_finite() {
        return (lo, hi);
    }
    if hi - lo > MIN_RELATIVE_SPAN * mag {
        let p = (hi - lo) * frac;
        (lo - p, hi + p)
    } else {
        let mid = lo / 2.0 + hi / 2.0;
        let p = if mag == 0.0 { 1.0 } else { mag * 0.1 };
        (mid - p, mid + p)
    }
}

/// Cell edges around grid values: midpoints between neighbours, half a spacing beyond the ends.
pub(crate) fn cell_edges(v: &[f64]) -> Vec<f64> {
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

pub(crate) fn ordered(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

pub(crate) fn check_finite(path: &Path, what: &str, v: &[f64]) -> Result<(), PlotError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(perr(path, format!("{what}[{i}] is not finite"))),
        None => Ok(()),
    }
}

/// Line colours of the figures, in order.
pub(crate) const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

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

#[cfg(test)]
pub(crate) mod test_util {
    //! File checks shared by the figures' tests.
    use std::path::{Path, PathBuf};

    pub fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("squeal-plot-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Width and height from a PNG's IHDR chunk.
    pub fn png_size(path: &Path) -> (u32, u32) {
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

    pub fn svg_size(path: &Path) -> (u32, u32) {
        let s = std::fs::read_to_string(path).unwrap();
        let head = &s[s.find("<svg").expect("svg root")..];
        let attr = |name: &str| -> u32 {
            let k = head.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
            head[k..head[k..].find('"').unwrap() + k].parse().unwrap()
        };
        (attr("width"), attr("height"))
    }

    /// `f()` on its own thread, failing the test if it has not returned within a generous time
    /// limit (a hang, not a slow run: every figure draws in well under a second). A watchdog,
    /// not a timing assertion: the figure's result is returned when it finishes in time.
    pub fn within_time_limit<T: Send + 'static>(
        what: &str,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> T {
        const LIMIT: std::time::Duration = std::time::Duration::from_secs(120);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(f());
        });
        match rx.recv_timeout(LIMIT) {
            Ok(v) => v,
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                panic!("{what}: did not finish within {LIMIT:?} (hangs)")
            }
            Err(e) => panic!("{what}: the drawing thread panicked ({e})"),
        }
    }

    pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
