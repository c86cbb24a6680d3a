//! Steady-state operating points (paper Eq. 35).
//!
//! With all rates zero (`q̇ = 0`) and `ż = 0`, the unknowns `x = [q, z]` (length n2 + n1) solve
//!
//! ```text
//! r(x) = [ F(q, 0, z) ; G(q, 0, z) ] = 0        (Eq. 35, Regime::Linearized:
//!                                                 Coulomb terms → C_eq·v = 0, sliding sign +1)
//! ```
//!
//! For the single-wheel model the last row is Ω̇_w = 0, i.e. `T = F_drag R_r`.
//!
//! **Newton's method** with the exact dual-number Jacobian `J = ∂r/∂x`, step `J δ = −r`, and a
//! backtracking (Armijo) line search on the scaled merit `φ(x) = ½ Σ_i (r_i / s_i)²`.
//!
//! **Convergence** is judged on each row relative to the size of the terms that balance in it
//! ([`residual_scales`]):
//!
//! * force rows share the *force scale* `s_F = max(‖K q‖∞, ‖F(q,0,z) + K q‖∞)`: the largest
//!   linear spring force or nonlinear/applied force (lb or lb·in), i.e. the largest single term
//!   of the force balance;
//! * first-order row k has `s_k = max(|G_k|, max_j |∂G_k/∂x_j · x_j|)`: the largest linearized
//!   term of the rate equation, or the rate itself where those all vanish (unit of z_k per
//!   second);
//!
//! and `x` is an operating point when `max_i |r_i| / s_i ≤ tol` (default `1e-10`), or when the
//! residual is exactly zero. A state that never met this test is never returned.
//!
//! **All operating points**: multi-start (a set of guesses that vary each first-order state over a
//! range, [`first_order_starts`]) combined with *deflation* (Farrell, Birkisson & Funke,
//! "Deflation techniques for finding distinct solutions of nonlinear PDEs", SIAM J. Sci. Comput.
//! 37(4), 2015): after roots `x_1 … x_m` are known, Newton is run on
//! `G(x) = μ(x) r(x)`, `μ(x) = Π_i (‖x − x_i‖_w^{−p} + σ)` (p = 2, σ = 1 by default; ‖·‖_w the
//! 2-norm of `(x_j − x_i,j)/w_j`, `w_j = max(|x_j|, |x_i,j|, 1e-6)` over the start and the known
//! roots), whose Newton step is the undeflated one scaled by `τ = 1 / (1 − (∇μ/μ)·δ)`. Known
//! roots repel the iteration, so it converges to a new root or fails. Deflated iterations take
//! the full step (a merit line search on ‖μ r‖ stalls in the valleys deflation creates); the
//! iteration count stays bounded. Roots are deduplicated.
//!
//! Which of the points found is the *primary* one is an analysis decision, not the solver's:
//! `squeal_analysis::operating_point::primary_index` (docs/conventions.md, "Operating points").

use crate::jacobian::{expand_unknowns, EvalError, Workspace};
use crate::lu::{lu_factor, lu_solve};
use crate::model::{Model, Regime};

/// Options of one Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonOptions {
    /// Maximum Newton iterations per start.
    pub max_iter: usize,
    /// Relative residual tolerance `max_i |r_i|/s_i` (see module docs).
    pub tol: f64,
    /// Maximum halvings of the step in the line search.
    pub max_backtracks: usize,
    /// Regime of the residual; Eq. 35 uses [`Regime::Linearized`].
    pub regime: Regime,
    /// Deflation power p of `μ = Π (‖x − x_i‖^(−p) + σ)`.
    pub deflation_power: f64,
    /// Deflation shift σ.
    pub deflation_shift: f64,
    /// Largest deflated step in the component-scaled ∞-norm (each unknown moves by at most this
    /// multiple of its scale `max(|x_j|, |x_i,j|, 1e-6)`); `INFINITY` (default) is the plain
    /// deflated Newton step, which worked best in tests.
    pub deflated_max_step: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            max_iter: 60,
            tol: 1e-10,
            max_backtracks: 40,
            regime: Regime::Linearized,
            deflation_power: 2.0,
            deflation_shift: 1.0,
            deflated_max_step: f64::INFINITY,
        }
    }
}

