//! The first Lyapunov coefficient l₁ of a Hopf point: whether the onset of the oscillation is
//! soft (supercritical, l₁ < 0: a small stable limit cycle grows from the operating point as it
//! loses stability) or hard (subcritical, l₁ > 0: an unstable cycle shrinks onto it, the motion
//! jumps to a distant attractor, with hysteresis).
//!
//! At a Hopf point `x₀` of `ẋ = f(x)` with `A = f_x(x₀)`, `A q = iω q`, `Aᵀ p = −iω p`,
//! `⟨p, q⟩ = p̄ᵀ q = 1` and the multilinear forms `B(a, b) = f_xx[a, b]`,
//! `C(a, b, c) = f_xxx[a, b, c]` (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed.,
//! §3.5, Eq. 3.20):
//!
//! ```text
//! l₁ = 1/(2ω) Re[ ⟨p, C(q, q, q̄)⟩ − 2⟨p, B(q, A⁻¹ B(q, q̄))⟩ + ⟨p, B(q̄, (2iω I − A)⁻¹ B(q, q))⟩ ]
//! ```
//!
//! The model's vector field is `f = E⁻¹ R` with the mass-free residual R and the constant
//! `E = diag(I, M, I)` ([`crate::derivatives`]), so with `J = R_s`, its forms `B_R`, `C_R` and
//! `y = E⁻ᵀ p̄`, every term is one of the pencil `J − λE`, without M⁻¹:
//!
//! ```text
//! J q = iω E q,   (Jᵀ − iω E) y = 0,   yᵀ E q = 1,
//! l₁ = 1/(2ω) Re[ yᵀ C_R(q, q, q̄) − 2 yᵀ B_R(q, J⁻¹ B_R(q, q̄)) + yᵀ B_R(q̄, (2iω E − J)⁻¹ B_R(q, q)) ].
//! ```
//!
//! `y` is the null vector of `Jᵀ − iωE` from the bordered system
//! `[Jᵀ − iωE, q̄; (Eq)ᵀ, 0] [y; g] = [0; 1]`, which also normalizes `yᵀEq = 1`. The complex
//! forms come from the real ones by (bi/tri)linearity, e.g. `B(q, q̄) = B(q_r, q_r) + B(q_i, q_i)`,
//! `C(q, q, q̄) = C(q_r, q_r, q_r) + C(q_r, q_i, q_i) + i[C(q_r, q_r, q_i) + C(q_i, q_i, q_i)]`.
//!
//! l₁ scales with the normalization of q: here `⟨q, q⟩ = 1` in the state's own units (in, rad,
//! in/s, rad/s, …), so that the limit cycle near the Hopf point is
//! `x(t) ≈ x₀ + 2 Re(w e^{iωt} q)` with `|w|² = −α'(p₀)(p − p₀)/(ω l₁)` where `α = Re λ`
//! ([`crate::hopf::HopfPoint::cycle_amplitude`]). Its sign does not depend on the
//! normalization. l₁ is 0 when the terms cancel to rounding (a linear model gives exactly 0):
//! [`crate::hopf::Onset::Degenerate`], the onset is then decided at higher order.
//!
//! Also here: the transversality `dλ/dp = yᵀ[(J q)_p + B_R(q, ds/dp) − iω E_p q]` along the
//! branch of operating points (`ds/dp = −J_r⁻¹ r_p`), whose real part is the speed at which the
//! pair crosses the imaginary axis.

use squeal_runtime::eigen::C64;
use squeal_runtime::jacobian::expand_unknowns;
use squeal_runtime::Model;

use crate::dense::{solve_complex, Lu};
use crate::derivatives::Jets;
use crate::error::{Error, Result};

/// l₁ counts as 0 when `|l₁|` is at most this fraction of the sum of its terms' magnitudes
/// (they cancel to rounding).
pub const L1_ZERO_TOL: f64 = 1e-9;

/// The normal-form data of a Hopf point.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalForm {
    /// The first Lyapunov coefficient (module docs).
    pub l1: f64,
    /// Sum of the magnitudes of the terms of 2ω l₁: l₁ is 0 below [`L1_ZERO_TOL`] of it.
    pub term_scale: f64,
    /// `y` of the module docs (⟨p, ·⟩ = yᵀ applied to R-space vectors), length N_STATE.
    pub y: Vec<C64>,
}

impl NormalForm {
    /// Whether l₁ is 0 to rounding.
    pub fn degenerate(&self) -> bool {
        // NaN counts as degenerate
        !matches!(
            (self.l1.abs() * 2.0).partial_cmp(&(L1_ZERO_TOL * self.term_scale)),
            Some(std::cmp::Ordering::Greater)
        )
    }
}

