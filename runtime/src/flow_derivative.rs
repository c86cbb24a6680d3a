//! Exact derivatives of the discrete RK4 flow map, by dual numbers through the RK4 step.
//!
//! The classical RK4 step of [`crate::integrate`] maps a state `s` (Eq. 29 in first-order form,
//! `ṡ = f(s)`, [`crate::jacobian`]) to
//!
//! ```text
//! Φ_h(s) = s + h/6 (k1 + 2 (k2 + k3) + k4),   k1 = f(s), k2 = f(s + h/2 k1),
//!                                              k3 = f(s + h/2 k2), k4 = f(s + h k3)
//! ```
//!
//! and `N` steps give the discrete flow map `φ(s0, h, p) = Φ_h^N(s0)`. A periodic orbit of the
//! discrete map (the shooting method of `squeal-analysis`' `cycles`) needs its derivatives:
//! the state Jacobian `∂φ/∂s0` (the monodromy matrix of one period), `∂φ/∂h` (the period enters
//! through the step, `h = T/N`) and `∂φ/∂p` (the continuation parameter). They are the exact
//! derivatives *of the discrete map*, not of the exact flow: the model's force code is generic
//! over its scalar (`Model::forces_prepared<D>`), so the same RK4 arithmetic run on dual numbers
//! `s0 + Σ_j ε_j v_j`, `h + ε η` carries the directional derivatives along with the values
//! (forward-mode automatic differentiation). Nothing is differenced.
//!
//! The directions travel [`LANES`] at a time in `DualSVec64<LANES>` numbers: one pass of the
//! force code per stage evaluates the values once and the eight directional derivatives beside
//! them (the transcendental functions once, `squeal_runtime::elementary`), so the state
//! Jacobian of an 17-state model with the `h` and `p` columns takes three passes.
//!
//! The parameter is not a dual number in the force code (parameters are `f64`): its direction
//! gets `∂f/∂p` at the stage state added to its lane after each stage evaluation,
//! `f(s + ε ṡ_p, p + ε) = f(s, p) + ε (∂f/∂s · ṡ_p + ∂f/∂p)`, which is again the exact chain
//! rule of the step. The caller supplies `∂f/∂p` at a state (the analyses:
//! [`crate::jacobian::Workspace::param_jacobian`]).
//!
//! The arithmetic is that of `integrate::Rk4Buffers::step` operation for operation, so the
//! values are those of `squeal simulate`'s RK4 run of the same step (tested).

use std::marker::PhantomData;

use nalgebra::SVector;
use num_dual::{Derivative, DualNum, DualSVec64};

use crate::integrate::{state_component_name, IntegrateError};
use crate::jacobian::EvalError;
use crate::model::{Model, Regime};

/// Directions carried per pass of the force code.
pub const LANES: usize = 8;

/// A state component with [`LANES`] directional derivatives.
pub type Lane = DualSVec64<LANES>;

/// `∂f/∂p` at a state: the caller's parameter derivative of the right-hand side (writes
/// `N_STATE` values into its second argument).
pub type ParamRhsDerivative<'a> = &'a mut dyn FnMut(&[f64], &mut [f64]);

/// The discrete flow map after [`FlowDerivative::flow_jacobian`] and its derivatives.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlowJacobian {
    /// `φ(s0)`: the state after the steps.
    pub end: Vec<f64>,
    /// `∂φ_i/∂s0_j` at `i * n + j` (row-major `n × n`).
    pub d_state: Vec<f64>,
    /// `∂φ/∂h` (length n): the derivative with respect to the step size.
    pub d_step: Vec<f64>,
    /// `∂φ/∂p` (length n) when a parameter derivative was given, else empty.
    pub d_param: Vec<f64>,
}

/// RK4 stage buffers of one scalar type.
#[derive(Debug, Clone)]
struct Stages<D> {
    s: Vec<D>,
    k1: Vec<D>,
    k2: Vec<D>,
    k3: Vec<D>,
    k4: Vec<D>,
    tmp: Vec<D>,
}

impl<D: Clone> Stages<D> {
    fn new(n: usize, zero: D) -> Self {
        Stages {
            s: vec![zero.clone(); n],
            k1: vec![zero.clone(); n],
            k2: vec![zero.clone(); n],
            k3: vec![zero.clone(); n],
            k4: vec![zero.clone(); n],
            tmp: vec![zero; n],
        }
    }
}

/// The right-hand side `f(s) = [q̇, M⁻¹ F, G]` and RK4 steps of one model and parameter set
/// in any dual scalar, and the exact derivatives of the discrete flow map. Owns every buffer.
pub struct FlowDerivative<M: Model> {
    params: M::Params,
    prepared: Vec<f64>,
    inv_mass: Vec<f64>,
    /// Cholesky factor of M (row-major, lower) when M is not diagonal; empty otherwise.
    mass_factor: Vec<f64>,
    lanes: Stages<Lane>,
    real: Vec<f64>,
    fp: Vec<f64>,
    _model: PhantomData<fn() -> M>,
}

