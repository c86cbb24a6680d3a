//! Operating points: Newton, multi-start + deflation, errors. (Which point is primary is the
//! analysis crate's rule: analysis/tests/operating_point.rs.)

use squeal_runtime::equilibrium::{
    first_order_starts, EquilibriumError, EquilibriumSolver, NewtonOptions, SearchOptions,
};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};
use squeal_testkit::models::{Chain, ChainParams, TwoRoot, TwoRootParams};

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= tol * y.abs().max(1.0))
}

#[test]
fn linear_chain_operating_point_is_k_inverse_f() {
    let p = ChainParams::default();
    let mut s = EquilibriumSolver::<Chain>::from_params(p.clone()).unwrap();
    let op = s.solve_nominal(&NewtonOptions::default()).unwrap();
    // K = k L, L⁻¹ e0 = (3/4, 1/2, 1/4).
    let expect = [0.75 * p.f0 / p.k, 0.5 * p.f0 / p.k, 0.25 * p.f0 / p.k];
    assert!(close(&op.state[..3], &expect, 1e-12), "{:?}", op.state);
    assert!(op.state[3..].iter().all(|v| *v == 0.0));
    assert!(op.residual_rel <= 1e-10);
    assert!(
        op.iterations <= 2,
        "linear problem: {} iterations",
        op.iterations
    );
    assert!(op.compressive && op.min_contact_compression.is_none());
    assert!(
        (op.force_scale - p.f0).abs() < 1e-9 * p.f0,
        "force scale {}",
        op.force_scale
    );
}

#[test]
fn newton_from_nominal_reaches_the_nearer_root_with_tight_residual() {
    let p = TwoRootParams::default();
    let exact = TwoRoot::exact_points(&p);
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p).unwrap();
    let op = s.solve_nominal(&NewtonOptions::default()).unwrap();
    // z0 = 1.4 is nearer the z = 1.5 root.
    assert!(close(&op.state, &exact[1], 1e-10), "{:?}", op.state);
    assert!(op.residual_rel <= 1e-10);
    assert!(op.residual_force <= 1e-10 * op.force_scale);
    assert!(!op.compressive);
    assert!((op.min_contact_compression.unwrap() - (0.5 - exact[1][1])).abs() < 1e-12);
    // The residual really vanishes.
    let mut ws = Workspace::<TwoRoot>::new(TwoRootParams::default()).unwrap();
    let mut r = [0.0; 3];
    ws.residual(
        Regime::Linearized,
        &[op.state[0], op.state[1], op.state[4]],
        &mut r,
    )
    .unwrap();
    assert!(r.iter().all(|v| v.abs() < 1e-9), "{r:?}");
}

#[test]
fn deflation_finds_the_second_root_from_a_single_start() {
    let p = TwoRootParams::default();
    let exact = TwoRoot::exact_points(&p);
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p).unwrap();
    let nominal = s.nominal_state();
    let pts = s
        .find_all(std::slice::from_ref(&nominal), &SearchOptions::default())
        .unwrap();
    assert_eq!(pts.len(), 2, "{pts:#?}");
    assert!(!pts[0].deflated && pts[1].deflated);
    for e in &exact {
        assert!(
            pts.iter().any(|q| close(&q.state, e, 1e-9)),
            "missing {e:?}"
        );
    }
    // Only the z = 0.5 point is compressive, although Newton from nominal found the other first.
    let lower = pts
        .iter()
        .find(|q| close(&q.state, &exact[0], 1e-9))
        .unwrap();
    assert!(lower.compressive);
    assert!(!pts[0].compressive);
}

#[test]
fn repeated_starts_are_left_out() {
    let s = EquilibriumSolver::<TwoRoot>::from_params(TwoRootParams::default()).unwrap();
    let nominal = s.nominal_state();
    // a range of width 0 at the nominal value: the nominal start only
    let z = nominal[nominal.len() - 1];
    let starts = first_order_starts::<TwoRoot>(&nominal, &[(z, z)], 7);
    assert_eq!(starts, vec![nominal.clone()]);
    // a range of width 0 elsewhere: one start there
    let starts = first_order_starts::<TwoRoot>(&nominal, &[(z + 1.0, z + 1.0)], 7);
    assert_eq!(starts.len(), 2);
    assert_eq!(starts[1][nominal.len() - 1], z + 1.0);
}

