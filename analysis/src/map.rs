//! Stability maps over two parameters (paper Fig. 4): at every grid point the primary operating
//! point by continuation ([`crate::grid_continuation`]), its eigenvalues, and the further operating
//! points the point counts ([`Count`]).
//!
//! The first column is computed first, by continuation along `y` (the full search only at its
//! first point and where continuation fails); then the rows run in parallel on the current rayon
//! pool (install a pool to bound the threads), each by continuation along `x` from its
//! first-column point. The result is deterministic: every point depends only on its row's and
//! column's predecessors, never on the thread schedule. Points are stored row-major,
//! `k = iy · nx + ix`.

use rayon::prelude::*;
use serde::Serialize;
use squeal_runtime::Model;

use crate::axis::Axis;
use crate::error::{Ref, Result};
use crate::grid_continuation::{Count, Worker};
use crate::grid_point::{GridPoint, GridSummary};
use crate::msg;
use crate::params::set_param;
use crate::progress::{advance, Progress};
use crate::ser::number_text;

/// How a map point is computed (recorded with a map's results).
pub const MAP_METHOD: &str = "primary operating point (compressive, smallest tilt, smallest first-order deviation) by Newton continuation with a secant predictor, along y for the first column and from it along x for every row, full multi-start + deflation search at the first point and where continuation fails; max_real/freq_hz of the primary point; n_operating_points = primary + roots seeded by a scan of the first-order rates at the primary's q";

/// A finished map: the axes and the grid points, row-major (`k = iy · nx + ix`, x fastest).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Map {
    pub x: Axis,
    pub y: Axis,
    pub points: Vec<GridPoint>,
}

impl Map {
    /// The summary of every grid point, row-major.
    pub fn summaries(&self) -> Vec<GridSummary> {
        self.points.iter().map(GridPoint::summary).collect()
    }

    /// (grid points, with an operating point, unstable).
    pub fn counts(&self) -> (usize, usize, usize) {
        let s = self.summaries();
        (
            s.len(),
            s.iter().filter(|s| s.n_operating_points > 0).count(),
            s.iter().filter(|s| s.unstable).count(),
        )
    }

    /// Grid points whose stability cannot be decided ([`GridSummary::undetermined`]).
    pub fn n_undetermined(&self) -> usize {
        self.points
            .iter()
            .filter(|p| p.summary().undetermined)
            .count()
    }

    /// The grid points whose analysis failed: `(x, y, reason)`, row-major.
    pub fn failures(&self) -> Vec<(f64, f64, &str)> {
        let nx = self.x.values.len();
        self.points
            .iter()
            .enumerate()
            .filter_map(|(k, p)| {
                let why = p.failed.as_deref()?;
                Some((self.x.values[k % nx], self.y.values[k / nx], why))
            })
            .collect()
    }
}

/// Check two map axes for parameter set `P`: known parameters, a bounded grid, no parameter
/// set by both ([`crate::axis::check_pair`]).
pub fn check_axes<P: squeal_runtime::ParamSet>(x: &Axis, y: &Axis) -> Result<()> {
    crate::axis::check_pair::<P>(x, y)
}

/// Stability map of model `M` over `x × y` on top of `base` (see the module docs).
pub fn map<M: Model>(
    base: &M::Params,
    x: &Axis,
    y: &Axis,
    count: Count,
    progress: &dyn Progress,
) -> Result<Map> {
    check_axes::<M::Params>(x, y)?;
    let (xs, ys) = (&x.values, &y.values);
    let (nx, ny) = (xs.len(), ys.len());
    progress.begin("map", (nx * ny) as u64);
    let point = |w: &mut Worker<M>, ix: usize, iy: usize, continuing: bool| {
        let mut p = base.clone();
        set_param(&mut p, &x.name, xs[ix], msg![Ref::X])?;
        set_param(&mut p, &y.name, ys[iy], msg![Ref::Y])?;
        w.point(p, continuing, count).map_err(|e| {
            e.context(format!(
                "grid point {}={}, {}={}",
                x.name,
                number_text(xs[ix]),
                y.name,
                number_text(ys[iy])
            ))
        })
    };
    // The first column, in order, continuing along y; each primary state seeds its row.
    let mut w = Worker::<M>::default();
    let mut first: Vec<(GridPoint, Option<Vec<f64>>)> = Vec::with_capacity(ny);
    for iy in 0..ny {
        let g = point(&mut w, 0, iy, iy > 0)?;
        let seed = w
            .last_state()
            .filter(|_| !g.points.is_empty())
            .map(<[f64]>::to_vec);
        first.push((g, seed));
    }
    let rows: Vec<Result<Vec<GridPoint>>> = (0..ny)
        .into_par_iter()
        .map_init(Worker::<M>::default, |w, iy| {
            let mut row = Vec::with_capacity(nx);
            let (g, seed) = &first[iy];
            w.seed(seed.as_deref());
            row.push(g.clone());
            advance(progress, 1)?;
            for ix in 1..nx {
                row.push(point(w, ix, iy, true)?);
                advance(progress, 1)?;
            }
            Ok(row)
        })
        .collect();
    let mut points = Vec::with_capacity(nx * ny);
    for r in rows {
        points.extend(r?);
    }
    Ok(Map {
        x: x.clone(),
        y: y.clone(),
        points,
    })
}
