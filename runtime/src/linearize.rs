//! Linearization about an operating point (paper Sec. IV.B, Eq. 39).
//!
//! Small motions `s = s̄ + Δs` about an operating point `s̄` obey `Δṡ = A Δs` with the state
//! matrix
//!
//! ```text
//! A = ∂f/∂s |_(s̄, Regime::Linearized)          (Eq. 39)
//! ```
//!
//! where in [`Regime::Linearized`] the model replaces every Coulomb term `μ N sgn(v)` by its
//! equivalent viscous damper `C_eq v` and takes the sliding direction of every contact patch as
//! `+1`. `A` is exact (dual numbers, [`crate::jacobian`]); units of entry (i, j) are
//! (unit of s_i)/(s·unit of s_j).

use crate::jacobian::{EvalError, Workspace};
use crate::model::{Model, Regime};

/// The state matrix `A` (row-major N_STATE × N_STATE) at `state` in Regime::Linearized into
/// `out`. No allocation.
pub fn state_matrix_into<M: Model>(
    ws: &mut Workspace<M>,
    state: &[f64],
    out: &mut [f64],
) -> Result<(), EvalError> {
    ws.jacobian(Regime::Linearized, state, out)
}

/// The state matrix `A` at `state` as a new row-major `Vec` (N_STATE²).
pub fn state_matrix<M: Model>(ws: &mut Workspace<M>, state: &[f64]) -> Result<Vec<f64>, EvalError> {
    let n = M::N_STATE;
    let mut a = vec![0.0; n * n];
    state_matrix_into(ws, state, &mut a)?;
    Ok(a)
}
