//! Euler–Bernoulli `beam` elements with `mass = ρA` (consistent mass) and `damping = β`
//! (β·K_e): K, C and M of a cantilever and of a free beam against closed forms — static
//! deflections (exact for Hermite elements), the rigid-body mass and inertia of M, C = β K, and
//! the cantilever's natural frequencies through the runtime (M factored once, M⁻¹ through the
//! factor in the Jacobian).
use squeal_runtime::cholesky::{cholesky_factor, cholesky_solve};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{eigen, Model, ParamSet, Regime};

squeal_model_dsl::model! {
    /// A cantilever of N equal beam elements, clamped at z = 0.
    pub model Cantilever {
        name = "cantilever";
        const N = 4;
        params {
            /// Bending stiffness.
            EI: "lb*in^2" = 2.0e6 (positive),
            /// Element length.
            L: "in" = 5.0 (positive),
            /// Mass per length.
            rhoA: "lb*s^2/in^2" = 3.0e-3 (positive),
            /// Stiffness-proportional damping.
            beta: "s" = 0.0 (nonneg),
        }
        dofs {
            /// Deflection of node k (z = k L).
            y[k in 1..=N]: translation,
            /// Slope dy/dz of node k.
            s[k in 1..=N]: rotation,
        }
        beam ground -- (y[1], s[1]) EI = EI, L = L, mass = rhoA, damping = beta;
        for k in 1..=N - 1 {
            beam (y[k], s[k]) -- (y[k + 1], s[k + 1]) EI = EI, L = L, mass = rhoA, damping = beta;
        }
        eq y[k in 1..=N] { mass 0.0; }
        eq s[k in 1..=N] { mass 0.0; }
    }
}

squeal_model_dsl::model! {
    /// A free beam of two elements of different lengths, with a point mass at node 1.
    pub model Free {
        name = "free";
        params {
            /// Bending stiffness.
            EI: "lb*in^2" = 2.0e6 (positive),
            /// Element lengths.
            L[k in 1..=2]: "in" = [4.0, 6.0] (positive),
            /// Mass per length.
            rhoA: "lb*s^2/in^2" = 3.0e-3 (positive),
            /// Point mass at node 1.
            m1: "lb*s^2/in" = 0.5 (positive),
        }
        dofs { y[k in 1..=3]: translation, s[k in 1..=3]: rotation }
        for k in 1..=2 {
            beam (y[k], s[k]) -- (y[k + 1], s[k + 1]) EI = EI, L = L[k], mass = rhoA;
        }
        eq y[k in 1..=3] { mass m1 if k == 1; mass 0.0 if k > 1; }
        eq s[k in 1..=3] { mass 0.0; }
    }
}

fn matrix<M: Model>(p: &M::Params, f: fn(&M::Params, &mut [f64])) -> Vec<f64> {
    let mut out = vec![0.0; M::N2 * M::N2];
    f(p, &mut out);
    out
}

