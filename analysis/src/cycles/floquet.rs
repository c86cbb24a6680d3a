//! Floquet multipliers of a periodic orbit and its stability: the one home of the cycle
//! stability tolerance, of the trivial multiplier and of the test functions of the cycle
//! bifurcations.
//!
//! The monodromy matrix of the discrete map is the product of the segments' exact state
//! Jacobians, `M = Φ_{m−1} ⋯ Φ_1 Φ_0` ([`squeal_runtime::flow_derivative`]). Its eigenvalues
//! are the Floquet multipliers (of `M̂ = D⁻¹ M D` in the state scales `D`: a similarity, the
//! same eigenvalues, a better balanced matrix). One of them belongs to the shift along the
//! orbit: `M f(x0) = f(x0)` for the exact flow, so the multiplier is 1 — for the discrete map to
//! its discretization error, which grows with the stiffness. It is split off by deflation
//! rather than by picking the multiplier nearest 1 — at a fold of cycles a second multiplier
//! passes through 1 and nearness cannot tell the two apart: with a Householder reflector `H`
//! that maps the scaled flow direction `f̂` to the first axis, `H M̂ H = [[μ₀, bᵀ], [ε, M̃]]`
//! with `ε = O(‖M̂ f̂ − f̂‖)`; `μ₀ = f̂ᵀ M̂ f̂ / f̂ᵀ f̂` is reported as the trivial multiplier and the
//! eigenvalues of `M̃` are the others. Where the discrete map's defect `ε` is not small (the
//! stiff stick–slip cycles of single_wheel, `μ₀` up to 0.1 from 1 at `h ρ ≈ 1`) the reported
//! `μ₀` shows it; the others keep their meaning there — the stability and the one fold of those
//! branches are the same at 1176 and at 4096 RK4 steps per period (docs/analyses-cycles.md,
//! "Stiffness"). Picking instead the eigenvalue of `M̂` whose eigenvector (inverse iteration)
//! lies nearest the flow was tried: on those cycles inverse iteration fails for the eigenvalue
//! near 1 often enough to pick a stiff multiplier near 0 as the trivial one, and the branch's
//! stability flickers.
//!
//! A cycle is stable when every nontrivial multiplier lies inside the unit circle by more than
//! [`FLOQUET_TOL`], unstable when one lies outside by more; within the tolerance it is
//! undetermined (a bifurcation point, or a conservative system). A real multiplier through −1 is
//! a period doubling, through +1 a fold (or branch point) of cycles, a complex pair through the
//! unit circle a Neimark–Sacker (torus) bifurcation: [`Signature`] counts them.

use serde::Serialize;
use squeal_runtime::eigen::{EigenWorkspace, C64};

use crate::error::{Error, Result};
use crate::ser::ser_f64;

/// Relative tolerance of the cycle stability decision: a nontrivial multiplier counts as
/// outside (inside) the unit circle when `|μ| > 1 + FLOQUET_TOL` (`< 1 − FLOQUET_TOL`).
pub const FLOQUET_TOL: f64 = 1e-6;

/// One Floquet multiplier μ = re + i·im.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Multiplier {
    #[serde(serialize_with = "ser_f64")]
    pub re: f64,
    #[serde(serialize_with = "ser_f64")]
    pub im: f64,
    /// |μ|.
    #[serde(serialize_with = "ser_f64")]
    pub abs: f64,
}

impl Multiplier {
    pub fn new(re: f64, im: f64) -> Multiplier {
        Multiplier {
            re,
            im,
            abs: re.hypot(im),
        }
    }
}

/// Counts of the nontrivial multipliers that decide the cycle bifurcations between two branch
/// points: a change of one of them between neighbours is a bifurcation between them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Signature {
    /// Real multipliers below −1 (period doubling when it changes).
    pub real_below_minus_one: usize,
    /// Real multipliers above +1 (fold or branch point of cycles when it changes).
    pub real_above_one: usize,
    /// Complex multipliers outside the unit circle, counting both of a pair (Neimark–Sacker).
    pub complex_outside: usize,
}

/// The Floquet multipliers of one cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Floquet {
    /// The trivial multiplier (shift along the orbit, ≈ 1), excluded from the others.
    pub trivial: Multiplier,
    /// The nontrivial multipliers, largest |μ| first.
    pub multipliers: Vec<Multiplier>,
}

impl Floquet {
    /// Largest |μ| of the nontrivial multipliers (0 when there are none).
    pub fn max_abs(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.abs)
    }

    /// `Some(true)` stable, `Some(false)` unstable, `None` within [`FLOQUET_TOL`] of the unit
    /// circle (module docs).
    pub fn stable(&self) -> Option<bool> {
        let r = self.max_abs();
        if r > 1.0 + FLOQUET_TOL {
            Some(false)
        } else if r < 1.0 - FLOQUET_TOL {
            Some(true)
        } else {
            None
        }
    }

    /// The counts that locate bifurcations ([`Signature`]); a real multiplier is one the QR
    /// algorithm returns with zero imaginary part.
    pub fn signature(&self) -> Signature {
        let mut s = Signature {
            real_below_minus_one: 0,
            real_above_one: 0,
            complex_outside: 0,
        };
        for m in &self.multipliers {
            if m.im == 0.0 {
                if m.re < -1.0 {
                    s.real_below_minus_one += 1;
                } else if m.re > 1.0 {
                    s.real_above_one += 1;
                }
            } else if m.abs > 1.0 {
                s.complex_outside += 1;
            }
        }
        s
    }
}

