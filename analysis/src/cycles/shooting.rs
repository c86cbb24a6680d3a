//! The multiple-shooting equations of a periodic orbit and their Newton corrector.
//!
//! Unknowns `z = [x_0, …, x_{m−1}, T, p]` (the states at the starts of `m` segments of equal
//! duration `T/m`, the period, the parameter); equations
//!
//! ```text
//! r_i = φ(x_i) − x_{(i+1) mod m} = 0      (i = 0 … m−1; φ = N_s RK4 steps of h = T/(m N_s))
//! ψ   = ⟨ĝ, x̂_0 − x̂̃⟩ / |ĝ| = 0             (phase: the Poincaré section through the reference
//!                                         x̃ orthogonal to the scaled flow ĝ = D⁻¹ f(x̃))
//! c   = ⟨t, z − z_pred⟩_W = 0  or  p − p* = 0   (pseudo-arclength, or the parameter fixed)
//! ```
//!
//! Newton's matrix holds the exact derivatives of the discrete map
//! ([`squeal_runtime::flow_derivative`]): `∂r_i/∂x_i = Φ_i`, `∂r_i/∂x_{i+1} = −I`,
//! `∂r_i/∂T = (∂φ/∂h)/(m N_s)`, `∂r_i/∂p = ∂φ/∂p`. Unknowns and rows are scaled
//! ([`Scales`]: each state component by its range over the orbit, the period by itself, the
//! parameter by the width of the requested range), so that the matrix is O(1), the convergence
//! test is relative and the arclength measures the orbit's shape, period and parameter alike.

use squeal_runtime::flow_derivative::{FlowDerivative, FlowJacobian};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::lu::{lu_factor, lu_solve};
use squeal_runtime::{Model, ParamSet, Regime};

use crate::error::{Error, Result};
use crate::msg;
use crate::params::{set_param, validate};

/// Positions in the unknown vector `z` of `m` segments of `n` states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub n: usize,
    pub m: usize,
}

impl Layout {
    /// The number of unknowns, the length of `z`: `m n + 2`.
    pub fn unknowns(&self) -> usize {
        self.m * self.n + 2
    }
    /// Index of the period.
    pub fn period(&self) -> usize {
        self.m * self.n
    }
    /// Index of the parameter.
    pub fn param(&self) -> usize {
        self.m * self.n + 1
    }
    /// The states of segment `i`.
    pub fn segment<'a>(&self, z: &'a [f64], i: usize) -> &'a [f64] {
        &z[i * self.n..(i + 1) * self.n]
    }
}

/// Scales of the unknowns: a state component by its range over the orbit, the period by
/// itself, the parameter by the width of the requested range.
#[derive(Debug, Clone, PartialEq)]
pub struct Scales {
    pub state: Vec<f64>,
    pub period: f64,
    pub param: f64,
}

/// A state component's scale is at least this fraction of the largest range among the
/// components of its unit (a component that barely moves is measured against its kin).
pub const SCALE_CLASS_FLOOR: f64 = 1e-2;

impl Scales {
    /// From the ranges (`max − min`) and means of the state components over an orbit, `units`
    /// their units: `σ_i = max(range_i, SCALE_CLASS_FLOOR · max range of the components of
    /// unit_i, 1e-6 |mean_i|, 1e-12 · largest range)` (and never 0).
    pub fn from_ranges(
        ranges: &[f64],
        means: &[f64],
        units: &[String],
        period: f64,
        param: f64,
    ) -> Scales {
        let all = ranges.iter().copied().fold(0.0f64, f64::max);
        let state = ranges
            .iter()
            .enumerate()
            .map(|(i, &r)| {
                let class = ranges
                    .iter()
                    .zip(units)
                    .filter(|(_, u)| **u == units[i])
                    .map(|(r, _)| *r)
                    .fold(0.0f64, f64::max);
                r.max(SCALE_CLASS_FLOOR * class)
                    .max(1e-6 * means[i].abs())
                    .max(1e-12 * all)
                    .max(f64::MIN_POSITIVE)
            })
            .collect();
        Scales {
            state,
            period: period.abs().max(f64::MIN_POSITIVE),
            param: param.abs().max(f64::MIN_POSITIVE),
        }
    }

    /// Scale of unknown `k`.
    pub fn of(&self, l: &Layout, k: usize) -> f64 {
        if k < l.period() {
            self.state[k % l.n]
        } else if k == l.period() {
            self.period
        } else {
            self.param
        }
    }

    /// Weight of unknown `k` in the arclength: the states share one (their mean square), the
    /// period and the parameter one each.
    pub fn weight(&self, l: &Layout, k: usize) -> f64 {
        if k < l.period() {
            1.0 / l.period() as f64
        } else {
            1.0
        }
    }

