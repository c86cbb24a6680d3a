//! The whole chain on a 17-state model of the single-wheel size: operating point → state
//! matrix → modes, cross-checked against finite differences and nalgebra.

use nalgebra::DMatrix;
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::integrate::{rk4, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix;
use squeal_runtime::{Model, Regime};
use squeal_testkit::fd::{jacobian as fd_jacobian, relative_step};
use squeal_testkit::models::{Chain8, Chain8Params};
use squeal_testkit::Rng;
use std::ops::ControlFlow;

#[test]
fn stiffness_and_damping_matrices_match_the_force_code() {
    // With the nonlinear terms switched off, F = −K q − C q̇ exactly.
    let p = Chain8Params {
        k3: 0.0,
        f0: 0.0,
        mu_n: 0.0,
        c_eq: 0.0,
        g: 0.0,
        ..Chain8Params::default()
    };
    let (mut k, mut c) = (vec![0.0; 64], vec![0.0; 64]);
    Chain8::stiffness_matrix(&p, &mut k);
    Chain8::damping_matrix(&p, &mut c);
    let mut rng = Rng(3);
    let s: Vec<f64> = (0..17).map(|_| rng.range(-1e-3, 1e-3)).collect();
    let mut ws = Workspace::<Chain8>::new(p).unwrap();
    let (f, _) = ws.forces(Regime::Linearized, &s);
    for i in 0..8 {
        let expect: f64 = -(0..8)
            .map(|j| k[i * 8 + j] * s[j] + c[i * 8 + j] * s[8 + j])
            .sum::<f64>();
        assert!(
            (f[i] - expect).abs() <= 1e-9 * expect.abs().max(1.0),
            "row {i}: {} vs {expect}",
            f[i]
        );
    }
}

#[test]
fn operating_point_state_matrix_and_modes() {
    let p = Chain8Params::default();
    let mut solver = EquilibriumSolver::<Chain8>::from_params(p.clone()).unwrap();
    let op = solver.solve_nominal(&NewtonOptions::default()).unwrap();
    assert!(op.residual_rel <= 1e-10 && op.compressive);
    let mut ws = Workspace::<Chain8>::new(p).unwrap();
    let a = state_matrix(&mut ws, &op.state).unwrap();
    let mut ws2 = ws.clone();
    let fd = fd_jacobian(
        |x, out| ws2.rhs(Regime::Linearized, x, out),
        &op.state,
        17,
        relative_step(1e-4, 1.0),
    )
    .values;
    let amax = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a.iter().zip(&fd) {
        assert!((x - y).abs() <= 1e-6 * amax, "{x} vs {y}");
    }
    let vals = squeal_runtime::eigen::eigenvalues(&a, 17).unwrap();
    // Nine modes: eight oscillatory pairs and the real state (pairs counted once).
    let n_modes = vals.iter().filter(|z| z.im >= 0.0).count();
    assert!((9..=17).contains(&n_modes), "{n_modes}");
    let rho = vals.iter().map(|z| z.norm()).fold(0.0, f64::max);
    // nalgebra on the balanced matrix agrees on the largest real part.
    let mut b = a.clone();
    let mut d = vec![0.0; 17];
    squeal_runtime::balance::balance(&mut b, 17, &mut d);
    let sch = DMatrix::from_row_slice(17, 17, &b)
        .try_schur(f64::EPSILON, 100_000)
        .unwrap();
    let re_max = sch
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let ours = vals.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    assert!((ours - re_max).abs() <= 1e-9 * rho, "{ours} vs {re_max}");
    // Every eigenvector by inverse iteration has a small relative residual.
    for z in vals.iter().filter(|z| z.im >= 0.0) {
        let (v, residual) =
            squeal_runtime::eigen::eigenvector(&a, 17, *z, squeal_runtime::eigen::VECTOR_TOL)
                .unwrap();
        assert!(residual <= 1e-8, "{z}: {residual:e}");
        assert_eq!(v.len(), 17);
    }
}

#[test]
fn rk4_from_the_operating_point_stays_there() {
    // At the operating point with rates zero the Coulomb tanh term vanishes, so the Nonlinear
    // right-hand side is zero too: the state must not drift.
    let p = Chain8Params::default();
    let mut solver = EquilibriumSolver::<Chain8>::from_params(p.clone()).unwrap();
    let op = solver.solve_nominal(&NewtonOptions::default()).unwrap();
    let mut ws = Workspace::<Chain8>::new(p).unwrap();
    let mut s = op.state.clone();
    let opts = Rk4Options {
        dt: 1e-5,
        duration: 0.05,
        every: 100,
        regime: Regime::Nonlinear,
    };
    rk4(
        &mut ws,
        &mut s,
        0.0,
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    for (x, y) in s.iter().zip(&op.state) {
        assert!((x - y).abs() <= 1e-9 * y.abs().max(1e-3), "{x} vs {y}");
    }
}