fn c(re: f64, im: f64) -> C64 {
    C64::new(re, im)
}

/// `yᵀ (a + i b)` for real `a`, `b`.
fn ydot(y: &[C64], a: &[f64], b: &[f64]) -> C64 {
    y.iter()
        .zip(a.iter().zip(b))
        .map(|(y, (a, b))| y * c(*a, *b))
        .sum()
}

/// The first Lyapunov coefficient at the Hopf point `s` (full state) with frequency `omega` and
/// right eigenvector `q = qr + i qi` (`J q = iω E q`, any normalization: it is rescaled to
/// ⟨q, q⟩ = 1 here), with `jets` at the point's parameters.
pub fn first_lyapunov<M: Model>(
    jets: &mut Jets<M>,
    s: &[f64],
    omega: f64,
    qr: &[f64],
    qi: &[f64],
) -> Result<NormalForm> {
    let n = M::N_STATE;
    let norm = qr.iter().chain(qi).map(|v| v * v).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0 && omega.is_finite() && omega > 0.0) {
        return Err(Error::analysis(format!(
            "first Lyapunov coefficient: the eigenvector (norm {norm:e}) or ω = {omega:e} rad/s \
             is not usable"
        )));
    }
    let qr: Vec<f64> = qr.iter().map(|v| v / norm).collect();
    let qi: Vec<f64> = qi.iter().map(|v| v / norm).collect();
    let mut jac = vec![0.0; n * n];
    jets.jacobian(s, &mut jac);
    let mut e = vec![0.0; n * n];
    jets.mass_full(&mut e);
    let iw = c(0.0, omega);
    // left null vector: [Jᵀ − iωE, q̄; (Eq)ᵀ, 0] [y; g] = [0; 1]
    let mut eq_r = vec![0.0; n];
    let mut eq_i = vec![0.0; n];
    jets.mass_times(&qr, &mut eq_r);
    jets.mass_times(&qi, &mut eq_i);
    let n1 = n + 1;
    let mut k = vec![c(0.0, 0.0); n1 * n1];
    for i in 0..n {
        for j in 0..n {
            k[i * n1 + j] = c(jac[j * n + i], 0.0) - iw * e[j * n + i];
        }
        k[i * n1 + n] = c(qr[i], -qi[i]);
        k[n * n1 + i] = c(eq_r[i], eq_i[i]);
    }
    let mut rhs = vec![c(0.0, 0.0); n1];
    rhs[n] = c(1.0, 0.0);
    let sol = solve_complex(&k, n1, &rhs).ok_or_else(|| {
        Error::analysis(
            "first Lyapunov coefficient: the bordered adjoint system is singular (a double \
             eigenvalue iω?)",
        )
    })?;
    let y: Vec<C64> = sol[..n].to_vec();
    let mut b = |a: &[f64], bb: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; n];
        jets.bilinear(s, a, bb, &mut out);
        out
    };
    let brr = b(&qr, &qr);
    let bii = b(&qi, &qi);
    let bri = b(&qr, &qi);
    // B(q, q̄) = B(qr,qr) + B(qi,qi) (real); B(q, q) = B(qr,qr) − B(qi,qi) + 2i B(qr,qi)
    let b11: Vec<f64> = brr.iter().zip(&bii).map(|(a, b)| a + b).collect();
    let b20: Vec<C64> = (0..n).map(|i| c(brr[i] - bii[i], 2.0 * bri[i])).collect();
    // h11 = J⁻¹ B(q, q̄)
    let lu = Lu::factor(&jac, n).ok_or_else(|| {
        Error::analysis(
            "first Lyapunov coefficient: the Jacobian is singular at the Hopf point (a zero \
             eigenvalue beside the pair: fold-Hopf)",
        )
    })?;
    let mut h11 = b11;
    lu.solve(&mut h11);
    // h20 = (2iωE − J)⁻¹ B(q, q)
    let mut a20 = vec![c(0.0, 0.0); n * n];
    for i in 0..n {
        for j in 0..n {
            a20[i * n + j] = 2.0 * iw * e[i * n + j] - c(jac[i * n + j], 0.0);
        }
    }
    let h20 = solve_complex(&a20, n, &b20).ok_or_else(|| {
        Error::analysis("first Lyapunov coefficient: 2iω is an eigenvalue as well (1:2 resonance)")
    })?;
    let h20r: Vec<f64> = h20.iter().map(|z| z.re).collect();
    let h20i: Vec<f64> = h20.iter().map(|z| z.im).collect();
    // B(q, h11) = B(qr, h11) + i B(qi, h11)
    let bq11 = ydot(&y, &b(&qr, &h11), &b(&qi, &h11));
    // B(q̄, h20) = B(qr,hr) + B(qi,hi) + i[B(qr,hi) − B(qi,hr)]
    let (b_rr, b_ii, b_ri, b_ir) = (b(&qr, &h20r), b(&qi, &h20i), b(&qr, &h20i), b(&qi, &h20r));
    let re: Vec<f64> = b_rr.iter().zip(&b_ii).map(|(a, b)| a + b).collect();
    let im: Vec<f64> = b_ri.iter().zip(&b_ir).map(|(a, b)| a - b).collect();
    let bq20 = ydot(&y, &re, &im);
    // C(q, q, q̄) = C(r,r,r) + C(r,i,i) + i[C(r,r,i) + C(i,i,i)]
    let mut t = |a: &[f64], bb: &[f64], cc: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; n];
        jets.trilinear(s, a, bb, cc, &mut out);
        out
    };
    let (crrr, crii, crri, ciii) = (
        t(&qr, &qr, &qr),
        t(&qr, &qi, &qi),
        t(&qr, &qr, &qi),
        t(&qi, &qi, &qi),
    );
    let cre: Vec<f64> = crrr.iter().zip(&crii).map(|(a, b)| a + b).collect();
    let cim: Vec<f64> = crri.iter().zip(&ciii).map(|(a, b)| a + b).collect();
    let cq = ydot(&y, &cre, &cim);
    let total = cq - 2.0 * bq11 + bq20;
    let term_scale = cq.norm() + 2.0 * bq11.norm() + bq20.norm();
    let l1 = total.re / (2.0 * omega);
    if !l1.is_finite() {
        return Err(Error::analysis(format!(
            "first Lyapunov coefficient is not finite ({l1}) at ω = {omega:e} rad/s"
        )));
    }
    Ok(NormalForm {
        l1,
        term_scale: term_scale / (2.0 * omega),
        y,
    })
}

