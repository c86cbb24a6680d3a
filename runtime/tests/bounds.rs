//! No hangs: every iterative solver of the runtime has an explicit bound, and when it is reached
//! the error says what the solver tried. Each test drives one solver to its bound.
//!
//! The signal routines (`squeal_runtime::signal`) have no such bound to reach: none iterates to
//! convergence (each is a fixed number of passes over its input, the FFT O(n log n)).

use squeal_runtime::balance::{balance, balance_bounded, MAX_SWEEPS};
use squeal_runtime::eigen::{EigenError, EigenWorkspace, MAX_ITER_PER_EIGENVALUE};
use squeal_runtime::equilibrium::{EquilibriumError, EquilibriumSolver, NewtonOptions};
use squeal_runtime::integrate::{
    dopri5, rk4, DopriOptions, IntegrateError, Rk4Options, MAX_FIXED_STEPS,
};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};
use squeal_testkit::models::{Duffing, DuffingParams, TwoRoot, TwoRootParams};
use squeal_testkit::Rng;
use std::ops::ControlFlow;

fn cont(_: f64, _: &[f64]) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

fn random_matrix(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n * n).map(|_| rng.range(-1.0, 1.0)).collect()
}

/// Francis QR: with a bound of k iterations without a deflation (and the fallback off), a matrix
/// that needs more stops with NoConvergence naming what it found, the iterations and the bound.
/// The fallback's own bound: runtime/tests/eigen.rs `fallback_takes_over_where_francis_qr_stops`.
#[test]
fn francis_qr_stops_at_its_iteration_bound() {
    let mut rng = Rng(11);
    let n = 12;
    let a = random_matrix(&mut rng, n);
    let mut ws = EigenWorkspace::new(n);
    assert_eq!(ws.max_iterations(), MAX_ITER_PER_EIGENVALUE);
    ws.eigenvalues(&a, n)
        .expect("converges within the default bound");
    let needed = ws.iterations();
    assert!(needed > n / 2, "{needed} iterations");
    let mut ws = EigenWorkspace::new(n)
        .with_max_iterations(1)
        .with_fallback(false);
    let e = ws.eigenvalues(&a, n).unwrap_err();
    match e {
        EigenError::NoConvergence {
            n: en,
            found,
            iterations,
            limit,
            fallback,
            ..
        } => {
            assert_eq!((en, limit, fallback), (n, 1, None));
            assert!(found < n && iterations < needed, "{e:?}");
        }
        ref other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.starts_with("Francis QR did not converge: ")
            && msg.contains(" of 12 eigenvalues found in ")
            && msg.contains("did not deflate within 1 iterations"),
        "{msg}"
    );
    // A bound of 0 stops at the first block that needs an iteration; the fallback, whose bound
    // would be 0 too, does not run.
    let e = EigenWorkspace::new(n)
        .with_max_iterations(0)
        .eigenvalues(&a, n)
        .unwrap_err();
    assert!(
        matches!(
            e,
            EigenError::NoConvergence {
                iterations: 0,
                limit: 0,
                fallback: None,
                ..
            }
        ),
        "{e:?}"
    );
}

/// Balancing: at its sweep bound it stops, reports that it did not converge, and the matrix is
/// still an exact similarity of the input (powers of 2), so nothing downstream is wrong.
#[test]
fn balancing_stops_at_its_sweep_bound() {
    // A = D0 B D0⁻¹ with D0 spanning 1e-9 … 1e9.
    let n = 5;
    let mut rng = Rng(5);
    let b = random_matrix(&mut rng, n);
    let d0 = [1.0, 1e9, 1e-9, 3e5, 1e-4];
    let a: Vec<f64> = (0..n * n).map(|k| d0[k / n] * b[k] / d0[k % n]).collect();
    let mut full = a.clone();
    let mut d_full = vec![0.0; n];
    let sweeps = balance(&mut full, n, &mut d_full);
    assert!((2..MAX_SWEEPS).contains(&sweeps), "{sweeps} sweeps");
    let mut one = a.clone();
    let mut d = vec![0.0; n];
    let r = balance_bounded(&mut one, n, &mut d, 1);
    assert_eq!((r.sweeps, r.converged), (1, false));
    for i in 0..n {
        assert_eq!(d[i].log2().fract(), 0.0, "power of two");
        for j in 0..n {
            assert_eq!(
                one[i * n + j],
                a[i * n + j] / d[i] * d[j],
                "exact similarity"
            );
        }
    }
    let r = balance_bounded(&mut a.clone(), n, &mut d, MAX_SWEEPS);
    assert_eq!((r.sweeps, r.converged), (sweeps, true));
    assert_eq!(d, d_full);
}

