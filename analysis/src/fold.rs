//! Folds (limit points) of operating points: where two operating points merge and vanish as a
//! parameter moves — the branch turns back — e.g. the onset of skid as the wheel load falls,
//! where the rising- and falling-branch roots of μ_grd meet at its peak (docs/conventions.md,
//! "Operating points").
//!
//! A fold is located by Newton's method on the standard augmented system (Kuznetsov, *Elements
//! of Applied Bifurcation Theory*, 3rd ed., §10.2.1) in the unknowns `(x, p, v)`:
//!
//! ```text
//! r(x, p)  = 0         operating point (Eq. 35), x = [q, z]
//! r_x v    = 0         v spans the null space of the operating-point Jacobian
//! ⟨v₀, v⟩  = 1         v₀ the guess's null vector
//! ```
//!
//! — `2m + 1` equations in `2m + 1` unknowns with one free parameter. The Jacobian is exact:
//! `∂(r_x v)/∂x` is the bilinear form `B(·, v)` of the residual (hyper-dual numbers,
//! [`crate::derivatives`]), `(r_x v)_p` the parameter derivative. A zero eigenvalue of
//! `r_x` is a zero eigenvalue of the state matrix (Eq. 39) — its null vector is `[v_q, 0, v_z]`
//! — so the operating point changes stability there too.

use serde::Serialize;
use squeal_runtime::equilibrium::residual_scales;
use squeal_runtime::jacobian::expand_unknowns;
use squeal_runtime::Model;

use crate::arclength::{Curve, Solved};
use crate::derivatives::Jets;
use crate::error::Result;
use crate::ser::ser_f64;
use crate::state_names::state_names;

/// `max_j |a_j u_j|`: the largest term of a linearized row `a` at `u` — the change of the row
/// when one unknown changes by 100 % (floored at the smallest positive normal).
pub(crate) fn largest_term(a: &[f64], u: &[f64]) -> f64 {
    a.iter()
        .zip(u)
        .map(|(a, u)| (a * u).abs())
        .fold(f64::MIN_POSITIVE, f64::max)
}

/// A located fold of operating points.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoldPoint {
    /// The parameters with their values at the fold, the continued parameter first.
    pub params: Vec<(String, f64)>,
    /// The operating point, the full state `[q, q̇ = 0, z]` in state order.
    pub state: Vec<f64>,
    /// The names of the state components.
    pub state_names: Vec<String>,
    /// The null vector of the operating-point Jacobian as a full state `[v_q, 0, v_z]`, unit
    /// 2-norm in the state's own units, largest component positive.
    pub null_vector: Vec<f64>,
    /// Relative residual of the augmented system at the fold.
    #[serde(serialize_with = "ser_f64")]
    pub residual: f64,
}

impl FoldPoint {
    /// The value of the continued parameter.
    pub fn value(&self) -> f64 {
        self.params[0].1
    }
}

/// The augmented fold system of the module docs, unknowns `[x (m), p (np), v (m)]`.
pub(crate) struct FoldSystem<M: Model> {
    pub jets: Jets<M>,
    pub params: Vec<String>,
    /// The normalization reference v₀ (length m).
    pub c: Vec<f64>,
    k: Vec<f64>,
    s: Vec<f64>,
    vfull: Vec<f64>,
    rfull: Vec<f64>,
    jac: Vec<f64>,
    h: Vec<f64>,
    jr: Vec<f64>,
    scales: Vec<f64>,
    rp: Vec<f64>,
    jp: Vec<Vec<f64>>,
    ep: Vec<Vec<f64>>,
}

impl<M: Model> FoldSystem<M> {
    pub fn new(jets: Jets<M>, params: Vec<String>, c: Vec<f64>) -> Self {
        let (n, n2) = (M::N_STATE, M::N2);
        let m = M::N2 + M::N1;
        FoldSystem {
            jets,
            params,
            c,
            k: vec![0.0; n2 * n2],
            s: vec![0.0; n],
            vfull: vec![0.0; n],
            rfull: vec![0.0; n],
            jac: vec![0.0; n * n],
            h: vec![0.0; n * n],
            jr: vec![0.0; m * m],
            scales: vec![0.0; 2 * m + 1],
            rp: vec![0.0; n],
            jp: vec![vec![0.0; n]],
            ep: vec![vec![0.0; n]],
        }
    }

