//! The exact derivatives of the discrete RK4 flow map (dual numbers through the step, the
//! parameter's lane fed by `Workspace::param_derivative`) against finite differences of the f64
//! RK4 map, and its values against `integrate`'s RK4 step.

use squeal_runtime::flow_derivative::{FlowDerivative, FlowJacobian};
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::fd::{jacobian as fd_jacobian, relative_step};
use squeal_testkit::models::{Bautin, BautinParams, Duffing, DuffingParams};

/// `steps` f64 RK4 steps of size `h` from `s0` with the parameters `p`.
fn rk4_map<M: Model>(p: &M::Params, s0: &[f64], h: f64, steps: u64) -> Vec<f64> {
    let mut ws = Workspace::<M>::new(p.clone()).unwrap();
    let mut buf = Rk4Buffers::new(M::N_STATE);
    let mut s = s0.to_vec();
    for _ in 0..steps {
        buf.step(&mut ws, Regime::Nonlinear, &mut s, h);
    }
    s
}

/// Check `jac` against finite differences of the f64 RK4 map in the state, the step and the
/// parameter `name`.
fn check_against_fd<M: Model>(p: &M::Params, name: &str, s0: &[f64], h: f64, steps: u64) {
    let n = M::N_STATE;
    let mut flow = FlowDerivative::<M>::new(p.clone()).unwrap();
    let mut jac = FlowJacobian::default();
    // ∂f/∂p at the stage states: the compiler's exact parameter derivative
    let k = <M::Params as ParamSet>::info()
        .iter()
        .position(|i| i.name == name)
        .unwrap();
    let mut ws = Workspace::<M>::new(p.clone()).unwrap();
    let mut dfdp = |s: &[f64], out: &mut [f64]| ws.param_derivative(Regime::Nonlinear, s, k, out);
    flow.flow_jacobian(Regime::Nonlinear, s0, h, steps, Some(&mut dfdp), &mut jac)
        .unwrap();

    // the values are integrate's RK4 map, bit for bit
    assert_eq!(jac.end, rk4_map::<M>(p, s0, h, steps));

    let close = |exact: f64, fd: f64, round: f64, what: &str| {
        let tol = 1e-7 * exact.abs().max(1.0) + round;
        assert!(
            (exact - fd).abs() <= tol,
            "{what}: dual {exact:e} vs fd {fd:e} (tol {tol:e})"
        );
    };
    let fd = fd_jacobian(
        |x, out| out.copy_from_slice(&rk4_map::<M>(p, x, h, steps)),
        s0,
        n,
        relative_step(1e-4, 1e-2),
    );
    for i in 0..n {
        for j in 0..n {
            close(
                jac.d_state[i * n + j],
                fd.get(i, j),
                fd.roundoff(i, j),
                &format!("∂φ_{i}/∂s0_{j}"),
            );
        }
    }
    let fd_h = fd_jacobian(
        |x, out| out.copy_from_slice(&rk4_map::<M>(p, s0, x[0], steps)),
        &[h],
        n,
        relative_step(1e-3, 0.0),
    );
    for i in 0..n {
        close(jac.d_step[i], fd_h.get(i, 0), fd_h.roundoff(i, 0), "∂φ/∂h");
    }
    let v = p.get(name).unwrap();
    let fd_p = fd_jacobian(
        |x, out| {
            let mut q = p.clone();
            *q.get_mut(name).unwrap() = x[0];
            out.copy_from_slice(&rk4_map::<M>(&q, s0, h, steps));
        },
        &[v],
        n,
        relative_step(1e-4, 1.0),
    );
    for i in 0..n {
        close(jac.d_param[i], fd_p.get(i, 0), fd_p.roundoff(i, 0), "∂φ/∂p");
    }
    // without a parameter: the same state columns, no parameter column
    let mut plain = FlowJacobian::default();
    flow.flow_jacobian(Regime::Nonlinear, s0, h, steps, None, &mut plain)
        .unwrap();
    assert_eq!(plain.d_state, jac.d_state);
    assert_eq!(plain.d_step, jac.d_step);
    assert!(plain.d_param.is_empty());
}

#[test]
fn duffing_flow_derivatives_match_finite_differences() {
    // second-order DOF with a cubic spring and a forcing phase state; 300 steps over 3 s
    let p = DuffingParams::default();
    let s0 = [0.7, -1.1, 0.3];
    check_against_fd::<Duffing>(&p, "k3", &s0, 0.01, 300);
    check_against_fd::<Duffing>(&p, "w", &s0, 0.01, 300);
}

#[test]
fn normal_form_flow_derivatives_match_finite_differences() {
    // first-order states only, near the cycle of radius 0.2
    let p = BautinParams::default();
    let s0 = [0.21, -0.03];
    check_against_fd::<Bautin>(&p, "mu", &s0, 0.02, 200);
    check_against_fd::<Bautin>(&p, "b", &s0, 0.02, 200);
}

#[test]
fn normal_form_monodromy_has_the_closed_form_multipliers() {
    // One period of the RK4 map from a point of the exact cycle: the monodromy matrix has the
    // trivial multiplier 1 and exp(-2 μ T), to the discretization error of 2000 steps per period.
    let p = BautinParams::default();
    let c = Bautin::cycles(&p)[0];
    let steps = 2000;
    let mut flow = FlowDerivative::<Bautin>::new(p).unwrap();
    let mut jac = FlowJacobian::default();
    flow.flow_jacobian(
        Regime::Nonlinear,
        &[c.radius, 0.0],
        c.period / steps as f64,
        steps,
        None,
        &mut jac,
    )
    .unwrap();
    let m = &jac.d_state;
    let (tr, det) = (m[0] + m[3], m[0] * m[3] - m[1] * m[2]);
    let disc = (tr * tr - 4.0 * det).sqrt();
    let (big, small) = ((tr + disc) / 2.0, (tr - disc) / 2.0);
    assert!((big - 1.0).abs() < 1e-9, "trivial multiplier {big}");
    assert!(
        (small - c.multiplier).abs() < 1e-9,
        "{small} vs {}",
        c.multiplier
    );
    // φ(s0) = s0 on the exact cycle, to the discretization error
    assert!((jac.end[0] - c.radius).abs() < 1e-10 && jac.end[1].abs() < 1e-10);
}

#[test]
fn bad_settings_are_errors() {
    let p = DuffingParams::default();
    let mut flow = FlowDerivative::<Duffing>::new(p).unwrap();
    let mut jac = FlowJacobian::default();
    let s0 = [0.0; 3];
    for (h, steps) in [(0.0, 10), (f64::NAN, 10), (0.01, 0)] {
        assert!(flow
            .flow_jacobian(Regime::Nonlinear, &s0, h, steps, None, &mut jac)
            .is_err());
    }
    assert!(flow
        .flow_jacobian(Regime::Nonlinear, &[0.0; 2], 0.01, 1, None, &mut jac)
        .is_err());
    let e = flow
        .flow_jacobian(
            Regime::Nonlinear,
            &[1e200, 0.0, 0.0],
            0.01,
            10,
            None,
            &mut jac,
        )
        .unwrap_err();
    assert!(e.to_string().contains("non-finite"), "{e}");
}
