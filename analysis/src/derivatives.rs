//! Exact derivatives of a model's equations of motion at a state, for the augmented systems of
//! continuation and for the normal-form coefficient of a Hopf point.
//!
//! The continuation works with the mass-free residual of the first-order system
//!
//! ```text
//! R(s, p) = [ q̇ ;  F(q, q̇, z) ;  G(q, q̇, z) ],     E ṡ = R(s, p),     E = diag(I, M, I)
//! ```
//!
//! (docs/conventions.md, state layout; `ṡ = f(s) = E⁻¹ R` is `Workspace::rhs`), in
//! `Regime::Linearized`: the vector field whose operating points (Eq. 35) and state matrices
//! (Eq. 39) the analyses report. M is constant in the state, so the derivatives of f in the
//! state are those of R times E⁻¹, and every eigen-problem `A v = λ v` of `A = ∂f/∂s` is the
//! pencil `J v = λ E v` of `J = ∂R/∂s`, without M⁻¹.
//!
//! Directional derivatives come from dual numbers through the generated force code
//! (`Model::forces_prepared` is generic over its scalar): `J a` and `J` column by column from
//! first-order duals, the bilinear form `B(a, b) = Σ ∂²R/∂s_j∂s_k a_j b_k` from hyper-dual
//! numbers (ε₁ along a, ε₂ along b: the ε₁ε₂ part), the trilinear form
//! `C(a, b, c) = Σ ∂³R/∂s_j∂s_k∂s_l a_j b_k c_l` from hyper-hyper-dual numbers (the ε₁ε₂ε₃
//! part). The elementary functions of the force code carry closed-form derivatives up to third
//! order (`squeal_runtime::elementary`), so all three are exact. The parameter derivatives come
//! the same way from the force and mass code with the parameters as dual numbers
//! (`Model::forces_params`, `Model::mass_matrix_params`).

use squeal_runtime::jacobian::{EvalError, Workspace};
use squeal_runtime::num_dual::{Dual64, HyperDual64, HyperHyperDual64};
use squeal_runtime::{Model, ParamSet, Regime};

use crate::error::{Error, Result};

/// The regime of every continuation: operating points and eigenvalues are those of the
/// linearization (docs/conventions.md, "Two regimes").
pub const REGIME: Regime = Regime::Linearized;

pub(crate) fn eval_err(e: EvalError) -> Error {
    Error::analysis(e.to_string())
}

/// Derivatives of one model's `R(s, p)` with a changing parameter set: the runtime's
/// [`Workspace`] (residual, reduced Jacobian, state matrix) and the higher-order dual buffers.
pub struct Jets<M: Model> {
    pub(crate) ws: Workspace<M>,
    prepared: Vec<f64>,
    /// M, row-major n2 × n2.
    mass: Vec<f64>,
    d1: Vec<Dual64>,
    d1f: Vec<Dual64>,
    d1r: Vec<Dual64>,
    d2: Vec<HyperDual64>,
    d2f: Vec<HyperDual64>,
    d2r: Vec<HyperDual64>,
    d3: Vec<HyperHyperDual64>,
    d3f: Vec<HyperHyperDual64>,
    d3r: Vec<HyperHyperDual64>,
    fbuf: Vec<f64>,
    rbuf: Vec<f64>,
    /// The parameters as duals for `Model::forces_params` / `mass_matrix_params`.
    p1: Vec<Dual64>,
    p2: Vec<HyperDual64>,
    mass_d: Vec<Dual64>,
    target_cache: Vec<(String, Vec<usize>)>,
}

impl<M: Model> Jets<M> {
    /// Derivatives for the parameter set `p` (validated by the caller).
    pub fn new(p: M::Params) -> Result<Self> {
        let (n, n2, n1) = (M::N_STATE, M::N2, M::N1);
        let np = <M::Params as ParamSet>::info().len();
        let mut mass = vec![0.0; n2 * n2];
        M::mass_matrix(&p, &mut mass);
        Ok(Jets {
            prepared: M::prepare(&p),
            ws: Workspace::new(p).map_err(eval_err)?,
            mass,
            d1: vec![Dual64::from(0.0); n],
            d1f: vec![Dual64::from(0.0); n2],
            d1r: vec![Dual64::from(0.0); n1],
            d2: vec![HyperDual64::from(0.0); n],
            d2f: vec![HyperDual64::from(0.0); n2],
            d2r: vec![HyperDual64::from(0.0); n1],
            d3: vec![HyperHyperDual64::from(0.0); n],
            d3f: vec![HyperHyperDual64::from(0.0); n2],
            d3r: vec![HyperHyperDual64::from(0.0); n1],
            fbuf: vec![0.0; n2],
            rbuf: vec![0.0; n1],
            p1: vec![Dual64::from(0.0); np],
            p2: vec![HyperDual64::from(0.0); np],
            mass_d: vec![Dual64::from(0.0); n2 * n2],
            target_cache: Vec::new(),
        })
    }

