//! Exact parameter derivatives of the testkit's fixture models (`Workspace::param_derivative`,
//! `param_jacobian`, `residual_param_jacobian`, `state_matrix_param_derivative`): against hand
//! derivations where they are short, and against central finite differences at random
//! parameter sets and states (`squeal_testkit::derivatives`, relative error ≤ 1e-6 above the
//! floor documented there).

use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::derivatives::{check_fd, check_state_matrix_fd, check_values};
use squeal_testkit::models::{
    Chain, Chain8, Duffing, Lag, LagParams, RootSlope, RootSlopeParams, TwoRoot, TwoRootParams,
};
use squeal_testkit::random::{random_params, random_state};
use squeal_testkit::Rng;

fn check<M: Model>(seed: u64, sets: usize) -> (usize, f64) {
    let mut rng = Rng(seed);
    let (mut compared, mut worst) = (0, 0.0f64);
    for _ in 0..sets {
        let p: M::Params = random_params(&mut rng);
        let s = random_state::<M>(&p, &mut rng);
        check_values::<M>(&p, &s, &mut rng);
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let (c, w) = check_fd::<M>(&p, &s, regime);
            compared += c;
            worst = worst.max(w);
            let (c, w) = check_state_matrix_fd::<M>(&p, &s, regime, &mut rng);
            compared += c;
            worst = worst.max(w);
        }
    }
    (compared, worst)
}

#[test]
fn fixture_parameter_derivatives_equal_finite_differences() {
    for (name, (compared, worst)) in [
        ("chain", check::<Chain>(1, 20)),
        ("two_root", check::<TwoRoot>(2, 20)),
        ("lag", check::<Lag>(3, 20)),
        ("duffing", check::<Duffing>(4, 20)),
        ("chain8", check::<Chain8>(5, 10)),
    ] {
        assert!(compared >= 100, "{name}: only {compared} entries compared");
        assert!(worst <= 1e-6, "{name}: {worst:e}");
    }
}

/// Lag: `m q̈ = −k q − c q̇`, `τ ż = q − z`. At a state (q, v, z): ∂q̈/∂m = −q̈/m (the mass
/// correction), ∂q̈/∂k = −q/m, ∂q̈/∂c = −v/m, ∂ż/∂τ = −(q − z)/τ².
#[test]
fn lag_derivatives_are_the_hand_derivation() {
    let p = LagParams::default();
    let names: Vec<&str> = LagParams::info().iter().map(|i| i.name).collect();
    let k = |n: &str| names.iter().position(|x| *x == n).unwrap();
    let s = [0.01, 0.3, 0.004];
    let mut ws = Workspace::<Lag>::new(p.clone()).unwrap();
    let mut out = [0.0; 3];
    let qdd = (-p.k * s[0] - p.c * s[1]) / p.m;
    let cases = [
        ("m", [0.0, -qdd / p.m, 0.0]),
        ("k", [0.0, -s[0] / p.m, 0.0]),
        ("c", [0.0, -s[1] / p.m, 0.0]),
        ("tau", [0.0, 0.0, -(s[0] - s[2]) / (p.tau * p.tau)]),
    ];
    for (name, want) in cases {
        ws.param_derivative(Regime::Linearized, &s, k(name), &mut out);
        for (a, b) in out.iter().zip(want) {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1e-12),
                "{name}: {out:?} vs {want:?}"
            );
        }
    }
}

