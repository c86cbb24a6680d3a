//! Right-hand side and exact Jacobians vs hand derivations and central finite differences.

use squeal_runtime::jacobian::{rhs, state_jacobian, EvalError, Workspace};
use squeal_runtime::Regime;
use squeal_testkit::fd::{jacobian as fd_jacobian, relative_step};
use squeal_testkit::models::{Chain, ChainParams, TwoRoot, TwoRootParams};
use squeal_testkit::Rng;

#[test]
fn rhs_is_qdot_then_force_over_mass_then_rates() {
    let p = TwoRootParams::default();
    let s = [0.3, -0.2, 0.5, 0.1, 1.2];
    let mut d = [0.0; 5];
    rhs::<TwoRoot>(&p, Regime::Linearized, &s, &mut d).unwrap();
    assert_eq!(d[0], 0.5);
    assert_eq!(d[1], 0.1);
    let f0 = p.P - p.k0 * s[0] - p.c0 * s[2] - p.C_eq * s[2];
    let f1 = -p.k1 * s[1] - p.c1 * s[3] + p.g * s[0] * s[4];
    assert!((d[2] - f0 / p.m0).abs() < 1e-12);
    assert!((d[3] - f1 / p.m1).abs() < 1e-12);
    assert!((d[4] - (p.kap * s[0] - s[4] * (2.0 - s[4])) / p.I).abs() < 1e-12);
    // Nonlinear regime uses tanh(v/eps) for the Coulomb term.
    rhs::<TwoRoot>(&p, Regime::Nonlinear, &s, &mut d).unwrap();
    let f0 = p.P - p.k0 * s[0] - p.c0 * s[2] - p.mu * p.N * (s[2] / p.v_eps).tanh();
    assert!((d[2] - f0 / p.m0).abs() < 1e-12);
}

#[test]
fn state_jacobian_matches_finite_differences_at_random_states() {
    let mut rng = Rng(5);
    for _ in 0..50 {
        let p = TwoRootParams {
            P: rng.range(100.0, 900.0),
            g: rng.range(-500.0, 500.0),
            v_eps: rng.range(0.5, 2.0),
            ..TwoRootParams::default()
        };
        let s: Vec<f64> = (0..5).map(|_| rng.range(-1.0, 1.0)).collect();
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let mut ws = Workspace::<TwoRoot>::new(p.clone()).unwrap();
            let mut jac = vec![0.0; 25];
            ws.jacobian(regime, &s, &mut jac).unwrap();
            let mut ws2 = ws.clone();
            let fd = fd_jacobian(
                |x, out| ws2.rhs(regime, x, out),
                &s,
                5,
                relative_step(1e-4, 1.0),
            )
            .values;
            for (a, b) in jac.iter().zip(&fd) {
                let scale = a.abs().max(b.abs()).max(1.0);
                assert!((a - b).abs() <= 1e-6 * scale, "{regime:?}: {a} vs fd {b}");
            }
        }
    }
}

#[test]
fn chain_jacobian_is_the_exact_block_matrix() {
    let p = ChainParams::default();
    let a =
        state_jacobian::<Chain>(&p, Regime::Linearized, &[0.1, 0.2, -0.3, 1.0, 2.0, 3.0]).unwrap();
    let l = Chain::laplacian();
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(a[(i, j)], 0.0);
            assert_eq!(a[(i, 3 + j)], f64::from(u8::from(i == j)));
            assert!((a[(3 + i, j)] + p.k * l[i][j] / p.m).abs() < 1e-9);
            assert!((a[(3 + i, 3 + j)] + p.c * l[i][j] / p.m).abs() < 1e-12);
        }
    }
}

#[test]
fn residual_jacobian_matches_finite_differences() {
    let p = TwoRootParams::default();
    let mut ws = Workspace::<TwoRoot>::new(p).unwrap();
    let x = [0.4, 0.7, 1.1];
    let (mut r, mut jac) = ([0.0; 3], [0.0; 9]);
    ws.residual_jacobian(Regime::Linearized, &x, &mut r, &mut jac)
        .unwrap();
    let mut r2 = [0.0; 3];
    ws.residual(Regime::Linearized, &x, &mut r2).unwrap();
    assert_eq!(r, r2);
    let mut ws2 = ws.clone();
    let fd = fd_jacobian(
        |x, out| ws2.residual(Regime::Linearized, x, out).unwrap(),
        &x,
        3,
        relative_step(1e-4, 1.0),
    )
    .values;
    for (a, b) in jac.iter().zip(&fd) {
        assert!((a - b).abs() <= 1e-6 * a.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn bad_mass_and_lengths_are_errors() {
    let p = ChainParams {
        m: 0.0,
        ..ChainParams::default()
    };
    match Workspace::<Chain>::new(p) {
        Err(EvalError::BadMass { dof: "q0", value }) => assert_eq!(value, 0.0),
        other => panic!("{other:?}"),
    }
    let mut ws = Workspace::<Chain>::new(ChainParams::default()).unwrap();
    let mut jac = vec![0.0; 36];
    assert!(matches!(
        ws.jacobian(Regime::Linearized, &[0.0; 5], &mut jac),
        Err(EvalError::Length {
            got: 5,
            expected: 6,
            ..
        })
    ));
    let mut d = [0.0; 6];
    assert!(rhs::<Chain>(
        &ChainParams::default(),
        Regime::Nonlinear,
        &[0.0; 4],
        &mut d
    )
    .is_err());
}

#[test]
fn everything_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Workspace<TwoRoot>>();
    check::<squeal_runtime::equilibrium::EquilibriumSolver<TwoRoot>>();
    check::<squeal_runtime::equilibrium::OperatingPoint>();
    check::<squeal_runtime::eigen::EigenWorkspace>();
    check::<squeal_runtime::integrate::Rk4Buffers>();
    check::<squeal_runtime::equilibrium::EquilibriumError>();
    check::<squeal_runtime::integrate::IntegrateError>();
}
