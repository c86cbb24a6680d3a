//! Indexed families compile and run: flattened public names (`x[2]`, `face[1].T`, `k[2]`),
//! the same text reused with another size (`Stack(N = 2)`), and the force code against the
//! equations written out by hand. (Parameter files and `--set` on such families are the input
//! layer's: input/tests/families.rs.)
use squeal_runtime::{Model, ParamSet, Regime};

squeal_model_dsl::model! {
    component
    /// A stack of N masses on springs, with a contact patch between neighbours.
    pub model Stack {
        name = "stack";
        const N = 3;
        params {
            /// Link stiffness.
            k[i in 1..=N - 1]: "lb/in" = 10.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 2.0 (positive),
            /// Yaw inertia.
            J: "lb*in*s^2" = 2.0 (positive),
            /// Contact stiffness (stress per compression).
            K_c: "lb/in^3" = 100.0 (positive),
        }
        dofs {
            /// Axial displacement.
            x[i in 1..=N]: translation, init = 0.01 * i,
            /// Yaw.
            phi[i in 1..=N]: rotation,
        }
        /// Link load.
        let F[j in 1..=N - 1]: "lb" = k[j] * (x[j] - x[j + 1]);
        contact face[j in 1..=N - 1] {
            faces = (x[j], phi[j]), (x[j + 1], phi[j + 1]);
            annulus = 1.0..2.0;
            stress = K_c * x;
            friction = 0.5;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        /// Total friction torque.
        let T_tot: "lb*in" = sum(j in 1..=N - 1, face[j].T);
        eq x[i in 1..=N] {
            mass m;
            force -F[i] if i < N;
            force F[i - 1] if i > 1;
        }
        eq phi[i in 1..=N] { mass J; spring 1.0; }
    }
    /// Two stacks, the first with two elements.
    pub model Pair {
        name = "pair";
        instance a = Stack(N = 2);
        instance b = Stack;
        own k;
    }
}

squeal_model_dsl::model! {
    /// The stack on its own.
    pub model Single {
        name = "single";
        const N = 3;
        params {
            /// Link stiffness.
            k[i in 1..=N - 1]: "lb/in" = 10.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 2.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] {
            mass m;
            spring k[i] to x[i + 1] if i < N;
        }
    }
}

#[test]
fn flattened_names() {
    let names: Vec<&str> = Pair::dofs().iter().map(|d| d.name).collect();
    assert_eq!(
        names,
        [
            "a.x[1]", "a.x[2]", "a.phi[1]", "a.phi[2]", "b.x[1]", "b.x[2]", "b.x[3]", "b.phi[1]",
            "b.phi[2]", "b.phi[3]"
        ]
    );
    let ps: Vec<&str> = <Pair as Model>::Params::info()
        .iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(ps, ["m", "J", "K_c", "a.k[1]", "b.k[1]", "b.k[2]"]);
    let outs: Vec<&str> = Pair::output_info().iter().map(|o| o.name).collect();
    assert_eq!(
        &outs[..5],
        [
            "a.F[1]",
            "a.face[1].F_n",
            "a.face[1].M_b",
            "a.face[1].T",
            "a.T_tot"
        ]
    );
}

#[test]
fn forces_and_outputs_match_the_equations_by_hand() {
    // forces of the plain stack: springs k[i] between x[i] and x[i+1]
    let mut sp = <Single as Model>::Params::default();
    *sp.get_mut("k[2]").unwrap() = 20.0;
    let mut st = [0.0; 6];
    st[..3].copy_from_slice(&[0.1, 0.3, -0.2]);
    let (mut f, mut z) = ([0.0f64; 3], [0.0f64; 0]);
    Single::forces(&sp, Regime::Nonlinear, &st, &mut f, &mut z);
    let want = [
        -10.0 * (0.1 - 0.3),
        10.0 * (0.1 - 0.3) - 20.0 * (0.3 + 0.2),
        20.0 * (0.3 + 0.2),
    ];
    for (a, b) in f.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{f:?} vs {want:?}");
    }
    // the stack component inside the pair: outputs by hand
    let p = <Pair as Model>::Params::default();
    let mut st = vec![0.0; Pair::N_STATE];
    Pair::initial_state(&p, &mut st);
    assert_eq!(&st[..2], [0.01, 0.02]);
    let mut out = vec![0.0; Pair::output_info().len()];
    Pair::outputs(&p, Regime::Linearized, &st, &mut out);
    assert!((out[0] - 10.0 * (0.01 - 0.02)).abs() < 1e-15, "a.F[1]");
}