    /// `⟨a, b⟩_W = Σ w_k a_k b_k / s_k²`.
    pub fn dot(&self, l: &Layout, a: &[f64], b: &[f64]) -> f64 {
        (0..l.unknowns())
            .map(|k| {
                let s = self.of(l, k);
                self.weight(l, k) * (a[k] / s) * (b[k] / s)
            })
            .sum()
    }

    /// `‖a‖_W`.
    pub fn norm(&self, l: &Layout, a: &[f64]) -> f64 {
        self.dot(l, a, a).sqrt()
    }
}

/// The phase condition's reference: a point `x̃` and the flow `f(x̃)` there.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub x: Vec<f64>,
    pub g: Vec<f64>,
}

/// The last equation of the corrector.
#[derive(Debug, Clone, Copy)]
pub enum Closing<'a> {
    /// `⟨t, z − z_pred⟩_W = 0`: a step of length `‖z_pred − z_prev‖_W` along the tangent `t`.
    Arclength {
        tangent: &'a [f64],
        predicted: &'a [f64],
    },
    /// The parameter fixed at the value.
    Parameter(f64),
}

/// Newton's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    pub max_iterations: usize,
    /// Converged when the largest scaled update is at most this.
    pub tol: f64,
    /// Converged, too, when the largest scaled residual is at most this and no longer falls by
    /// a factor of 4 from one iteration to the next: the residual has reached its round-off
    /// floor (`φ(x) − x` of states of magnitude |x| carries ε|x| per step, which beside a small
    /// orbit — a start near a Hopf point, a wheel speed of 43 rad/s beside oscillations of
    /// 1e-5 rad/s — is not small in the orbit's scale).
    pub noise: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            max_iterations: 12,
            tol: 1e-9,
            noise: 1e-7,
        }
    }
}

/// A converged corrector.
#[derive(Debug, Clone)]
pub struct Solution {
    pub z: Vec<f64>,
    pub iterations: usize,
    /// The scaled Newton matrix of the last iteration (row-major `len × len`), its last row
    /// the closing equation.
    pub jac: Vec<f64>,
    /// The segments' state Jacobians of the last iteration (monodromy factors).
    pub blocks: Vec<Vec<f64>>,
    /// Largest scaled residual of the last evaluation.
    pub residual: f64,
}

/// The shooting equations of model `M` for one continuation parameter, with every buffer.
pub struct Shooting<M: Model> {
    base: M::Params,
    name: String,
    pub layout: Layout,
    /// RK4 steps per segment.
    pub steps: u64,
    flow: FlowDerivative<M>,
    /// The f64 workspace at the current parameter value.
    pub ws: Workspace<M>,
    value: f64,
    /// The continued parameter's indices in `ParamSet::info` order: itself, or every element
    /// or per-instance copy its name sets (`crate::params::targets_or_none`).
    ks: Vec<usize>,
    /// Their `∂f/∂p_k` columns at a state (row-major `N_STATE × ks.len()`).
    cols: Vec<f64>,
    jac: FlowJacobian,
}

impl<M: Model> Shooting<M> {
    /// For the parameter `name` of `base` (already set to `value` and validated), `m` segments
    /// of `steps` RK4 steps.
    pub fn new(base: &M::Params, name: &str, value: f64, m: usize, steps: u64) -> Result<Self> {
        let n = M::N_STATE;
        let eval = |e: squeal_runtime::jacobian::EvalError| Error::analysis(e.to_string());
        let info = <M::Params as ParamSet>::info();
        let ks: Vec<usize> = crate::params::targets_or_none::<M::Params>(name)
            .into_iter()
            .filter_map(|t| info.iter().position(|i| i.name == t))
            .collect();
        if ks.is_empty() {
            return Err(Error::analysis(format!(
                "{}: no parameter `{name}` to continue",
                M::NAME
            )));
        }
        let mut s = Shooting {
            base: base.clone(),
            name: name.to_string(),
            layout: Layout { n, m },
            steps,
            flow: FlowDerivative::new(base.clone()).map_err(eval)?,
            ws: Workspace::new(base.clone()).map_err(eval)?,
            value: f64::NAN,
            cols: vec![0.0; n * ks.len()],
            ks,
            jac: FlowJacobian::default(),
        };
        s.set_value(value)?;
        Ok(s)
    }

    /// The parameters at `value` of the continuation parameter.
    pub fn params_at(&self, value: f64) -> Result<M::Params> {
        let mut p = self.base.clone();
        set_param(&mut p, &self.name, value, msg![format!("`{}`", self.name)])?;
        validate(&p).map_err(|e| e.context(format!("{} = {value}", self.name)))?;
        Ok(p)
    }

