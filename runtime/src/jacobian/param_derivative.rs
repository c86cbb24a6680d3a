//! Exact parameter derivatives of the first-order right-hand side and of the state matrix.
//!
//! With `f(s, p) = [q̇, M(p)⁻¹ F(s, p), G(s, p)]` (paper Eq. 29 as a first-order system,
//! [`super`]) the derivative in parameter `p_k` at fixed state is
//!
//! ```text
//! ∂f/∂p_k = [0,  M⁻¹ (∂F/∂p_k − ∂M/∂p_k · q̈),  ∂G/∂p_k],      q̈ = M⁻¹ F
//! ```
//!
//! (the mass matrix's dependence through `d(M⁻¹)/dp = −M⁻¹ (∂M/∂p) M⁻¹`). `∂F/∂p`, `∂G/∂p` and
//! `∂M/∂p` come from the model's force and mass code with the parameters as dual numbers
//! ([`Model::forces_params`], [`Model::mass_matrix_params`]), [`PARAM_CHUNK`] parameters per
//! forward pass (`DualSVec64`).
//!
//! The total derivative of the state matrix `A = ∂f/∂s` along a path `s(p) = s + δs_k p_k`
//! applied to a direction `u` (what eigenvalue sensitivities need when the operating point moves
//! with the parameter) is the mixed second derivative
//!
//! ```text
//! d/dp_k (A u) = [0,  M⁻¹ (D²F[u, (δs_k, e_k)] − ∂M/∂p_k · M⁻¹ ∂F/∂s u),  D²G[u, (δs_k, e_k)]]
//! ```
//!
//! from one hyper-dual pass (`HyperDualSVec64`: ε₁ along the directions `u`, ε₂ along
//! `(δs_k, e_k)`), two directions and [`MIXED_PARAM_CHUNK`] parameters per pass. No finite
//! differences anywhere; a discrete selector ([`ParamSet::is_differentiable`] false) has no
//! derivative and is refused.
//!
//! # Infinite slopes
//!
//! Where the force code has an infinite slope in a parameter — `√U` at `U = 0` (the
//! describing-function resistance of the hydraulic models grows as `U^0.75` with the amplitude
//! `U_ring`, 0 by default) — the chain rule multiplies that infinite derivative with every
//! direction of the pass, and `0 · ∞ = NaN` would reach the columns of the other parameters
//! of the pass. A pass with a derivative that is not finite is therefore repeated one parameter
//! at a time: the columns of every other parameter are exact, those of the parameter with the
//! infinite slope are not finite (it has no derivative there, and the callers say so).
//!
//! These functions allocate their dual buffers per call (a few kB): they serve sensitivity
//! analyses and continuation, not the integrators' hot loop.

use super::Workspace;
use crate::model::{Model, ParamSet, Regime};
use nalgebra::{Const, SMatrix, SVector};
use num_dual::{Derivative, DualVec, HyperDualVec};

/// Parameters per forward pass of the first derivatives ([`Workspace::param_jacobian`]).
pub const PARAM_CHUNK: usize = 8;
/// Parameters per hyper-dual pass of [`Workspace::state_matrix_param_derivative`] (with two
/// state directions per pass).
pub const MIXED_PARAM_CHUNK: usize = 4;

type D1 = DualVec<f64, Const<PARAM_CHUNK>>;
type H2 = HyperDualVec<f64, Const<2>, Const<MIXED_PARAM_CHUNK>>;

fn eps1<const P: usize>(x: &DualVec<f64, Const<P>>, c: usize) -> f64 {
    x.eps.0.as_ref().map_or(0.0, |v| v[c])
}

impl<M: Model> Workspace<M> {
    /// Every parameter's value in `ParamSet::info` order (the `pv` of `Model::forces_params`).
    pub fn param_values(&self) -> &[f64] {
        &self.param_values
    }

