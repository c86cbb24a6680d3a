//! Linearization + modal analysis on models with known eigenvalues and mode shapes.

use squeal_runtime::eigen::C64;
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix;
use squeal_runtime::modal::{analyze, modes_from_eigenvalues, Analyzer, Shapes, STABILITY_TOL};
use squeal_testkit::models::{Chain, ChainParams, Lag, LagParams, TwoRoot, TwoRootParams};

#[test]
fn chain_modes_match_the_analytic_eigenvalues_and_shapes() {
    let p = ChainParams::default();
    let mut s = EquilibriumSolver::<Chain>::from_params(p.clone()).unwrap();
    let op = s.solve_nominal(&NewtonOptions::default()).unwrap();
    let ma = analyze::<Chain>(&p, &op, Shapes::All).unwrap();
    assert_eq!(ma.modes.len(), 3, "three pairs shown once");
    let mut exact: Vec<(f64, f64)> = Chain::exact_eigenvalues(&p)
        .into_iter()
        .filter(|e| e.1 > 0.0)
        .collect();
    exact.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (m, (re, im)) in ma.modes.iter().zip(&exact) {
        assert!(
            (m.re - re).abs() <= 1e-10 * ma.spectral_radius,
            "{} vs {re}",
            m.re
        );
        assert!((m.im - im).abs() <= 1e-10 * ma.spectral_radius);
        assert!((m.freq_hz - im / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
        let zeta = -re / (re * re + im * im).sqrt();
        assert!((m.damping_ratio - zeta).abs() < 1e-10);
        assert_eq!(m.growth_rate, m.re);
        assert!(!m.unstable);
    }
    assert!(!ma.is_unstable());
    // Mode shapes: sin(j i π/4) patterns, mode 1 in phase with the middle mass dominant.
    let s1 = ma.modes[0].shape.as_ref().unwrap();
    let amps: Vec<f64> = s1.dofs.iter().map(|d| d.amplitude).collect();
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (amps[0] - r2).abs() < 1e-8 && (amps[1] - 1.0).abs() < 1e-12 && (amps[2] - r2).abs() < 1e-8
    );
    assert!(s1.dofs.iter().all(|d| d.phase_deg.abs() < 1e-6));
    assert_eq!(s1.dominant[0], "q1");
    // Mode 2: outer masses opposite, middle at rest.
    let s2 = ma.modes[1].shape.as_ref().unwrap();
    assert!(s2.dofs[1].amplitude < 1e-8);
    let dphase = (s2.dofs[0].phase_deg - s2.dofs[2].phase_deg).abs();
    assert!((dphase - 180.0).abs() < 1e-6, "{dphase}");
    assert!(s2.residual < 1e-10);
}

#[test]
fn first_order_state_and_stability_decision() {
    // Stable oscillator + lag.
    let p = LagParams::default();
    let op_state = vec![0.0; 3];
    let mut ws = Workspace::<Lag>::new(p.clone()).unwrap();
    let mut an = Analyzer::<Lag>::new();
    let ma = an.analyze_state(&mut ws, &op_state, Shapes::All).unwrap();
    let exact = Lag::exact_eigenvalues(&p);
    assert_eq!(ma.modes.len(), 2);
    // Sorted by frequency: the real lag eigenvalue first.
    assert!((ma.modes[0].re - exact[2].0).abs() < 1e-9 && ma.modes[0].im == 0.0);
    assert_eq!(ma.modes[0].freq_hz, 0.0);
    assert!((ma.modes[0].damping_ratio - 1.0).abs() < 1e-12);
    assert!((ma.modes[1].re - exact[0].0).abs() < 1e-9 * ma.spectral_radius);
    assert!((ma.modes[1].im - exact[0].1).abs() < 1e-9 * ma.spectral_radius);
    assert!(!ma.is_unstable());
    // Lag mode shape: the first-order state itself, with q at rest.
    let sh = ma.modes[0].shape.as_ref().unwrap();
    assert_eq!(sh.dofs[1].name, "z");
    assert!((sh.dofs[1].amplitude - 1.0).abs() < 1e-12 && sh.dofs[0].amplitude < 1e-10);
    // Negative damping → unstable, most_unstable is the oscillator pair.
    let p = LagParams {
        c: -2.0,
        ..LagParams::default()
    };
    ws.set_params(p.clone()).unwrap();
    let ma = an
        .analyze_state(&mut ws, &op_state, Shapes::Unstable)
        .unwrap();
    assert!(ma.is_unstable());
    let mu = ma.most_unstable().unwrap();
    assert!((mu.growth_rate - 2.0 / (2.0 * p.m)).abs() < 1e-9 * ma.spectral_radius);
    assert!(mu.shape.is_some() && ma.modes[0].shape.is_none());
    assert_eq!(ma.unstable_modes().len(), 1);
}

#[test]
fn zero_real_parts_within_tolerance_are_not_unstable() {
    let rho = 1e4;
    let vals = [
        C64::new(1e-12 * rho, rho),
        C64::new(1e-12 * rho, -rho),
        C64::new(2e-6 * rho, 10.0),
        C64::new(2e-6 * rho, -10.0),
        C64::new(-3.0, 0.0),
    ];
    let ma = modes_from_eigenvalues(&vals, STABILITY_TOL);
    assert_eq!(ma.modes.len(), 3);
    let hi = ma.modes.iter().find(|m| m.im == rho).unwrap();
    assert!(!hi.unstable, "1e-12·ρ is numerical zero");
    let lo = ma.modes.iter().find(|m| m.im == 10.0).unwrap();
    assert!(lo.unstable, "2e-6·ρ is real growth");
}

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
    // The two operating points differ in stability: z' = −(2 − 2z)/I (z−z*) decays for z < 1.
    let ma0 = Analyzer::<TwoRoot>::new()
        .analyze_state(&mut ws, &pts[0], Shapes::None)
        .unwrap();
    let ma1 = Analyzer::<TwoRoot>::new()
        .analyze_state(&mut ws, &pts[1], Shapes::None)
        .unwrap();
    assert!(!ma0.is_unstable());
    assert!(ma1.is_unstable());
    assert!((ma1.most_unstable().unwrap().re - (2.0 * 1.5 - 2.0) / p.I).abs() < 1e-9);
}
