//! Hopf points: operating points where a complex pair of eigenvalues of the state matrix
//! crosses the imaginary axis, where self-excited oscillation (squeal) begins.
//!
//! A Hopf point is located by Newton's method on the standard augmented system (Kuznetsov,
//! *Elements of Applied Bifurcation Theory*, 3rd ed., §10.2.2; Govaerts, *Numerical Methods for
//! Bifurcations of Dynamical Equilibria*, §4.3) written for the pencil `J − λE` of the
//! mass-free residual ([`crate::derivatives`]), in the unknowns `(x, p, ω, v_r, v_i)`:
//!
//! ```text
//! r(x, p)            = 0        operating point (Eq. 35), x = [q, z], s = [q, 0, z]
//! J(s, p) v_r + ω E v_i = 0      J v = iω E v,  v = v_r + i v_i
//! J(s, p) v_i − ω E v_r = 0
//! ⟨c, v⟩ − 1         = 0        Re and Im: fixes the scale and phase of v
//! ```
//!
//! — `m + 2N + 2` equations (m = n2 + n1 unknowns of the operating point, N = 2 n2 + n1 states).
//! With one free parameter the system is square; with two it is a curve, the Hopf curve of
//! [`crate::boundary`]. Its Jacobian is exact: `∂(J v)/∂s` is the bilinear form `B(·, v)`
//! (hyper-dual numbers), the parameter column `(J v)_p ∓ ω E_p v`. The reference vector `c` is
//! the guess's eigenvector (for a curve, the previous point's), so `⟨c, v⟩ = 1` stays well
//! posed. At the solution [`crate::lyapunov`] gives l₁, the onset's character ([`Onset`]).

use serde::Serialize;
use squeal_runtime::eigen::{eigenvector, C64};
use squeal_runtime::equilibrium::residual_scales;
use squeal_runtime::jacobian::expand_unknowns;
use squeal_runtime::Model;

use crate::arclength::{newton, Corrector, Curve, Solved};
use crate::derivatives::Jets;
use crate::error::{Error, Result};
use crate::fold::largest_term;
use crate::lyapunov::{eigenvalue_slope, first_lyapunov};
use crate::ser::ser_f64;
use crate::state_names::state_names;

/// The character of a Hopf point's onset, from the sign of l₁.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Onset {
    /// l₁ < 0, supercritical: a small stable limit cycle grows from the operating point past
    /// the Hopf point, its amplitude ∝ √|p − p₀|.
    Soft,
    /// l₁ > 0, subcritical: an unstable limit cycle exists before the Hopf point; past it the
    /// motion jumps to a distant attractor (hysteresis).
    Hard,
    /// l₁ = 0 to rounding (e.g. a linear model): not decided at this order.
    Degenerate,
}

impl Onset {
    /// `soft`, `hard` or `degenerate`.
    pub fn word(self) -> &'static str {
        match self {
            Onset::Soft => "soft",
            Onset::Hard => "hard",
            Onset::Degenerate => "degenerate",
        }
    }
}