/// Solve K u = f for the cantilever (K is symmetric positive definite once clamped).
fn solve(k: &[f64], n: usize, f: &[f64]) -> Vec<f64> {
    let mut l = k.to_vec();
    cholesky_factor(&mut l, n).unwrap();
    let mut u = f.to_vec();
    cholesky_solve(&l, n, &mut u);
    u
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn cantilever_statics_are_the_closed_form_deflections() {
    let p = <Cantilever as Model>::Params::default();
    let (ei, l) = (p.get("EI").unwrap(), p.get("L").unwrap());
    let n = 4;
    let len = n as f64 * l;
    let k = matrix::<Cantilever>(&p, Cantilever::stiffness_matrix);
    // DOF order: y[1..=4], s[1..=4]
    // tip load P: y(z) = P z² (3ℓ − z) / (6 EI), y'(z) = P z (2ℓ − z) / (2 EI)
    let pl = 100.0;
    let mut f = vec![0.0; 2 * n];
    f[n - 1] = pl;
    let u = solve(&k, 2 * n, &f);
    for node in 1..=n {
        let z = node as f64 * l;
        let (y, s) = (u[node - 1], u[n + node - 1]);
        let (yw, sw) = (
            pl * z * z * (3.0 * len - z) / (6.0 * ei),
            pl * z * (2.0 * len - z) / (2.0 * ei),
        );
        assert!(
            close(y, yw, 1e-11) && close(s, sw, 1e-11),
            "tip load, node {node}: {y} {s} vs {yw} {sw}"
        );
    }
    // tip moment M0: y = M0 z² / (2 EI), y' = M0 z / EI
    let m0 = 250.0;
    let mut f = vec![0.0; 2 * n];
    f[2 * n - 1] = m0;
    let u = solve(&k, 2 * n, &f);
    for node in 1..=n {
        let z = node as f64 * l;
        let (y, s) = (u[node - 1], u[n + node - 1]);
        let (yw, sw) = (m0 * z * z / (2.0 * ei), m0 * z / ei);
        assert!(
            close(y, yw, 1e-11) && close(s, sw, 1e-11),
            "tip moment, node {node}: {y} {s} vs {yw} {sw}"
        );
    }
}

#[test]
fn beam_damping_is_beta_times_the_beam_stiffness() {
    let mut p = <Cantilever as Model>::Params::default();
    *p.get_mut("beta").unwrap() = 2.5e-4;
    let k = matrix::<Cantilever>(&p, Cantilever::stiffness_matrix);
    let c = matrix::<Cantilever>(&p, Cantilever::damping_matrix);
    for (ci, ki) in c.iter().zip(&k) {
        assert!(
            (ci - 2.5e-4 * ki).abs() <= 1e-15 * ki.abs(),
            "{ci} vs β·{ki}"
        );
    }
    assert!(k.iter().filter(|v| **v != 0.0).count() > 2 * 4);
}

#[test]
fn consistent_mass_matrix_has_the_rigid_body_mass_and_inertia() {
    const { assert!(!Free::MASS_DIAGONAL && !Cantilever::MASS_DIAGONAL) };
    let p = <Free as Model>::Params::default();
    let (rho_a, m1) = (p.get("rhoA").unwrap(), p.get("m1").unwrap());
    let (l1, l2) = (p.get("L[1]").unwrap(), p.get("L[2]").unwrap());
    let m = matrix::<Free>(&p, Free::mass_matrix);
    let k = matrix::<Free>(&p, Free::stiffness_matrix);
    let n = 6;
    // symmetric, diagonal = mass_diag
    let mut d = vec![0.0; n];
    Free::mass_diag(&p, &mut d);
    for i in 0..n {
        assert_eq!(m[i * n + i], d[i]);
        for j in 0..n {
            assert!((m[i * n + j] - m[j * n + i]).abs() <= 1e-15 * m[i * n + i]);
        }
    }
    let quad = |u: &[f64], a: &[f64]| -> f64 {
        (0..n)
            .map(|i| (0..n).map(|j| u[i] * a[i * n + j] * u[j]).sum::<f64>())
            .sum()
    };
    // rigid translation (y = 1, s = 0) and rigid rotation about node 1 (y = z, s = 1)
    let len = l1 + l2;
    let trans = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
    let rot = [0.0, l1, len, 1.0, 1.0, 1.0];
    assert!(
        close(quad(&trans, &m), rho_a * len + m1, 1e-14),
        "{}",
        quad(&trans, &m)
    );
    assert!(
        close(quad(&rot, &m), rho_a * len.powi(3) / 3.0, 1e-14),
        "{}",
        quad(&rot, &m)
    );
    // both are free of strain: K u = 0
    for u in [trans, rot] {
        for i in 0..n {
            let r: f64 = (0..n).map(|j| k[i * n + j] * u[j]).sum();
            assert!(r.abs() < 1e-9 * k[i * n + i], "K·rigid = {r}");
        }
    }
}

#[test]
fn cantilever_frequencies_through_the_factored_mass_matrix() {
    // ω_r = (β_r ℓ)² √(EI / (ρA ℓ⁴)); consistent-mass Hermite elements converge from above
    let p = <Cantilever as Model>::Params::default();
    let (ei, l, rho_a) = (
        p.get("EI").unwrap(),
        p.get("L").unwrap(),
        p.get("rhoA").unwrap(),
    );
    let len = 4.0 * l;
    let mut ws = Workspace::<Cantilever>::new(p).unwrap();
    let ns = Cantilever::N_STATE;
    let mut a = vec![0.0; ns * ns];
    ws.jacobian(Regime::Linearized, &vec![0.0; ns], &mut a)
        .unwrap();
    let mut w: Vec<f64> = eigen::eigenvalues(&a, ns)
        .unwrap()
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| {
            assert!(z.re.abs() < 1e-6 * z.im, "undamped: {z}");
            z.im
        })
        .collect();
    w.sort_by(f64::total_cmp);
    assert_eq!(w.len(), 8);
    for (r, (bl, tol)) in [(1.875_104_068_711_961, 1e-4), (4.694_091_132_974_175, 2e-3)]
        .into_iter()
        .enumerate()
    {
        let exact = bl * bl * (ei / (rho_a * len.powi(4))).sqrt();
        assert!(
            w[r] >= exact * (1.0 - 1e-12) && close(w[r], exact, tol),
            "mode {}: {} vs {exact}",
            r + 1,
            w[r]
        );
    }
    // the RHS applies the same M⁻¹: f(s) = A s for this linear model
    let s: Vec<f64> = (0..ns).map(|i| 1e-3 * (i as f64 + 1.0).sin()).collect();
    let mut f = vec![0.0; ns];
    ws.rhs(Regime::Nonlinear, &s, &mut f);
    for i in 0..ns {
        let want: f64 = (0..ns).map(|j| a[i * ns + j] * s[j]).sum();
        assert!(
            (f[i] - want).abs() <= 1e-9 * want.abs().max(1e-6),
            "row {i}: {} vs {want}",
            f[i]
        );
    }
}