    fn check_params(&self, ks: &[usize]) {
        let info = <M::Params as ParamSet>::info();
        for &k in ks {
            assert!(
                k < info.len(),
                "parameter index {k} out of range: {} has {} parameters",
                M::NAME,
                info.len()
            );
            assert!(
                <M::Params as ParamSet>::is_differentiable(info[k].name),
                "parameter `{}` of {} is a discrete selector (named values): it has no derivative",
                info[k].name,
                M::NAME
            );
        }
    }

    /// `∂f/∂p_k` (length `N_STATE`) of the first-order right-hand side at `state` (module
    /// docs): zeros in the q rows, `M⁻¹(∂F/∂p_k − ∂M/∂p_k q̈)` in the q̇ rows, `∂G/∂p_k` in the
    /// z rows; `k` indexes `ParamSet::info`.
    ///
    /// # Panics
    ///
    /// If a slice has the wrong length, `k` is out of range or parameter `k` is a discrete
    /// selector (`ParamSet::is_differentiable`).
    pub fn param_derivative(&mut self, regime: Regime, state: &[f64], k: usize, out: &mut [f64]) {
        self.param_jacobian(regime, state, &[k], out);
    }

    /// The columns `∂f/∂p_k` for every `k` of `ks` ([`Self::param_derivative`]), row-major
    /// `N_STATE × ks.len()` (`out[i * ks.len() + c] = ∂f_i/∂p_{ks[c]}`), [`PARAM_CHUNK`]
    /// parameters per forward pass. A parameter with an infinite slope has entries that are
    /// not finite in its own column only (module docs, "Infinite slopes"); so in the other
    /// two entry points.
    ///
    /// # Panics
    ///
    /// As [`Self::param_derivative`].
    pub fn param_jacobian(&mut self, regime: Regime, state: &[f64], ks: &[usize], out: &mut [f64]) {
        let (n2, n) = (M::N2, M::N_STATE);
        let nc = ks.len();
        assert_eq!(state.len(), n, "state must have N_STATE entries");
        assert_eq!(
            out.len(),
            n * nc,
            "output must have N_STATE × ks.len() entries"
        );
        self.check_params(ks);
        let mut qdd = vec![0.0; n2];
        let mut col = vec![0.0; n2];
        for (j0, chunk, pass) in self.first_order_passes(regime, state, ks, true) {
            // q̈ = M⁻¹ F
            for (a, f) in qdd.iter_mut().zip(&pass.force) {
                *a = f.re;
            }
            self.apply_inv_mass(&mut qdd);
            for c in 0..chunk {
                let j = j0 + c;
                for (i, (ci, f)) in col.iter_mut().zip(&pass.force).enumerate() {
                    let mut v = eps1(f, c);
                    for (l, a) in qdd.iter().enumerate() {
                        let mk = eps1(&pass.mass[i * n2 + l], c);
                        if mk != 0.0 {
                            v -= mk * a;
                        }
                    }
                    *ci = v;
                }
                self.apply_inv_mass(&mut col);
                for i in 0..n2 {
                    out[i * nc + j] = 0.0;
                    out[(n2 + i) * nc + j] = col[i];
                }
                for (k, g) in pass.rate.iter().enumerate() {
                    out[(2 * n2 + k) * nc + j] = eps1(g, c);
                }
            }
        }
    }

