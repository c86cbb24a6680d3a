//! Mode shapes: the eigenvector of one eigenvalue of a state matrix (Eq. 39), by inverse
//! iteration (`squeal_runtime::eigen::eigenvector`) with its residual checked against
//! [`MODE_SHAPE_TOL`]. The one computation of mode shapes and the one home of their tolerance —
//! the modal tables ([`crate::modes`]), the mode families of maps ([`crate::family`]) and the
//! mode starts of time histories ([`crate::simulate::start`]) all call [`mode_shape`].

use squeal_runtime::eigen::{eigenvector, C64, VECTOR_TOL};
use squeal_runtime::Model;

use crate::error::{Error, Result};

/// Largest accepted relative residual `‖A v − λ v‖∞ / (‖A‖∞ ‖v‖∞)` of a mode shape: the
/// runtime's default for inverse iteration, `1e-8` — a backward-stable eigenvalue of a matrix
/// with entries to 10¹² (multi_stage_pair) leaves ~1e-12 of residual; a value that is no
/// eigenvalue or a defective one leaves orders more.
pub const MODE_SHAPE_TOL: f64 = VECTOR_TOL;

/// The mode shape of eigenvalue `lambda` of model `M`'s row-major state matrix `a`
/// (`N_STATE × N_STATE`): the complex eigenvector, unit ∞-norm, largest component real
/// positive; an analysis error naming λ where inverse iteration does not reach
/// [`MODE_SHAPE_TOL`].
pub fn mode_shape<M: Model>(a: &[f64], lambda: C64) -> Result<Vec<C64>> {
    eigenvector(a, M::N_STATE, lambda, MODE_SHAPE_TOL)
        .map(|(v, _)| v.as_slice().to_vec())
        .map_err(|e| {
            Error::analysis(format!(
                "{}: mode shape of λ = {:.6e} {:+.6e}i: {e}",
                M::NAME,
                lambda.re,
                lambda.im
            ))
        })
}
