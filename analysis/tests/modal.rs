//! Modes and the stability decision on fixture models with known eigenvalues and mode shapes
//! (`squeal_testkit::models`).

use squeal_analysis::modes::modes;
use squeal_analysis::operating_point::Engine;
use squeal_analysis::stability::{is_unstable, least_stable, spectral_radius};
use squeal_testkit::models::{Chain, ChainParams, Lag, LagParams, TwoRoot, TwoRootParams};

#[test]
fn chain_modes_match_the_analytic_eigenvalues_and_shapes() {
    let p = ChainParams::default();
    let sets = modes::<Chain>(&p).unwrap();
    assert_eq!(sets.len(), 1, "one operating point");
    let set = &sets[0];
    let eigs = &set.point.eigenvalues;
    assert_eq!(eigs.len(), 3, "three pairs shown once");
    let rho = spectral_radius(eigs);
    let mut exact: Vec<(f64, f64)> = Chain::exact_eigenvalues(&p)
        .into_iter()
        .filter(|e| e.1 > 0.0)
        .collect();
    exact.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut by_freq: Vec<&squeal_analysis::Mode> = set.modes.iter().collect();
    by_freq.sort_by(|a, b| a.eigen.im.total_cmp(&b.eigen.im));
    for (m, (re, im)) in by_freq.iter().zip(&exact) {
        let e = m.eigen;
        assert!((e.re - re).abs() <= 1e-10 * rho, "{} vs {re}", e.re);
        assert!((e.im - im).abs() <= 1e-10 * rho);
        assert!((e.freq_hz - im / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
        let zeta = -re / (re * re + im * im).sqrt();
        assert!((e.damping_ratio - zeta).abs() < 1e-10);
    }
    assert!(!is_unstable(eigs));
    // Mode shapes: sin(j i π/4) patterns, mode 1 in phase with the middle mass dominant.
    let (amp, phase) = by_freq[0].polar().unwrap();
    let r2 = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (amp[0] - r2).abs() < 1e-8 && (amp[1] - 1.0).abs() < 1e-12 && (amp[2] - r2).abs() < 1e-8
    );
    assert!(phase.iter().all(|p| p.abs() < 1e-6), "{phase:?}");
    assert_eq!(by_freq[0].dominant_dofs(&set.dofs)[0], "q1");
    // Mode 2: outer masses opposite, middle at rest.
    let (amp, phase) = by_freq[1].polar().unwrap();
    assert!(amp[1] < 1e-8);
    assert!(
        ((phase[0] - phase[2]).abs() - 180.0).abs() < 1e-6,
        "{phase:?}"
    );
    // Kinetic-energy shares sum to 1.
    for m in &set.modes {
        assert!((m.energy.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn first_order_state_and_stability_decision() {
    // Stable oscillator + lag: the real lag eigenvalue −1/τ and the oscillator pair.
    let p = LagParams::default();
    let exact = Lag::exact_eigenvalues(&p);
    let mut e = Engine::<Lag>::new(p.clone()).unwrap();
    let eigs = e.eigenvalues(&[0.0; 3]).unwrap();
    assert_eq!(eigs.len(), 2);
    let rho = spectral_radius(&eigs);
    let lag = eigs.iter().find(|e| e.im == 0.0).unwrap();
    assert!((lag.re - exact[2].0).abs() < 1e-9);
    assert_eq!(lag.freq_hz, 0.0);
    assert!((lag.damping_ratio - 1.0).abs() < 1e-12);
    let osc = eigs.iter().find(|e| e.im > 0.0).unwrap();
    assert!((osc.re - exact[0].0).abs() < 1e-9 * rho);
    assert!((osc.im - exact[0].1).abs() < 1e-9 * rho);
    assert!(!is_unstable(&eigs));
    // Negative damping → unstable; the least stable eigenvalue is the oscillator pair.
    let p = LagParams {
        c: -2.0,
        ..LagParams::default()
    };
    e.set_params(p.clone()).unwrap();
    let eigs = e.eigenvalues(&[0.0; 3]).unwrap();
    let rho = spectral_radius(&eigs);
    assert!(is_unstable(&eigs));
    let top = eigs[least_stable(&eigs).unwrap()];
    assert!(top.im > 0.0);
    assert!((top.re - 2.0 / (2.0 * p.m)).abs() < 1e-9 * rho);
    assert_eq!(eigs.iter().filter(|e| e.is_unstable_in(rho)).count(), 1);
}

#[test]
fn the_two_root_points_differ_in_stability() {
    // z' = −(2 − 2z)/I (z − z*) decays for z* < 1 and grows for z* > 1.
    let p = TwoRootParams::default();
    let pts = TwoRoot::exact_points(&p);
    let mut e = Engine::<TwoRoot>::new(p.clone()).unwrap();
    let e0 = e.eigenvalues(&pts[0]).unwrap();
    let e1 = e.eigenvalues(&pts[1]).unwrap();
    assert!(!is_unstable(&e0));
    assert!(is_unstable(&e1));
    let top = e1[least_stable(&e1).unwrap()];
    assert!((top.re - (2.0 * 1.5 - 2.0) / p.I).abs() < 1e-9);
}