#[test]
fn multi_start_without_deflation_finds_both_roots() {
    let p = TwoRootParams::default();
    let exact = TwoRoot::exact_points(&p);
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p).unwrap();
    let starts = first_order_starts::<TwoRoot>(&s.nominal_state(), &[(0.0, 2.0)], 5);
    assert_eq!(starts.len(), 6);
    let opts = SearchOptions {
        deflation: false,
        ..SearchOptions::default()
    };
    let pts = s.find_all(&starts, &opts).unwrap();
    assert_eq!(pts.len(), 2);
    for e in &exact {
        assert!(pts.iter().any(|q| close(&q.state, e, 1e-9)));
    }
    // Range filter keeps only the lower root.
    let opts = SearchOptions {
        z_range: Some(vec![(0.0, 1.0)]),
        ..SearchOptions::default()
    };
    let pts = s.find_all(&starts, &opts).unwrap();
    assert_eq!(pts.len(), 1);
    assert!(close(&pts[0].state, &exact[0], 1e-9));
}

#[test]
fn warm_start_continuation_converges_fast() {
    let mut p = TwoRootParams::default();
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p.clone()).unwrap();
    let mut op = s.solve_nominal(&NewtonOptions::default()).unwrap();
    for k in 1..=10 {
        p.P = 750.0 - 20.0 * k as f64;
        s.set_params(p.clone()).unwrap();
        op = s.solve_from(&op.state, &NewtonOptions::default()).unwrap();
        assert!(op.iterations <= 5, "step {k}: {} iterations", op.iterations);
        let exact = TwoRoot::exact_points(&p);
        assert!(close(&op.state, &exact[1], 1e-9), "stays on the branch");
    }
}

#[test]
fn no_operating_point_is_an_error_saying_what_was_tried() {
    // kap P/k0 = 1.5 > 1: ż = 0 has no real root (validate() would reject it; bypass on purpose).
    let p = TwoRootParams {
        kap: 2.0,
        ..TwoRootParams::default()
    };
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p).unwrap();
    let opts = NewtonOptions {
        max_iter: 40,
        ..NewtonOptions::default()
    };
    match s.solve_nominal(&opts) {
        Err(EquilibriumError::NoConvergence {
            starts: 1,
            iterations,
            last_residual,
            ..
        }) => {
            assert!(iterations > 0);
            assert!(last_residual > 1e-10);
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
    let starts = first_order_starts::<TwoRoot>(&s.nominal_state(), &[(0.0, 2.0)], 4);
    let e = s
        .find_all(
            &starts,
            &SearchOptions {
                newton: opts,
                ..SearchOptions::default()
            },
        )
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("5 start(s) tried") && msg.contains("relative residual"),
        "{msg}"
    );
}

#[test]
fn bad_guesses_and_options_are_errors() {
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(TwoRootParams::default()).unwrap();
    let e = s
        .solve_from(&[0.0, f64::NAN, 0.0, 0.0, 1.0], &NewtonOptions::default())
        .unwrap_err();
    assert!(matches!(e, EquilibriumError::NonFinite { .. }), "{e:?}");
    assert!(e.to_string().contains("q1"), "{e}");
    assert!(matches!(
        s.solve_from(&[0.0; 3], &NewtonOptions::default()),
        Err(EquilibriumError::Eval(_))
    ));
    let bad = NewtonOptions {
        tol: 0.0,
        ..NewtonOptions::default()
    };
    assert!(matches!(
        s.solve_nominal(&bad),
        Err(EquilibriumError::Options(_))
    ));
    assert!(matches!(
        s.find_all(&[], &SearchOptions::default()),
        Err(EquilibriumError::Options(_))
    ));
}

#[test]
fn state_matrix_reuses_newtons_jacobian_and_equals_the_full_one() {
    let n = TwoRoot::N_STATE;
    let mut p = TwoRootParams::default();
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p.clone()).unwrap();
    let op = s.solve_nominal(&NewtonOptions::default()).unwrap();
    let full = |p: &TwoRootParams, state: &[f64]| {
        let mut ws = Workspace::<TwoRoot>::new(p.clone()).unwrap();
        let mut a = vec![0.0; n * n];
        ws.jacobian(Regime::Linearized, state, &mut a).unwrap();
        a
    };
    // Right after convergence: Newton's Jacobian is reused, the matrix is the same bit for bit.
    let mut a = vec![f64::NAN; n * n];
    s.state_matrix(Regime::Linearized, &op.state, &mut a)
        .unwrap();
    assert_eq!(a, full(&p, &op.state));
    // Another state, and the same state after a parameter change: recomputed, not stale.
    let mut other = op.state.clone();
    other[0] += 0.01;
    s.state_matrix(Regime::Linearized, &other, &mut a).unwrap();
    assert_eq!(a, full(&p, &other));
    p.k0 *= 2.0;
    s.set_params(p.clone()).unwrap();
    s.state_matrix(Regime::Linearized, &op.state, &mut a)
        .unwrap();
    assert_eq!(a, full(&p, &op.state));
    assert_ne!(a, full(&TwoRootParams::default(), &op.state));
}