/// Newton (operating points): at `max_iter` the error names the starts, the iterations, the
/// residuals and the tolerance.
#[test]
fn newton_stops_at_its_iteration_bound() {
    let p = TwoRootParams::default();
    let mut s = EquilibriumSolver::<TwoRoot>::from_params(p).unwrap();
    let far = [3.0, -2.0, 0.0, 0.0, 40.0];
    let opts = NewtonOptions {
        max_iter: 1,
        ..NewtonOptions::default()
    };
    let e = s.solve_from(&far, &opts).unwrap_err();
    assert!(
        matches!(
            &e,
            EquilibriumError::NoConvergence {
                starts: 1,
                iterations: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with("no operating point found: 1 start(s) tried, 1 Newton iterations in total, last relative residual ")
            && msg.contains("tolerance 1e-10")
            && msg.ends_with("start 0: 1 iterations without reaching the tolerance"),
        "{msg}"
    );
    // The same start converges with the default bound.
    s.solve_from(&far, &NewtonOptions::default()).unwrap();
}

/// RK4: a step count above MAX_FIXED_STEPS is refused before the first step.
#[test]
fn rk4_refuses_more_than_its_step_bound() {
    let p = DuffingParams::default();
    let mut ws = Workspace::<Duffing>::new(p.clone()).unwrap();
    let mut s = vec![0.0; Duffing::N_STATE];
    Duffing::initial_state(&p, &mut s);
    let s0 = s.clone();
    let opts = Rk4Options {
        dt: 1.0 / MAX_FIXED_STEPS / 4.0,
        duration: 1.0,
        every: 1,
        regime: Regime::Nonlinear,
    };
    let mut calls = 0;
    let e = rk4(&mut ws, &mut s, 0.0, &opts, |_, _| {
        calls += 1;
        ControlFlow::Continue(())
    })
    .unwrap_err();
    assert_eq!(calls, 0, "refused before the first step");
    assert_eq!(s, s0);
    assert!(
        matches!(e, IntegrateError::Setting { name: "dt", .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("MAX_FIXED_STEPS = 1e15"), "{e}");
}

fn duffing() -> (Workspace<Duffing>, Vec<f64>) {
    let p = DuffingParams::default();
    let ws = Workspace::<Duffing>::new(p.clone()).unwrap();
    let mut s = vec![0.0; Duffing::N_STATE];
    Duffing::initial_state(&p, &mut s);
    (ws, s)
}

/// Dormand–Prince: the step budget (accepted + rejected steps) ends the run with the counts,
/// the time reached and the tolerances.
#[test]
fn dopri_stops_at_its_step_budget() {
    let (mut ws, mut s) = duffing();
    let opts = DopriOptions {
        max_steps: 25,
        rtol: 1e-12,
        atol: 1e-14,
        ..DopriOptions::new(5.0)
    };
    let e = dopri5(&mut ws, &mut s, 0.0, &opts, cont).unwrap_err();
    match e {
        IntegrateError::TooManySteps {
            steps,
            rejected,
            max_steps,
            time,
            t_end,
            ..
        } => {
            assert_eq!((steps + rejected, max_steps), (25, 25));
            assert!(time > 0.0 && time < t_end && t_end == 5.0, "{e:?}");
        }
        ref other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.starts_with("adaptive integration used its budget of 25 steps (")
            && msg.contains("rtol 1e-12, atol 1e-14"),
        "{msg}"
    );
}

/// Dormand–Prince step rejection: when the error test keeps rejecting, the step shrinks until
/// it falls below `h_min`, and the error names the step, the counts and the tolerances.
#[test]
fn dopri_step_rejection_stops_at_the_minimum_step() {
    let (mut ws, mut s) = duffing();
    let opts = DopriOptions {
        rtol: 1e-13,
        atol: 1e-15,
        h0: Some(0.5),
        h_min: 0.05,
        ..DopriOptions::new(5.0)
    };
    let e = dopri5(&mut ws, &mut s, 0.0, &opts, cont).unwrap_err();
    match e {
        IntegrateError::StepTooSmall {
            h, h_min, rejected, ..
        } => {
            assert!(h < h_min && h_min == 0.05 && rejected >= 1, "{e:?}");
        }
        ref other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .contains("rejected steps (rtol 1e-13, atol 1e-15)"),
        "{e}"
    );
}

/// Dormand–Prince with `h_min = 0` far from t = 0: a step below the resolution of `t` does not
/// advance time. Such steps used to be accepted without progress (the observer saw the same
/// time again, and a run whose steps stayed that small spun until the step budget, 10⁷ by
/// default); now the run stops at once and names the resolution of `t` as the minimum.
#[test]
fn dopri_stops_when_a_step_no_longer_advances_time() {
    let (mut ws, mut s) = duffing();
    let t0 = 1e6; // ulp(t0) ≈ 1.2e-10 s
    let opts = DopriOptions {
        h0: Some(1e-12),
        h_min: 0.0,
        ..DopriOptions::new(1.0)
    };
    let mut seen = Vec::new();
    let e = dopri5(&mut ws, &mut s, t0, &opts, |t, _| {
        seen.push(t);
        ControlFlow::Continue(())
    })
    .unwrap_err();
    assert_eq!(seen, [t0], "no step without progress reached the observer");
    match e {
        IntegrateError::StepTooSmall {
            time,
            h,
            h_min,
            steps,
            ..
        } => {
            assert_eq!((time, steps, h), (t0, 0, 1e-12));
            assert!(h_min > h && t0 + h_min > t0, "{e:?}");
        }
        ref other => panic!("{other:?}"),
    }
}