    /// `∂r/∂p_k` of the operating-point residual ([`Self::residual`], paper Eq. 35: `r = [F(q,
    /// 0, z), G(q, 0, z)]`, no mass) at the unknowns `x = [q, z]` for every `k` of `ks`,
    /// row-major `(n2 + n1) × ks.len()`. With the residual Jacobian `∂r/∂x` the operating
    /// point's shift is `dx/dp = −(∂r/∂x)⁻¹ ∂r/∂p` (implicit-function theorem).
    ///
    /// # Panics
    ///
    /// As [`Self::param_derivative`].
    pub fn residual_param_jacobian(
        &mut self,
        regime: Regime,
        x: &[f64],
        ks: &[usize],
        out: &mut [f64],
    ) {
        let (n2, n1) = (M::N2, M::N1);
        let (m, nc) = (n2 + n1, ks.len());
        assert_eq!(
            x.len(),
            m,
            "operating-point unknowns must have n2 + n1 entries"
        );
        assert_eq!(
            out.len(),
            m * nc,
            "output must have (n2 + n1) × ks.len() entries"
        );
        self.check_params(ks);
        let mut state = vec![0.0; M::N_STATE];
        super::expand_unknowns::<M>(x, &mut state);
        for (j0, chunk, pass) in self.first_order_passes(regime, &state, ks, false) {
            for c in 0..chunk {
                let j = j0 + c;
                for (i, f) in pass.force.iter().enumerate() {
                    out[i * nc + j] = eps1(f, c);
                }
                for (k, g) in pass.rate.iter().enumerate() {
                    out[(n2 + k) * nc + j] = eps1(g, c);
                }
            }
        }
    }

    /// The forward passes over the parameters `ks`, [`PARAM_CHUNK`] per pass, as `(first
    /// column, number of parameters, pass)`: parameter `ks[first + c]` is direction `c` of the
    /// pass. A pass with a derivative that is not finite is repeated one parameter at a time
    /// (module docs, "Infinite slopes").
    fn first_order_passes(
        &self,
        regime: Regime,
        state: &[f64],
        ks: &[usize],
        mass: bool,
    ) -> Vec<(usize, usize, Pass<D1>)> {
        let mut out = Vec::new();
        for (ci, chunk) in ks.chunks(PARAM_CHUNK).enumerate() {
            let j0 = ci * PARAM_CHUNK;
            let pass = self.first_order_pass(regime, state, chunk, mass);
            let finite = pass
                .force
                .iter()
                .chain(&pass.rate)
                .chain(&pass.mass)
                .all(|d| (0..chunk.len()).all(|c| eps1(d, c).is_finite()));
            if finite || chunk.len() == 1 {
                out.push((j0, chunk.len(), pass));
            } else {
                for (c, k) in chunk.iter().enumerate() {
                    let alone = self.first_order_pass(regime, state, &[*k], mass);
                    out.push((j0 + c, 1, alone));
                }
            }
        }
        out
    }

    /// One forward pass with the parameters of `chunk` (at most [`PARAM_CHUNK`]) as the dual
    /// directions; with `mass` also `∂M/∂p` (`mass_matrix_params`).
    fn first_order_pass(
        &self,
        regime: Regime,
        state: &[f64],
        chunk: &[usize],
        mass: bool,
    ) -> Pass<D1> {
        let (n2, n1) = (M::N2, M::N1);
        let mut pv: Vec<D1> = self.param_values.iter().map(|&v| D1::from(v)).collect();
        for (c, &k) in chunk.iter().enumerate() {
            let mut e = SVector::<f64, PARAM_CHUNK>::zeros();
            e[c] = 1.0;
            pv[k].eps = Derivative::some(e);
        }
        let s: Vec<D1> = state.iter().map(|&v| D1::from(v)).collect();
        let mut force = vec![D1::from(0.0); n2];
        let mut rate = vec![D1::from(0.0); n1];
        M::forces_params(&self.params, &pv, regime, &s, &mut force, &mut rate);
        let mut m = Vec::new();
        if mass {
            m = vec![D1::from(0.0); n2 * n2];
            M::mass_matrix_params(&self.params, &pv, &mut m);
        }
        Pass {
            force,
            rate,
            mass: m,
        }
    }

    /// `x ← M⁻¹ x` (length n2), diagonal or through the Cholesky factor.
    fn apply_inv_mass(&self, x: &mut [f64]) {
        if M::MASS_DIAGONAL {
            for (v, im) in x.iter_mut().zip(&self.inv_mass) {
                *v *= im;
            }
        } else {
            Self::solve_mass(&self.mass_factor, x);
        }
    }