    fn m() -> usize {
        M::N2 + M::N1
    }

    /// The [`FoldPoint`] of a solved system.
    pub fn point(&mut self, p: &Solved) -> FoldPoint {
        let (m, np) = (Self::m(), self.params.len());
        let mut s = vec![0.0; M::N_STATE];
        expand_unknowns::<M>(&p.u[..m], &mut s);
        let mut v = vec![0.0; M::N_STATE];
        expand_unknowns::<M>(&p.u[m + np..], &mut v);
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let big = v
            .iter()
            .copied()
            .max_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(1.0);
        let sign = if big < 0.0 { -1.0 } else { 1.0 };
        FoldPoint {
            params: self
                .params
                .iter()
                .enumerate()
                .map(|(k, n)| (n.clone(), p.u[m + k]))
                .collect(),
            state: s,
            state_names: state_names::<M>(),
            null_vector: v.iter().map(|a| sign * a / norm).collect(),
            residual: p.rel_residual,
        }
    }
}

impl<M: Model> Curve for FoldSystem<M> {
    fn unknowns(&self) -> usize {
        2 * Self::m() + self.params.len()
    }
    fn equations(&self) -> usize {
        2 * Self::m() + 1
    }

    fn eval(&mut self, u: &[f64], g: &mut [f64], jac: &mut [f64]) -> Result<()> {
        let (n, n2, m, np) = (M::N_STATE, M::N2, Self::m(), self.params.len());
        let nu = self.unknowns();
        for (k, name) in self.params.clone().iter().enumerate() {
            if self.jets.param(name) != u[m + k] {
                self.jets.set_param(name, u[m + k])?;
            }
        }
        let v = &u[m + np..];
        expand_unknowns::<M>(&u[..m], &mut self.s);
        expand_unknowns::<M>(v, &mut self.vfull);
        let (s, vf) = (self.s.clone(), self.vfull.clone());
        self.jets.residual(&s, &mut self.rfull);
        self.jets
            .jac_and_bilinear(&s, &vf, &mut self.jac, &mut self.h);
        jac.fill(0.0);
        let col = |c: usize| if c < n2 { c } else { c + n2 };
        for k in 0..np {
            let name = self.params[k].clone();
            self.jets.param_derivatives(
                &name,
                &s,
                &[&vf],
                &mut self.rp,
                &mut self.jp,
                &mut self.ep,
            )?;
            for i in 0..m {
                jac[i * nu + m + k] = self.rp[n2 + i];
                jac[(m + i) * nu + m + k] = self.jp[0][n2 + i];
            }
        }
        for i in 0..m {
            g[i] = self.rfull[n2 + i];
            let mut jv = 0.0;
            let mut scale = 0.0f64;
            for c in 0..m {
                let a = self.jac[(n2 + i) * n + col(c)];
                self.jr[i * m + c] = a;
                jac[i * nu + c] = a;
                jac[(m + i) * nu + c] = self.h[(n2 + i) * n + col(c)];
                jac[(m + i) * nu + m + np + c] = a;
                jv += a * v[c];
                scale = scale.max((a * v[c]).abs());
            }
            g[m + i] = jv;
            self.scales[m + i] = scale.max(f64::MIN_POSITIVE);
        }
        let row = 2 * m;
        g[row] = self.c.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() - 1.0;
        for c in 0..m {
            jac[row * nu + m + np + c] = self.c[c];
        }
        // the null-vector rows: the largest linearized term over every unknown (a row whose one
        // term must vanish has no other scale)
        for i in m..2 * m {
            let t = largest_term(&jac[i * nu..(i + 1) * nu], u);
            self.scales[i] = self.scales[i].max(t);
        }
        self.scales[row] = 1.0;
        M::stiffness_matrix(self.jets.params(), &mut self.k);
        residual_scales::<M>(&self.k, &u[..m], &g[..m], &self.jr, &mut self.scales[..m]);
        Ok(())
    }

    fn rel_residual(&self, _u: &[f64], g: &[f64], _jac: &[f64]) -> f64 {
        g.iter()
            .zip(&self.scales)
            .map(|(r, s)| if *r == 0.0 { 0.0 } else { r.abs() / s })
            .fold(0.0, f64::max)
    }
}