squeal_model_dsl::model! {
    /// Three plates with two friction faces whose stress and friction are family parameters,
    /// and Coulomb terms switched per element by a condition after their options.
    pub model Faces {
        name = "faces";
        const N = 3;
        params {
            /// Constant contact stress of face j.
            K0[j in 1..=N - 1]: "psi" = [10.0, 30.0],
            /// Per-face friction multiplier.
            mu[j in 1..=N - 1]: "-" = [0.5, 0.25] (nonneg),
            /// Coulomb force.
            F_c: "lb" = 4.0 (nonneg),
            /// Equivalent damper of the Coulomb term.
            C_eq: "lb*s/in" = 7.0 (nonneg),
            /// Regularization width.
            v_eps: "in/s" = 0.01 (positive),
        }
        dofs { x[i in 1..=N]: translation, phi[i in 1..=N]: rotation }
        contact face[j in 1..=N - 1] {
            faces = (x[j], phi[j]), (x[j + 1], phi[j + 1]);
            annulus = 1.0..2.0;
            stress = K0[j];
            friction = 2.0 * mu[j];
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        eq x[i in 1..=N] {
            mass 1.0;
            coulomb F_c, eps = v_eps, equiv = C_eq if i > 1;
            force face[i - 1].F_n if i > 1;
        }
        eq phi[i in 1..=N] { mass 1.0; }
    }
}

#[test]
fn family_params_in_contacts_and_conditional_coulomb_lines() {
    use std::f64::consts::PI;
    let p = <Faces as Model>::Params::default();
    let mut st = vec![0.0; Faces::N_STATE];
    st[Faces::N2] = 1.0; // der(x[1])
    st[Faces::N2 + 1] = 2.0; // der(x[2])
    let mut out = vec![0.0; Faces::output_info().len()];
    Faces::outputs(&p, Regime::Linearized, &st, &mut out);
    let names: Vec<&str> = Faces::output_info().iter().map(|o| o.name).collect();
    assert_eq!(
        names,
        [
            "face[1].F_n",
            "face[1].M_b",
            "face[1].T",
            "face[2].F_n",
            "face[2].M_b",
            "face[2].T"
        ]
    );
    // uniform stress K0[j] on the annulus 1..2: F_n = K0 π (R_o² − R_i²), T = μ K0 2π/3 (R_o³ − R_i³)
    for (j, (k0, mu)) in [(10.0, 0.5), (30.0, 0.25)].into_iter().enumerate() {
        let (f_n, t) = (out[3 * j], out[3 * j + 2]);
        assert!(
            (f_n - k0 * PI * 3.0).abs() < 1e-10 * f_n,
            "face[{}].F_n = {f_n}",
            j + 1
        );
        assert!(
            (t - 2.0 * mu * k0 * 2.0 * PI / 3.0 * 7.0).abs() < 1e-10 * t,
            "face[{}].T = {t}",
            j + 1
        );
    }
    // Coulomb on x[2], x[3] only: linearized, its equivalent damper C_eq·v
    let (mut f, mut z) = ([0.0f64; 6], [0.0f64; 0]);
    Faces::forces(&p, Regime::Linearized, &st, &mut f, &mut z);
    assert!(f[0].abs() < 1e-12, "x[1] has no Coulomb term: {}", f[0]);
    assert!(
        (f[1] - (out[0] - 7.0 * 2.0)).abs() < 1e-10,
        "x[2]: {}",
        f[1]
    );
    assert!((f[2] - out[3]).abs() < 1e-10, "x[3] at rest: {}", f[2]);
}