/// A converged operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// Full state `[q, 0, z]` (length N_STATE).
    pub state: Vec<f64>,
    /// Largest |F_i| over the force rows (lb or lb·in).
    pub residual_force: f64,
    /// Largest |G_k| over the first-order rows (unit of z per second).
    pub residual_rate: f64,
    /// Relative residual `max_i |r_i| / s_i` (≤ the tolerance).
    pub residual_rel: f64,
    /// The force scale `s_F` (lb) used for the relative residual.
    pub force_scale: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Index of the start (in the order tried) that reached it; 0 is the nominal/given guess.
    pub start_index: usize,
    /// Whether the start was deflated by previously found roots.
    pub deflated: bool,
    /// `Model::min_contact_compression` at the point (in); `None` without contacts.
    pub min_contact_compression: Option<f64>,
    /// Contact compressive everywhere (`min_contact_compression ≥ 0`), or no contacts.
    pub compressive: bool,
}

/// Failure to find an operating point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// No start converged.
    #[error("no operating point found: {starts} start(s) tried, {iterations} Newton iterations in total, last relative residual {last_residual:e} (best {best_residual:e}), tolerance {tol:e}; {reason}")]
    NoConvergence {
        starts: usize,
        iterations: usize,
        last_residual: f64,
        best_residual: f64,
        tol: f64,
        reason: String,
    },
    /// A guess or an evaluation produced NaN/Inf.
    #[error("non-finite value: {what}")]
    NonFinite { what: String },
    /// The guess has the wrong length, or the parameters cannot be evaluated.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// Invalid options.
    #[error("invalid operating-point options: {0}")]
    Options(String),
}

/// Reusable operating-point solver (buffers for residual, Jacobian, LU, stiffness matrix).
pub struct EquilibriumSolver<M: Model> {
    /// The evaluation workspace (parameters, masses, dual buffers).
    pub ws: Workspace<M>,
    k: Vec<f64>,
    x: Vec<f64>,
    xt: Vec<f64>,
    r: Vec<f64>,
    rt: Vec<f64>,
    jac: Vec<f64>,
    step: Vec<f64>,
    scale: Vec<f64>,
    piv: Vec<usize>,
    state: Vec<f64>,
    /// `jac` holds ∂r/∂x at `x` in regime `jac_regime` (false once LU overwrote it).
    jac_valid: bool,
    jac_regime: Regime,
}

impl<M: Model> Clone for EquilibriumSolver<M> {
    fn clone(&self) -> Self {
        EquilibriumSolver {
            ws: self.ws.clone(),
            k: self.k.clone(),
            x: self.x.clone(),
            xt: self.xt.clone(),
            r: self.r.clone(),
            rt: self.rt.clone(),
            jac: self.jac.clone(),
            step: self.step.clone(),
            scale: self.scale.clone(),
            piv: self.piv.clone(),
            state: self.state.clone(),
            jac_valid: self.jac_valid,
            jac_regime: self.jac_regime,
        }
    }
}

impl<M: Model> std::fmt::Debug for EquilibriumSolver<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EquilibriumSolver")
            .field("ws", &self.ws)
            .finish_non_exhaustive()
    }
}

/// Outcome of one Newton run (internal).
struct Run {
    converged: bool,
    iterations: usize,
    rel: f64,
    reason: String,
}

impl<M: Model> EquilibriumSolver<M> {
    /// Solver for the parameter set held by `ws`.
    pub fn new(ws: Workspace<M>) -> Self {
        let (n2, m) = (M::N2, M::N2 + M::N1);
        let mut k = vec![0.0; n2 * n2];
        M::stiffness_matrix(ws.params(), &mut k);
        EquilibriumSolver {
            ws,
            k,
            x: vec![0.0; m],
            xt: vec![0.0; m],
            r: vec![0.0; m],
            rt: vec![0.0; m],
            jac: vec![0.0; m * m],
            step: vec![0.0; m],
            scale: vec![0.0; m],
            piv: vec![0; m],
            state: vec![0.0; M::N_STATE],
            jac_valid: false,
            jac_regime: Regime::Linearized,
        }
    }

    /// Solver from a parameter set.
    pub fn from_params(p: M::Params) -> Result<Self, EvalError> {
        Ok(Self::new(Workspace::new(p)?))
    }

