//! Operating points (paper Eq. 35) of any compiled model and the one rule for the *primary*
//! operating point.
//!
//! # All operating points
//!
//! [`Engine::find_all`]: Newton with the exact Jacobian and a line search
//! ([`squeal_runtime::equilibrium`]) from a multi-start set — the nominal state
//! (`Model::initial_state`, e.g. free rolling Ω_w = v/R_r) and, for every first-order state
//! z_k, [`STARTS_PER_STATE`] values evenly spaced over [`START_RANGE`] × its nominal value —
//! combined with deflation of the roots already found. Only points in the *physical range*
//! ([`z_range`]) are kept: every first-order state between 0 and [`Z_RANGE_FACTOR`] × its
//! nominal value (for the wheel speed: slip S from −0.5 to 1, the wheel does not spin
//! backwards). Each point carries its residual, whether the contact is compressive over the
//! whole annulus (`Model::min_contact_compression ≥ 0`) and its eigenvalues. Two points are the
//! same root by [`squeal_runtime::equilibrium::same_root`]. Where there is none, the error says
//! why ([`crate::diagnosis`]).
//!
//! # The primary operating point
//!
//! [`primary_index`] (docs/conventions.md, "Operating points"): compressive contact everywhere
//! first; then the smallest tilt — the sum of |q_i| over the rotational DOFs, compared with a
//! relative tolerance of 1e-6 (for the single-wheel model the roots on the rising and falling
//! branches of μ_grd have identical q, so this ties and the next key decides); then the smallest
//! relative deviation of the first-order states from nominal (for the single-wheel model the
//! smallest slip |S|). Maps, sweeps, `modes` and time histories all use this rule; maps and
//! sweeps reach it by continuation from the neighbouring grid point where they can
//! ([`crate::grid_continuation`]).

use serde::Serialize;
use squeal_runtime::eigen::{EigenWorkspace, C64};
use squeal_runtime::equilibrium::{
    first_order_starts, same_root, EquilibriumError, EquilibriumSolver, NewtonOptions,
    OperatingPoint as Root, SearchOptions, SAME_ROOT_TOL,
};
use squeal_runtime::jacobian::{check_prepared, EvalError};
use squeal_runtime::{DofKind, Model, Regime};

use crate::error::{Error, Result};
use crate::ser::ser_f64;
use crate::stability::{pairs_once, Eigen};
use crate::state_names::named_state;

/// Multi-start range of each first-order state, as fractions of its nominal value.
pub const START_RANGE: (f64, f64) = (0.05, 1.05);
/// Starting values per first-order state in the full search.
pub const STARTS_PER_STATE: usize = 11;
/// Physical range of each first-order state: between 0 and this multiple of its nominal value.
pub const Z_RANGE_FACTOR: f64 = 1.5;

/// One steady-state operating point (Eq. 35) with its linearization's eigenvalues.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OperatingPoint {
    /// State values by name, in state order (`q`, `q̇` as `<name>_dot`, `z`).
    pub state: Vec<(String, f64)>,
    /// Relative residual of Eq. 35 at the solution.
    #[serde(serialize_with = "ser_f64")]
    pub residual: f64,
    /// Eigenvalues of the state matrix, one per conjugate pair, least stable first.
    pub eigenvalues: Vec<Eigen>,
    /// The model's named outputs at the point.
    pub outputs: Vec<(String, f64)>,
    /// Contact compressive over the whole annulus (or the model has no contact).
    pub compressive: bool,
    /// Smallest local compression `a − R_o|b|` over the contact patches (in); `None` without
    /// contacts.
    pub min_contact_compression: Option<f64>,
    /// The primary operating point ([`primary_index`]).
    pub primary: bool,
    /// The compression-only contact law is selected (`Model::compression_only`): where the
    /// contact is not compressive everywhere the point is in *partial* contact, its forces come
    /// from the part of the annulus in contact and its linearization moves that boundary with
    /// the state (docs/contact.md).
    pub compression_only: bool,
}