    /// Move the workspaces to `value` of the continuation parameter.
    pub fn set_value(&mut self, value: f64) -> Result<()> {
        if value == self.value {
            return Ok(());
        }
        let eval = |e: squeal_runtime::jacobian::EvalError| Error::analysis(e.to_string());
        let p = self.params_at(value)?;
        self.flow = FlowDerivative::new(p.clone()).map_err(eval)?;
        self.ws.set_params(p).map_err(eval)?;
        self.value = value;
        Ok(())
    }

    /// `f(x)` at the current parameter value.
    pub fn rhs(&mut self, x: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; x.len()];
        self.ws.rhs(Regime::Nonlinear, x, &mut g);
        g
    }

    /// RK4 step size of the period `period`.
    pub fn step(&self, period: f64) -> f64 {
        period / (self.layout.m as u64 * self.steps) as f64
    }

    /// The residuals `r_i` (length `m n`) at `z`, and per segment its state Jacobian, `∂/∂T`
    /// and `∂/∂p` (row-major blocks).
    fn evaluate(
        &mut self,
        z: &[f64],
        r: &mut [f64],
        blocks: &mut [Vec<f64>],
        d_period: &mut [Vec<f64>],
        d_param: &mut [Vec<f64>],
    ) -> Result<()> {
        let l = self.layout;
        let (n, m) = (l.n, l.m);
        let period = z[l.period()];
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::analysis(format!(
                "the period became {period} s (not > 0)"
            )));
        }
        self.set_value(z[l.param()])?;
        let h = self.step(period);
        let per_t = 1.0 / (m as u64 * self.steps) as f64;
        for i in 0..m {
            let x = l.segment(z, i).to_vec();
            let Self {
                flow,
                jac,
                ws,
                ks,
                cols,
                steps,
                ..
            } = self;
            // ∂f/∂p at a stage state: the exact parameter derivative of the right-hand side,
            // summed over every copy the parameter's name sets
            let mut dfdp = |s: &[f64], out: &mut [f64]| {
                ws.param_jacobian(Regime::Nonlinear, s, ks, cols);
                let nc = ks.len();
                for (i, o) in out.iter_mut().enumerate() {
                    *o = cols[i * nc..(i + 1) * nc].iter().sum();
                }
            };
            flow.flow_jacobian(Regime::Nonlinear, &x, h, *steps, Some(&mut dfdp), jac)
                .map_err(|e| Error::analysis(format!("segment {i} of the trial orbit: {e}")))?;
            let next = l.segment(z, (i + 1) % m);
            for a in 0..n {
                r[i * n + a] = jac.end[a] - next[a];
            }
            blocks[i].copy_from_slice(&jac.d_state);
            for (d, &ds) in d_period[i].iter_mut().zip(&jac.d_step) {
                *d = ds * per_t;
            }
            d_param[i].copy_from_slice(&jac.d_param);
        }
        Ok(())
    }

    /// Newton's method on the shooting equations, the phase condition and `closing` from `z`
    /// (module docs). `Err` says why it did not converge.
    pub fn correct(
        &mut self,
        mut z: Vec<f64>,
        phase: &Phase,
        closing: Closing<'_>,
        sc: &Scales,
        newton: &NewtonSettings,
    ) -> std::result::Result<Solution, String> {
        let l = self.layout;
        let (n, m, len) = (l.n, l.m, l.unknowns());
        let mut r = vec![0.0; m * n];
        let mut blocks = vec![vec![0.0; n * n]; m];
        let mut d_period = vec![vec![0.0; n]; m];
        let mut d_param = vec![vec![0.0; n]; m];
        let mut jac = vec![0.0; len * len];
        let mut rhs = vec![0.0; len];
        let mut piv = vec![0; len];
        let ghat: Vec<f64> = phase.g.iter().zip(&sc.state).map(|(g, s)| g / s).collect();
        let gnorm = ghat.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(gnorm.is_finite() && gnorm > 0.0) {
            return Err("the phase reference is an equilibrium (f = 0 there)".into());
        }
        let mut first_residual = None;
        let mut previous = f64::INFINITY;
        for it in 1..=newton.max_iterations {
            self.evaluate(&z, &mut r, &mut blocks, &mut d_period, &mut d_param)
                .map_err(|e| e.to_string())?;
            jac.fill(0.0);
            let (tc, pc) = (l.period(), l.param());
            for i in 0..m {
                let j = (i + 1) % m;
                for a in 0..n {
                    let row = i * n + a;
                    let sa = sc.state[a];
                    rhs[row] = -r[row] / sa;
                    for b in 0..n {
                        jac[row * len + i * n + b] += blocks[i][a * n + b] * sc.state[b] / sa;
                    }
                    jac[row * len + j * n + a] -= 1.0;
                    jac[row * len + tc] = d_period[i][a] * sc.period / sa;
                    jac[row * len + pc] = d_param[i][a] * sc.param / sa;
                }
            }
            let prow = m * n;
            let mut psi = 0.0;
            for b in 0..n {
                jac[prow * len + b] = ghat[b] / gnorm;
                psi += ghat[b] * (z[b] - phase.x[b]) / sc.state[b] / gnorm;
            }
            rhs[prow] = -psi;
            let crow = prow + 1;
            match closing {
                Closing::Arclength { tangent, predicted } => {
                    let mut c = 0.0;
                    for k in 0..len {
                        let s = sc.of(&l, k);
                        let w = sc.weight(&l, k) * tangent[k] / s;
                        jac[crow * len + k] = w;
                        c += w * (z[k] - predicted[k]) / s;
                    }
                    rhs[crow] = -c;
                }
                Closing::Parameter(p) => {
                    jac[crow * len + pc] = 1.0;
                    rhs[crow] = -(z[pc] - p) / sc.param;
                }
            }
            let res = rhs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if !res.is_finite() {
                return Err(format!("the residual became non-finite (iteration {it})"));
            }
            let r0 = *first_residual.get_or_insert(res);
            if it > 3 && res > 1e6 * r0.max(1e-12) {
                return Err(format!(
                    "Newton diverges (scaled residual {res:.2e} after {it} iterations, {r0:.2e} \
                     at the start)"
                ));
            }
            let saved = jac.clone();
            if !lu_factor(&mut jac, len, &mut piv) {
                return Err(format!(
                    "the Newton matrix is singular (iteration {it}, scaled residual {res:.2e})"
                ));
            }
            lu_solve(&jac, len, &piv, &mut rhs);
            let mut step = 0.0f64;
            for k in 0..len {
                let d = rhs[k];
                step = step.max(d.abs());
                z[k] += d * sc.of(&l, k);
            }
            if !step.is_finite() {
                return Err(format!(
                    "the Newton step became non-finite (iteration {it})"
                ));
            }
            let floor = res <= newton.noise && res > 0.25 * previous;
            previous = res;
            if step <= newton.tol || floor {
                return Ok(Solution {
                    z,
                    iterations: it,
                    jac: saved,
                    blocks,
                    residual: res,
                });
            }
            jac = saved;
        }
        Err(format!(
            "Newton did not converge in {} iterations",
            newton.max_iterations
        ))
    }
}

