//! Eigenvalue sensitivities: for the primary operating point and its least-stable modes, the
//! derivative of each eigenvalue λ in every parameter that has one — which parameter to change,
//! and by how much, to move a squeal mode.
//!
//! # What is computed
//!
//! At the primary operating point `x* = [q*, z*]` (paper Eq. 35, residual `r(x, p) = 0`) the
//! state matrix is `A(p) = ∂f/∂s (s*(p), p)` (Eq. 39) with `s* = [q*, 0, z*]`. A parameter moves
//! the eigenvalue both directly and through the operating point:
//!
//! ```text
//! dx*/dp = −(∂r/∂x)⁻¹ ∂r/∂p                                   (implicit-function theorem)
//! dA/dp  = ∂A/∂p + Σ_j ∂A/∂s_j · ds*_j/dp                     (total derivative)
//! dλ/dp  = yᵀ (dA/dp) v / (yᵀ v)                               (simple eigenvalue)
//! ```
//!
//! with `v` the right (`A v = λ v`) and `y` the left eigenvector (`yᵀ A = λ yᵀ`, i.e. `Aᵀ y =
//! λ y`; `wᴴ = yᵀ` in the usual notation), both by inverse iteration on the balanced matrix
//! (`squeal_runtime::eigen::eigenvector`). `(dA/dp) v` is the mixed second derivative of the
//! right-hand side along `v` and `(ds*/dp, e_p)`, one hyper-dual pass per two directions and a
//! few parameters through the model's force code with the parameters as dual numbers
//! (`Workspace::state_matrix_param_derivative`; the mass matrix's derivative enters through
//! `M⁻¹`); `∂r/∂p` comes from dual numbers too (`Workspace::residual_param_jacobian`). No finite
//! differences.
//!
//! Every parameter with a derivative (`ParamSet::is_differentiable`: all but discrete
//! selectors such as a contact's `mode`) is a lever, family elements (`K_sp[2]`) and instance
//! parameters (`fore.d_e`) alike. For each lever the result gives `dRe λ/dp` (1/s per unit of
//! p), `dIm λ/dp / 2π` (Hz per unit), and the normalised `p · dRe λ/dp` (1/s): a 1 % increase of
//! p moves Re λ by `p · dRe λ/dp / 100`. Levers are ranked by `|p · dRe λ/dp|`.
//!
//! # Where the derivative does not exist
//!
//! The formula holds for a simple eigenvalue. A mode is not differentiated — it is reported
//! with a reason ([`ModeSensitivity::not_differentiated`]) — when its eigenvalue condition
//! number `κ = ‖y_B‖ ‖v_B‖ / |y_Bᵀ v_B|` (in the balanced coordinates of the eigen solver)
//! exceeds [`CONDITION_LIMIT`] (nearly defective: the derivative is unbounded at a defective
//! eigenvalue), or another eigenvalue lies within [`REPEATED_GAP`] `· |λ|` of it (nearly repeated,
//! including its own conjugate when Im λ is tiny: two modes about to collide, where the
//! eigenvalues are not differentiable). Where `∂r/∂x` is singular (a fold of the operating
//! point) there is no operating-point derivative and the analysis says so. A parameter with an
//! infinite slope at the point (`√U_ring` at `U_ring = 0` in the hydraulic models) is no lever
//! and is listed in [`Sensitivities::not_differentiable_here`]; the other parameters'
//! derivatives are unaffected (squeal_runtime::jacobian::param_derivative, "Infinite slopes").
//!
//! # Verified
//!
//! analysis/tests/every_model/sensitivity.rs: every entry equals central differences of the recomputed eigenvalue
//! (operating point by Newton, state matrix, eigenvalues at `p ± h`) for every registered model
//! at random parameter sets, and for `negative_damping` the derivatives of its closed form
//! (docs/analyses-sensitivity.md).

use serde::Serialize;
use squeal_runtime::balance::balance;
use squeal_runtime::eigen::{eigenvector, C64, VECTOR_TOL};
use squeal_runtime::equilibrium::OperatingPoint as Root;
use squeal_runtime::jacobian::{expand_unknowns, reduce_state};
use squeal_runtime::{Model, ParamSet, Regime};

