//! Consistency tests of the nonlinear time integration (`squeal simulate`) on the
//! single-wheel model with its default parameters (paper Sec. IV.C).
//!
//! **Why Coulomb friction is switched off in the linear-growth tests.** The eigenvalues of the
//! paper's Sec. IV.B linearization replace every Coulomb term `μ|F| sgn(v)` by an equivalent
//! viscous damper `C_eq v`, and the default parameter file sets `C_eq_xs = C_eq_theta =
//! C_eq_xr = 0`. In time integration the same term is `μ|F| tanh(v/eps)`, whose slope at v = 0 is
//! `μ|F|/eps` — with `v_eps = 0.01 in/s` a damper of ≈ 1.5·10⁴ lb·s/in on x_s, some 2000 times
//! C_xs. At small amplitude the regularized equations are therefore a different, heavily damped
//! linear system, and a small perturbation does not grow at the C_eq = 0 eigenvalue's rate (the
//! `coulomb_friction_*` test documents what it does instead). With `mu_s = mu_ph = mu_r = 0` the
//! Coulomb terms vanish identically; the only remaining regularized sign is the sliding
//! direction `tanh((Ω_w − θ̇_s)/w_eps)`, with Ω_w ≈ 43 rad/s and w_eps = 0.001 rad/s saturated
//! at exactly 1.0 in f64 (argument > 4·10⁴ ≫ 19), as the Sec. IV.B linearization assumes (+1).
//! The linearized and the time-integrated equations then agree to first order at the operating
//! point, and the growth rate and frequency must match the eigenvalue.

use std::ops::ControlFlow;

use squeal_analysis::simulate::{
    linearize, mode_perturbation, primary_operating_point, simulate, Method, NullSink, SimRequest,
    Simulation, Start,
};
use squeal_analysis::Silent;
use squeal_models::SingleWheel;
use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};

type P = <SingleWheel as Model>::Params;

fn params(sets: &[(&str, f64)]) -> P {
    let mut p = P::default();
    for (k, v) in sets {
        *p.get_mut(k).unwrap_or_else(|| panic!("parameter {k}")) = *v;
    }
    p.validate().unwrap();
    p
}

fn no_coulomb(extra: &[(&str, f64)]) -> P {
    let mut s = vec![("mu_s", 0.0), ("mu_ph", 0.0), ("mu_r", 0.0)];
    s.extend_from_slice(extra);
    params(&s)
}