/// The unit tangent of the branch at a solution: the null vector of the shooting and phase
/// rows of `sol.jac`, oriented along `previous` (`⟨t, previous⟩_W > 0`), `‖t‖_W = 1`.
pub fn tangent(l: &Layout, sol: &Solution, previous: &[f64], sc: &Scales) -> Result<Vec<f64>> {
    let len = l.unknowns();
    let mut a = sol.jac.clone();
    let crow = len - 1;
    for k in 0..len {
        let s = sc.of(l, k);
        a[crow * len + k] = sc.weight(l, k) * previous[k] / s;
    }
    let mut piv = vec![0; len];
    if !lu_factor(&mut a, len, &mut piv) {
        return Err(Error::analysis(
            "the branch's tangent is not unique here (a branch point of cycles?)",
        ));
    }
    let mut t = vec![0.0; len];
    t[crow] = 1.0;
    lu_solve(&a, len, &piv, &mut t);
    for (k, x) in t.iter_mut().enumerate() {
        *x *= sc.of(l, k);
    }
    let norm = sc.norm(l, &t);
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::analysis("the branch's tangent is not finite"));
    }
    for x in &mut t {
        *x /= norm;
    }
    Ok(t)
}

/// The 1-norm condition number of the scaled Newton matrix `jac` (`len × len`), `∞` when it
/// is singular.
pub fn condition(jac: &[f64], len: usize) -> f64 {
    let norm1 = |a: &[f64]| {
        (0..len)
            .map(|j| (0..len).map(|i| a[i * len + j].abs()).sum::<f64>())
            .fold(0.0f64, f64::max)
    };
    let anorm = norm1(jac);
    let mut lu = jac.to_vec();
    let mut piv = vec![0; len];
    if !lu_factor(&mut lu, len, &mut piv) {
        return f64::INFINITY;
    }
    let mut inv_norm = 0.0f64;
    let mut e = vec![0.0; len];
    for j in 0..len {
        e.fill(0.0);
        e[j] = 1.0;
        lu_solve(&lu, len, &piv, &mut e);
        inv_norm = inv_norm.max(e.iter().map(|x| x.abs()).sum());
    }
    anorm * inv_norm
}
