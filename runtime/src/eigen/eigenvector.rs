//! Eigenvectors of selected eigenvalues by inverse iteration with complex arithmetic on the
//! original (unbalanced) matrix, with a residual check.

use super::{EigenError, C64};
use nalgebra::{DMatrix, DVector};

/// Infinity norm (max row sum) of a row-major matrix.
fn norm_inf(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|i| a[i * n..(i + 1) * n].iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Default relative residual accepted by [`eigenvector`].
pub const VECTOR_TOL: f64 = 1e-8;

/// An eigenvector of the row-major `n × n` matrix `a` for the (computed) eigenvalue `lambda`,
/// by inverse iteration with complex LU (nalgebra) on `A − σ I`, σ = λ + δ, δ = 1e-14·‖A‖∞
/// (an exact shift would make the matrix singular), then 1e-10·‖A‖∞ and 1e-7·‖A‖∞ if that fails.
/// The first offset must be small: in a stiff model (‖A‖∞ ≈ 10¹² for `multi_stage_pair`) an
/// offset of 1e-10·‖A‖∞ is as large as the distance between neighbouring squeal-band
/// eigenvalues, and three iterations returned a mixture of two modes. Normalized to unit ∞-norm
/// with the largest component real positive. Returns the vector and its relative residual
/// `‖A v − λ v‖∞ / (‖A‖∞ ‖v‖∞)`, an error if the residual exceeds `tol`.
pub fn eigenvector(
    a: &[f64],
    n: usize,
    lambda: C64,
    tol: f64,
) -> Result<(DVector<C64>, f64), EigenError> {
    if a.len() != n * n {
        return Err(EigenError::Shape { n, got: a.len() });
    }
    if let Some(k) = a.iter().position(|x| !x.is_finite()) {
        return Err(EigenError::NonFinite {
            row: k / n,
            col: k % n,
            value: a[k],
        });
    }
    let anorm = norm_inf(a, n).max(f64::MIN_POSITIVE);
    let am = DMatrix::<C64>::from_fn(n, n, |i, j| C64::new(a[i * n + j], 0.0));
    let mut best: Option<(DVector<C64>, f64)> = None;
    // Shift offsets: if one is (numerically) singular or gives a poor vector, retry.
    for delta in [1e-14, 1e-10, 1e-7] {
        let sigma = lambda + C64::new(delta * anorm, delta * anorm * 0.5);
        let shifted = DMatrix::<C64>::from_fn(n, n, |i, j| {
            if i == j {
                am[(i, j)] - sigma
            } else {
                am[(i, j)]
            }
        });
        let lu = shifted.lu();
        // Start vector with all components excited, deterministic.
        let mut v = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0, 0.1 * i as f64 / n as f64));
        let mut ok = true;
        for _ in 0..3 {
            match lu.solve(&v) {
                Some(y) => {
                    let m = y.iter().map(|c| c.norm()).fold(0.0, f64::max);
                    if !(m.is_finite() && m > 0.0) {
                        ok = false;
                        break;
                    }
                    v = y / C64::new(m, 0.0);
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        // Normalize: largest component real positive, unit modulus.
        let (imax, vmax) = v
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .map(|(i, c)| (i, *c))
            .unwrap_or((0, C64::new(1.0, 0.0)));
        let _ = imax;
        v /= vmax;
        let res = (&am * &v - &v * lambda)
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max);
        let vn = v.iter().map(|c| c.norm()).fold(0.0, f64::max);
        let rel = res / (anorm * vn);
        if best.as_ref().is_none_or(|b| rel < b.1) {
            best = Some((v, rel));
        }
        if rel <= tol {
            break;
        }
    }
    match best {
        Some((v, rel)) if rel <= tol => Ok((v, rel)),
        Some((_, rel)) => Err(EigenError::VectorResidual {
            re: lambda.re,
            im: lambda.im,
            residual: rel,
            tol,
        }),
        None => Err(EigenError::VectorResidual {
            re: lambda.re,
            im: lambda.im,
            residual: f64::INFINITY,
            tol,
        }),
    }
}
