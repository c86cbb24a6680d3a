//! The pad–disc mode-coupling model (models/src/pad_disc.rs, docs/pad_disc.md) against its
//! closed form: the friction coefficient at which the two undamped modes coalesce, from the
//! 2×2 stiffness matrix by hand, and the eigenvalues on either side of it, through the
//! library's operating-point analysis (Newton, the dual-number linearization of the generated
//! point contact, the eigen solver).

use squeal_analysis::operating_point::operating_points;
use squeal_models::PadDisc;
use squeal_runtime::{Model, ParamSet};

type P = <PadDisc as Model>::Params;

/// (k_11, k_12, k_22) of the two inclined support springs, k_i e_i e_iᵀ with
/// e_i = (cos α_i, sin α_i).
fn support(p: &P) -> (f64, f64, f64) {
    let (c1, s1, c2, s2) = (
        p.alpha_1.cos(),
        p.alpha_1.sin(),
        p.alpha_2.cos(),
        p.alpha_2.sin(),
    );
    (
        p.k_1 * c1 * c1 + p.k_2 * c2 * c2,
        p.k_1 * c1 * s1 + p.k_2 * c2 * s2,
        p.k_1 * s1 * s1 + p.k_2 * s2 * s2,
    )
}

/// μ_c = ((k_11 − k_22 − k_3)² + 4 k_12²) / (4 k_12 k_3): the discriminant of
/// det(K − ω² m I) = 0 with K = [k_11, k_12 − μ k_3; k_12, k_22 + k_3] vanishes there.
fn critical_mu(p: &P) -> f64 {
    let (k11, k12, k22) = support(p);
    let d = k11 - k22 - p.k_3;
    (d * d + 4.0 * k12 * k12) / (4.0 * k12 * p.k_3)
}

/// √z of a complex number (principal branch).
fn csqrt((re, im): (f64, f64)) -> (f64, f64) {
    let r = re.hypot(im);
    let a = ((r + re) / 2.0).sqrt();
    let b = ((r - re) / 2.0).sqrt();
    (a, if im < 0.0 { -b } else { b })
}

/// The closed-form eigenvalues with equal support damping c_x = c_y = c (C = (c/m) M): with
/// ω² an eigenvalue of K/m, ω² = (tr K ± √disc)/(2m), λ = −γ ± √(γ² − ω²), γ = c/(2m); one
/// per conjugate pair (im ≥ 0).
fn closed_form_eigenvalues(p: &P) -> Vec<(f64, f64)> {
    assert_eq!(p.c_x, p.c_y, "the closed form is for equal damping");
    let (k11, k12, k22) = support(p);
    let (a, b, c, d) = (k11, k12 - p.mu * p.k_3, k12, k22 + p.k_3);
    let tr = a + d;
    let disc = (a - d) * (a - d) + 4.0 * b * c;
    let sq = if disc >= 0.0 {
        (disc.sqrt(), 0.0)
    } else {
        (0.0, (-disc).sqrt())
    };
    let g = p.c_x / (2.0 * p.m);
    let mut out = Vec::new();
    for s1 in [1.0, -1.0] {
        let w2 = ((tr + s1 * sq.0) / (2.0 * p.m), s1 * sq.1 / (2.0 * p.m));
        let z = csqrt((g * g - w2.0, -w2.1));
        for s2 in [1.0, -1.0] {
            let l = (-g + s2 * z.0, s2 * z.1);
            if l.1 >= 0.0 {
                out.push(l);
            }
        }
    }
    out
}

fn with_mu(mu: f64, c: f64) -> P {
    let p = P {
        mu,
        c_x: c,
        c_y: c,
        ..P::default()
    };
    p.validate().unwrap();
    p
}