/// TwoRoot's operating point `q0* = P/k0`, `z* = 1 ± √(1 − kap q0*)`, `q1* = g q0* z*/k1`: the
/// implicit-function derivative `−(∂r/∂x)⁻¹ ∂r/∂p` from `residual_param_jacobian` equals the
/// closed form's derivative in P.
#[test]
fn residual_parameter_jacobian_gives_the_closed_form_shift() {
    let p = TwoRootParams::default();
    let info = TwoRootParams::info();
    let kp = info.iter().position(|i| i.name == "P").unwrap();
    for root in TwoRoot::exact_points(&p) {
        let x = [root[0], root[1], root[4]];
        let mut ws = Workspace::<TwoRoot>::new(p.clone()).unwrap();
        let (mut r, mut rx) = ([0.0; 3], [0.0; 9]);
        ws.residual_jacobian(Regime::Linearized, &x, &mut r, &mut rx)
            .unwrap();
        let mut rp = [0.0; 3];
        ws.residual_param_jacobian(Regime::Linearized, &x, &[kp], &mut rp);
        let m = nalgebra::Matrix3::from_row_slice(&rx);
        let dx = -(m
            .lu()
            .solve(&nalgebra::Vector3::from_row_slice(&rp))
            .unwrap());
        // closed form: dq0/dP = 1/k0; z = 1 ± √(1 − kap q0) → dz/dP = ∓ kap/(2√(·) k0)
        let q0 = p.P / p.k0;
        let sq = (1.0 - p.kap * q0).sqrt();
        let sign = if root[4] > 1.0 { 1.0 } else { -1.0 };
        let dq0 = 1.0 / p.k0;
        let dz = -sign * p.kap * dq0 / (2.0 * sq);
        let dq1 = p.g * (dq0 * root[4] + q0 * dz) / p.k1;
        for (a, b) in dx.iter().zip([dq0, dq1, dz]) {
            assert!(
                (a - b).abs() <= 1e-10 * b.abs(),
                "{dx:?} vs {:?}",
                [dq0, dq1, dz]
            );
        }
    }
}

/// RootSlope at `U = 0`: `√U` has an infinite slope, and `0 · ∞ = NaN` in a shared dual pass
/// would reach every parameter of the pass. The other parameters' columns are their hand
/// derivatives, `U`'s is not finite, in all three entry points.
#[test]
fn an_infinite_slope_stays_in_its_own_column() {
    let p = RootSlopeParams::default();
    assert_eq!(p.U, 0.0);
    let info = RootSlopeParams::info();
    let ks = RootSlopeParams::differentiable();
    let name = |c: usize| info[ks[c]].name;
    let (q, v) = (0.01, 0.3);
    let s = [q, v];
    let qdd = (-p.k * q - p.c * v + p.f) / p.m;
    let hand = |n: &str| match n {
        "m" => -qdd / p.m,
        "k" => -q / p.m,
        "c" => -v / p.m,
        "c_u" => 0.0,
        "f" => 1.0 / p.m,
        other => panic!("{other}"),
    };
    let mut ws = Workspace::<RootSlope>::new(p.clone()).unwrap();
    let nc = ks.len();
    let mut out = vec![0.0; 2 * nc];
    ws.param_jacobian(Regime::Linearized, &s, &ks, &mut out);
    for c in 0..nc {
        let d = out[nc + c];
        if name(c) == "U" {
            assert!(!d.is_finite(), "∂q̈/∂U = {d}");
        } else {
            assert!(
                (d - hand(name(c))).abs() <= 1e-12 * hand(name(c)).abs().max(1.0),
                "{}: {d}",
                name(c)
            );
        }
    }
    // the residual at x = [q]: F = −k q + f (q̇ = 0), ∂F/∂U = −c_u q̇ / (2√U) = 0 · ∞
    let mut rp = vec![0.0; nc];
    ws.residual_param_jacobian(Regime::Linearized, &[q], &ks, &mut rp);
    for (c, &d) in rp.iter().enumerate() {
        let want = match name(c) {
            "k" => -q,
            "f" => 1.0,
            "U" => {
                assert!(!d.is_finite(), "∂F/∂U = {d}");
                continue;
            }
            _ => 0.0,
        };
        assert_eq!(d, want, "{}", name(c));
    }
    // d/dp (A u) at fixed state along u = (0, 1): the q̈ row is −c_eq/m, ∂/∂c = −1/m,
    // ∂/∂m = c_eq/m², ∂/∂c_u = −√U/m = 0, ∂/∂U = −c_u/(2√U m) (infinite)
    let u = [0.0, 1.0];
    let ds = vec![0.0; nc * 2];
    let mut dav = vec![0.0; nc * 2];
    ws.state_matrix_param_derivative(Regime::Linearized, &s, &u, &ks, &ds, &mut dav);
    for c in 0..nc {
        let d = dav[c * 2 + 1];
        let want = match name(c) {
            "c" => -1.0 / p.m,
            "m" => p.c / (p.m * p.m),
            "U" => {
                assert!(!d.is_finite(), "∂(A u)/∂U = {d}");
                continue;
            }
            _ => 0.0,
        };
        assert!(
            (d - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{}: {d} vs {want}",
            name(c)
        );
    }
}
