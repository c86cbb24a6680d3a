//! A second, different brake configuration written in the DSL: the classical two-DOF
//! mode-coupling (flutter) model of a pad/disc contact. A mass m has a tangential DOF x and a
//! normal DOF y, coupled by the structural stiffness block [k11 kc; kc k22]; the contact spring
//! k3 carries the normal load N = k3·y and friction adds μ·N on the tangential DOF:
//!
//! ```text
//! m ẍ + k11 x + kc y        = μ k3 y
//! m ÿ + kc x + (k22 + k3) y = 0
//! ```
//!
//! The effective stiffness K_eff = [k11, kc − μk3; kc, k22 + k3] is non-symmetric; the two modes
//! merge and flutter when its eigenvalues turn complex, i.e. beyond
//! μ_c = kc/k3 + (k11 − k22 − k3)² / (4 kc k3). Below μ_c the undamped system is marginally
//! stable (purely imaginary eigenvalues); above it one eigenvalue pair has a positive real part.
//! Eigenvalues come from the 4×4 state matrix built from the dual-number Jacobian of `forces`.

use nalgebra::{Matrix4, Schur};
use num_dual::Dual64;
use squeal_runtime::{Model, ParamSet, Regime};

squeal_model_dsl::model! {
    /// Two-DOF mode-coupling brake (pad on disc, friction-induced flutter).
    pub model ModeCoupling {
        name = "mode_coupling";

        params {
            /// Pad/disc modal mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Tangential structural stiffness.
            k11: "lb/in" = 1.0e4 (positive),
            /// Normal structural stiffness.
            k22: "lb/in" = 8.0e3 (positive),
            /// Tangential–normal coupling stiffness (inclined support springs).
            kc: "lb/in" = 2.0e3,
            /// Contact (normal) stiffness.
            k3: "lb/in" = 5.0e3 (positive),
            /// Friction coefficient.
            mu: "-" = 0.3 (nonneg),
        }

        dofs {
            /// Tangential (sliding-direction) displacement.
            x: translation,
            /// Normal displacement (compression of the contact).
            y: translation,
        }

        /// Contact normal force.
        let N: "lb" = k3 * y;
        /// Friction force on the tangential DOF.
        let F_f: "lb" = mu * N;

        eq x {
            mass m;
            force F_f;
        }
        eq y {
            mass m;
            spring k3;
        }
        stiffness (x, y) = [k11, kc; kc, k22];
    }
}

type P = <ModeCoupling as Model>::Params;

/// State matrix A = [0 I; M⁻¹ ∂F/∂q, M⁻¹ ∂F/∂q̇] from dual-number passes over `forces`.
fn state_matrix(p: &P) -> Matrix4<f64> {
    let s0 = [0.0; 4];
    let mut mass = [0.0; 2];
    ModeCoupling::mass_diag(p, &mut mass);
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for j in 0..4 {
        let s: Vec<Dual64> = s0
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
            .collect();
        let mut f = [Dual64::from(0.0); 2];
        let mut r: [Dual64; 0] = [];
        ModeCoupling::forces(p, Regime::Linearized, &s, &mut f, &mut r);
        for i in 0..2 {
            a[(2 + i, j)] = f[i].eps / mass[i];
        }
    }
    a
}

fn eigenvalues(a: Matrix4<f64>) -> Vec<(f64, f64)> {
    let schur = Schur::try_new(a, 1e-14, 10_000).expect("Schur converged");
    schur
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect()
}

fn critical_mu(p: &P) -> f64 {
    p.kc / p.k3 + (p.k11 - p.k22 - p.k3).powi(2) / (4.0 * p.kc * p.k3)
}

#[test]
fn generated_structure_matches_the_model_text() {
    let p = P::default();
    assert_eq!((ModeCoupling::N2, ModeCoupling::N1), (2, 0));
    assert_eq!(ModeCoupling::NAME, "mode_coupling");
    assert!(ModeCoupling::default_toml().is_none());
    let mut k = [0.0; 4];
    ModeCoupling::stiffness_matrix(&p, &mut k);
    assert_eq!(k, [p.k11, p.kc, p.kc, p.k22 + p.k3]);
    let mut c = [1.0; 4];
    ModeCoupling::damping_matrix(&p, &mut c);
    assert_eq!(c, [0.0; 4]);
    let names: Vec<_> = ModeCoupling::output_info().iter().map(|o| o.name).collect();
    assert_eq!(names, ["N", "F_f"]);
    let mut q = P::default();
    *q.get_mut("mu").unwrap() = -0.1;
    let errs = q.validate().unwrap_err();
    assert!(errs.iter().any(|e| e.contains("`mu`")), "{errs:?}");
}

#[test]
fn flutter_beyond_critical_friction_and_stability_below() {
    let base = P::default();
    let mu_c = critical_mu(&base);
    assert!((mu_c - 0.625).abs() < 1e-12);
    for factor in [0.2, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 2.0] {
        let mut p = base.clone();
        p.mu = factor * mu_c;
        let ev = eigenvalues(state_matrix(&p));
        let rho = ev.iter().map(|(r, i)| r.hypot(*i)).fold(0.0, f64::max);
        let max_re = ev.iter().map(|(r, _)| *r).fold(f64::NEG_INFINITY, f64::max);
        // analytic: λ² = eigenvalues of −K_eff/m
        let (a11, a12, a21, a22) = (p.k11, p.kc - p.mu * p.k3, p.kc, p.k22 + p.k3);
        let disc = (a11 - a22).powi(2) + 4.0 * a12 * a21;
        if factor < 1.0 {
            assert!(disc > 0.0);
            assert!(
                max_re.abs() <= 1e-9 * rho,
                "μ = {} < μ_c = {mu_c}: expected marginal stability, max Re λ = {max_re:e}",
                p.mu
            );
            // two distinct natural frequencies ω² = (a11 + a22 ± √disc)/(2m)
            let mut w: Vec<f64> = ev.iter().map(|(_, i)| i.abs()).collect();
            w.sort_by(f64::total_cmp);
            let w_lo = ((a11 + a22 - disc.sqrt()) / (2.0 * p.m)).sqrt();
            let w_hi = ((a11 + a22 + disc.sqrt()) / (2.0 * p.m)).sqrt();
            assert!((w[0] - w_lo).abs() < 1e-8 * w_hi && (w[3] - w_hi).abs() < 1e-8 * w_hi);
        } else {
            assert!(disc < 0.0);
            // λ² = (−(a11 + a22) ± i√−disc)/(2m): Re λ = √((|z| + Re z)/2) for z = λ²
            let (zr, zi) = (-(a11 + a22) / (2.0 * p.m), (-disc).sqrt() / (2.0 * p.m));
            let re_expected = ((zr.hypot(zi) + zr) / 2.0).sqrt();
            assert!(
                max_re > 1e-6 * rho,
                "μ = {} > μ_c = {mu_c}: expected flutter, max Re λ = {max_re:e}",
                p.mu
            );
            assert!(
                (max_re - re_expected).abs() <= 1e-8 * rho,
                "growth rate {max_re} vs analytic {re_expected}"
            );
            assert!(
                ev.iter().all(|(_, i)| i.abs() > 1e-6 * rho),
                "flutter is oscillatory"
            );
        }
    }
}