    /// The parameter set.
    pub fn params(&self) -> &M::Params {
        self.ws.params()
    }

    /// Replace the parameter set.
    pub fn set_params(&mut self, p: M::Params) -> Result<()> {
        M::mass_matrix(&p, &mut self.mass);
        self.prepared = M::prepare(&p);
        self.ws.set_params(p).map_err(eval_err)
    }

    /// Set the parameter `name` (every copy of a per-instance name) to `value`.
    pub fn set_param(&mut self, name: &str, value: f64) -> Result<()> {
        let mut p = self.ws.params().clone();
        if squeal_input::params::set_value(&mut p, name, value) == 0 {
            return Err(Error::input(format!("the model has no parameter `{name}`")));
        }
        self.set_params(p)
    }

    /// The value of parameter `name` (the first copy of a per-instance name).
    pub fn param(&self, name: &str) -> f64 {
        param_value(self.ws.params(), name)
    }

    /// `R(s)` (length N_STATE).
    pub fn residual(&mut self, s: &[f64], out: &mut [f64]) {
        let n2 = M::N2;
        M::forces_prepared(
            self.ws.params(),
            &self.prepared,
            REGIME,
            s,
            &mut self.fbuf,
            &mut self.rbuf,
        );
        out[..n2].copy_from_slice(&s[n2..2 * n2]);
        out[n2..2 * n2].copy_from_slice(&self.fbuf);
        out[2 * n2..].copy_from_slice(&self.rbuf);
    }

    /// `J a` at `s` (one first-order dual pass): the derivative of R along `a`.
    pub fn jac_times(&mut self, s: &[f64], a: &[f64], out: &mut [f64]) {
        let n2 = M::N2;
        for ((d, &v), &e) in self.d1.iter_mut().zip(s).zip(a) {
            *d = Dual64::new(v, e);
        }
        M::forces_prepared(
            self.ws.params(),
            &self.prepared,
            REGIME,
            &self.d1,
            &mut self.d1f,
            &mut self.d1r,
        );
        out[..n2].copy_from_slice(&a[n2..2 * n2]);
        for (o, f) in out[n2..2 * n2].iter_mut().zip(&self.d1f) {
            *o = f.eps;
        }
        for (o, g) in out[2 * n2..].iter_mut().zip(&self.d1r) {
            *o = g.eps;
        }
    }

    /// `J = ∂R/∂s` (row-major N²) and `H = B(·, v)` (row-major N², column j = `B(e_j, v)`) at
    /// `s`: one hyper-dual pass per column, ε₁ along `e_j`, ε₂ along `v`.
    pub fn jac_and_bilinear(&mut self, s: &[f64], v: &[f64], jac: &mut [f64], h: &mut [f64]) {
        let (n, n2) = (M::N_STATE, M::N2);
        for ((d, &x), &e) in self.d2.iter_mut().zip(s).zip(v) {
            *d = HyperDual64::new(x, 0.0, e, 0.0);
        }
        for j in 0..n {
            self.d2[j].eps1 = 1.0;
            M::forces_prepared(
                self.ws.params(),
                &self.prepared,
                REGIME,
                &self.d2,
                &mut self.d2f,
                &mut self.d2r,
            );
            self.d2[j].eps1 = 0.0;
            for i in 0..n2 {
                jac[i * n + j] = if j == n2 + i { 1.0 } else { 0.0 };
                h[i * n + j] = 0.0;
            }
            for (i, f) in self.d2f.iter().enumerate() {
                jac[(n2 + i) * n + j] = f.eps1;
                h[(n2 + i) * n + j] = f.eps1eps2;
            }
            for (k, g) in self.d2r.iter().enumerate() {
                jac[(2 * n2 + k) * n + j] = g.eps1;
                h[(2 * n2 + k) * n + j] = g.eps1eps2;
            }
        }
    }