impl OperatingPoint {
    /// In partial contact: the compression-only law is selected and part of an annulus has
    /// separated at the point (docs/contact.md).
    pub fn partial_contact(&self) -> bool {
        self.compression_only && !self.compressive
    }
}

/// Operating-point search and linearization for one model and a changing parameter set.
/// Holds every buffer, so a map worker reuses one engine for all its points.
pub struct Engine<M: Model> {
    pub(crate) solver: EquilibriumSolver<M>,
    eig: EigenWorkspace,
    /// The state matrix of the last [`Engine::eigenvalues`] call (row-major).
    pub(crate) a: Vec<f64>,
    pub(crate) nominal: Vec<f64>,
    starts: Vec<Vec<f64>>,
    /// Scratch unknowns `[q, z]`, residual and full state of the map's rate scan
    /// ([`crate::grid_continuation`]).
    pub(crate) xs: Vec<f64>,
    pub(crate) rs: Vec<f64>,
    pub(crate) seed: Vec<f64>,
    search: SearchOptions,
    pub(crate) newton: NewtonOptions,
    /// The start sets and `search.z_range` belong to an older parameter set.
    stale: bool,
}

fn eval_err(e: impl std::fmt::Display) -> Error {
    Error::analysis(e.to_string())
}

/// An evaluation error of a parameter set: the parameters' fault (a mass that is not positive,
/// a parameter-only constant that overflows) is an input error naming them, anything else an
/// analysis failure.
fn param_err<M: Model>(e: EvalError) -> Error {
    match e {
        EvalError::BadMass { .. }
        | EvalError::MassNotDefinite { .. }
        | EvalError::NonFiniteConstant { .. } => Error::input(format!("{}: {e}", M::NAME)),
        EvalError::Length { .. } => Error::analysis(e.to_string()),
    }
}

/// The model's parameter-only constants at `p` (`Model::prepare`) are finite, else an input
/// error naming the constant and the parameters it comes from
/// ([`squeal_runtime::jacobian::check_prepared`]): where parameters combine beyond the 64-bit
/// range the analyses would otherwise blame what follows from it (an infinite orifice
/// coefficient reads as "the wheel skids").
pub fn check_constants<M: Model>(p: &M::Params) -> Result<()> {
    check_prepared::<M>(&M::prepare(p)).map_err(param_err::<M>)
}

impl<M: Model> Engine<M> {
    /// Engine for the parameter set `p` (already validated).
    pub fn new(p: M::Params) -> Result<Self> {
        let solver = EquilibriumSolver::<M>::from_params(p).map_err(param_err::<M>)?;
        let n = M::N_STATE;
        let mut e = Engine {
            solver,
            eig: EigenWorkspace::new(n),
            a: vec![0.0; n * n],
            nominal: vec![0.0; n],
            starts: Vec::new(),
            xs: vec![0.0; M::N2 + M::N1],
            rs: vec![0.0; M::N2 + M::N1],
            seed: vec![0.0; n],
            search: SearchOptions::default(),
            newton: NewtonOptions::default(),
            stale: true,
        };
        e.refresh();
        Ok(e)
    }

    /// Replace the parameter set, keeping the buffers.
    pub fn set_params(&mut self, p: M::Params) -> Result<()> {
        self.solver.set_params(p).map_err(param_err::<M>)?;
        self.refresh();
        Ok(())
    }

    /// The parameter set in use.
    pub fn params(&self) -> &M::Params {
        self.solver.ws.params()
    }

    /// New parameters: the nominal state now (cheap), the start sets on first use (the
    /// continuation hot path never needs them).
    fn refresh(&mut self) {
        M::initial_state(self.solver.ws.params(), &mut self.nominal);
        self.stale = true;
    }

    fn ensure_starts(&mut self) {
        if !self.stale {
            return;
        }
        self.stale = false;
        let n2 = M::N2;
        let ranges: Vec<(f64, f64)> = (0..M::N1)
            .map(|k| {
                let z0 = self.nominal[2 * n2 + k];
                (START_RANGE.0 * z0, START_RANGE.1 * z0)
            })
            .collect();
        self.starts = first_order_starts::<M>(&self.nominal, &ranges, STARTS_PER_STATE);
        self.search.z_range = Some(
            (0..M::N1)
                .map(|k| z_range(self.nominal[2 * n2 + k]))
                .collect(),
        );
    }