/// `dλ/dp` of the critical eigenvalue `λ = iω` along the branch of operating points in the
/// parameter `name` (module docs), with `y` from [`first_lyapunov`] and the unit eigenvector
/// `q`. `x` are the operating point's unknowns `[q, z]`.
pub fn eigenvalue_slope<M: Model>(
    jets: &mut Jets<M>,
    name: &str,
    x: &[f64],
    omega: f64,
    qr: &[f64],
    qi: &[f64],
    y: &[C64],
) -> Result<C64> {
    let (n, n2) = (M::N_STATE, M::N2);
    let m = M::N2 + M::N1;
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(x, &mut s);
    let norm = qr.iter().chain(qi).map(|v| v * v).sum::<f64>().sqrt();
    let qr: Vec<f64> = qr.iter().map(|v| v / norm).collect();
    let qi: Vec<f64> = qi.iter().map(|v| v / norm).collect();
    let mut rp = vec![0.0; n];
    let mut jp = vec![vec![0.0; n]; 2];
    let mut ep = vec![vec![0.0; n]; 2];
    jets.param_derivatives(name, &s, &[&qr, &qi], &mut rp, &mut jp, &mut ep)?;
    // ds/dp = −J_r⁻¹ r_p on the reduced unknowns
    let mut jac = vec![0.0; n * n];
    jets.jacobian(&s, &mut jac);
    let col = |c: usize| if c < n2 { c } else { c + n2 };
    let mut jr = vec![0.0; m * m];
    for i in 0..m {
        for cc in 0..m {
            jr[i * m + cc] = jac[(n2 + i) * n + col(cc)];
        }
    }
    let lu = Lu::factor(&jr, m).ok_or_else(|| {
        Error::analysis("eigenvalue slope: the operating point's Jacobian is singular (a fold)")
    })?;
    let mut dx: Vec<f64> = (0..m).map(|i| -rp[n2 + i]).collect();
    lu.solve(&mut dx);
    let mut ds = vec![0.0; n];
    expand_unknowns::<M>(&dx, &mut ds);
    let mut b = |a: &[f64], bb: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; n];
        jets.bilinear(&s, a, bb, &mut out);
        out
    };
    let bq = (b(&qr, &ds), b(&qi, &ds));
    let iw = c(0.0, omega);
    let total: C64 = (0..n)
        .map(|i| {
            let jq = c(jp[0][i], jp[1][i]) + c(bq.0[i], bq.1[i]);
            let eq = c(ep[0][i], ep[1][i]);
            y[i] * (jq - iw * eq)
        })
        .sum();
    Ok(total)
}