    /// Replace the parameter set (keeps buffers; for sweeps with continuation).
    pub fn set_params(&mut self, p: M::Params) -> Result<(), EvalError> {
        self.jac_valid = false;
        self.ws.set_params(p)?;
        M::stiffness_matrix(self.ws.params(), &mut self.k);
        Ok(())
    }

    /// Nominal guess `Model::initial_state` (full state).
    pub fn nominal_state(&self) -> Vec<f64> {
        let mut s = vec![0.0; M::N_STATE];
        M::initial_state(self.ws.params(), &mut s);
        s
    }

    /// Newton from `guess` (a full state; its rates are ignored). Warm start / continuation:
    /// pass the previous grid point's `OperatingPoint::state`.
    pub fn solve_from(
        &mut self,
        guess: &[f64],
        opts: &NewtonOptions,
    ) -> Result<OperatingPoint, EquilibriumError> {
        let run = self.newton(guess, opts, &[], 0)?;
        if run.converged {
            Ok(self.point(run, 0, false))
        } else if let Some(g) = self.full_contact_point(guess, opts) {
            // compression-only contact: from the full-contact law's root near the guess
            let run = self.newton(&g, opts, &[], 0)?;
            if run.converged {
                return Ok(self.point(run, 0, false));
            }
            Err(EquilibriumError::NoConvergence {
                starts: 2,
                iterations: run.iterations,
                last_residual: run.rel,
                best_residual: run.rel,
                tol: opts.tol,
                reason: run.reason,
            })
        } else {
            Err(EquilibriumError::NoConvergence {
                starts: 1,
                iterations: run.iterations,
                last_residual: run.rel,
                best_residual: run.rel,
                tol: opts.tol,
                reason: run.reason,
            })
        }
    }

    /// Under the compression-only contact law ([`Model::compression_only`]): the operating
    /// point of the full-contact law ([`Model::full_contact`]) reached from `guess`, `None`
    /// otherwise or if there is none. From a guess where the contact is separated the
    /// compression-only forces and their derivatives vanish and Newton has nothing to work
    /// with; a full-contact point is a root of both laws where the contact is compressive
    /// everywhere, and a nearby start where it is not (docs/contact.md).
    fn full_contact_point(&self, guess: &[f64], opts: &NewtonOptions) -> Option<Vec<f64>> {
        if !M::compression_only(self.ws.params()) {
            return None;
        }
        let mut full =
            EquilibriumSolver::<M>::from_params(M::full_contact(self.ws.params())).ok()?;
        full.solve_from(guess, opts).ok().map(|p| p.state)
    }

    /// Newton from the nominal state ([`Model::initial_state`]).
    pub fn solve_nominal(
        &mut self,
        opts: &NewtonOptions,
    ) -> Result<OperatingPoint, EquilibriumError> {
        let g = self.nominal_state();
        self.solve_from(&g, opts)
    }

    /// The state matrix `A = ∂f/∂s` (Eq. 39 for `Regime::Linearized`; row-major N_STATE²) at
    /// `state` into `out`. When `state` is the point of the last Newton evaluation (its q and z
    /// equal the unknowns bit for bit, `q̇ = 0`, same regime) and that Jacobian is intact — as
    /// right after [`Self::solve_from`] converged — its q and z columns are reused
    /// ([`Workspace::jacobian_from_residual`]); otherwise the full [`Workspace::jacobian`] runs.
    /// Either way the result is the same matrix. [`Self::set_params`] invalidates the stored
    /// Jacobian; changing the parameters through the public `ws` field directly does not, so
    /// call this only through the solver's own methods after such a change.
    pub fn state_matrix(
        &mut self,
        regime: Regime,
        state: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let n2 = M::N2;
        let reuse = self.jac_valid
            && self.jac_regime == regime
            && state.len() == M::N_STATE
            && state[..n2] == self.x[..n2]
            && state[2 * n2..] == self.x[n2..]
            && state[n2..2 * n2].iter().all(|v| *v == 0.0);
        if reuse {
            self.ws
                .jacobian_from_residual(regime, state, &self.jac, out)
        } else {
            self.ws.jacobian(regime, state, out)
        }
    }