    /// The nominal state (`Model::initial_state`).
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// All operating points in the physical range (module docs);
    /// [`Error::NoOperatingPoint`] with the reason when there is none.
    pub fn find_all(&mut self) -> Result<Vec<Root>> {
        self.ensure_starts();
        match self.solver.find_all(&self.starts, &self.search) {
            // distinct roots already (`SearchOptions::dedup_tol` is `SAME_ROOT_TOL`)
            Ok(v) => {
                if v.is_empty() {
                    Err(self.no_point_error(None))
                } else {
                    Ok(v)
                }
            }
            Err(e @ EquilibriumError::NoConvergence { .. }) => Err(self.no_point_error(Some(e))),
            Err(e) => Err(eval_err(e)),
        }
    }

    fn no_point_error(&mut self, e: Option<EquilibriumError>) -> Error {
        let n2 = M::N2;
        let ranges: Vec<(f64, f64)> = (0..M::N1)
            .map(|k| z_range(self.nominal[2 * n2 + k]))
            .collect();
        let why = crate::diagnosis::no_operating_point::<M>(self.solver.ws.params(), &ranges);
        // what was tried, in brief (the full EquilibriumError would double the line's length)
        let detail = match e {
            // a run within the tolerance converged: its root was outside the physical range
            Some(EquilibriumError::NoConvergence {
                starts,
                iterations,
                best_residual,
                tol,
                ..
            }) if best_residual <= tol => format!(
                " ({starts} starts, {iterations} Newton iterations; every root they converged \
                 to lies outside the physical range of the first-order states)"
            ),
            Some(EquilibriumError::NoConvergence {
                starts,
                iterations,
                best_residual,
                tol,
                ..
            }) => format!(
                " ({starts} starts, {iterations} Newton iterations, best relative residual \
                 {best_residual:.2e}, tolerance {tol:e})"
            ),
            Some(e) => format!(" ({e})"),
            None => String::new(),
        };
        Error::NoOperatingPoint(format!("{}: no operating point: {why}{detail}", M::NAME).into())
    }

    /// The primary operating point by the full search ([`Self::find_all`], [`primary_index`]),
    /// and every point the search found. (From a neighbouring grid point's state:
    /// [`Self::primary`], [`crate::grid_continuation`].)
    pub fn primary_by_search(&mut self) -> Result<(Root, Vec<Root>)> {
        let all = self.find_all()?;
        let i = primary_index::<M>(&all, &self.nominal).expect("non-empty");
        Ok((all[i].clone(), all))
    }

    /// All eigenvalues of the state matrix (Eq. 39) at `state`, one per conjugate pair
    /// (im ≥ 0), least stable first. Leaves the state matrix in the engine.
    pub fn eigenvalues(&mut self, state: &[f64]) -> Result<Vec<Eigen>> {
        Ok(pairs_once(self.spectrum(state)?))
    }

    /// Build the state matrix (Eq. 39) at `state` into `self.a` and return all its
    /// eigenvalues (balanced Francis QR), the shared step of [`Self::eigenvalues`] and
    /// [`Self::max_real`].
    fn spectrum(&mut self, state: &[f64]) -> Result<&[C64]> {
        let n = M::N_STATE;
        // Reuses Newton's last Jacobian when `state` is the point it just converged to.
        self.solver
            .state_matrix(Regime::Linearized, state, &mut self.a)
            .map_err(eval_err)?;
        self.eig
            .eigenvalues(&self.a, n)
            .map_err(|e| Error::analysis(format!("{}: eigenvalues: {e}", M::NAME)))
    }