impl<M: Model> std::fmt::Debug for FlowDerivative<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FlowDerivative")
            .field("model", &M::NAME)
            .finish_non_exhaustive()
    }
}

impl<M: Model> Clone for FlowDerivative<M> {
    fn clone(&self) -> Self {
        FlowDerivative {
            params: self.params.clone(),
            prepared: self.prepared.clone(),
            inv_mass: self.inv_mass.clone(),
            mass_factor: self.mass_factor.clone(),
            lanes: self.lanes.clone(),
            real: self.real.clone(),
            fp: self.fp.clone(),
            _model: PhantomData,
        }
    }
}

impl<M: Model> FlowDerivative<M> {
    /// For the parameter set `params`; fails as [`crate::jacobian::Workspace::new`] does on a
    /// mass that is not finite and positive or a mass matrix that is not positive definite.
    pub fn new(params: M::Params) -> Result<Self, EvalError> {
        let (n2, n) = (M::N2, M::N_STATE);
        let mut m = vec![0.0; n2];
        M::mass_diag(&params, &mut m);
        let mut inv_mass = vec![0.0; n2];
        for (i, (&mi, inv)) in m.iter().zip(inv_mass.iter_mut()).enumerate() {
            if !(mi.is_finite() && mi > 0.0) {
                return Err(EvalError::BadMass {
                    dof: M::dofs().get(i).map_or("?", |d| d.name),
                    value: mi,
                });
            }
            *inv = 1.0 / mi;
        }
        let mut mass_factor = Vec::new();
        if !M::MASS_DIAGONAL {
            mass_factor = vec![0.0; n2 * n2];
            M::mass_matrix(&params, &mut mass_factor);
            crate::cholesky::cholesky_factor(&mut mass_factor, n2).map_err(|(i, pivot)| {
                EvalError::MassNotDefinite {
                    dof: M::dofs().get(i).map_or("?", |d| d.name),
                    pivot,
                }
            })?;
        }
        Ok(FlowDerivative {
            prepared: M::prepare(&params),
            params,
            inv_mass,
            mass_factor,
            lanes: Stages::new(n, Lane::from(0.0)),
            real: vec![0.0; n],
            fp: vec![0.0; n],
            _model: PhantomData,
        })
    }

    /// The parameter set.
    pub fn params(&self) -> &M::Params {
        &self.params
    }

    /// `ds = f(s)` in the scalar `D` (for `D = f64` the values of
    /// [`crate::jacobian::Workspace::rhs`]).
    pub fn rhs<D: DualNum<Primitive = f64> + Copy>(&self, regime: Regime, s: &[D], ds: &mut [D]) {
        rhs_in::<M, D>(
            &self.params,
            &self.prepared,
            &self.inv_mass,
            &self.mass_factor,
            regime,
            s,
            ds,
        );
    }