    /// Residual `r` and scales `s` at `x` into self.r / self.scale, Jacobian into self.jac.
    fn eval(&mut self, regime: Regime) -> Result<f64, EquilibriumError> {
        self.jac_valid = false;
        self.ws
            .residual_jacobian(regime, &self.x, &mut self.r, &mut self.jac)?;
        self.jac_valid = true;
        self.jac_regime = regime;
        residual_scales::<M>(&self.k, &self.x, &self.r, &self.jac, &mut self.scale);
        Ok(rel_residual(&self.r, &self.scale))
    }

    fn newton(
        &mut self,
        guess: &[f64],
        opts: &NewtonOptions,
        roots: &[Vec<f64>],
        start: usize,
    ) -> Result<Run, EquilibriumError> {
        let (n2, m) = (M::N2, M::N2 + M::N1);
        if guess.len() != M::N_STATE {
            return Err(EvalError::Length {
                what: "operating-point guess",
                got: guess.len(),
                expected: M::N_STATE,
            }
            .into());
        }
        if !(opts.tol.is_finite() && opts.tol > 0.0) {
            return Err(EquilibriumError::Options(format!(
                "tol = {} must be finite and > 0",
                opts.tol
            )));
        }
        if let Some(i) = guess.iter().position(|v| !v.is_finite()) {
            return Err(EquilibriumError::NonFinite {
                what: format!(
                    "start {start}: guess component {i} ({}) is {}",
                    crate::model::state_name::<M>(i),
                    guess[i]
                ),
            });
        }
        self.jac_valid = false;
        self.x[..n2].copy_from_slice(&guess[..n2]);
        self.x[n2..].copy_from_slice(&guess[2 * n2..]);
        // Component scales of the deflation norm.
        let dscale: Vec<f64> = (0..m)
            .map(|j| {
                roots
                    .iter()
                    .map(|r| r[j].abs())
                    .fold(self.x[j].abs(), f64::max)
                    .max(1e-6)
            })
            .collect();
        let mut rel = self.eval(opts.regime)?;
        let mut it = 0;
        loop {
            if !rel.is_finite() || self.r.iter().any(|v| !v.is_finite()) {
                return Ok(Run {
                    converged: false,
                    iterations: it,
                    rel,
                    reason: format!("start {start}: residual became non-finite at iteration {it}"),
                });
            }
            if rel <= opts.tol {
                return Ok(Run {
                    converged: true,
                    iterations: it,
                    rel,
                    reason: String::new(),
                });
            }
            if it >= opts.max_iter {
                return Ok(Run {
                    converged: false,
                    iterations: it,
                    rel,
                    reason: format!(
                        "start {start}: {it} iterations without reaching the tolerance"
                    ),
                });
            }
            it += 1;
            // Newton step J δ = −r.
            for i in 0..m {
                self.step[i] = -self.r[i];
            }
            self.jac_valid = false;
            if !lu_factor(&mut self.jac, m, &mut self.piv) {
                return Ok(Run {
                    converged: false,
                    iterations: it,
                    rel,
                    reason: format!("start {start}: singular Jacobian at iteration {it}"),
                });
            }
            lu_solve(&self.jac, m, &self.piv, &mut self.step);
            // Deflation (Farrell et al. 2015): δ ← τ δ, τ = 1/(1 − (∇μ/μ)·δ).
            if let Some((_, gdot)) = deflation(
                &self.x,
                roots,
                &dscale,
                Some(&self.step),
                opts.deflation_power,
                opts.deflation_shift,
            ) {
                let den = 1.0 - gdot;
                if den.abs() > 1e-12 {
                    let tau = 1.0 / den;
                    for s in self.step.iter_mut() {
                        *s *= tau;
                    }
                }
            }
            let accepted = self.line_search(opts, roots, &dscale)?;
            if !accepted {
                // No decrease along the Newton direction: take the smallest tried step if it
                // is finite (the merit is only a globalization device), else give up.
                if !self.xt.iter().all(|v| v.is_finite()) {
                    return Ok(Run {
                        converged: false,
                        iterations: it,
                        rel,
                        reason: format!("start {start}: step became non-finite at iteration {it}"),
                    });
                }
            }
            self.x.copy_from_slice(&self.xt);
            rel = self.eval(opts.regime)?;
        }
    }