use crate::error::{Error, Ref, Result};
use crate::msg;
use crate::operating_point::{primary_index, Engine, OperatingPoint};
use crate::ser::ser_f64;
use crate::stability::{spectral_radius, Eigen};
use crate::state_names::state_components;

/// A mode whose eigenvalue condition number exceeds this is reported as nearly defective, not
/// differentiated.
pub const CONDITION_LIMIT: f64 = 1e8;
/// A mode with another eigenvalue within this fraction of `|λ|` is reported as nearly
/// repeated, not differentiated.
pub const REPEATED_GAP: f64 = 1e-6;
/// How many levers the summaries name ([`ModeSensitivity::top`]): the bar chart of the
/// command line shows as many.
pub const TOP_LEVERS: usize = 15;

/// Which modes of the primary operating point to differentiate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModeSelection {
    /// Every unstable mode; the least stable one when none is unstable.
    #[default]
    Unstable,
    /// The `k` least stable eigenvalues (one per conjugate pair), `1 ≤ k ≤` their number.
    LeastStable(usize),
}

/// The derivative of one eigenvalue in one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lever {
    /// Parameter name (`K_sp[2]`, `fore.d_e`).
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Its value.
    #[serde(serialize_with = "ser_f64")]
    pub value: f64,
    /// dRe λ/dp (1/s per unit of p).
    #[serde(serialize_with = "ser_f64")]
    pub d_re: f64,
    /// dIm λ/dp / 2π: the mode frequency's change (Hz per unit of p).
    #[serde(serialize_with = "ser_f64")]
    pub d_freq_hz: f64,
    /// p · dRe λ/dp (1/s): 1 % more of p moves Re λ by this / 100.
    #[serde(serialize_with = "ser_f64")]
    pub p_d_re: f64,
    /// p · dIm λ/dp / 2π (Hz): 1 % more of p moves the frequency by this / 100.
    #[serde(serialize_with = "ser_f64")]
    pub p_d_freq_hz: f64,
}

/// The sensitivities of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeSensitivity {
    /// The eigenvalue (Re 1/s, Im rad/s, frequency Hz, damping ratio).
    pub eigen: Eigen,
    /// Whether the mode grows (`Eigen::is_unstable_in` the spectral radius).
    pub unstable: bool,
    /// Eigenvalue condition number `‖y_B‖ ‖v_B‖ / |y_Bᵀ v_B|` (balanced coordinates).
    #[serde(serialize_with = "ser_f64")]
    pub condition: f64,
    /// Distance to the nearest other eigenvalue (conjugates included) relative to `|λ|`.
    #[serde(serialize_with = "ser_f64")]
    pub relative_gap: f64,
    /// Why the mode is not differentiated (nearly defective or nearly repeated); `None` when
    /// `levers` holds its derivatives.
    pub not_differentiated: Option<String>,
    /// Every differentiable parameter, ranked by `|p · dRe λ/dp|` (largest first); empty when
    /// not differentiated.
    pub levers: Vec<Lever>,
}

impl ModeSensitivity {
    /// The `n` strongest levers.
    pub fn top(&self, n: usize) -> &[Lever] {
        &self.levers[..n.min(self.levers.len())]
    }
}

/// The shift of the operating point with one parameter: `dx*/dp` for each unknown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointShift {
    /// Parameter name.
    pub name: String,
    /// `d(unknown)/dp` per unknown of [`Sensitivities::unknowns`] (unit of the unknown per
    /// unit of p).
    pub d: Vec<f64>,
}

/// Eigenvalue sensitivities at the primary operating point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivities {
    /// The primary operating point (state, eigenvalues, outputs).
    pub point: OperatingPoint,
    /// The modes differentiated, least stable first.
    pub modes: Vec<ModeSensitivity>,
    /// Names and units of the operating-point unknowns `x = [q, z]`, the rows of `shifts`.
    pub unknowns: Vec<(String, String)>,
    /// `dx*/dp` for every differentiable parameter (declaration order).
    pub shifts: Vec<PointShift>,
    /// Parameters without a derivative (discrete selectors), not levers.
    pub not_differentiable: Vec<String>,
    /// Parameters without a finite derivative at this parameter set and operating point, not
    /// levers either (declaration order): an infinite slope, as of `√U_ring` at `U_ring = 0`
    /// in the hydraulic models' describing-function resistance (∝ U^0.75).
    pub not_differentiable_here: Vec<String>,
    /// How the derivatives were computed (one line).
    pub method: &'static str,
}