    /// `J = ∂R/∂s` at `s` (row-major N²), one first-order dual pass per column.
    pub fn jacobian(&mut self, s: &[f64], jac: &mut [f64]) {
        let (n, n2) = (M::N_STATE, M::N2);
        for (d, &x) in self.d1.iter_mut().zip(s) {
            *d = Dual64::new(x, 0.0);
        }
        for j in 0..n {
            self.d1[j].eps = 1.0;
            M::forces_prepared(
                self.ws.params(),
                &self.prepared,
                REGIME,
                &self.d1,
                &mut self.d1f,
                &mut self.d1r,
            );
            self.d1[j].eps = 0.0;
            for i in 0..n2 {
                jac[i * n + j] = if j == n2 + i { 1.0 } else { 0.0 };
            }
            for (i, f) in self.d1f.iter().enumerate() {
                jac[(n2 + i) * n + j] = f.eps;
            }
            for (k, g) in self.d1r.iter().enumerate() {
                jac[(2 * n2 + k) * n + j] = g.eps;
            }
        }
    }

    /// The bilinear form `B(a, b)` of R at `s` (one hyper-dual pass).
    pub fn bilinear(&mut self, s: &[f64], a: &[f64], b: &[f64], out: &mut [f64]) {
        let n2 = M::N2;
        for (((d, &x), &u), &w) in self.d2.iter_mut().zip(s).zip(a).zip(b) {
            *d = HyperDual64::new(x, u, w, 0.0);
        }
        M::forces_prepared(
            self.ws.params(),
            &self.prepared,
            REGIME,
            &self.d2,
            &mut self.d2f,
            &mut self.d2r,
        );
        out[..n2].fill(0.0);
        for (o, f) in out[n2..2 * n2].iter_mut().zip(&self.d2f) {
            *o = f.eps1eps2;
        }
        for (o, g) in out[2 * n2..].iter_mut().zip(&self.d2r) {
            *o = g.eps1eps2;
        }
    }

    /// The trilinear form `C(a, b, c)` of R at `s` (one hyper-hyper-dual pass).
    pub fn trilinear(&mut self, s: &[f64], a: &[f64], b: &[f64], c: &[f64], out: &mut [f64]) {
        let n2 = M::N2;
        for (i, d) in self.d3.iter_mut().enumerate() {
            *d = HyperHyperDual64::new(s[i], a[i], b[i], c[i], 0.0, 0.0, 0.0, 0.0);
        }
        M::forces_prepared(
            self.ws.params(),
            &self.prepared,
            REGIME,
            &self.d3,
            &mut self.d3f,
            &mut self.d3r,
        );
        out[..n2].fill(0.0);
        for (o, f) in out[n2..2 * n2].iter_mut().zip(&self.d3f) {
            *o = f.eps1eps2eps3;
        }
        for (o, g) in out[2 * n2..].iter_mut().zip(&self.d3r) {
            *o = g.eps1eps2eps3;
        }
    }

    /// `E v` (length N_STATE), E = diag(I, M, I).
    pub fn mass_times(&self, v: &[f64], out: &mut [f64]) {
        mass_times::<M>(&self.mass, v, out);
    }

    /// E, row-major N².
    pub fn mass_full(&self, out: &mut [f64]) {
        let (n, n2) = (M::N_STATE, M::N2);
        out.fill(0.0);
        for i in 0..n {
            out[i * n + i] = 1.0;
        }
        for i in 0..n2 {
            for j in 0..n2 {
                out[(n2 + i) * n + n2 + j] = self.mass[i * n2 + j];
            }
        }
    }