    /// The step `x + α δ` of a Newton iteration into `self.xt` (its residual into `self.rt`):
    /// without `roots` a backtracking (Armijo) line search on the scaled merit; with them the
    /// deflated step, halved only until the residual is finite. True when a step was accepted;
    /// otherwise `self.xt` holds the smallest step tried.
    fn line_search(
        &mut self,
        opts: &NewtonOptions,
        roots: &[Vec<f64>],
        dscale: &[f64],
    ) -> Result<bool, EquilibriumError> {
        let m = M::N2 + M::N1;
        let mut alpha = 1.0;
        let mut accepted = false;
        if roots.is_empty() {
            // Backtracking (Armijo) line search on the scaled merit, scales frozen.
            let phi0 = merit(&self.r, &self.scale);
            for _ in 0..=opts.max_backtracks {
                for i in 0..m {
                    self.xt[i] = self.x[i] + alpha * self.step[i];
                }
                if self.xt.iter().all(|v| v.is_finite()) {
                    self.ws.residual(opts.regime, &self.xt, &mut self.rt)?;
                    let phi = merit(&self.rt, &self.scale);
                    if phi.is_finite() && phi <= (1.0 - 1e-4 * alpha) * phi0 {
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
        } else {
            // Deflated run: a merit line search on ‖μ r‖ stalls in the valleys deflation
            // creates, so take the deflated Newton step (optionally capped by
            // deflated_max_step), halved only until the residual is finite.
            let big = self
                .step
                .iter()
                .zip(dscale)
                .map(|(s, w)| (s / w).abs())
                .fold(0.0, f64::max);
            if big > opts.deflated_max_step {
                alpha = opts.deflated_max_step / big;
            }
            for _ in 0..=opts.max_backtracks {
                for i in 0..m {
                    self.xt[i] = self.x[i] + alpha * self.step[i];
                }
                if self.xt.iter().all(|v| v.is_finite()) {
                    self.ws.residual(opts.regime, &self.xt, &mut self.rt)?;
                    if self.rt.iter().all(|v| v.is_finite()) {
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
        }
        Ok(accepted)
    }

    fn point(&mut self, run: Run, start_index: usize, deflated: bool) -> OperatingPoint {
        let n2 = M::N2;
        expand_unknowns::<M>(&self.x, &mut self.state);
        let residual_force = self.r[..n2].iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        let residual_rate = self.r[n2..].iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        let mcc = M::min_contact_compression(self.ws.params(), &self.state);
        OperatingPoint {
            state: self.state.clone(),
            residual_force,
            residual_rate,
            residual_rel: run.rel,
            force_scale: if n2 > 0 { self.scale[0] } else { 0.0 },
            iterations: run.iterations,
            start_index,
            deflated,
            min_contact_compression: mcc,
            compressive: mcc.is_none_or(|c| c >= 0.0),
        }
    }

    /// All operating points reachable from `starts` (full states; put the nominal guess first),
    /// see the module docs. With `opts.deflation`, after each start converges Newton is rerun
    /// from the same start deflated by every root found so far, until it fails or
    /// `opts.max_points` roots are known. Points outside `opts.z_range` (if given) are dropped.
    /// Returns the distinct points in the order found; an error only if none was found.
    pub fn find_all(
        &mut self,
        starts: &[Vec<f64>],
        opts: &SearchOptions,
    ) -> Result<Vec<OperatingPoint>, EquilibriumError> {
        if starts.is_empty() {
            return Err(EquilibriumError::Options("no starting guesses".into()));
        }
        if let Some(rg) = &opts.z_range {
            if rg.len() != M::N1 {
                return Err(EquilibriumError::Options(format!(
                    "z_range has {} entries, the model has {} first-order states",
                    rg.len(),
                    M::N1
                )));
            }
        }
        // Compression-only contact: the full-contact law's points first (see
        // `full_contact_point`), then the given starts.
        let mut law_starts: Vec<Vec<f64>> = Vec::new();
        if M::compression_only(self.ws.params()) {
            if let Ok(mut full) =
                EquilibriumSolver::<M>::from_params(M::full_contact(self.ws.params()))
            {
                if let Ok(points) = full.find_all(starts, opts) {
                    law_starts.extend(points.into_iter().map(|p| p.state));
                }
            }
        }
        let all_starts: Vec<Vec<f64>>;
        let starts: &[Vec<f64>] = if law_starts.is_empty() {
            starts
        } else {
            law_starts.extend(starts.iter().cloned());
            all_starts = law_starts;
            &all_starts
        };
        let mut found: Vec<OperatingPoint> = Vec::new();
        let mut roots: Vec<Vec<f64>> = Vec::new();
        let (mut total_it, mut last, mut best) = (0usize, f64::NAN, f64::INFINITY);
        let mut reason = String::new();
        let mut tried = 0usize;
        'starts: for (si, start) in starts.iter().enumerate() {
            let mut deflated = false;
            loop {
                if found.len() >= opts.max_points {
                    break 'starts;
                }
                tried += 1;
                let run =
                    self.newton(start, &opts.newton, if deflated { &roots } else { &[] }, si)?;
                total_it += run.iterations;
                last = run.rel;
                if run.rel.is_finite() {
                    best = best.min(run.rel);
                }
                if !run.converged {
                    reason = run.reason.clone();
                    break;
                }
                let pt = self.point(run, si, deflated);
                let in_range = opts.z_range.as_ref().is_none_or(|rg| {
                    rg.iter().enumerate().all(|(k, &(lo, hi))| {
                        let z = pt.state[2 * M::N2 + k];
                        z >= lo && z <= hi
                    })
                });
                let x: Vec<f64> = self.x.clone();
                let dup = roots.iter().any(|r| same_root(r, &x, opts.dedup_tol));
                if !dup {
                    roots.push(x);
                    if in_range {
                        found.push(pt);
                    }
                } else if deflated {
                    // Deflation failed to repel a known root: stop deflating this start.
                    break;
                }
                if !opts.deflation {
                    break;
                }
                deflated = true;
            }
        }
        if found.is_empty() {
            return Err(EquilibriumError::NoConvergence {
                starts: tried,
                iterations: total_it,
                last_residual: last,
                best_residual: best,
                tol: opts.newton.tol,
                reason: if reason.is_empty() {
                    "every converged point was outside the requested range".into()
                } else {
                    reason
                },
            });
        }
        Ok(found)
    }
}

/// Options of [`EquilibriumSolver::find_all`].
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOptions {
    pub newton: NewtonOptions,
    /// Deflate known roots and rerun from each start.
    pub deflation: bool,
    /// Stop after this many distinct points.
    pub max_points: usize,
    /// Two points are the same when [`same_root`] with this tolerance says so
    /// (default [`SAME_ROOT_TOL`]).
    pub dedup_tol: f64,
    /// Optional range `(lo, hi)` per first-order state; points outside are dropped.
    pub z_range: Option<Vec<(f64, f64)>>,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            newton: NewtonOptions::default(),
            deflation: true,
            max_points: 16,
            dedup_tol: SAME_ROOT_TOL,
            z_range: None,
        }
    }
}

/// Relative tolerance of [`same_root`] by default: Newton converges to a relative residual of
/// `1e-10` ([`NewtonOptions`]), so two runs that reach the same root agree far closer than this,
/// and distinct roots of the models (the two slip roots of μ_grd, contact branches) differ in
/// some component by far more.
pub const SAME_ROOT_TOL: f64 = 1e-6;

/// Smallest component scale of [`same_root`]: a component below it in both roots compares
/// absolutely, within `tol · SAME_ROOT_FLOOR` (1e-12 in, rad, psi, … at the default tolerance).
/// A component that is zero at the root (a yaw angle of a symmetric point, a fluid velocity)
/// comes out of Newton as rounding noise of either sign, which a relative test alone would
/// take for two different roots.
pub const SAME_ROOT_FLOOR: f64 = 1e-6;

/// Whether `a` and `b` (operating-point states, or unknown vectors `[q, z]`) are the same root:
/// every component within `tol · max(|a_j|, |b_j|, SAME_ROOT_FLOOR)`. The one test of "same root"
/// of the search's deduplication and of the analyses' (the primary among further points, a root
/// the map's rate scan finds again).
pub fn same_root(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * x.abs().max(y.abs()).max(SAME_ROOT_FLOOR))
}

/// `(μ(x), (∇μ/μ)·δ)` of the deflation operator `μ(x) = Π_i (‖x − x_i‖_w^{−2} + 1)`, or `None`
/// without roots. With `dir = None` the second entry is 0.
fn deflation(
    x: &[f64],
    roots: &[Vec<f64>],
    w: &[f64],
    dir: Option<&[f64]>,
    power: f64,
    shift: f64,
) -> Option<(f64, f64)> {
    if roots.is_empty() {
        return None;
    }
    let mut mu = 1.0;
    let mut gdot = 0.0;
    for r in roots {
        let mut d2 = 0.0;
        let mut ddot = 0.0;
        for j in 0..x.len() {
            let e = (x[j] - r[j]) / w[j];
            d2 += e * e;
            if let Some(s) = dir {
                ddot += e * s[j] / w[j];
            }
        }
        let d2 = d2.max(1e-300);
        // m_i = ‖e‖^(−p) + σ ;  ∇m_i·δ = −p ‖e‖^(−p−2) (e·δ)_w
        let dp = d2.powf(-0.5 * power);
        let mi = dp + shift;
        mu *= mi;
        gdot += (-power * dp / d2 * ddot) / mi;
    }
    Some((mu, gdot))
}

fn merit(r: &[f64], s: &[f64]) -> f64 {
    0.5 * r
        .iter()
        .zip(s)
        .map(|(ri, si)| (ri / si).powi(2))
        .sum::<f64>()
}

fn rel_residual(r: &[f64], s: &[f64]) -> f64 {
    r.iter()
        .zip(s)
        .map(|(ri, si)| if *ri == 0.0 { 0.0 } else { ri.abs() / si })
        .fold(0.0, f64::max)
}

/// Row scales of the operating-point residual (see module docs): `s_F = max(‖K q‖∞,
/// ‖r_F + K q‖∞)` for every force row, `s_k = max(|r_k|, max_j |J_kj x_j|)` for first-order
/// row k (so the relative residual is at most 1 and finite even where every linearized term
/// vanishes), each floored at the smallest positive normal number. `k` is the row-major n2 × n2 stiffness matrix.
pub fn residual_scales<M: Model>(k: &[f64], x: &[f64], r: &[f64], jac: &[f64], s: &mut [f64]) {
    let (n2, m) = (M::N2, M::N2 + M::N1);
    let mut sf = 0.0f64;
    for i in 0..n2 {
        let kq: f64 = (0..n2).map(|j| k[i * n2 + j] * x[j]).sum();
        sf = sf.max(kq.abs()).max((r[i] + kq).abs());
    }
    let sf = sf.max(f64::MIN_POSITIVE);
    for v in s[..n2].iter_mut() {
        *v = sf;
    }
    for row in n2..m {
        let sk = (0..m)
            .map(|j| (jac[row * m + j] * x[j]).abs())
            .fold(r[row].abs(), f64::max);
        s[row] = sk.max(f64::MIN_POSITIVE);
    }
}

/// Starting guesses for [`EquilibriumSolver::find_all`]: the nominal state first, then for each
/// first-order state k and each of `count` values evenly spaced in `ranges[k] = (lo, hi)`, the
/// nominal state with `z_k` replaced by that value. A start equal to the one before it is left
/// out: [`EquilibriumSolver::find_all`] would repeat the same Newton runs from it against the
/// same known roots (deflated or not) and find nothing new. A range of width 0 (a first-order
/// state whose nominal value is 0, as a fluid velocity: `START_RANGE × 0`) so gives one start at
/// most, not `count` copies of the nominal state.
pub fn first_order_starts<M: Model>(
    nominal: &[f64],
    ranges: &[(f64, f64)],
    count: usize,
) -> Vec<Vec<f64>> {
    let mut out = vec![nominal.to_vec()];
    for (k, &(lo, hi)) in ranges.iter().enumerate().take(M::N1) {
        for c in 0..count {
            let t = if count == 1 {
                0.5
            } else {
                c as f64 / (count - 1) as f64
            };
            let mut s = nominal.to_vec();
            s[2 * M::N2 + k] = lo + t * (hi - lo);
            if out.last() != Some(&s) {
                out.push(s);
            }
        }
    }
    out
}