/// [`Sensitivities::method`].
pub const METHOD: &str = "dλ/dp = yᵀ(dA/dp)v/(yᵀv) with left and right eigenvectors by inverse iteration on the balanced state matrix; dA/dp including the operating point's shift dx*/dp = −(∂r/∂x)⁻¹ ∂r/∂p, exact second derivatives from hyper-dual numbers through the model's force code";

/// Sensitivities at the primary operating point of `p` (full search, [`primary_index`]).
pub fn sensitivities<M: Model>(p: &M::Params, modes: ModeSelection) -> Result<Sensitivities> {
    let mut e = Engine::<M>::new(p.clone())?;
    let all = e.find_all()?;
    let ip = primary_index::<M>(&all, e.nominal()).expect("non-empty");
    at_root(&mut e, &all[ip], modes)
}

/// Sensitivities at the operating point `root` of the engine's parameters (reported as the
/// primary one).
pub fn at_root<M: Model>(
    e: &mut Engine<M>,
    root: &Root,
    modes: ModeSelection,
) -> Result<Sensitivities> {
    let (n2, n1, n) = (M::N2, M::N1, M::N_STATE);
    let nx = n2 + n1;
    let point = e.report(root, true)?;
    // report() left the state matrix at the point in e.a
    let a = e.a.clone();
    let rho = spectral_radius(&point.eigenvalues);
    let chosen: Vec<Eigen> = select(&point.eigenvalues, modes, rho)?;
    let info = M::Params::info();
    let not_differentiable = info
        .iter()
        .filter(|i| !M::Params::is_differentiable(i.name))
        .map(|i| i.name.to_string())
        .collect();

    // the operating point's shift: dx*/dp = −(∂r/∂x)⁻¹ ∂r/∂p
    let mut x = vec![0.0; nx];
    reduce_state::<M>(&root.state, &mut x);
    let ws = &mut e.solver.ws;
    let (mut r, mut rx) = (vec![0.0; nx], vec![0.0; nx * nx]);
    ws.residual_jacobian(Regime::Linearized, &x, &mut r, &mut rx)
        .map_err(|err| Error::analysis(format!("{}: {err}", M::NAME)))?;
    // a parameter with an infinite slope at this point has a column of ∂r/∂p that is not
    // finite (squeal_runtime::jacobian::param_derivative, "Infinite slopes"): no lever
    let all = M::Params::differentiable();
    let mut rp_all = vec![0.0; nx * all.len()];
    ws.residual_param_jacobian(Regime::Linearized, &x, &all, &mut rp_all);
    let finite: Vec<bool> = (0..all.len())
        .map(|c| (0..nx).all(|i| rp_all[i * all.len() + c].is_finite()))
        .collect();
    let ks: Vec<usize> = (0..all.len())
        .filter(|&c| finite[c])
        .map(|c| all[c])
        .collect();
    let mut not_differentiable_here: Vec<String> = (0..all.len())
        .filter(|&c| !finite[c])
        .map(|c| info[all[c]].name.to_string())
        .collect();
    let np = ks.len();
    let mut rp = vec![0.0; nx * np];
    for i in 0..nx {
        let row = (0..all.len())
            .filter(|&c| finite[c])
            .map(|c| rp_all[i * all.len() + c]);
        for (d, v) in rp[i * np..(i + 1) * np].iter_mut().zip(row) {
            *d = v;
        }
    }
    let dx = solve_shift(nx, np, &rx, &rp).ok_or_else(|| {
        Error::analysis(format!(
            "{}: the operating point is singular (∂r/∂x has no inverse: a fold of the \
             operating point), so it has no derivative in the parameters",
            M::NAME
        ))
    })?;
    // state shifts per parameter (q̇ = 0), rows of N_STATE
    let mut ds = vec![0.0; np * n];
    let mut col = vec![0.0; nx];
    for c in 0..np {
        for (i, v) in col.iter_mut().enumerate() {
            *v = dx[i * np + c];
        }
        expand_unknowns::<M>(&col, &mut ds[c * n..(c + 1) * n]);
    }

    // balanced coordinates for the eigenvectors: B = D⁻¹ A D
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    balance(&mut b, n, &mut d);
    let bt = transpose(&b, n);
    let all_eigs: Vec<C64> = point
        .eigenvalues
        .iter()
        .flat_map(|ev| {
            let z = C64::new(ev.re, ev.im);
            if ev.im != 0.0 {
                vec![z, z.conj()]
            } else {
                vec![z]
            }
        })
        .collect();

    struct Vecs {
        v: Vec<C64>,
        y: Vec<C64>,
        yv: C64,
    }
    let mut out_modes: Vec<ModeSensitivity> = Vec::with_capacity(chosen.len());
    let mut vecs: Vec<Option<Vecs>> = Vec::with_capacity(chosen.len());
    for ev in &chosen {
        let lambda = C64::new(ev.re, ev.im);
        let vector = |m: &[f64]| {
            eigenvector(m, n, lambda, VECTOR_TOL).map_err(|err| {
                Error::analysis(format!(
                    "{}: eigenvector of λ = {:.6e} {:+.6e}i: {err}",
                    M::NAME,
                    ev.re,
                    ev.im
                ))
            })
        };
        let (vb, _) = vector(&b)?;
        let (yb, _) = vector(&bt)?;
        let ybv: C64 = yb.iter().zip(vb.iter()).map(|(p, q)| p * q).sum();
        let norm = |z: &nalgebra::DVector<C64>| z.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        let condition = norm(&yb) * norm(&vb) / ybv.norm();
        let mag = lambda.norm();
        // λ itself is one entry of the spectrum: leave out that one, not an exact twin of it
        let own = all_eigs.iter().position(|z| *z == lambda);
        let gap = all_eigs
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != own)
            .map(|(_, z)| (z - lambda).norm())
            .fold(f64::INFINITY, f64::min)
            / mag.max(f64::MIN_POSITIVE);
        // the gap first: at a repeated eigenvalue the eigenvectors inverse iteration returns
        // are any vectors of the eigenspace, and their condition number means nothing
        let why = if gap < REPEATED_GAP {
            Some(format!(
                "nearly repeated: another eigenvalue lies within {gap:.3e}·|λ| \
                 (< {REPEATED_GAP:.0e}), where eigenvalues are not differentiable"
            ))
        } else if !condition.is_finite() || condition > CONDITION_LIMIT {
            Some(format!(
                "nearly defective: eigenvalue condition number {condition:.3e} exceeds \
                 {CONDITION_LIMIT:.0e}, the derivative is not defined at a defective eigenvalue"
            ))
        } else {
            None
        };
        // back to A's coordinates: v = D v_B, y = D⁻¹ y_B (yᵀ v = y_Bᵀ v_B)
        vecs.push(why.is_none().then(|| Vecs {
            v: vb.iter().zip(&d).map(|(c, s)| c * *s).collect(),
            y: yb.iter().zip(&d).map(|(c, s)| c / *s).collect(),
            yv: ybv,
        }));
        out_modes.push(ModeSensitivity {
            eigen: *ev,
            unstable: ev.is_unstable_in(rho),
            condition,
            relative_gap: gap,
            not_differentiated: why,
            levers: Vec::new(),
        });
    }

    // (dA/dp) v for every differentiated mode and parameter: directions Re v, Im v
    let live: Vec<usize> = (0..chosen.len()).filter(|&m| vecs[m].is_some()).collect();
    if !live.is_empty() && np > 0 {
        let mut us = vec![0.0; 2 * live.len() * n];
        for (j, &m) in live.iter().enumerate() {
            let v = &vecs[m].as_ref().expect("live").v;
            for i in 0..n {
                us[(2 * j) * n + i] = v[i].re;
                us[(2 * j + 1) * n + i] = v[i].im;
            }
        }
        let nu = 2 * live.len();
        let mut dav = vec![0.0; np * nu * n];
        e.solver.ws.state_matrix_param_derivative(
            Regime::Linearized,
            &root.state,
            &us,
            &ks,
            &ds,
            &mut dav,
        );
        let values = e.solver.ws.param_values().to_vec();
        let two_pi = 2.0 * std::f64::consts::PI;
        for (j, &m) in live.iter().enumerate() {
            let vv = vecs[m].as_ref().expect("live");
            let mut levers = Vec::with_capacity(np);
            for (c, &k) in ks.iter().enumerate() {
                let re = &dav[(c * nu + 2 * j) * n..(c * nu + 2 * j + 1) * n];
                let im = &dav[(c * nu + 2 * j + 1) * n..(c * nu + 2 * j + 2) * n];
                let num: C64 = (0..n).map(|i| vv.y[i] * C64::new(re[i], im[i])).sum();
                let dl = num / vv.yv;
                let pk = values[k];
                levers.push(Lever {
                    name: info[k].name.to_string(),
                    unit: info[k].unit.to_string(),
                    value: pk,
                    d_re: dl.re,
                    d_freq_hz: dl.im / two_pi,
                    p_d_re: pk * dl.re,
                    p_d_freq_hz: pk * dl.im / two_pi,
                });
            }
            levers.sort_by(|a, b| b.p_d_re.abs().total_cmp(&a.p_d_re.abs()));
            out_modes[m].levers = levers;
        }
        // an infinite slope of the state matrix alone (the operating point's shift finite)
        for &k in &ks {
            let name = info[k].name;
            let bad = live.iter().any(|&m| {
                out_modes[m]
                    .levers
                    .iter()
                    .any(|l| l.name == name && !(l.d_re.is_finite() && l.d_freq_hz.is_finite()))
            });
            if bad {
                not_differentiable_here.push(name.to_string());
            }
        }
        for &m in &live {
            out_modes[m]
                .levers
                .retain(|l| !not_differentiable_here.contains(&l.name));
        }
    }

    let comps = state_components::<M>();
    let unknowns = (0..n2).chain(2 * n2..n).map(|i| comps[i].clone()).collect();
    let shifts = ks
        .iter()
        .enumerate()
        .filter(|(_, &k)| !not_differentiable_here.iter().any(|n| n == info[k].name))
        .map(|(c, &k)| PointShift {
            name: info[k].name.to_string(),
            d: (0..nx).map(|i| dx[i * np + c]).collect(),
        })
        .collect();
    // declaration order
    not_differentiable_here.sort_by_key(|n| info.iter().position(|i| i.name == n));
    Ok(Sensitivities {
        point,
        modes: out_modes,
        unknowns,
        shifts,
        not_differentiable,
        not_differentiable_here,
        method: METHOD,
    })
}