fn run(p: &P, req: &SimRequest) -> Simulation {
    simulate::<SingleWheel>(p, req, &mut NullSink, &Silent, false).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn small_perturbation_grows_at_the_most_unstable_eigenvalue() {
    let p = no_coulomb(&[]);
    let mut req = SimRequest::new(0.4, 1e-5);
    req.start = Start::ModeAmplitude(1e-8);
    // The other modes are hardly excited by a mode-shape start; skip 0.1 s (≥ 5 decay times
    // of the least damped other mode) anyway.
    req.fit_window = Some((0.1, 0.4));
    let sim = run(&p, &req);
    let s = &sim.summary;
    eprintln!("{s:#?}");
    assert_eq!(s.linearly_unstable, Some(true));
    assert!(s.linear_growth_rate > 1.0, "{}", s.linear_growth_rate);
    let eg = rel(s.growth_rate, s.linear_growth_rate);
    let ef = rel(s.dominant_freq_hz, s.linear_freq_hz);
    // Measured: growth error 2.3e-7, frequency error 1.4e-3 (spectral peak of a growing
    // record of 0.4 s, bin width 2.5 Hz).
    eprintln!("growth error {eg:e}, frequency error {ef:e}");
    assert!(
        eg < 0.01,
        "growth {} vs Re λ {}",
        s.growth_rate,
        s.linear_growth_rate
    );
    assert!(
        ef < 0.005,
        "freq {} vs {}",
        s.dominant_freq_hz,
        s.linear_freq_hz
    );
    assert!(s.growth_r_squared > 0.999);
    assert!(s.limit_cycle.is_none(), "still growing: no limit cycle");
    assert!(s.rim_separation.is_none());
    // Still small at the end: the linear regime (rod-load amplitude ≪ the 1536 lb mean).
    assert!(s.signal_amplitude < 1.0, "{}", s.signal_amplitude);
}

#[test]
fn sliding_direction_regularization_is_saturated_along_the_run() {
    // (Ω_w − θ̇_s)/w_eps stays far above 19 (where tanh = 1 in f64) over a growing run.
    let p = no_coulomb(&[]);
    let op = primary_operating_point::<SingleWheel>(&p).unwrap();
    let lin = linearize::<SingleWheel>(&p, &op).unwrap();
    let mut s = op.clone();
    let d = mode_perturbation::<SingleWheel>(&lin.a, lin.lambda, 1e-6).unwrap();
    for (x, dx) in s.iter_mut().zip(&d) {
        *x += dx;
    }
    let names = squeal_analysis::state_names::state_names::<SingleWheel>();
    let iw = names.iter().position(|n| n == "omega_w").unwrap();
    let it = names.iter().position(|n| n == "theta_s_dot").unwrap();
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut min_arg = f64::INFINITY;
    let opts = Rk4Options {
        dt: 1e-5,
        duration: 0.3,
        every: 1,
        regime: Regime::Nonlinear,
    };
    rk4(&mut ws, &mut s, 0.0, &opts, |_, st| {
        min_arg = min_arg.min((st[iw] - st[it]) / p.w_eps);
        ControlFlow::Continue(())
    })
    .unwrap();
    eprintln!("min (Ω_w − θ̇_s)/w_eps = {min_arg:e}");
    assert!(min_arg > 1e4);
    assert_eq!(min_arg.tanh(), 1.0);
}

#[test]
fn stable_operating_point_decays_at_its_eigenvalue_rate() {
    let p = no_coulomb(&[("P_net", 2000.0)]);
    let mut req = SimRequest::new(0.3, 1e-5);
    req.start = Start::ModeAmplitude(1e-6);
    let sim = run(&p, &req);
    let s = &sim.summary;
    eprintln!("{s:#?}");
    assert_eq!(s.linearly_unstable, Some(false));
    assert!(s.linear_growth_rate < 0.0);
    assert!(s.growth_rate < 0.0, "{}", s.growth_rate);
    assert!(
        rel(s.growth_rate, s.linear_growth_rate) < 0.02,
        "{} vs {}",
        s.growth_rate,
        s.linear_growth_rate
    );
    assert!(s.limit_cycle.is_none());
}

/// Operating point + mode perturbation of amplitude `a` (in/rad) for parameters `p`.
fn start_state(p: &P, a: f64) -> Vec<f64> {
    let op = primary_operating_point::<SingleWheel>(p).unwrap();
    let lin = linearize::<SingleWheel>(p, &op).unwrap();
    let d = mode_perturbation::<SingleWheel>(&lin.a, lin.lambda, a).unwrap();
    op.iter().zip(&d).map(|(x, dx)| x + dx).collect()
}

fn rk4_final(p: &P, s0: &[f64], dt: f64, t: f64) -> Vec<f64> {
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut s = s0.to_vec();
    let opts = Rk4Options {
        dt,
        duration: t,
        every: u64::MAX,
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
    s
}

fn dopri_final(p: &P, s0: &[f64], t: f64, rtol: f64, atol: f64) -> Vec<f64> {
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut s = s0.to_vec();
    let mut opts = DopriOptions::new(t);
    opts.rtol = rtol;
    opts.atol = atol;
    dopri5(
        &mut ws,
        &mut s,
        0.0,
        &opts,
        |_, _| ControlFlow::Continue(()),
    )
    .unwrap();
    s
}

/// Largest component error, each component scaled by the size of its motion: the largest
/// |s_i − s0_i| of the reference over the same block (displacements, rates, first-order).
fn scaled_error(a: &[f64], b: &[f64], s0: &[f64]) -> f64 {
    let n2 = SingleWheel::N2;
    let blocks = [0..n2, n2..2 * n2, 2 * n2..SingleWheel::N_STATE];
    let mut e = 0.0f64;
    for r in blocks {
        let scale = r
            .clone()
            .map(|i| (b[i] - s0[i]).abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for i in r {
            e = e.max((a[i] - b[i]).abs() / scale);
        }
    }
    e
}

#[test]
fn rk4_and_dormand_prince_agree() {
    // Default parameters, Coulomb friction on, large motion (the limit-cycle regime, rim
    // separation): 20 ms, RK4 dt = 1 µs vs DOPRI rtol 1e-11.
    let p = params(&[]);
    let s0 = start_state(&p, 1e-2);
    let a = rk4_final(&p, &s0, 1e-6, 0.02);
    let b = dopri_final(&p, &s0, 0.02, 1e-11, 1e-15);
    let e = scaled_error(&a, &b, &s0);
    eprintln!("RK4 (dt = 1e-6) vs DOPRI: scaled error {e:e}");
    // Measured: 7.9e-7.
    assert!(e < 2e-6, "{e}");
}

#[test]
fn rk4_error_shrinks_sixteen_fold_when_dt_halves() {
    // Coulomb friction off (the tanh terms with eps = 0.01 in/s are stiff, which delays the
    // asymptotic regime), large motion (cubic contact active), 10 ms.
    let p = no_coulomb(&[]);
    let s0 = start_state(&p, 5e-3);
    let t = 0.01;
    let reference = dopri_final(&p, &s0, t, 1e-13, 1e-17);
    let errs: Vec<f64> = [1e-5, 5e-6, 2.5e-6]
        .iter()
        .map(|&dt| scaled_error(&rk4_final(&p, &s0, dt, t), &reference, &s0))
        .collect();
    let ratios = [errs[0] / errs[1], errs[1] / errs[2]];
    // Measured: errors 9.6e-8, 6.1e-9, 3.8e-10; ratios 15.8, 15.9.
    eprintln!("errors {errs:?}, ratios {ratios:?}");
    for r in ratios {
        assert!((13.0..19.0).contains(&r), "ratio {r} (errors {errs:?})");
    }
}

#[test]
fn dopri_method_matches_rk4_summary() {
    let p = no_coulomb(&[]);
    let mut req = SimRequest::new(0.4, 1e-5);
    req.start = Start::ModeAmplitude(1e-8);
    req.fit_window = Some((0.1, 0.4));
    let a = run(&p, &req).summary;
    req.method = Method::Dopri {
        rtol: 1e-9,
        atol: 1e-13,
    };
    let b = run(&p, &req).summary;
    eprintln!(
        "rk4 {} {} dopri {} {}",
        a.growth_rate, a.dominant_freq_hz, b.growth_rate, b.dominant_freq_hz
    );
    assert!(rel(a.growth_rate, b.growth_rate) < 1e-4);
    assert!(rel(a.dominant_freq_hz, b.dominant_freq_hz) < 1e-5);
}

#[test]
fn coulomb_friction_suppresses_small_motion_and_keeps_a_limit_cycle() {
    // Default parameters (Coulomb friction on). Measured: a 1e-3 mode perturbation dies out
    // although the C_eq = 0 linearization is unstable; a 1e-2 one settles on a limit cycle.
    let p = params(&[]);
    let mut req = SimRequest::new(0.6, 1e-5);
    req.start = Start::ModeAmplitude(1e-3);
    let small = run(&p, &req).summary;
    eprintln!("small: {small:#?}");
    assert_eq!(small.linearly_unstable, Some(true));
    assert!(small.limit_cycle.is_none());
    // Measured: ≈ 3e-3 lb left of an initial ≈ 200 lb oscillation (the motion sticks).
    assert!(small.growth_rate < 0.0, "{}", small.growth_rate);
    assert!(small.signal_amplitude < 1e-2, "{}", small.signal_amplitude);
    req.start = Start::ModeAmplitude(1e-2);
    let big = run(&p, &req).summary;
    eprintln!("big: {big:#?}");
    let lc = big.limit_cycle.expect("limit cycle");
    // Measured: 3878.25 lb at 211.754 Hz about 1551.7 lb, settled at 0.158 s.
    assert!(rel(lc.amplitude, 3878.0) < 0.02, "{lc:?}");
    assert!(rel(lc.freq_hz, 211.75) < 0.005, "{lc:?}");
    assert!(big.rim_separation.is_some());
}

#[test]
fn limit_cycle_does_not_depend_on_the_regularization_width() {
    // Coulomb friction on: halving v_eps and w_eps (stiffer tanh terms) must not change the
    // limit cycle reached from a 1e-2 mode perturbation.
    let mut req = SimRequest::new(0.6, 1e-5);
    req.start = Start::ModeAmplitude(1e-2);
    let mut out = Vec::new();
    for f in [1.0, 0.5, 0.25] {
        let p = params(&[("v_eps", 0.01 * f), ("w_eps", 0.001 * f)]);
        let lc = run(&p, &req).summary.limit_cycle.expect("limit cycle");
        out.push(lc);
    }
    eprintln!("{out:#?}");
    // Measured: 3878.25 / 3876.49 / 3876.63 lb, 211.7536 / 211.7525 / 211.7525 Hz: the
    // default widths are already in the converged range (changes ≤ 0.05 % in amplitude).
    for lc in &out[1..] {
        assert!(rel(lc.amplitude, out[0].amplitude) < 2e-3);
        assert!(rel(lc.freq_hz, out[0].freq_hz) < 1e-4);
        assert!(rel(lc.amplitude, out[2].amplitude) < 1e-4);
    }
}