fn max_real(p: &P) -> f64 {
    let ops = operating_points::<PadDisc>(p).unwrap();
    assert_eq!(ops.len(), 1, "one operating point");
    ops[0]
        .eigenvalues
        .iter()
        .map(|e| e.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_modes_coalesce_at_the_closed_form_friction_coefficient() {
    let mu_c = critical_mu(&P::default());
    assert!((mu_c - 0.595624).abs() < 1e-6, "mu_c = {mu_c}");
    // bisect the library's stability boundary in mu, undamped
    let (mut lo, mut hi) = (0.3, 0.9);
    assert!(max_real(&with_mu(lo, 0.0)) < 1e-6 && max_real(&with_mu(hi, 0.0)) > 1.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        // undamped: the real parts are 0 (to rounding) below μ_c and grow like √(μ − μ_c)
        if max_real(&with_mu(mid, 0.0)) > 1e-3 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    eprintln!("mu_c closed form {mu_c:.12}, library boundary [{lo:.12}, {hi:.12}]");
    // |Re λ| ≈ C √(μ − μ_c) with C ~ 10³/s here: a threshold of 10⁻³ in Re λ resolves μ_c to
    // ~10⁻¹², far inside 10⁻⁸
    assert!(
        (lo - mu_c).abs() < 1e-8 && (hi - mu_c).abs() < 1e-8,
        "[{lo}, {hi}] vs {mu_c}"
    );
}

#[test]
fn eigenvalues_equal_the_closed_form_on_both_sides_of_the_threshold() {
    let mu_c = critical_mu(&with_mu(0.0, 0.0));
    for c in [0.0, 0.05, 0.5] {
        for mu in [0.0, 0.3, mu_c - 0.05, mu_c + 0.05, 0.8, 1.0] {
            let p = with_mu(mu, c);
            let ops = operating_points::<PadDisc>(&p).unwrap();
            let got: Vec<(f64, f64)> = ops[0].eigenvalues.iter().map(|e| (e.re, e.im)).collect();
            let want = closed_form_eigenvalues(&p);
            assert_eq!(got.len(), 2, "{got:?}");
            assert_eq!(want.len(), 2, "{want:?}");
            let scale = scale_of(&want);
            for w in &want {
                let err = got
                    .iter()
                    .map(|g| (g.0 - w.0).hypot(g.1 - w.1))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    err < 1e-9 * scale,
                    "mu = {mu}, c = {c}: closed form {w:?} not among the library's {got:?}"
                );
            }
            // undamped: flutter exactly above μ_c
            if c == 0.0 {
                assert_eq!(
                    got.iter().any(|e| e.0 > 1e-6 * scale),
                    mu > mu_c,
                    "mu = {mu}: {got:?}"
                );
            }
        }
    }
}

fn scale_of(ev: &[(f64, f64)]) -> f64 {
    ev.iter().map(|e| e.1.abs()).fold(1.0, f64::max)
}

#[test]
fn the_operating_point_is_the_static_balance_of_the_brake_force() {
    // k_12 x + (k_22 + k_3) y = F_N and k_11 x + (k_12 − μ k_3) y = 0 (sgn = +1, V > 0)
    let p = P::default();
    let (k11, k12, k22) = support(&p);
    let (a, b, c, d) = (k11, k12 - p.mu * p.k_3, k12, k22 + p.k_3);
    let det = a * d - b * c;
    let (x, y) = (-b * p.F_N / det, a * p.F_N / det);
    let ops = operating_points::<PadDisc>(&p).unwrap();
    let st: std::collections::HashMap<_, _> = ops[0].state.iter().cloned().collect();
    assert!(
        (st["x"] - x).abs() < 1e-12 * x.abs().max(y.abs()),
        "x {} vs {x}",
        st["x"]
    );
    assert!(
        (st["y"] - y).abs() < 1e-12 * y.abs(),
        "y {} vs {y}",
        st["y"]
    );
    let out: std::collections::HashMap<_, _> = ops[0].outputs.iter().cloned().collect();
    assert!((out["N"] - p.k_3 * y).abs() < 1e-9 * p.F_N);
    assert!((out["F_f"] - p.mu * p.k_3 * y).abs() < 1e-9 * p.F_N);
    assert_eq!(out["in_contact"], 1.0);
}
