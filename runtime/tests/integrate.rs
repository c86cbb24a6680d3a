//! Time integration: RK4 order, DOPRI agreement, growth rate vs eigenvalue, errors.

use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, IntegrateError, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};
use squeal_testkit::models::{Duffing, DuffingParams, Lag, LagParams, TwoRoot, TwoRootParams};
use std::ops::ControlFlow;

fn duffing_rk4(dt: f64, t: f64) -> Vec<f64> {
    let p = DuffingParams::default();
    let mut ws = Workspace::<Duffing>::new(p.clone()).unwrap();
    let mut s = vec![0.0; 3];
    Duffing::initial_state(&p, &mut s);
    let opts = Rk4Options {
        dt,
        duration: t,
        every: 1_000_000,
        regime: Regime::Nonlinear,
    };
    let sum = rk4(
        &mut ws,
        &mut s,
        0.0,
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!(!sum.stopped);
    assert!((sum.t - t).abs() < 1e-12);
    s
}

fn duffing_reference(t: f64) -> Vec<f64> {
    let p = DuffingParams::default();
    let mut ws = Workspace::<Duffing>::new(p.clone()).unwrap();
    let mut s = vec![0.0; 3];
    Duffing::initial_state(&p, &mut s);
    let opts = DopriOptions {
        rtol: 1e-12,
        atol: 1e-13,
        ..DopriOptions::new(t)
    };
    let sum = dopri5(
        &mut ws,
        &mut s,
        0.0,
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!((sum.t - t).abs() < 1e-12);
    s
}

#[test]
fn rk4_is_fourth_order_and_agrees_with_dopri() {
    let t = 4.0;
    let reference = duffing_reference(t);
    assert!(
        (reference[2] - t).abs() < 1e-10,
        "phase state integrates time exactly"
    );
    let err = |dt: f64| {
        let s = duffing_rk4(dt, t);
        (s[0] - reference[0]).abs().max((s[1] - reference[1]).abs())
    };
    let (e1, e2, e3) = (err(0.02), err(0.01), err(0.005));
    let (r1, r2) = (e1 / e2, e2 / e3);
    eprintln!("RK4 errors {e1:e} {e2:e} {e3:e}, ratios {r1:.2} {r2:.2}");
    assert!(
        (13.0..19.5).contains(&r1) && (13.0..19.5).contains(&r2),
        "ratios {r1} {r2}"
    );
    assert!(e3 < 1e-5);
    // DOPRI at a looser tolerance agrees with the tight reference accordingly.
    let p = DuffingParams::default();
    let mut ws = Workspace::<Duffing>::new(p.clone()).unwrap();
    let mut s = vec![0.0; 3];
    Duffing::initial_state(&p, &mut s);
    let opts = DopriOptions {
        rtol: 1e-7,
        atol: 1e-9,
        ..DopriOptions::new(t)
    };
    let sum = dopri5(
        &mut ws,
        &mut s,
        0.0,
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!(
        (s[0] - reference[0]).abs() < 1e-5,
        "{} vs {}",
        s[0],
        reference[0]
    );
    assert!(sum.steps > 10);
}

#[test]
fn growth_of_a_perturbation_matches_the_unstable_eigenvalue() {
    // Negative damping: λ = −c/2m ± iω, growth σ = 5 1/s.
    let p = LagParams {
        c: -2.0,
        ..LagParams::default()
    };
    let mut ws = Workspace::<Lag>::new(p.clone()).unwrap();
    let a = squeal_runtime::linearize::state_matrix(&mut ws, &[0.0; 3]).unwrap();
    let mode = squeal_runtime::eigen::eigenvalues(&a, 3)
        .unwrap()
        .into_iter()
        .max_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)))
        .unwrap();
    let (sigma, omega) = (mode.re, mode.im);
    assert!(sigma > 1.0);
    // Perturb and integrate several periods; fit ln of the energy-like amplitude.
    let mut s = vec![1e-6, 0.0, 0.0];
    let dt = 2.0 * std::f64::consts::PI / omega / 400.0;
    let t_end = 1.0;
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let opts = Rk4Options {
        dt,
        duration: t_end,
        every: 1,
        regime: Regime::Nonlinear,
    };
    rk4(&mut ws, &mut s, 0.0, &opts, |t, st| {
        // amplitude of the oscillator: sqrt(q² + (q̇/ω)²) (exact for the undamped part)
        samples.push((t, (st[0] * st[0] + (st[1] / omega).powi(2)).sqrt()));
        ControlFlow::Continue(())
    })
    .unwrap();
    // Least squares slope of ln A over the second half (the lag transient has decayed).
    let tail: Vec<(f64, f64)> = samples
        .iter()
        .filter(|(t, _)| *t > 0.5)
        .map(|&(t, a)| (t, a.ln()))
        .collect();
    let n = tail.len() as f64;
    let (mt, ma_) = (
        tail.iter().map(|x| x.0).sum::<f64>() / n,
        tail.iter().map(|x| x.1).sum::<f64>() / n,
    );
    let slope = tail.iter().map(|(t, a)| (t - mt) * (a - ma_)).sum::<f64>()
        / tail.iter().map(|(t, _)| (t - mt).powi(2)).sum::<f64>();
    eprintln!("fitted growth {slope}, eigenvalue {sigma}");
    assert!(
        (slope - sigma).abs() < 0.02 * sigma,
        "growth {slope} vs σ {sigma}"
    );
    // A stable point decays.
    let p = LagParams::default();
    ws.set_params(p).unwrap();
    let mut s = vec![1e-3, 0.0, 0.0];
    rk4(
        &mut ws,
        &mut s,
        0.0,
        &Rk4Options {
            dt,
            duration: 2.0,
            every: 1000,
            regime: Regime::Nonlinear,
        },
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    assert!(s[0].abs() < 1e-3 * (-1.0f64).exp(), "decayed: {}", s[0]);
}

#[test]
fn observer_stride_stop_and_last_step() {
    let p = DuffingParams::default();
    let mut ws = Workspace::<Duffing>::new(p).unwrap();
    let mut s = vec![1.0, 0.0, 0.0];
    let mut times = Vec::new();
    let opts = Rk4Options {
        dt: 0.1,
        duration: 1.05,
        every: 3,
        regime: Regime::Nonlinear,
    };
    let sum = rk4(&mut ws, &mut s, 2.0, &opts, |t, _| {
        times.push(t);
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(sum.steps, 11, "10 full steps + a shortened one");
    assert!((s[2] - 1.05).abs() < 1e-12, "phase = elapsed time");
    let expect = [2.0, 2.3, 2.6, 2.9, 3.05];
    assert_eq!(times.len(), expect.len(), "{times:?}");
    for (a, b) in times.iter().zip(expect) {
        assert!((a - b).abs() < 1e-12);
    }
    // Observer stop.
    let mut count = 0;
    let sum = rk4(
        &mut ws,
        &mut s,
        0.0,
        &Rk4Options {
            every: 1,
            ..opts.clone()
        },
        |_, _| {
            count += 1;
            if count == 4 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap();
    assert!(sum.stopped);
    assert_eq!(sum.steps, 3);
}

#[test]
fn invalid_settings_and_blow_up_are_errors() {
    let mut ws = Workspace::<Duffing>::new(DuffingParams::default()).unwrap();
    let mut s = vec![1.0, 0.0, 0.0];
    let cont = |_: f64, _: &[f64]| ControlFlow::Continue(());
    for (dt, dur) in [
        (0.0, 1.0),
        (-0.1, 1.0),
        (f64::NAN, 1.0),
        (0.1, 0.0),
        (0.1, f64::INFINITY),
    ] {
        let e = rk4(
            &mut ws,
            &mut s,
            0.0,
            &Rk4Options {
                dt,
                duration: dur,
                every: 1,
                regime: Regime::Nonlinear,
            },
            cont,
        )
        .unwrap_err();
        assert!(matches!(e, IntegrateError::Setting { .. }), "{e:?}");
    }
    let e = rk4(
        &mut ws,
        &mut [1.0, 0.0],
        0.0,
        &Rk4Options {
            dt: 0.1,
            duration: 1.0,
            every: 1,
            regime: Regime::Nonlinear,
        },
        cont,
    )
    .unwrap_err();
    assert!(matches!(e, IntegrateError::Length { .. }));
    assert!(matches!(
        dopri5(
            &mut ws,
            &mut s,
            0.0,
            &DopriOptions {
                rtol: -1.0,
                ..DopriOptions::new(1.0)
            },
            cont
        ),
        Err(IntegrateError::Setting { name: "rtol", .. })
    ));
    // Hardening cubic with a huge step blows up: error names the time and a DOF.
    let mut s = vec![10.0, 0.0, 0.0];
    let e = rk4(
        &mut ws,
        &mut s,
        0.0,
        &Rk4Options {
            dt: 0.5,
            duration: 100.0,
            every: 1,
            regime: Regime::Nonlinear,
        },
        cont,
    )
    .unwrap_err();
    match &e {
        IntegrateError::NonFinite { time, dof, .. } => {
            assert!(*time > 0.0 && *time <= 100.0);
            assert!(dof == "q" || dof == "q_dot", "{dof}");
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("t = "), "{e}");
}

#[test]
fn nonlinear_coulomb_regime_in_time_history_settles_at_the_operating_point() {
    // Start near the stable (z = 0.5) operating point of the two-root model; RK4 in the
    // Nonlinear regime (tanh Coulomb) settles there.
    let p = TwoRootParams::default();
    let target = TwoRoot::exact_points(&p)[0];
    let mut ws = Workspace::<TwoRoot>::new(p).unwrap();
    let mut s = target.to_vec();
    s[0] += 0.01;
    s[4] += 0.05;
    rk4(
        &mut ws,
        &mut s,
        0.0,
        &Rk4Options {
            dt: 1e-3,
            duration: 20.0,
            every: 100,
            regime: Regime::Nonlinear,
        },
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    for (a, b) in s.iter().zip(&target) {
        assert!((a - b).abs() < 1e-3, "{s:?} vs {target:?}");
    }
}