    /// The derivatives in the parameter `name` at `s`: `R_p` into `rp` and, for every
    /// direction `d` of `dirs`, `(J d)_p` into `jp[k]` and `E_p d` into `ep[k]` (all length
    /// N_STATE). A name with several copies (per-instance, family) moves them together: the
    /// sum of their partial derivatives.
    ///
    /// Exact: the model's force code with the parameters as dual numbers
    /// (`Model::forces_params`; ε₁ on every copy of the parameter, ε₂ along `d` in the state —
    /// the ε₁ part is `R_p`, the ε₁ε₂ part `(J d)_p`) and its mass matrix likewise
    /// (`Model::mass_matrix_params`).
    pub fn param_derivatives(
        &mut self,
        name: &str,
        s: &[f64],
        dirs: &[&[f64]],
        rp: &mut [f64],
        jp: &mut [Vec<f64>],
        ep: &mut [Vec<f64>],
    ) -> Result<()> {
        let (n, n2) = (M::N_STATE, M::N2);
        let targets = self.targets(name)?;
        let values = self.ws.param_values();
        rp[..n2].fill(0.0);
        if dirs.is_empty() {
            for (d, &v) in self.p1.iter_mut().zip(values) {
                *d = Dual64::from(v);
            }
            for &k in &targets {
                self.p1[k].eps = 1.0;
            }
            for (d, &x) in self.d1.iter_mut().zip(s) {
                *d = Dual64::from(x);
            }
            M::forces_params(
                self.ws.params(),
                &self.p1,
                REGIME,
                &self.d1,
                &mut self.d1f,
                &mut self.d1r,
            );
            for (o, f) in rp[n2..2 * n2].iter_mut().zip(&self.d1f) {
                *o = f.eps;
            }
            for (o, g) in rp[2 * n2..].iter_mut().zip(&self.d1r) {
                *o = g.eps;
            }
            return Ok(());
        }
        for (d, &v) in self.p2.iter_mut().zip(values) {
            *d = HyperDual64::from(v);
        }
        for &k in &targets {
            self.p2[k].eps1 = 1.0;
        }
        for (k, dir) in dirs.iter().enumerate() {
            for ((h, &x), &e) in self.d2.iter_mut().zip(s).zip(dir.iter()) {
                *h = HyperDual64::new(x, 0.0, e, 0.0);
            }
            M::forces_params(
                self.ws.params(),
                &self.p2,
                REGIME,
                &self.d2,
                &mut self.d2f,
                &mut self.d2r,
            );
            jp[k][..n2].fill(0.0);
            for (i, f) in self.d2f.iter().enumerate() {
                if k == 0 {
                    rp[n2 + i] = f.eps1;
                }
                jp[k][n2 + i] = f.eps1eps2;
            }
            for (i, g) in self.d2r.iter().enumerate() {
                if k == 0 {
                    rp[2 * n2 + i] = g.eps1;
                }
                jp[k][2 * n2 + i] = g.eps1eps2;
            }
        }
        // E_p d = [0, M_p d_v, 0]
        for (d, &v) in self.p1.iter_mut().zip(values) {
            *d = Dual64::from(v);
        }
        for &k in &targets {
            self.p1[k].eps = 1.0;
        }
        M::mass_matrix_params(self.ws.params(), &self.p1, &mut self.mass_d);
        for (k, dir) in dirs.iter().enumerate() {
            ep[k][..n].fill(0.0);
            for i in 0..n2 {
                ep[k][n2 + i] = (0..n2)
                    .map(|j| self.mass_d[i * n2 + j].eps * dir[n2 + j])
                    .sum();
            }
        }
        Ok(())
    }

    /// The indices (`ParamSet::info` order) of the parameters `name` sets, cached.
    fn targets(&mut self, name: &str) -> Result<Vec<usize>> {
        if let Some((_, t)) = self.target_cache.iter().find(|(n, _)| n == name) {
            return Ok(t.clone());
        }
        let info = <M::Params as ParamSet>::info();
        let idx: Vec<usize> = if let Some(k) = info.iter().position(|i| i.name == name) {
            vec![k]
        } else {
            crate::params::targets_or_none::<M::Params>(name)
                .into_iter()
                .filter_map(|t| info.iter().position(|i| i.name == t))
                .collect()
        };
        if idx.is_empty() {
            return Err(Error::input(format!("the model has no parameter `{name}`")));
        }
        if let Some(&k) = idx
            .iter()
            .find(|&&k| !<M::Params as ParamSet>::is_differentiable(info[k].name))
        {
            return Err(Error::input(format!(
                "`{}` is a discrete selector: it has no derivative",
                info[k].name
            )));
        }
        self.target_cache.push((name.to_string(), idx.clone()));
        Ok(idx)
    }
}

/// `E v` for the mass matrix `mass` (row-major n2 × n2) of model `M`.
pub(crate) fn mass_times<M: Model>(mass: &[f64], v: &[f64], out: &mut [f64]) {
    let n2 = M::N2;
    out.copy_from_slice(v);
    for i in 0..n2 {
        out[n2 + i] = (0..n2).map(|j| mass[i * n2 + j] * v[n2 + j]).sum();
    }
}

/// The value of parameter `name` of `p`: the parameter itself, else its first copy (a family's
/// first element, a per-instance parameter's first instance); NaN if there is none.
pub fn param_value<P: ParamSet>(p: &P, name: &str) -> f64 {
    p.get(name)
        .or_else(|| {
            crate::params::targets_or_none::<P>(name)
                .into_iter()
                .next()
                .and_then(|t| p.get(t))
        })
        .unwrap_or(f64::NAN)
}