    /// The total derivatives `d/dp_k (A u_j)` of the state matrix `A = ∂f/∂s` (module docs)
    /// along the paths `s + δs_k p_k` for every direction `u_j` and every parameter `k` of `ks`:
    ///
    /// * `us`: the directions, row-major `nu × N_STATE` (direction `j` is
    ///   `us[j * N_STATE..(j + 1) * N_STATE]`);
    /// * `ds`: the state's shift per unit of each parameter, row-major `ks.len() × N_STATE`
    ///   (zeros: at fixed state; an operating point's `dx*/dp_k` expanded with `q̇ = 0` for
    ///   one that moves with the parameter);
    /// * `out`: row-major `ks.len() × nu × N_STATE`, `out[(c * nu + j) * N_STATE + i] =
    ///   [d/dp_{ks[c]} (A u_j)]_i`.
    ///
    /// Two directions and [`MIXED_PARAM_CHUNK`] parameters per hyper-dual pass.
    ///
    /// # Panics
    ///
    /// As [`Self::param_derivative`].
    pub fn state_matrix_param_derivative(
        &mut self,
        regime: Regime,
        state: &[f64],
        us: &[f64],
        ks: &[usize],
        ds: &[f64],
        out: &mut [f64],
    ) {
        let (n2, n) = (M::N2, M::N_STATE);
        assert_eq!(state.len(), n, "state must have N_STATE entries");
        assert_eq!(
            us.len() % n.max(1),
            0,
            "directions must be rows of N_STATE entries"
        );
        let nu = us.len().checked_div(n).unwrap_or(0);
        let nc = ks.len();
        assert_eq!(
            ds.len(),
            nc * n,
            "state shifts must be ks.len() rows of N_STATE entries"
        );
        assert_eq!(
            out.len(),
            nc * nu * n,
            "output must have ks.len() × nu × N_STATE entries"
        );
        self.check_params(ks);
        const P: usize = MIXED_PARAM_CHUNK;
        let mut x1 = vec![[0.0f64; 2]; n2];
        let mut col = vec![0.0; n2];
        let dirs: Vec<usize> = (0..nu).collect();
        for uchunk in dirs.chunks(2) {
            for (ci, chunk) in ks.chunks(P).enumerate() {
                let k0 = ci * P;
                let pass = self.mixed_pass(regime, state, us, uchunk, chunk, &ds[k0 * n..]);
                let finite = pass.force.iter().chain(&pass.rate).all(|d| {
                    d.eps1eps2.0.as_ref().is_none_or(|m| {
                        (0..uchunk.len()).all(|a| (0..chunk.len()).all(|c| m[(a, c)].is_finite()))
                    })
                }) && pass.mass.iter().all(|d| {
                    d.eps2
                        .0
                        .as_ref()
                        .is_none_or(|m| (0..chunk.len()).all(|c| m[(0, c)].is_finite()))
                });
                if finite || chunk.len() == 1 {
                    self.write_mixed(&pass, uchunk, k0, chunk.len(), nu, &mut x1, &mut col, out);
                } else {
                    // one parameter at a time (module docs, "Infinite slopes")
                    for c in 0..chunk.len() {
                        let k = k0 + c;
                        let alone =
                            self.mixed_pass(regime, state, us, uchunk, &chunk[c..=c], &ds[k * n..]);
                        self.write_mixed(&alone, uchunk, k, 1, nu, &mut x1, &mut col, out);
                    }
                }
            }
        }
    }

