//! The first-order right-hand side of the equations of motion and its exact Jacobians.
//!
//! With the state `s = [q, q̇, z]` (lengths n2, n2, n1) the equations of motion (paper Eq. 29)
//!
//! ```text
//! M q̈ = F(q, q̇, z),   ż = G(q, q̇, z),   M = diag(m)   (m in lb·s²/in or lb·in·s²)
//! ```
//!
//! are written as `ṡ = f(s) = [q̇, M⁻¹ F, G]`. A model whose M is not diagonal
//! (`Model::MASS_DIAGONAL = false`, consistent-mass beams) has M factored once per parameter
//! set (Cholesky, `M = L Lᵀ`) and M⁻¹ applied through the factor; a diagonal M keeps `1/m_i`. Jacobians are exact: the model's force code is
//! evaluated with `num_dual::Dual64` scalars, one directional pass per column (`s + ε e_j`).
//! [`Workspace`] owns every buffer, so neither [`Workspace::rhs`] nor the Jacobians allocate.

use crate::model::{Model, ParamSet, Regime};
use num_dual::Dual64;
use std::marker::PhantomData;

mod param_derivative;
pub use param_derivative::{MIXED_PARAM_CHUNK, PARAM_CHUNK};

/// A parameter set the runtime cannot evaluate, or a state of the wrong length.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A mass or inertia (Model::mass_diag) that is not finite and positive.
    #[error("mass of DOF `{dof}` is {value}, expected finite and > 0")]
    BadMass { dof: &'static str, value: f64 },
    /// A non-diagonal mass matrix (Model::mass_matrix) that is not symmetric positive definite.
    #[error(
        "the mass matrix is not positive definite: its Cholesky pivot at DOF `{dof}` is {pivot}"
    )]
    MassNotDefinite { dof: &'static str, pivot: f64 },
    /// A parameter-only constant of the force code ([`Model::prepare`]) that is not finite:
    /// parameters whose combination overflows (an orifice diameter of 1e-100 in makes its
    /// coefficient ∝ 1/d⁴ infinite).
    #[error("{}", non_finite_constant(*.name, .params, *.value))]
    NonFiniteConstant {
        /// The `let` whose value it is, if it is one.
        name: Option<&'static str>,
        /// The parameters it is computed from.
        params: &'static [&'static str],
        value: f64,
    },
    /// A state or output slice of the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Length {
        what: &'static str,
        got: usize,
        expected: usize,
    },
}

fn non_finite_constant(name: Option<&str>, params: &[&str], value: f64) -> String {
    let what = name.map_or("a constant".to_string(), |n| format!("`{n}`"));
    let from: Vec<String> = params.iter().map(|p| format!("`{p}`")).collect();
    format!(
        "{what} computed from the parameters {} is {value}: they combine to a value beyond the \
         64-bit range (is one of them far outside its physical range?)",
        from.join(", ")
    )
}

/// Check that every parameter-only constant `prepared` (= `M::prepare(p)`) is finite, naming
/// the first that is not by its `let` and the parameters it comes from
/// ([`Model::prepared_info`]); a named one is preferred, since an unnamed constant is often
/// computed from it.
pub fn check_prepared<M: Model>(prepared: &[f64]) -> Result<(), EvalError> {
    let info = M::prepared_info();
    let bad = |named: bool| {
        prepared.iter().enumerate().find(|(k, v)| {
            !v.is_finite() && (!named || info.get(*k).is_some_and(|i| i.name.is_some()))
        })
    };
    match bad(true).or_else(|| bad(false)) {
        None => Ok(()),
        Some((k, &value)) => {
            let i = info.get(k).copied().unwrap_or(crate::model::PreparedInfo {
                name: None,
                params: &[],
            });
            Err(EvalError::NonFiniteConstant {
                name: i.name,
                params: i.params,
                value,
            })
        }
    }
}