    /// The largest real part and the frequency of that eigenvalue at `state` without building
    /// the eigenvalue list (the map's hot path).
    pub fn max_real(&mut self, state: &[f64]) -> Result<(f64, f64)> {
        let best = self
            .spectrum(state)?
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)))
            .copied()
            .unwrap_or(C64::new(f64::NAN, f64::NAN));
        Ok((best.re, best.im.abs() / (2.0 * std::f64::consts::PI)))
    }

    /// Report form of a root: state by name, relative residual, eigenvalues, outputs,
    /// compressive flag. Leaves the state matrix at `p` in the engine.
    pub fn report(&mut self, p: &Root, primary: bool) -> Result<OperatingPoint> {
        let eigenvalues = self.eigenvalues(&p.state)?;
        Ok(OperatingPoint {
            state: named_state::<M>(&p.state),
            residual: p.residual_rel,
            eigenvalues,
            outputs: outputs::<M>(self.solver.ws.params(), &p.state),
            compressive: p.compressive,
            min_contact_compression: p.min_contact_compression,
            primary,
            compression_only: M::compression_only(self.solver.ws.params()),
        })
    }

    /// Every operating point (full search), the primary first, each with its root.
    pub fn all_points(&mut self) -> Result<Vec<(Root, OperatingPoint)>> {
        let all = self.find_all()?;
        let ip = primary_index::<M>(&all, &self.nominal).expect("non-empty");
        let order = std::iter::once(ip).chain((0..all.len()).filter(|&i| i != ip));
        let mut out = Vec::with_capacity(all.len());
        for i in order {
            let r = self.report(&all[i], i == ip)?;
            out.push((all[i].clone(), r));
        }
        Ok(out)
    }
}

/// The model's named outputs at `state` (Regime::Linearized, as at operating points).
pub fn outputs<M: Model>(p: &M::Params, state: &[f64]) -> Vec<(String, f64)> {
    let info = M::output_info();
    let mut out = vec![0.0; info.len()];
    M::outputs::<f64>(p, Regime::Linearized, state, &mut out);
    info.iter()
        .zip(out)
        .map(|(i, v)| (i.name.to_string(), v))
        .collect()
}

/// Physical range of a first-order state with nominal value `z0`: between 0 and
/// [`Z_RANGE_FACTOR`] × `z0`; unbounded for a state of nominal value 0 (a fluid velocity), which
/// has no scale to bound it by.
pub fn z_range(z0: f64) -> (f64, f64) {
    if z0 == 0.0 {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        let b = Z_RANGE_FACTOR * z0;
        (b.min(0.0), b.max(0.0))
    }
}

/// Whether two operating-point states are the same root ([`same_root`] at [`SAME_ROOT_TOL`]).
pub(crate) fn same_state(a: &[f64], b: &[f64]) -> bool {
    same_root(a, b, SAME_ROOT_TOL)
}

/// Index of the primary operating point among `points` (module docs; `nominal` is
/// `Model::initial_state`); `None` for an empty slice.
pub fn primary_index<M: Model>(points: &[Root], nominal: &[f64]) -> Option<usize> {
    let n2 = M::N2;
    let tilt = |p: &Root| -> f64 {
        M::dofs()
            .iter()
            .take(n2)
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Rotation)
            .map(|(i, _)| p.state[i].abs())
            .sum()
    };
    let zdev = |p: &Root| -> f64 {
        (0..M::N1)
            .map(|k| {
                let (z, z0) = (p.state[2 * n2 + k], nominal[2 * n2 + k]);
                (z - z0).abs() / z0.abs().max(1e-12)
            })
            .fold(0.0, f64::max)
    };
    let mut best: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        let Some(b) = best else {
            best = Some(i);
            continue;
        };
        let q = &points[b];
        let (tp, tq) = (tilt(p), tilt(q));
        let better = if p.compressive != q.compressive {
            p.compressive
        } else if (tp - tq).abs() > 1e-6 * tp.max(tq) {
            tp < tq
        } else {
            zdev(p) < zdev(q)
        };
        if better {
            best = Some(i);
        }
    }
    best
}

/// All operating points at `p` (full search), the primary first and marked.
pub fn operating_points<M: Model>(p: &M::Params) -> Result<Vec<OperatingPoint>> {
    let mut e = Engine::<M>::new(p.clone())?;
    Ok(e.all_points()?.into_iter().map(|(_, r)| r).collect())
}