/// The Floquet multipliers of the orbit whose segments have the state Jacobians `blocks`
/// (each row-major `n × n`, in orbit order), flow direction `g = f(x0)` at the first segment's
/// start and state scales `scales` (module docs).
pub fn multipliers(blocks: &[&[f64]], g: &[f64], scales: &[f64], n: usize) -> Result<Floquet> {
    if n < 2 {
        return Err(Error::analysis(
            "a periodic orbit needs at least two state components",
        ));
    }
    // M = Φ_{m-1} ⋯ Φ_0, then scaled: M̂_ij = M_ij σ_j / σ_i
    let mut m = blocks
        .first()
        .ok_or_else(|| Error::analysis("no shooting segments"))?
        .to_vec();
    let mut tmp = vec![0.0; n * n];
    for b in &blocks[1..] {
        for i in 0..n {
            for j in 0..n {
                tmp[i * n + j] = (0..n).map(|k| b[i * n + k] * m[k * n + j]).sum();
            }
        }
        std::mem::swap(&mut m, &mut tmp);
    }
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] *= scales[j] / scales[i];
        }
    }
    let mut u: Vec<f64> = g.iter().zip(scales).map(|(gi, si)| gi / si).collect();
    let norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::analysis(
            "the orbit's flow direction f(x0) is zero: the orbit is an equilibrium",
        ));
    }
    // Householder w = u + sign(u0)|u| e0, H = I − 2 w wᵀ / wᵀw, H u ∥ e0
    u[0] += if u[0] >= 0.0 { norm } else { -norm };
    let ww: f64 = u.iter().map(|x| x * x).sum();
    let reflect_rows = |a: &mut [f64]| {
        for j in 0..n {
            let d: f64 = (0..n).map(|k| u[k] * a[k * n + j]).sum::<f64>() * 2.0 / ww;
            for k in 0..n {
                a[k * n + j] -= d * u[k];
            }
        }
    };
    let reflect_cols = |a: &mut [f64]| {
        for i in 0..n {
            let d: f64 = (0..n).map(|k| a[i * n + k] * u[k]).sum::<f64>() * 2.0 / ww;
            for k in 0..n {
                a[i * n + k] -= d * u[k];
            }
        }
    };
    reflect_rows(&mut m);
    reflect_cols(&mut m);
    let trivial = Multiplier::new(m[0], 0.0);
    let k = n - 1;
    let sub: Vec<f64> = (1..n)
        .flat_map(|i| (1..n).map(move |j| (i, j)))
        .map(|(i, j)| m[i * n + j])
        .collect();
    let mut eig = EigenWorkspace::new(k);
    let vals: Vec<C64> = eig
        .eigenvalues(&sub, k)
        .map_err(|e| Error::analysis(format!("Floquet multipliers: {e}")))?
        .to_vec();
    let mut multipliers: Vec<Multiplier> =
        vals.iter().map(|z| Multiplier::new(z.re, z.im)).collect();
    multipliers.sort_by(|a, b| b.abs.total_cmp(&a.abs).then(b.im.total_cmp(&a.im)));
    Ok(Floquet {
        trivial,
        multipliers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Q diag(d) Qᵀ` for a rotation Q of the first two axes by `a` (orthogonal similarity).
    fn rotated(d: &[f64], a: f64) -> Vec<f64> {
        let n = d.len();
        let mut q = vec![0.0; n * n];
        for i in 0..n {
            q[i * n + i] = 1.0;
        }
        let (s, c) = a.sin_cos();
        q[0] = c;
        q[1] = -s;
        q[n] = s;
        q[n + 1] = c;
        let mut out = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                out[i * n + j] = (0..n).map(|k| q[i * n + k] * d[k] * q[j * n + k]).sum();
            }
        }
        out
    }

    #[test]
    fn the_trivial_multiplier_is_the_flow_direction_not_the_nearest_to_one() {
        // multipliers 1 (along g), 1.0000001 (a fold about to happen), 0.3; g = first column
        // of the rotation: the deflation removes exactly the one along g
        let a = 0.4f64;
        let m = rotated(&[1.0, 1.000_000_1, 0.3], a);
        let g = [a.cos(), a.sin(), 0.0];
        let f = multipliers(&[&m], &g, &[1.0, 1.0, 1.0], 3).unwrap();
        assert!((f.trivial.re - 1.0).abs() < 1e-14, "{:?}", f.trivial);
        assert!((f.multipliers[0].re - 1.000_000_1).abs() < 1e-14);
        assert!((f.multipliers[1].re - 0.3).abs() < 1e-14);
        assert_eq!(f.stable(), None, "within the tolerance of the unit circle");
        // two segments: the product; scales are a similarity
        let half = rotated(&[1.0, 0.5, 2.0], a);
        let f = multipliers(&[&half, &half], &g, &[2.0, 0.1, 5.0], 3).unwrap();
        assert!((f.multipliers[0].re - 4.0).abs() < 1e-12);
        assert!((f.multipliers[1].re - 0.25).abs() < 1e-12);
        assert_eq!(f.stable(), Some(false));
        assert!(multipliers(&[&half], &[0.0; 3], &[1.0; 3], 3).is_err());
    }

    #[test]
    fn signatures_count_the_crossings() {
        let f = |ms: &[(f64, f64)]| Floquet {
            trivial: Multiplier::new(1.0, 0.0),
            multipliers: ms.iter().map(|&(r, i)| Multiplier::new(r, i)).collect(),
        };
        let s = f(&[(-1.2, 0.0), (0.2, 1.1), (0.2, -1.1), (1.5, 0.0), (0.5, 0.0)]).signature();
        assert_eq!(
            (s.real_below_minus_one, s.real_above_one, s.complex_outside),
            (1, 1, 2)
        );
        assert_eq!(f(&[(0.9, 0.0)]).stable(), Some(true));
        assert_eq!(f(&[(-1.1, 0.0)]).stable(), Some(false));
        assert_eq!(f(&[]).max_abs(), 0.0);
    }
}