/// A located Hopf point. The start of a branch of limit cycles: near it the cycle is
/// `x(t) ≈ state + 2 Re(w e^{iωt} q)` with `q` = [`HopfPoint::eigenvector_re`] + i [`HopfPoint::eigenvector_im`] and `|w|` from
/// [`HopfPoint::cycle_amplitude`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfPoint {
    /// The parameters the point was solved in, with their values at the point: the continued
    /// parameter first (one for a branch, two for a point of a boundary curve). Every other
    /// parameter has the study's value.
    pub params: Vec<(String, f64)>,
    /// The operating point, the full state `[q, q̇ = 0, z]` in state order (length N_STATE).
    pub state: Vec<f64>,
    /// The names of the state components ([`crate::state_names::state_names`]).
    pub state_names: Vec<String>,
    /// The frequency ω of the critical pair λ = ±iω (rad/s).
    #[serde(serialize_with = "ser_f64")]
    pub omega: f64,
    /// ω / 2π (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Real part of the right eigenvector q of `A q = iω q` (A the state matrix, Eq. 39),
    /// normalised to `⟨q, q⟩ = Σ|q_k|² = 1` in the state's own units with its largest
    /// component real and positive.
    pub eigenvector_re: Vec<f64>,
    /// Imaginary part of q.
    pub eigenvector_im: Vec<f64>,
    /// Real part of the adjoint eigenvector p of `Aᵀ p = −iω p` with `⟨p, q⟩ = p̄ᵀ q = 1`.
    pub adjoint_re: Vec<f64>,
    /// Imaginary part of p.
    pub adjoint_im: Vec<f64>,
    /// The first Lyapunov coefficient (Kuznetsov Eq. 3.20, [`crate::lyapunov`]), with q as
    /// normalised here (1/s per unit² of the state's norm).
    #[serde(serialize_with = "ser_f64")]
    pub l1: f64,
    /// The onset from the sign of l₁.
    pub onset: Onset,
    /// `d Re λ / dp` of the critical pair along the branch of operating points in the first
    /// parameter, the others held (1/s per unit of it): the speed at which the pair crosses the axis, nonzero
    /// at a regular Hopf point. NaN (null) where the operating point's Jacobian is singular.
    #[serde(serialize_with = "ser_f64")]
    pub re_lambda_slope: f64,
    /// Relative residual of the augmented system at the point.
    #[serde(serialize_with = "ser_f64")]
    pub residual: f64,
}

impl HopfPoint {
    /// The value of the first (continued) parameter.
    pub fn value(&self) -> f64 {
        self.params[0].1
    }

    /// The normal-form amplitude `|w|` of the limit cycle at the value `p` of the first
    /// parameter near the point: `|w|² = −α'(p − p₀)/(ω l₁)` with α' =
    /// [`HopfPoint::re_lambda_slope`]. `None` on the side where the cycle does not exist, or
    /// where l₁ is 0 or the slope undefined. The cycle is `state + 2 Re(w e^{iωt} q)`: the
    /// amplitude of state component k is `2 |w| |q_k|`.
    pub fn cycle_amplitude(&self, p: f64) -> Option<f64> {
        let w2 = -self.re_lambda_slope * (p - self.value()) / (self.omega * self.l1);
        (self.onset != Onset::Degenerate && w2.is_finite() && w2 >= 0.0).then(|| w2.sqrt())
    }
}

/// The augmented Hopf system of the module docs in `params.len()` free parameters.
pub(crate) struct HopfSystem<M: Model> {
    pub jets: Jets<M>,
    pub params: Vec<String>,
    /// The normalization reference c = c_r + i c_i.
    pub cr: Vec<f64>,
    pub ci: Vec<f64>,
    k: Vec<f64>,
    s: Vec<f64>,
    rfull: Vec<f64>,
    jac: Vec<f64>,
    hr: Vec<f64>,
    hi: Vec<f64>,
    e: Vec<f64>,
    evr: Vec<f64>,
    evi: Vec<f64>,
    jr: Vec<f64>,
    scales: Vec<f64>,
    rp: Vec<f64>,
    jp: Vec<Vec<f64>>,
    ep: Vec<Vec<f64>>,
}

/// Layout of the unknowns `[x (m), p (np), ω, v_r (N), v_i (N)]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    pub m: usize,
    pub np: usize,
    pub n: usize,
}

impl Layout {
    pub fn of<M: Model>(np: usize) -> Layout {
        Layout {
            m: M::N2 + M::N1,
            np,
            n: M::N_STATE,
        }
    }
    pub fn omega(&self) -> usize {
        self.m + self.np
    }
    pub fn vr(&self) -> usize {
        self.m + self.np + 1
    }
    pub fn vi(&self) -> usize {
        self.vr() + self.n
    }
    pub fn unknowns(&self) -> usize {
        self.m + self.np + 1 + 2 * self.n
    }
    pub fn equations(&self) -> usize {
        self.m + 2 * self.n + 2
    }
}