    /// The discrete flow map of `steps` RK4 steps of size `h` from `s0` (length `N_STATE`) in
    /// `regime`, with its exact derivatives with respect to `s0`, `h` and — when `param` gives
    /// `∂f/∂p` at a state — the parameter (module docs). Fails on a non-finite state (naming the
    /// step and the component) or an invalid `h`, `steps` or length.
    pub fn flow_jacobian(
        &mut self,
        regime: Regime,
        s0: &[f64],
        h: f64,
        steps: u64,
        mut param: Option<ParamRhsDerivative<'_>>,
        out: &mut FlowJacobian,
    ) -> Result<(), IntegrateError> {
        let n = M::N_STATE;
        if s0.len() != n {
            return Err(IntegrateError::Length {
                got: s0.len(),
                expected: n,
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(IntegrateError::Setting {
                name: "h",
                value: h,
                reason: "must be finite and > 0",
            });
        }
        if steps == 0 {
            return Err(IntegrateError::Setting {
                name: "steps",
                value: 0.0,
                reason: "must be ≥ 1",
            });
        }
        let with_param = param.is_some();
        let directions = n + 1 + usize::from(with_param);
        out.end.resize(n, 0.0);
        out.d_state.resize(n * n, 0.0);
        out.d_step.resize(n, 0.0);
        if with_param {
            out.d_param.resize(n, 0.0);
        } else {
            out.d_param.clear();
        }
        for first in (0..directions).step_by(LANES) {
            // lane j carries direction first + j: state e_i (i < n), the step (n), the parameter
            let dir = |j: usize| first + j;
            for (i, x) in self.lanes.s.iter_mut().enumerate() {
                let mut e = SVector::<f64, LANES>::zeros();
                for j in 0..LANES {
                    if dir(j) == i {
                        e[j] = 1.0;
                    }
                }
                *x = Lane::new(s0[i], Derivative::some(e));
            }
            let mut eh = SVector::<f64, LANES>::zeros();
            let mut param_lane = None;
            for j in 0..LANES {
                if dir(j) == n {
                    eh[j] = 1.0;
                }
                if with_param && dir(j) == n + 1 {
                    param_lane = Some(j);
                }
            }
            let hd = Lane::new(h, Derivative::some(eh));
            for step in 1..=steps {
                let Self {
                    params,
                    prepared,
                    inv_mass,
                    mass_factor,
                    lanes,
                    real,
                    fp,
                    ..
                } = self;
                let f = |s: &[Lane], k: &mut [Lane]| {
                    rhs_in::<M, Lane>(params, prepared, inv_mass, mass_factor, regime, s, k);
                    if let (Some(j), Some(dfdp)) = (param_lane, param.as_mut()) {
                        for (r, x) in real.iter_mut().zip(s) {
                            *r = x.re;
                        }
                        dfdp(real, fp);
                        for (k, &d) in k.iter_mut().zip(fp.iter()) {
                            add_to_lane(k, j, d);
                        }
                    }
                };
                rk4_step_in(lanes, hd, f);
                if let Some(i) = lanes.s.iter().position(|x| !x.re.is_finite()) {
                    return Err(IntegrateError::NonFinite {
                        time: h * step as f64,
                        step,
                        dof: state_component_name::<M>(i),
                        value: lanes.s[i].re,
                    });
                }
            }
            for (i, x) in self.lanes.s.iter().enumerate() {
                let eps = x.eps.0.unwrap_or_else(SVector::zeros);
                if first == 0 {
                    out.end[i] = x.re;
                }
                for j in 0..LANES {
                    let d = dir(j);
                    if d < n {
                        out.d_state[i * n + d] = eps[j];
                    } else if d == n {
                        out.d_step[i] = eps[j];
                    } else if with_param && d == n + 1 {
                        out.d_param[i] = eps[j];
                    }
                }
            }
        }
        Ok(())
    }
}

/// Add `d` to directional derivative `j` of `x`.
fn add_to_lane(x: &mut Lane, j: usize, d: f64) {
    let mut e = x.eps.0.unwrap_or_else(SVector::zeros);
    e[j] += d;
    x.eps = Derivative::some(e);
}

/// `ds = f(s) = [q̇, M⁻¹ F, G]` in the scalar `D`, with the arithmetic of
/// [`crate::jacobian::Workspace::rhs`].
fn rhs_in<M: Model, D: DualNum<Primitive = f64> + Copy>(
    params: &M::Params,
    prepared: &[f64],
    inv_mass: &[f64],
    mass_factor: &[f64],
    regime: Regime,
    s: &[D],
    ds: &mut [D],
) {
    let n2 = M::N2;
    let (dq, rest) = ds.split_at_mut(n2);
    let (dv, dz) = rest.split_at_mut(n2);
    M::forces_prepared(params, prepared, regime, s, dv, dz);
    dq.copy_from_slice(&s[n2..2 * n2]);
    if M::MASS_DIAGONAL {
        for (d, &im) in dv.iter_mut().zip(inv_mass) {
            *d *= im;
        }
    } else {
        cholesky_solve_in(mass_factor, n2, dv);
    }
}

/// `L Lᵀ x = b` for a vector of `D` with the `f64` factor `l`, in the order of
/// [`crate::cholesky::cholesky_solve`].
fn cholesky_solve_in<D: DualNum<Primitive = f64> + Copy>(l: &[f64], n: usize, b: &mut [D]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= b[k] * l[i * n + k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= b[k] * l[k * n + i];
        }
        b[i] = s / l[i * n + i];
    }
}

/// One RK4 step of size `h` on `st.s` in place, `f(s, k)` the right-hand side, in the order of
/// operations of `integrate::Rk4Buffers::step`.
fn rk4_step_in<D, F>(st: &mut Stages<D>, h: D, mut f: F)
where
    D: DualNum<Primitive = f64> + Copy,
    F: FnMut(&[D], &mut [D]),
{
    let Stages {
        s,
        k1,
        k2,
        k3,
        k4,
        tmp,
    } = st;
    let h2 = h * 0.5;
    f(s, k1);
    stage(tmp, s, h2, k1);
    f(tmp, k2);
    stage(tmp, s, h2, k2);
    f(tmp, k3);
    stage(tmp, s, h, k3);
    f(tmp, k4);
    let h6 = h / 6.0;
    for i in 0..s.len() {
        s[i] += h6 * (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]);
    }
}

fn stage<D: DualNum<Primitive = f64> + Copy>(out: &mut [D], s: &[D], a: D, k: &[D]) {
    for ((o, &x), &k) in out.iter_mut().zip(s).zip(k) {
        *o = x + a * k;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_add_to_one_direction() {
        let mut x = Lane::from(2.0);
        add_to_lane(&mut x, 3, 1.5);
        add_to_lane(&mut x, 3, 0.5);
        let e = x.eps.0.unwrap();
        assert_eq!((x.re, e[3], e[0]), (2.0, 2.0, 0.0));
    }
}