/// Evaluation context of one model and one parameter set: the parameters, the inverse masses and
/// all scratch buffers (f64 and `Dual64`). Create once per parameter set and reuse; it is
/// `Send + Sync`, so sweeps make one per worker.
pub struct Workspace<M: Model> {
    params: M::Params,
    /// `M::prepare(&params)`, refreshed with the parameters.
    prepared: Vec<f64>,
    /// `params.values()` (`ParamSet::info` order), refreshed with the parameters: the `pv` of
    /// the parameter derivatives (jacobian/param_derivative.rs).
    param_values: Vec<f64>,
    inv_mass: Vec<f64>,
    /// Cholesky factor of M (row-major n2 × n2, lower) when M is not diagonal; empty otherwise.
    mass_factor: Vec<f64>,
    /// Scratch column of length n2 for solves with `mass_factor` (empty when M is diagonal).
    mass_col: Vec<f64>,
    force: Vec<f64>,
    rate: Vec<f64>,
    state_buf: Vec<f64>,
    dstate: Vec<Dual64>,
    dforce: Vec<Dual64>,
    drate: Vec<Dual64>,
    _model: PhantomData<fn() -> M>,
}

impl<M: Model> Clone for Workspace<M> {
    fn clone(&self) -> Self {
        Workspace {
            params: self.params.clone(),
            prepared: self.prepared.clone(),
            param_values: self.param_values.clone(),
            inv_mass: self.inv_mass.clone(),
            mass_factor: self.mass_factor.clone(),
            mass_col: self.mass_col.clone(),
            force: self.force.clone(),
            rate: self.rate.clone(),
            state_buf: self.state_buf.clone(),
            dstate: self.dstate.clone(),
            dforce: self.dforce.clone(),
            drate: self.drate.clone(),
            _model: PhantomData,
        }
    }
}

