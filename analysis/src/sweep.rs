//! One-parameter sweeps (root loci): at every value the operating points (the full search where
//! continuation from the previous value is not accepted, [`crate::grid_continuation`]), each
//! with its eigenvalues; a value whose analysis fails is marked failed with the reason.

use serde::Serialize;
use squeal_runtime::Model;

use crate::axis::Axis;
use crate::error::{Ref, Result};
use crate::grid_continuation::{Count, Worker};
use crate::grid_point::GridPoint;
use crate::msg;
use crate::params::set_param;
use crate::progress::{advance, Progress};

/// A finished sweep: one [`GridPoint`] per value of `param`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    pub param: Axis,
    pub points: Vec<GridPoint>,
}

impl Sweep {
    /// (values, with an operating point, unstable).
    pub fn counts(&self) -> (usize, usize, usize) {
        let found = self.points.iter().filter(|p| !p.points.is_empty()).count();
        let unstable = self.points.iter().filter(|p| p.summary().unstable).count();
        (self.points.len(), found, unstable)
    }

    /// Values whose stability cannot be decided ([`crate::GridSummary::undetermined`]).
    pub fn n_undetermined(&self) -> usize {
        self.points
            .iter()
            .filter(|p| p.summary().undetermined)
            .count()
    }

    /// The values whose analysis failed: `(value, reason)`, in order.
    pub fn failures(&self) -> Vec<(f64, &str)> {
        self.param
            .values
            .iter()
            .zip(&self.points)
            .filter_map(|(v, p)| Some((*v, p.failed.as_deref()?)))
            .collect()
    }
}

/// Sweep of model `M` over `param` on top of `base`, in order, with continuation.
pub fn sweep<M: Model>(base: &M::Params, param: &Axis, progress: &dyn Progress) -> Result<Sweep> {
    param.check::<M::Params>(Ref::Param)?;
    progress.begin("sweep", param.len() as u64);
    let mut w = Worker::<M>::default();
    let mut points = Vec::with_capacity(param.len());
    for (i, v) in param.values.iter().enumerate() {
        let mut p = base.clone();
        set_param(&mut p, &param.name, *v, msg![Ref::Param])?;
        let g = w
            .point(p, i > 0, Count::Full)
            .map_err(|e| e.context(format!("{}={v}", param.name)))?;
        points.push(g);
        advance(progress, 1)?;
    }
    Ok(Sweep {
        param: param.clone(),
        points,
    })
}
