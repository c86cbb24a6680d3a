//! Continuation of operating points, folds, Hopf points and the first Lyapunov coefficient on
//! fixture models with known answers (`squeal_testkit::models`): the Hopf normal form (μ = 0,
//! l₁ = 2 a_GH / ω in closed form, both signs, with quadratic terms and a slave direction), a
//! softening spring (fold in closed form), the damped mode-coupling oscillator (Hopf threshold
//! in closed form).

use squeal_analysis::{ContinuationOptions, EndReason, Onset, ParamRange, Silent, Study};
use squeal_testkit::models::{
    HopfNormalForm, HopfNormalFormParams, ModeCoupling, ModeCouplingParams, SoftSpring,
    SoftSpringParams,
};

fn branch_hopf(p: HopfNormalFormParams) -> squeal_analysis::Branch {
    let study = Study::<HopfNormalForm>::new(p).unwrap();
    study
        .continuation(
            &ParamRange::new("mu", -1.0, 1.0),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap()
}

#[test]
fn the_normal_form_has_its_hopf_point_at_mu_zero_with_the_closed_form_l1() {
    for (a, b) in [(-1.0, 0.5), (1.0, 0.5), (-0.3, -2.0), (2.5, 0.0)] {
        let p = HopfNormalFormParams {
            a,
            b,
            ..Default::default()
        };
        let br = branch_hopf(p.clone());
        assert_eq!(br.end.reason, EndReason::Stop, "{:?}", br.end);
        assert!(br.notes.is_empty(), "{:?}", br.notes);
        let h: Vec<_> = br.hopf_points().collect();
        assert_eq!(h.len(), 1, "{:?}", br.special);
        let h = h[0];
        assert!(
            h.value().abs() <= 1e-8,
            "mu at the Hopf point {}",
            h.value()
        );
        assert!((h.omega - p.omega).abs() <= 1e-10 * p.omega);
        let l1 = HopfNormalForm::l1(&p);
        assert!(
            (h.l1 - l1).abs() <= 1e-9 * l1.abs(),
            "a = {a}: l1 {} vs closed form {l1}",
            h.l1
        );
        assert_eq!(h.onset, if a < 0.0 { Onset::Soft } else { Onset::Hard });
        assert!((h.re_lambda_slope - 1.0).abs() <= 1e-6, "dRe λ/dμ = 1");
        // the stability changes at the Hopf point: stable below, unstable above
        for bp in &br.points {
            if bp.value < -1e-6 {
                assert_eq!(bp.stable, Some(true));
            } else if bp.value > 1e-6 {
                assert_eq!(bp.stable, Some(false));
            }
        }
        // the normal form's cycle: radius √(−μ/a) in z = x + iy, |w| = radius/√2
        if a < 0.0 {
            let w = h.cycle_amplitude(0.01).unwrap();
            assert!((w * 2.0f64.sqrt() - (0.01 / -a).sqrt()).abs() < 1e-9);
            assert!(h.cycle_amplitude(-0.01).is_none());
        }
    }
}

#[test]
fn quadratic_terms_and_the_slave_direction_enter_l1_as_the_closed_form_says() {
    let cases = [
        // quadratic terms only (the resolvent terms with 2iω and 0 in the plane)
        HopfNormalFormParams {
            a: -0.2,
            f20: 0.7,
            f11: -1.3,
            f02: 0.4,
            g20: 0.9,
            g11: 0.6,
            g02: -0.8,
            ..Default::default()
        },
        // the slave direction: w = (c_w/κ)(x² + y²) fed back through d_w x w
        HopfNormalFormParams {
            a: 0.1,
            c_w: 1.5,
            d_w: -0.9,
            ..Default::default()
        },
        // both, with the other sign
        HopfNormalFormParams {
            a: 0.05,
            b: -1.0,
            f20: -0.5,
            f11: 0.8,
            g02: 1.1,
            g11: -0.4,
            c_w: 2.0,
            d_w: 0.7,
            kappa: 1.3,
            omega: 3.5,
            ..Default::default()
        },
    ];
    for p in cases {
        let br = branch_hopf(p.clone());
        let h: Vec<_> = br.hopf_points().collect();
        assert_eq!(h.len(), 1, "{:?}", br.special);
        let l1 = HopfNormalForm::l1(&p);
        assert!(
            (h[0].l1 - l1).abs() <= 1e-8 * l1.abs(),
            "{p:?}: l1 {} vs closed form {l1}",
            h[0].l1
        );
        assert!(h[0].value().abs() <= 1e-8);
    }
}

#[test]
fn the_softening_spring_folds_at_the_closed_form_load() {
    let p = SoftSpringParams::default();
    let (f_star, q_star) = SoftSpring::fold(&p);
    let study = Study::<SoftSpring>::new(p).unwrap();
    let br = study
        .continuation(
            &ParamRange::new("F", 0.0, 2.0 * f_star),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    let folds: Vec<_> = br.folds().collect();
    assert_eq!(folds.len(), 1, "{:?} {:?}", br.special, br.notes);
    let f = folds[0];
    assert!(
        (f.value() - f_star).abs() <= 1e-8 * f_star,
        "{} vs {f_star}",
        f.value()
    );
    assert!((f.state[0] - q_star).abs() <= 1e-8 * q_star);
    // the branch turns back to F = 0 on the unstable side, at q = √(k/k3)
    assert_eq!(br.end.reason, EndReason::Start, "{:?}", br.end);
    let last = br.points.last().unwrap();
    assert!(last.value.abs() < 1e-12);
    assert!((last.x[0] - (3.0f64).sqrt()).abs() < 1e-9, "{}", last.x[0]);
    assert_eq!(last.stable, Some(false));
    assert_eq!(br.points[0].stable, Some(true));
    assert_eq!(br.hopf_points().count(), 0);
}

#[test]
fn the_damped_mode_coupling_oscillator_flutters_at_the_closed_form_friction() {
    let p = ModeCouplingParams {
        c: 10.0,
        ..Default::default()
    };
    let (mu_h, omega_h) = ModeCoupling::hopf(&p);
    let study = Study::<ModeCoupling>::new(p).unwrap();
    let br = study
        .continuation(
            &ParamRange::new("mu", 0.0, 1.5),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    let h: Vec<_> = br.hopf_points().collect();
    assert_eq!(h.len(), 1, "{:?} {:?}", br.special, br.notes);
    assert!(
        (h[0].value() - mu_h).abs() <= 1e-8 * mu_h,
        "{} vs {mu_h}",
        h[0].value()
    );
    assert!((h[0].omega - omega_h).abs() <= 1e-8 * omega_h);
    assert_eq!(h[0].onset, Onset::Degenerate, "a linear model: l1 = 0");
    assert!(h[0].re_lambda_slope > 0.0);
}