impl<M: Model> HopfSystem<M> {
    pub fn new(jets: Jets<M>, params: Vec<String>, cr: Vec<f64>, ci: Vec<f64>) -> Self {
        let (n, n2) = (M::N_STATE, M::N2);
        let m = M::N2 + M::N1;
        let l = Layout::of::<M>(params.len());
        let np = params.len();
        HopfSystem {
            jets,
            params,
            cr,
            ci,
            k: vec![0.0; n2 * n2],
            s: vec![0.0; n],
            rfull: vec![0.0; n],
            jac: vec![0.0; n * n],
            hr: vec![0.0; n * n],
            hi: vec![0.0; n * n],
            e: vec![0.0; n * n],
            evr: vec![0.0; n],
            evi: vec![0.0; n],
            jr: vec![0.0; m * m],
            scales: vec![0.0; l.equations()],
            rp: vec![0.0; n],
            jp: vec![vec![0.0; n]; 2 * np],
            ep: vec![vec![0.0; n]; 2 * np],
        }
    }

    pub fn layout(&self) -> Layout {
        Layout::of::<M>(self.params.len())
    }

    /// Set the free parameters to their values in `u` (when they changed).
    pub fn apply_params(&mut self, u: &[f64]) -> Result<()> {
        let l = self.layout();
        for (k, name) in self.params.clone().iter().enumerate() {
            let v = u[l.m + k];
            if self.jets.param(name) != v {
                self.jets.set_param(name, v)?;
            }
        }
        Ok(())
    }

    /// Make c the eigenvector of `u` scaled to `⟨c, v⟩ = 1` (for the next step of a curve).
    pub fn renormalize(&mut self, u: &[f64]) {
        let l = self.layout();
        let (vr, vi) = (&u[l.vr()..l.vi()], &u[l.vi()..l.vi() + l.n]);
        let nn: f64 = vr.iter().chain(vi).map(|v| v * v).sum();
        self.cr = vr.iter().map(|v| v / nn).collect();
        self.ci = vi.iter().map(|v| v / nn).collect();
    }

    /// The tangent `t` of the curve at `u` after [`Self::renormalize`] at `u`: its eigenvector
    /// part loses its component along v, `δv ← δv − ⟨c, δv⟩ v`, which satisfies the new
    /// normalization rows and leaves every other row satisfied (`(J − iωE) v = 0`).
    pub fn project_tangent(&self, u: &[f64], t: &mut [f64]) {
        let l = self.layout();
        let n = l.n;
        let (mut a, mut b) = (0.0, 0.0);
        for j in 0..n {
            let (dr, di) = (t[l.vr() + j], t[l.vi() + j]);
            a += self.cr[j] * dr + self.ci[j] * di;
            b += self.cr[j] * di - self.ci[j] * dr;
        }
        for j in 0..n {
            let (vr, vi) = (u[l.vr() + j], u[l.vi() + j]);
            t[l.vr() + j] -= a * vr - b * vi;
            t[l.vi() + j] -= a * vi + b * vr;
        }
    }

    /// [`Self::renormalize`] at the solved point `p`, whose normalization rows of `G` and `DG`
    /// are rewritten for the new reference (the point still solves the system exactly).
    pub fn renormalize_point(&mut self, p: &mut Solved) {
        self.renormalize(&p.u);
        let l = self.layout();
        let (n, nu) = (l.n, l.unknowns());
        let (nr, ni) = (l.m + 2 * n, l.m + 2 * n + 1);
        let (vr, vi) = (&p.u[l.vr()..l.vi()], &p.u[l.vi()..l.vi() + n]);
        let (mut re, mut im) = (-1.0, 0.0);
        for j in 0..n {
            re += self.cr[j] * vr[j] + self.ci[j] * vi[j];
            im += self.cr[j] * vi[j] - self.ci[j] * vr[j];
            p.jac[nr * nu + l.vr() + j] = self.cr[j];
            p.jac[nr * nu + l.vi() + j] = self.ci[j];
            p.jac[ni * nu + l.vr() + j] = -self.ci[j];
            p.jac[ni * nu + l.vi() + j] = self.cr[j];
        }
        p.g[nr] = re;
        p.g[ni] = im;
    }
}

