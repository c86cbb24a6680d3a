//! Linearization (Eq. 39): the state matrix in the Linearized regime. The modes and the
//! stability decision built on it are the analysis crate's (analysis/tests/modal.rs).

use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix;
use squeal_testkit::models::{TwoRoot, TwoRootParams};

#[test]
fn linearized_regime_uses_the_equivalent_damper() {
    let p = TwoRootParams::default();
    let mut ws = Workspace::<TwoRoot>::new(p.clone()).unwrap();
    let pts = TwoRoot::exact_points(&p);
    let a = state_matrix(&mut ws, &pts[0]).unwrap();
    // ∂q̈0/∂q̇0 = −(c0 + C_eq)/m0.
    assert!((a[2 * 5 + 2] + (p.c0 + p.C_eq) / p.m0).abs() < 1e-12);
    // ∂ż/∂z = −(2 − 2z)/I at z = 0.5.
    assert!((a[4 * 5 + 4] + (2.0 - 2.0 * 0.5) / p.I).abs() < 1e-12);
    // ... and +(2·1.5 − 2)/I at the other root z = 1.5, where it grows.
    let a = state_matrix(&mut ws, &pts[1]).unwrap();
    assert!((a[4 * 5 + 4] - (2.0 * 1.5 - 2.0) / p.I).abs() < 1e-12);
}