/// The modes `sel` picks from `eigs` (one per conjugate pair, least stable first).
fn select(eigs: &[Eigen], sel: ModeSelection, rho: f64) -> Result<Vec<Eigen>> {
    match sel {
        ModeSelection::Unstable => {
            let unstable: Vec<Eigen> = eigs
                .iter()
                .filter(|e| e.is_unstable_in(rho))
                .copied()
                .collect();
            Ok(if unstable.is_empty() {
                eigs.first().copied().into_iter().collect()
            } else {
                unstable
            })
        }
        ModeSelection::LeastStable(k) => {
            if k == 0 || k > eigs.len() {
                return Err(Error::request(msg![
                    Ref::Modes,
                    format!(
                        " `{k}`: expected 1 to {} (the operating point has {} eigenvalues, \
                         one per conjugate pair)",
                        eigs.len(),
                        eigs.len()
                    )
                ]));
            }
            Ok(eigs[..k].to_vec())
        }
    }
}

/// `dx = −rx⁻¹ rp` (row-major nx × nx and nx × np) by LU with partial pivoting; `None` when
/// `rx` is singular.
fn solve_shift(nx: usize, np: usize, rx: &[f64], rp: &[f64]) -> Option<Vec<f64>> {
    if nx == 0 {
        return Some(Vec::new());
    }
    let m = nalgebra::DMatrix::from_row_slice(nx, nx, rx);
    let lu = m.lu();
    let rhs = nalgebra::DMatrix::from_row_slice(nx, np, rp);
    let sol = lu.solve(&rhs)?;
    if sol.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut out = vec![0.0; nx * np];
    for i in 0..nx {
        for c in 0..np {
            out[i * np + c] = -sol[(i, c)];
        }
    }
    Some(out)
}

fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}