impl<M: Model> std::fmt::Debug for Workspace<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workspace")
            .field("model", &M::NAME)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl<M: Model> Workspace<M> {
    /// Build the workspace for `params`; fails if a mass is not finite and positive.
    pub fn new(params: M::Params) -> Result<Self, EvalError> {
        let (n2, n1, n) = (M::N2, M::N1, M::N_STATE);
        let mut ws = Workspace {
            prepared: M::prepare(&params),
            param_values: params.values(),
            params,
            inv_mass: vec![0.0; n2],
            mass_factor: if M::MASS_DIAGONAL {
                Vec::new()
            } else {
                vec![0.0; n2 * n2]
            },
            mass_col: if M::MASS_DIAGONAL {
                Vec::new()
            } else {
                vec![0.0; n2]
            },
            force: vec![0.0; n2],
            rate: vec![0.0; n1],
            state_buf: vec![0.0; n],
            dstate: vec![Dual64::from(0.0); n],
            dforce: vec![Dual64::from(0.0); n2],
            drate: vec![Dual64::from(0.0); n1],
            _model: PhantomData,
        };
        check_prepared::<M>(&ws.prepared)?;
        ws.refresh_mass()?;
        Ok(ws)
    }

    fn refresh_mass(&mut self) -> Result<(), EvalError> {
        let mut m = vec![0.0; M::N2];
        M::mass_diag(&self.params, &mut m);
        for (i, (&mi, inv)) in m.iter().zip(self.inv_mass.iter_mut()).enumerate() {
            if !(mi.is_finite() && mi > 0.0) {
                return Err(EvalError::BadMass {
                    dof: M::dofs().get(i).map(|d| d.name).unwrap_or("?"),
                    value: mi,
                });
            }
            *inv = 1.0 / mi;
        }
        if !M::MASS_DIAGONAL {
            M::mass_matrix(&self.params, &mut self.mass_factor);
            crate::cholesky::cholesky_factor(&mut self.mass_factor, M::N2).map_err(
                |(i, pivot)| EvalError::MassNotDefinite {
                    dof: M::dofs().get(i).map(|d| d.name).unwrap_or("?"),
                    pivot,
                },
            )?;
        }
        Ok(())
    }

    /// `x ← M⁻¹ x` (length n2) through the Cholesky factor (M not diagonal only).
    #[inline]
    fn solve_mass(factor: &[f64], x: &mut [f64]) {
        crate::cholesky::cholesky_solve(factor, M::N2, x);
    }

    /// The parameter set.
    pub fn params(&self) -> &M::Params {
        &self.params
    }

    /// Replace the parameter set (recomputes the masses and the prepared constants, checked
    /// finite by [`check_prepared`]).
    pub fn set_params(&mut self, params: M::Params) -> Result<(), EvalError> {
        self.params = params;
        self.prepared = M::prepare(&self.params);
        check_prepared::<M>(&self.prepared)?;
        self.param_values = self.params.values();
        self.refresh_mass()
    }

    /// Inverse masses 1/m_i (length n2): the inverse of M when `M::MASS_DIAGONAL`, else the
    /// inverse of its diagonal only (M⁻¹ is applied through its factor).
    pub fn inv_mass(&self) -> &[f64] {
        &self.inv_mass
    }

    /// `dstate = f(state) = [q̇, M⁻¹ F(q, q̇, z), G(q, q̇, z)]` (Eq. 29 as a first-order system).
    /// Slice lengths must be `N_STATE` (checked in debug builds only: this is the RK4 hot path).
    #[inline]
    pub fn rhs(&mut self, regime: Regime, state: &[f64], dstate: &mut [f64]) {
        let n2 = M::N2;
        debug_assert_eq!(state.len(), M::N_STATE);
        debug_assert_eq!(dstate.len(), M::N_STATE);
        // F and G straight into their places in `dstate`, then q̈ = M⁻¹ F in place
        let (state, dstate) = (&state[..M::N_STATE], &mut dstate[..M::N_STATE]);
        let (dq, rest) = dstate.split_at_mut(n2);
        let (dv, dz) = rest.split_at_mut(n2);
        M::forces_prepared(&self.params, &self.prepared, regime, state, dv, dz);
        dq.copy_from_slice(&state[n2..2 * n2]);
        if M::MASS_DIAGONAL {
            for (d, im) in dv.iter_mut().zip(&self.inv_mass[..n2]) {
                *d *= im;
            }
        } else {
            Self::solve_mass(&self.mass_factor, dv);
        }
    }

    /// Generalized forces F (length n2) and rates ż (length n1) at `state`, as the model
    /// computes them (lb or lb·in; unit of z per second).
    pub fn forces(&mut self, regime: Regime, state: &[f64]) -> (&[f64], &[f64]) {
        M::forces_prepared(
            &self.params,
            &self.prepared,
            regime,
            state,
            &mut self.force,
            &mut self.rate,
        );
        (&self.force, &self.rate)
    }

    /// One directional pass: evaluate the forces at `state + ε e_j`; afterwards `dforce[i].eps`
    /// = ∂F_i/∂s_j and `drate[k].eps` = ∂G_k/∂s_j.
    #[inline]
    fn directional(&mut self, regime: Regime, j: usize) {
        self.dstate[j].eps = 1.0;
        M::forces_prepared(
            &self.params,
            &self.prepared,
            regime,
            &self.dstate,
            &mut self.dforce,
            &mut self.drate,
        );
        self.dstate[j].eps = 0.0;
    }

    fn load_dual_state(&mut self, state: &[f64]) {
        for (d, &s) in self.dstate.iter_mut().zip(state) {
            *d = Dual64::new(s, 0.0);
        }
    }

    /// Exact state Jacobian `A = ∂f/∂s` (N_STATE × N_STATE, row-major, `jac[i*n + j] = ∂f_i/∂s_j`):
    ///
    /// ```text
    ///      ⎡ 0           I           0        ⎤
    /// A =  ⎢ M⁻¹ ∂F/∂q   M⁻¹ ∂F/∂q̇   M⁻¹ ∂F/∂z ⎥      (paper Eq. 39 when regime = Linearized)
    ///      ⎣ ∂G/∂q       ∂G/∂q̇       ∂G/∂z     ⎦
    /// ```
    pub fn jacobian(
        &mut self,
        regime: Regime,
        state: &[f64],
        jac: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = M::N_STATE;
        check_len("state", state.len(), n)?;
        check_len("jacobian buffer", jac.len(), n * n)?;
        self.load_dual_state(state);
        for j in 0..n {
            self.directional(regime, j);
            self.store_column(j, jac);
        }
        Ok(())
    }

    /// Column `j` of the state Jacobian from the last directional pass (`dforce`, `drate`).
    fn store_column(&mut self, j: usize, jac: &mut [f64]) {
        let (n2, n) = (M::N2, M::N_STATE);
        if M::MASS_DIAGONAL {
            for i in 0..n2 {
                jac[i * n + j] = if j == n2 + i { 1.0 } else { 0.0 };
                jac[(n2 + i) * n + j] = self.dforce[i].eps * self.inv_mass[i];
            }
        } else {
            for (c, f) in self.mass_col.iter_mut().zip(&self.dforce) {
                *c = f.eps;
            }
            Self::solve_mass(&self.mass_factor, &mut self.mass_col);
            for i in 0..n2 {
                jac[i * n + j] = if j == n2 + i { 1.0 } else { 0.0 };
                jac[(n2 + i) * n + j] = self.mass_col[i];
            }
        }
        for (k, r) in self.drate.iter().enumerate() {
            jac[(2 * n2 + k) * n + j] = r.eps;
        }
    }

    /// Operating-point residual (paper Eq. 35) at the unknowns `x = [q, z]` (length n2 + n1):
    /// `r = [F(q, 0, z), G(q, 0, z)]` with `q̇ = 0`, evaluated in Regime::Linearized by the caller's
    /// choice of `regime`. Units: force rows lb or lb·in, rate rows unit of z per second.
    pub fn residual(&mut self, regime: Regime, x: &[f64], r: &mut [f64]) -> Result<(), EvalError> {
        let (n2, n1) = (M::N2, M::N1);
        check_len("operating-point unknowns", x.len(), n2 + n1)?;
        check_len("residual buffer", r.len(), n2 + n1)?;
        expand_unknowns::<M>(x, &mut self.state_buf);
        M::forces_prepared(
            &self.params,
            &self.prepared,
            regime,
            &self.state_buf,
            &mut self.force,
            &mut self.rate,
        );
        r[..n2].copy_from_slice(&self.force);
        r[n2..].copy_from_slice(&self.rate);
        Ok(())
    }

    /// Residual and its exact Jacobian `∂r/∂x` ((n2+n1)², row-major) at `x = [q, z]`, `q̇ = 0`.
    /// No allocation.
    pub fn residual_jacobian(
        &mut self,
        regime: Regime,
        x: &[f64],
        r: &mut [f64],
        jac: &mut [f64],
    ) -> Result<(), EvalError> {
        let (n2, n1) = (M::N2, M::N1);
        let m = n2 + n1;
        check_len("operating-point unknowns", x.len(), m)?;
        check_len("residual buffer", r.len(), m)?;
        check_len("residual Jacobian buffer", jac.len(), m * m)?;
        for d in self.dstate.iter_mut() {
            *d = Dual64::new(0.0, 0.0);
        }
        for (d, &xi) in self.dstate[..n2].iter_mut().zip(&x[..n2]) {
            d.re = xi;
        }
        for (d, &xk) in self.dstate[2 * n2..].iter_mut().zip(&x[n2..]) {
            d.re = xk;
        }
        for c in 0..m {
            let j = if c < n2 { c } else { n2 + c };
            self.directional(regime, j);
            for i in 0..n2 {
                jac[i * m + c] = self.dforce[i].eps;
            }
            for k in 0..n1 {
                jac[(n2 + k) * m + c] = self.drate[k].eps;
            }
        }
        if m == 0 {
            return Ok(());
        }
        for (ri, f) in r[..n2].iter_mut().zip(&self.dforce) {
            *ri = f.re;
        }
        for (rk, g) in r[n2..].iter_mut().zip(&self.drate) {
            *rk = g.re;
        }
        Ok(())
    }

    // --- For the map hot path: reuse of the operating-point Jacobian. ---

    /// The state Jacobian [`Self::jacobian`] at an operating-point state (`q̇ = 0`, i.e.
    /// `state = [q, 0, z]`) from `rjac = ∂r/∂x`, the [`Self::residual_jacobian`] at its unknowns
    /// `x = [q, z]` in the same `regime` (e.g. Newton's last Jacobian). The q and z columns of
    /// `A` are `rjac`'s columns (force rows times `1/m_i`), so only the n2 q̇ columns take
    /// directional passes (n2 of N_STATE). The values are the ones [`Self::jacobian`] computes
    /// (same passes, same products). The caller guarantees that `rjac` belongs to `state`.
    pub fn jacobian_from_residual(
        &mut self,
        regime: Regime,
        state: &[f64],
        rjac: &[f64],
        jac: &mut [f64],
    ) -> Result<(), EvalError> {
        let (n2, n1, n) = (M::N2, M::N1, M::N_STATE);
        let m = n2 + n1;
        check_len("state", state.len(), n)?;
        check_len("residual Jacobian", rjac.len(), m * m)?;
        check_len("jacobian buffer", jac.len(), n * n)?;
        for (c, j) in (0..n2).chain(2 * n2..n).enumerate() {
            if M::MASS_DIAGONAL {
                for i in 0..n2 {
                    jac[i * n + j] = 0.0;
                    jac[(n2 + i) * n + j] = rjac[i * m + c] * self.inv_mass[i];
                }
            } else {
                for (i, x) in self.mass_col.iter_mut().enumerate() {
                    *x = rjac[i * m + c];
                }
                Self::solve_mass(&self.mass_factor, &mut self.mass_col);
                for i in 0..n2 {
                    jac[i * n + j] = 0.0;
                    jac[(n2 + i) * n + j] = self.mass_col[i];
                }
            }
            for k in 0..n1 {
                jac[(2 * n2 + k) * n + j] = rjac[(n2 + k) * m + c];
            }
        }
        self.load_dual_state(state);
        for j in n2..2 * n2 {
            self.directional(regime, j);
            self.store_column(j, jac);
        }
        Ok(())
    }
}

fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), EvalError> {
    if got == expected {
        Ok(())
    } else {
        Err(EvalError::Length {
            what,
            got,
            expected,
        })
    }
}

/// `state = [q, 0, z]` from the operating-point unknowns `x = [q, z]`.
pub fn expand_unknowns<M: Model>(x: &[f64], state: &mut [f64]) {
    let n2 = M::N2;
    state.fill(0.0);
    state[..n2].copy_from_slice(&x[..n2]);
    state[2 * n2..].copy_from_slice(&x[n2..]);
}

/// Operating-point unknowns `x = [q, z]` from a full state (the rates are dropped).
pub fn reduce_state<M: Model>(state: &[f64], x: &mut [f64]) {
    let n2 = M::N2;
    x[..n2].copy_from_slice(&state[..n2]);
    x[n2..].copy_from_slice(&state[2 * n2..]);
}

/// Convenience: `dstate = f(state)` with a throw-away workspace (allocates; use [`Workspace`] in
/// loops).
pub fn rhs<M: Model>(
    p: &M::Params,
    regime: Regime,
    state: &[f64],
    dstate: &mut [f64],
) -> Result<(), EvalError> {
    check_len("state", state.len(), M::N_STATE)?;
    check_len("state derivative", dstate.len(), M::N_STATE)?;
    let mut ws = Workspace::<M>::new(p.clone())?;
    ws.rhs(regime, state, dstate);
    Ok(())
}

/// Convenience: the exact state Jacobian as an `nalgebra::DMatrix` (allocates).
pub fn state_jacobian<M: Model>(
    p: &M::Params,
    regime: Regime,
    state: &[f64],
) -> Result<nalgebra::DMatrix<f64>, EvalError> {
    let n = M::N_STATE;
    let mut ws = Workspace::<M>::new(p.clone())?;
    let mut jac = vec![0.0; n * n];
    ws.jacobian(regime, state, &mut jac)?;
    Ok(nalgebra::DMatrix::from_row_slice(n, n, &jac))
}
