//! Limit-cycle branches of the Bautin normal form against its closed form: radius √(−μ/l),
//! period 2π/(ω + b r²), multiplier exp(T (μ + 3 l r² + 5 c5 r⁴)), the √distance growth with
//! the coefficient of the first Lyapunov coefficient that the operating-point continuation
//! computes, a subcritical (unstable) branch and its fold. The branches start at the Hopf point
//! that continuation finds.

use squeal_analysis::cycles::{CycleBranch, CyclePoint, SpecialKind};
use squeal_analysis::{
    ContinuationOptions, CycleRequest, CycleStart, HopfPoint, ParamRange, Silent, Study,
};
use squeal_testkit::models::{Bautin, BautinParams};

fn params(l: f64, c5: f64) -> BautinParams {
    BautinParams {
        mu: 0.0,
        omega: 2.0,
        l,
        b: 0.5,
        c5,
    }
}

/// The Hopf point at μ = 0 as the operating-point continuation finds it.
fn hopf_point(p: &BautinParams) -> HopfPoint {
    let study = Study::<Bautin>::new(p.clone()).unwrap();
    let br = study
        .continuation(
            &ParamRange::new("mu", -0.3, 0.3),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    let h: Vec<&HopfPoint> = br.hopf_points().collect();
    assert_eq!(h.len(), 1, "{:?}", br.special);
    assert!(h[0].value().abs() < 1e-8, "{}", h[0].value());
    h[0].clone()
}

fn hopf(p: &BautinParams) -> CycleStart {
    CycleStart::Hopf {
        point: hopf_point(p),
        amplitude: 1e-3,
    }
}

fn run(p: &BautinParams, start: f64, stop: f64) -> CycleBranch {
    run_with(p, CycleRequest::new("mu", start, stop))
}

fn run_with(p: &BautinParams, mut req: CycleRequest) -> CycleBranch {
    let study = Study::<Bautin>::new(p.clone()).unwrap();
    req.max_points = 400;
    study.cycles(&hopf(p), &req, &Silent).unwrap()
}

/// The closed-form cycle at the point's μ nearest in radius (at the fold the two coincide).
fn exact(p: &BautinParams, c: &CyclePoint) -> squeal_testkit::models::NormalFormCycle {
    let q = BautinParams {
        mu: c.value,
        ..p.clone()
    };
    Bautin::cycles(&q)
        .into_iter()
        .min_by(|a, b| {
            (a.radius - c.amplitude)
                .abs()
                .total_cmp(&(b.radius - c.amplitude).abs())
        })
        .expect("a cycle exists at the point's μ")
}

/// Every point on the closed-form branch: the parameter of the computed radius within 1e-6 of
/// the range's width (the RK4 map's cycle lies beside the exact one by its discretization
/// error: at 256 steps per period 1.2e-10 in μ near the Hopf point, 4e-9 at r = 0.7), and
/// where the radius is a well-conditioned function of μ (away from the Hopf point and the
/// fold: `r |∂F/∂r| ≥ 1e-2` for `F = μ + l r² + c5 r⁴`, so that the relative radius error
/// `Δμ / (r |∂F/∂r|)` is below 1e-6) the radius itself within a relative 1e-6; the period and
/// the multiplier within a relative 1e-6.
fn check_closed_form(p: &BautinParams, b: &CycleBranch) {
    assert!(b.points.len() > 5, "{} points: {}", b.points.len(), b.stop);
    let width = b.range.1 - b.range.0;
    for c in &b.points {
        let r = c.amplitude;
        let r2 = r * r;
        let mu = -(p.l * r2 + p.c5 * r2 * r2);
        assert!(
            (c.value - mu).abs() <= 1e-6 * width,
            "radius {r}: μ = {} vs {mu}",
            c.value
        );
        let e = exact(p, c);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        if r * (2.0 * p.l * r + 4.0 * p.c5 * r * r2).abs() >= 1e-2 {
            assert!(
                rel(r, e.radius) <= 1e-6,
                "μ = {}: radius {r} vs {}",
                c.value,
                e.radius
            );
        }
        let period = 2.0 * std::f64::consts::PI / (p.omega + p.b * r2);
        assert!(
            rel(c.period, period) <= 1e-6,
            "μ = {}: period {} vs {period}",
            c.value,
            c.period
        );
        let multiplier = (c.period * (c.value + 3.0 * p.l * r2 + 5.0 * p.c5 * r2 * r2)).exp();
        assert_eq!(c.multipliers.len(), 1);
        assert!(
            rel(c.multipliers[0].re, multiplier) <= 1e-6,
            "μ = {}: multiplier {} vs {multiplier}",
            c.value,
            c.multipliers[0].re
        );
        assert!((c.trivial_multiplier.re - 1.0).abs() < 1e-6);
        if (multiplier - 1.0).abs() > 1e-4 {
            assert_eq!(c.stable, Some(multiplier < 1.0), "μ = {}", c.value);
        }
    }
}

#[test]
fn supercritical_branch_is_the_closed_form_and_stable() {
    let p = params(-1.0, 0.0);
    let b = run(&p, 0.0, 0.2);
    check_closed_form(&p, &b);
    assert!(b.points.iter().all(|c| c.stable == Some(true)));
    assert_eq!(b.special_points[0].kind, SpecialKind::Hopf);
    assert!(b.special_points[0].point.value.abs() < 1e-12);
    assert_eq!(b.special_points.len(), 1, "{:?}", b.special_points);
    let last = b.points.last().unwrap();
    assert_eq!(last.value, 0.2, "{}", b.stop);
    assert!(
        b.stop.starts_with("reached the end of the range"),
        "{}",
        b.stop
    );
    // the operating point beside it: unstable for μ > 0 in both regimes (no regularized terms)
    assert_eq!(b.operating_points.len(), 41);
    assert!(b.operating_points[1..]
        .iter()
        .all(|e| e.stable == Some(false) && e.linearized_stable == Some(false)));
}

#[test]
fn amplitude_grows_as_the_root_of_the_distance_with_the_lyapunov_coefficient() {
    // ż = (μ + iω) z + (l + ib) z|z|²: the continuation's l₁ (Kuznetsov, ⟨q, q⟩ = 1) is
    // 2l/ω, and its normal-form amplitude |w| = √(−α' μ / (ω l₁)) gives the amplitude
    // 2|w||q_x| of x. (1024 RK4 steps per period: the map's cycle within 1e-13 of the exact μ,
    // so that r/√μ is resolved to 1e-6 down to μ = 1e-6.)
    let p = params(-0.7, 0.0);
    let h = hopf_point(&p);
    assert!((h.l1 - 2.0 * p.l / p.omega).abs() < 1e-9, "l1 = {}", h.l1);
    let qx = h.eigenvector_re[0].hypot(h.eigenvector_im[0]);
    let mut req = CycleRequest::new("mu", 0.0, 0.01);
    req.min_steps_per_period = 1024;
    let b = run_with(&p, req);
    let near: Vec<&CyclePoint> = b.points.iter().filter(|c| c.value < 1e-3).collect();
    assert!(near.len() >= 3, "{} points near the Hopf point", near.len());
    for c in near {
        let predicted = 2.0 * h.cycle_amplitude(c.value).unwrap() * qx;
        assert!(
            (c.amplitude - predicted).abs() <= 1e-6 * predicted,
            "μ = {}: amplitude {} vs {predicted} from l1",
            c.value,
            c.amplitude
        );
    }
}

#[test]
fn subcritical_branch_is_unstable() {
    let p = params(1.0, 0.0);
    let b = run(&p, -0.2, 0.0);
    check_closed_form(&p, &b);
    assert!(b.points.iter().all(|c| c.value <= 0.0));
    assert!(b.points.iter().all(|c| c.stable == Some(false)));
    assert_eq!(b.points.last().unwrap().value, -0.2, "{}", b.stop);
}

#[test]
fn subcritical_branch_turns_stable_at_the_located_fold() {
    // ṙ = μ r + r³ − r⁵: unstable from the Hopf point to the fold at μ = −1/4, r² = 1/2, then
    // stable
    let p = params(1.0, -1.0);
    let b = run(&p, -0.4, 0.1);
    check_closed_form(&p, &b);
    let folds: Vec<_> = b
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(folds.len(), 1, "{:?}", b.special_points);
    let f = &folds[0].point;
    assert!((f.value + 0.25).abs() < 1e-8, "fold at μ = {}", f.value);
    assert!(
        (f.amplitude - 0.5f64.sqrt()).abs() < 1e-6,
        "{}",
        f.amplitude
    );
    assert!(
        (f.multipliers[0].re - 1.0).abs() < 1e-4,
        "{:?}",
        f.multipliers
    );
    let k = folds[0].after;
    assert!(b.points[..=k].iter().all(|c| c.stable != Some(true)));
    assert!(b.points[k + 1..].iter().all(|c| c.stable != Some(false)));
    assert!(b.points.iter().any(|c| c.stable == Some(true)));
    assert_eq!(b.points.last().unwrap().value, 0.1, "{}", b.stop);
}