impl<M: Model> Curve for HopfSystem<M> {
    fn unknowns(&self) -> usize {
        self.layout().unknowns()
    }
    fn equations(&self) -> usize {
        self.layout().equations()
    }

    fn eval(&mut self, u: &[f64], g: &mut [f64], jac: &mut [f64]) -> Result<()> {
        let l = self.layout();
        let (n, n2, m, np) = (l.n, M::N2, l.m, l.np);
        let nu = l.unknowns();
        self.apply_params(u)?;
        let omega = u[l.omega()];
        let vr = u[l.vr()..l.vi()].to_vec();
        let vi = u[l.vi()..l.vi() + n].to_vec();
        expand_unknowns::<M>(&u[..m], &mut self.s);
        let s = self.s.clone();
        self.jets.residual(&s, &mut self.rfull);
        self.jets
            .jac_and_bilinear(&s, &vr, &mut self.jac, &mut self.hr);
        self.jets
            .jac_and_bilinear(&s, &vi, &mut self.jac, &mut self.hi);
        self.jets.mass_full(&mut self.e);
        self.jets.mass_times(&vr, &mut self.evr);
        self.jets.mass_times(&vi, &mut self.evi);
        jac.fill(0.0);
        let col = |c: usize| if c < n2 { c } else { c + n2 };
        // parameter columns: R_p on the equilibrium rows, (J v)_p ∓ ω E_p v on the others
        for k in 0..np {
            let name = self.params[k].clone();
            self.jets.param_derivatives(
                &name,
                &s,
                &[&vr, &vi],
                &mut self.rp,
                &mut self.jp[2 * k..2 * k + 2],
                &mut self.ep[2 * k..2 * k + 2],
            )?;
            let pc = m + k;
            for i in 0..m {
                jac[i * nu + pc] = self.rp[n2 + i];
            }
            let (jpr, jpi) = (&self.jp[2 * k], &self.jp[2 * k + 1]);
            let (epr, epi) = (&self.ep[2 * k], &self.ep[2 * k + 1]);
            for i in 0..n {
                jac[(m + i) * nu + pc] = jpr[i] + omega * epi[i];
                jac[(m + n + i) * nu + pc] = jpi[i] - omega * epr[i];
            }
        }
        // equilibrium rows: r = the rows n2.. of R, columns x
        for i in 0..m {
            g[i] = self.rfull[n2 + i];
            for c in 0..m {
                let v = self.jac[(n2 + i) * n + col(c)];
                jac[i * nu + c] = v;
                self.jr[i * m + c] = v;
            }
        }
        // eigenvector rows
        for i in 0..n {
            let (rr, ri) = (m + i, m + n + i);
            let jv_r: f64 = (0..n).map(|j| self.jac[i * n + j] * vr[j]).sum();
            let jv_i: f64 = (0..n).map(|j| self.jac[i * n + j] * vi[j]).sum();
            g[rr] = jv_r + omega * self.evi[i];
            g[ri] = jv_i - omega * self.evr[i];
            for c in 0..m {
                jac[rr * nu + c] = self.hr[i * n + col(c)];
                jac[ri * nu + c] = self.hi[i * n + col(c)];
            }
            jac[rr * nu + l.omega()] = self.evi[i];
            jac[ri * nu + l.omega()] = -self.evr[i];
            // scales: the largest term of each row
            let mut sr = (omega * self.evi[i]).abs();
            let mut si = (omega * self.evr[i]).abs();
            for j in 0..n {
                let (a, e) = (self.jac[i * n + j], self.e[i * n + j]);
                jac[rr * nu + l.vr() + j] = a;
                jac[rr * nu + l.vi() + j] = omega * e;
                jac[ri * nu + l.vr() + j] = -omega * e;
                jac[ri * nu + l.vi() + j] = a;
                sr = sr.max((a * vr[j]).abs()).max((omega * e * vi[j]).abs());
                si = si.max((a * vi[j]).abs()).max((omega * e * vr[j]).abs());
            }
            self.scales[rr] = sr.max(f64::MIN_POSITIVE);
            self.scales[ri] = si.max(f64::MIN_POSITIVE);
        }
        // normalization rows
        let (nr, ni) = (m + 2 * n, m + 2 * n + 1);
        let mut re = -1.0;
        let mut im = 0.0;
        for j in 0..n {
            re += self.cr[j] * vr[j] + self.ci[j] * vi[j];
            im += self.cr[j] * vi[j] - self.ci[j] * vr[j];
            jac[nr * nu + l.vr() + j] = self.cr[j];
            jac[nr * nu + l.vi() + j] = self.ci[j];
            jac[ni * nu + l.vr() + j] = -self.ci[j];
            jac[ni * nu + l.vi() + j] = self.cr[j];
        }
        g[nr] = re;
        g[ni] = im;
        self.scales[nr] = 1.0;
        self.scales[ni] = 1.0;
        // every linearized term of the eigenvector rows, those of x and p included
        for i in m..m + 2 * n {
            let t = largest_term(&jac[i * nu..(i + 1) * nu], u);
            self.scales[i] = self.scales[i].max(t);
        }
        // equilibrium scales (docs of squeal_runtime::equilibrium)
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

/// A first guess of a Hopf point: operating-point unknowns, parameter values, ω and the
/// eigenvector of the eigenvalue nearest iω of the state matrix at the guess.
#[derive(Debug, Clone)]
pub(crate) struct Guess {
    pub x: Vec<f64>,
    pub params: Vec<f64>,
    pub omega: f64,
}

/// Locate the Hopf point near `guess` in the free parameter(s) `params` (the others fixed by
/// `fixed`: for a point of a two-parameter problem with one parameter held, give both names
/// and the held one's index). Returns the point's unknowns, or `None` when Newton fails or ends
/// at ω ≤ 0.
pub(crate) fn solve_hopf<M: Model>(
    jets: Jets<M>,
    name: &str,
    guess: &Guess,
    opts: &Corrector,
) -> Result<(Option<Solved>, HopfSystem<M>)> {
    let n = M::N_STATE;
    let mut jets = jets;
    jets.set_param(name, guess.params[0])?;
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(&guess.x, &mut s);
    let (vr, vi) = critical_vector(&mut jets, &s, guess.omega)?;
    let mut sys = HopfSystem::new(jets, vec![name.to_string()], vr.clone(), vi.clone());
    let l = sys.layout();
    let mut u = vec![0.0; l.unknowns()];
    u[..l.m].copy_from_slice(&guess.x);
    u[l.m] = guess.params[0];
    u[l.omega()] = guess.omega;
    u[l.vr()..l.vi()].copy_from_slice(&vr);
    u[l.vi()..].copy_from_slice(&vi);
    let solved = newton(&mut sys, &u, opts)?.ok();
    let solved = solved.filter(|p| p.u[l.omega()] > 0.0);
    Ok((solved, sys))
}

/// The unit eigenvector `(v_r, v_i)` of the state matrix at `s` for its eigenvalue nearest
/// `iω`, with ω updated to that eigenvalue's imaginary part being the caller's business.
pub(crate) fn critical_vector<M: Model>(
    jets: &mut Jets<M>,
    s: &[f64],
    omega: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = M::N_STATE;
    let mut a = vec![0.0; n * n];
    jets.ws
        .jacobian(crate::derivatives::REGIME, s, &mut a)
        .map_err(crate::derivatives::eval_err)?;
    let vals = squeal_runtime::eigen::eigenvalues(&a, n)
        .map_err(|e| Error::analysis(format!("{}: eigenvalues: {e}", M::NAME)))?;
    let target = C64::new(0.0, omega);
    let lambda = vals
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .copied()
        .ok_or_else(|| Error::analysis("no complex eigenvalue near the Hopf guess"))?;
    let (v, _) = eigenvector(&a, n, lambda, 1e-6)
        .map_err(|e| Error::analysis(format!("{}: Hopf eigenvector: {e}", M::NAME)))?;
    let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    Ok((
        v.iter().map(|z| z.re / norm).collect(),
        v.iter().map(|z| z.im / norm).collect(),
    ))
}

/// The [`HopfPoint`] of a solved Hopf system: l₁, onset, the slope along the operating points
/// in the parameter `slope_param`, normalised eigenvectors.
pub(crate) fn hopf_point<M: Model>(
    sys: &mut HopfSystem<M>,
    p: &Solved,
    slope_param: &str,
) -> Result<HopfPoint> {
    let l = sys.layout();
    let n = l.n;
    sys.apply_params(&p.u)?;
    let x = p.u[..l.m].to_vec();
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(&x, &mut s);
    let omega = p.u[l.omega()];
    let (vr, vi) = (&p.u[l.vr()..l.vi()], &p.u[l.vi()..l.vi() + n]);
    // unit norm, largest component real positive
    let k = (0..n)
        .max_by(|&a, &b| vr[a].hypot(vi[a]).total_cmp(&vr[b].hypot(vi[b])))
        .unwrap_or(0);
    let norm = vr.iter().chain(vi).map(|v| v * v).sum::<f64>().sqrt();
    let rot = C64::new(vr[k], -vi[k]) / (vr[k].hypot(vi[k]) * norm);
    let q: Vec<C64> = (0..n).map(|j| C64::new(vr[j], vi[j]) * rot).collect();
    let qr: Vec<f64> = q.iter().map(|z| z.re).collect();
    let qi: Vec<f64> = q.iter().map(|z| z.im).collect();
    let nf = first_lyapunov(&mut sys.jets, &s, omega, &qr, &qi)?;
    let slope = eigenvalue_slope(&mut sys.jets, slope_param, &x, omega, &qr, &qi, &nf.y)
        .map(|z| z.re)
        .unwrap_or(f64::NAN);
    // p = conj(E y)
    let yr: Vec<f64> = nf.y.iter().map(|z| z.re).collect();
    let yi: Vec<f64> = nf.y.iter().map(|z| z.im).collect();
    let mut pr = vec![0.0; n];
    let mut pi = vec![0.0; n];
    sys.jets.mass_times(&yr, &mut pr);
    sys.jets.mass_times(&yi, &mut pi);
    let onset = if nf.degenerate() {
        Onset::Degenerate
    } else if nf.l1 < 0.0 {
        Onset::Soft
    } else {
        Onset::Hard
    };
    Ok(HopfPoint {
        params: sys
            .params
            .iter()
            .enumerate()
            .map(|(k, name)| (name.clone(), p.u[l.m + k]))
            .collect(),
        state: s,
        state_names: state_names::<M>(),
        omega,
        freq_hz: omega / (2.0 * std::f64::consts::PI),
        eigenvector_re: qr,
        eigenvector_im: qi,
        adjoint_re: pr,
        adjoint_im: pi.iter().map(|v| -v).collect(),
        l1: nf.l1,
        onset,
        re_lambda_slope: slope,
        residual: p.rel_residual,
    })
}