    /// One hyper-dual pass: ε₁ along the directions `uchunk` of `us` (at most two), ε₂ along
    /// `(δs_k, e_k)` for the parameters of `chunk` (at most [`MIXED_PARAM_CHUNK`]), whose state
    /// shifts are the first `chunk.len()` rows of `ds`.
    fn mixed_pass(
        &self,
        regime: Regime,
        state: &[f64],
        us: &[f64],
        uchunk: &[usize],
        chunk: &[usize],
        ds: &[f64],
    ) -> Pass<H2> {
        const P: usize = MIXED_PARAM_CHUNK;
        let (n2, n1, n) = (M::N2, M::N1, M::N_STATE);
        let mut pv: Vec<H2> = self.param_values.iter().map(|&v| H2::from(v)).collect();
        for (c, &k) in chunk.iter().enumerate() {
            let mut e = SMatrix::<f64, 1, P>::zeros();
            e[c] = 1.0;
            pv[k].eps2 = Derivative::some(e);
        }
        let s: Vec<H2> = (0..n)
            .map(|i| {
                let mut e1 = SVector::<f64, 2>::zeros();
                for (a, &j) in uchunk.iter().enumerate() {
                    e1[a] = us[j * n + i];
                }
                let mut e2 = SMatrix::<f64, 1, P>::zeros();
                for c in 0..chunk.len() {
                    e2[c] = ds[c * n + i];
                }
                H2::new(
                    state[i],
                    Derivative::some(e1),
                    Derivative::some(e2),
                    Derivative::none(),
                )
            })
            .collect();
        let mut force = vec![H2::from(0.0); n2];
        let mut rate = vec![H2::from(0.0); n1];
        M::forces_params(&self.params, &pv, regime, &s, &mut force, &mut rate);
        let mut mass = vec![H2::from(0.0); n2 * n2];
        M::mass_matrix_params(&self.params, &pv, &mut mass);
        Pass { force, rate, mass }
    }

    /// The rows `d/dp_k (A u_j)` of [`Self::state_matrix_param_derivative`] from one
    /// [`Self::mixed_pass`] over the directions `uchunk` and the `nk` parameters from column
    /// `k0` on; `x1` and `col` are scratch.
    #[allow(clippy::too_many_arguments)]
    fn write_mixed(
        &self,
        pass: &Pass<H2>,
        uchunk: &[usize],
        k0: usize,
        nk: usize,
        nu: usize,
        x1: &mut [[f64; 2]],
        col: &mut [f64],
        out: &mut [f64],
    ) {
        let (n2, n) = (M::N2, M::N_STATE);
        // X1 = M⁻¹ ∂F/∂s u per direction
        for a in 0..uchunk.len() {
            for (i, f) in pass.force.iter().enumerate() {
                col[i] = f.eps1.0.as_ref().map_or(0.0, |v| v[a]);
            }
            self.apply_inv_mass(col);
            for i in 0..n2 {
                x1[i][a] = col[i];
            }
        }
        for (a, &j) in uchunk.iter().enumerate() {
            for c in 0..nk {
                let row0 = ((k0 + c) * nu + j) * n;
                for (i, ci) in col.iter_mut().enumerate() {
                    let mut v = pass.force[i].eps1eps2.0.as_ref().map_or(0.0, |m| m[(a, c)]);
                    for (l, xl) in x1.iter().enumerate() {
                        let mk = pass.mass[i * n2 + l]
                            .eps2
                            .0
                            .as_ref()
                            .map_or(0.0, |m| m[(0, c)]);
                        if mk != 0.0 {
                            v -= mk * xl[a];
                        }
                    }
                    *ci = v;
                }
                self.apply_inv_mass(col);
                for i in 0..n2 {
                    out[row0 + i] = 0.0;
                    out[row0 + n2 + i] = col[i];
                }
                for (k, g) in pass.rate.iter().enumerate() {
                    out[row0 + 2 * n2 + k] = g.eps1eps2.0.as_ref().map_or(0.0, |m| m[(a, c)]);
                }
            }
        }
    }
}

/// The dual results of one forward pass.
struct Pass<D> {
    force: Vec<D>,
    rate: Vec<D>,
    /// `mass_matrix_params` (row-major n2 × n2), empty when not asked for.
    mass: Vec<D>,
}
