//! Brake configurations of squeal, written in the model DSL, and the registry the CLI uses to
//! pick one by name.
pub mod negative_damping;
pub mod single_wheel;

pub use negative_damping::NegativeDamping;
pub use single_wheel::SingleWheel;

/// A computation generic over the model type, run by [`with_model`] for a model chosen at run
/// time (the CLI's `--model NAME`).
pub trait ModelVisitor {
    type Output;
    fn visit<M: squeal_runtime::Model>(self) -> Self::Output;
}

/// Every model of this crate: `(name, one-line description)`.
pub const MODELS: &[(&str, &str)] = &[
    (
        <SingleWheel as squeal_runtime::Model>::NAME,
        <SingleWheel as squeal_runtime::Model>::DOC,
    ),
    (
        <NegativeDamping as squeal_runtime::Model>::NAME,
        <NegativeDamping as squeal_runtime::Model>::DOC,
    ),
];

/// The model used when none is named.
pub const DEFAULT_MODEL: &str = "single_wheel";

/// Run `v` with the model called `name`; `None` if there is no such model (see [`MODELS`]).
pub fn with_model<V: ModelVisitor>(name: &str, v: V) -> Option<V::Output> {
    use squeal_runtime::Model;
    if name == SingleWheel::NAME {
        Some(v.visit::<SingleWheel>())
    } else if name == NegativeDamping::NAME {
        Some(v.visit::<NegativeDamping>())
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_runtime::{Model, ParamSet};

    struct Describe;
    impl ModelVisitor for Describe {
        type Output = (usize, usize, usize);
        fn visit<M: Model>(self) -> Self::Output {
            (M::N2, M::N1, M::Params::info().len())
        }
    }

    #[test]
    fn registry_finds_every_model_by_name() {
        assert_eq!(with_model("single_wheel", Describe), Some((8, 1, 55)));
        assert_eq!(with_model("negative_damping", Describe), Some((1, 0, 12)));
        assert_eq!(with_model("no_such_model", Describe), None);
        assert!(MODELS.iter().any(|(n, _)| *n == DEFAULT_MODEL));
        for (n, _) in MODELS {
            assert!(with_model(n, Describe).is_some(), "{n}");
        }
    }

    /// The embedded defaults file and the model text's defaults agree key by key.
    fn toml_matches_defaults<M: Model>(complete: bool) {
        let text = M::default_toml().expect("embedded defaults");
        let table: toml::Table = text.parse().expect("valid TOML");
        let p = M::Params::default();
        let mut n = 0;
        for (k, v) in &table {
            let entries: Vec<(&String, &toml::Value)> = match v {
                toml::Value::Table(t) => t.iter().collect(),
                other => vec![(k, other)],
            };
            for (key, val) in entries {
                let x = val
                    .as_float()
                    .or(val.as_integer().map(|i| i as f64))
                    .unwrap();
                let d = p
                    .get(key)
                    .unwrap_or_else(|| panic!("{}: unknown key {key}", M::NAME));
                assert_eq!(
                    x,
                    d,
                    "{}: `{key}` differs between TOML and model text",
                    M::NAME
                );
                n += 1;
            }
        }
        assert!(
            !complete || n == M::Params::info().len(),
            "{}: every parameter is in the file",
            M::NAME
        );
        assert!(p.validate().is_ok());
    }

    #[test]
    fn embedded_defaults_agree_with_the_model_text() {
        toml_matches_defaults::<SingleWheel>(true);
        // negative_damping.toml leaves P_net (the swept pressure) to the model text
        toml_matches_defaults::<NegativeDamping>(false);
    }

    #[test]
    fn single_wheel_matrices_are_those_of_eqs_20_to_28() {
        let p = <SingleWheel as Model>::Params::default();
        let n = 8;
        let mut k = vec![0.0; n * n];
        let mut c = vec![0.0; n * n];
        let mut m = vec![0.0; n];
        SingleWheel::stiffness_matrix(&p, &mut k);
        SingleWheel::damping_matrix(&p, &mut c);
        SingleWheel::mass_diag(&p, &mut m);
        // x_s, phi_s, theta_s, x_r, phi_r, y_axle, phi_axle, y_lug
        assert_eq!(
            m,
            [p.m_s, p.I_phi_s, p.I_theta, p.m_r, p.I_phi_r, p.m_axle, p.I_axle, p.m_lug]
        );
        let mut ke = vec![0.0; n * n];
        ke[n + 1] = p.K_phi_s; // Eq. 21
        ke[3 * n + 3] = p.K_rr; // Eq. 23
        ke[4 * n + 4] = p.K_phi_r + p.K_wk; // Eq. 24
        ke[4 * n + 6] = -p.K_wk;
        ke[6 * n + 4] = -p.K_wk; // Eq. 26
        ke[5 * n + 5] = p.K11; // Eq. 25
        ke[5 * n + 6] = p.K12;
        ke[6 * n + 5] = p.K12;
        ke[6 * n + 6] = p.K22 + p.K_wk;
        ke[7 * n + 7] = p.K_lug; // Eq. 28
        assert_eq!(k, ke);
        let mut ce = vec![0.0; n * n];
        ce[0] = p.C_xs;
        ce[n + 1] = p.C_phi_s;
        ce[2 * n + 2] = p.C_theta;
        ce[3 * n + 3] = p.C_xr;
        ce[4 * n + 4] = p.C_phi_r + p.C_wk;
        ce[4 * n + 6] = -p.C_wk;
        ce[6 * n + 4] = -p.C_wk;
        ce[5 * n + 5] = p.C_y_axle;
        ce[6 * n + 6] = p.C_phi_ax + p.C_wk;
        ce[7 * n + 7] = p.C_lug;
        assert_eq!(c, ce);
    }

    #[test]
    fn single_wheel_forces_follow_eqs_20_to_28() {
        use squeal_runtime::Regime;
        let p = <SingleWheel as Model>::Params::default();
        let mut s = vec![0.0; SingleWheel::N_STATE];
        SingleWheel::initial_state(&p, &mut s);
        assert_eq!(s[16], p.v / p.R_r, "omega_w init = v / R_r (free rolling)");
        // a compressed, slightly yawed state with rates
        let q = [0.03, 1e-4, 2e-4, 0.005, -1e-4, 1e-3, -2e-5, 3e-4];
        let v = [0.1, -0.01, 0.02, -0.05, 0.03, 0.2, -0.01, 0.05];
        s[..8].copy_from_slice(&q);
        s[8..16].copy_from_slice(&v);
        s[16] = 40.0;
        let (mut f, mut r) = (vec![0.0; 8], vec![0.0; 1]);
        SingleWheel::forces(&p, Regime::Linearized, &s, &mut f, &mut r);
        let mut out = vec![0.0; SingleWheel::output_info().len()];
        SingleWheel::outputs(&p, Regime::Linearized, &s, &mut out);
        let idx = |name: &str| {
            SingleWheel::output_info()
                .iter()
                .position(|x| x.name == name)
                .unwrap()
        };
        let o = |name: &str| out[idx(name)];
        let f_rod = p.K_rod * (p.R_e * q[2] - p.d_e * q[1] + q[5] - q[7]); // Eq. 16 (ERRATA)
        assert!((o("F_rod") - f_rod).abs() < 1e-9 * f_rod.abs());
        let slip = ((p.v - v[5]) - s[16] * p.R_r) / (p.v - v[5]); // Eq. 17
        assert!((o("S") - slip).abs() < 1e-14);
        let (f_n, m_b, t, f_drag) = (o("F_n"), o("M_b"), o("T"), o("F_drag"));
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0),
                "{what}: {a} vs {b}"
            )
        };
        // Eq. 20 (linearized: Coulomb -> C_eq_xs)
        close(
            f[0],
            p.P_net * p.A_p - f_n - p.C_xs * v[0] - p.C_eq_xs * v[0],
            "Eq. 20",
        );
        // Eq. 21
        close(
            f[1],
            f_rod * p.d_e + m_b - p.C_phi_s * v[1] - p.K_phi_s * q[1],
            "Eq. 21",
        );
        // Eq. 22
        close(
            f[2],
            t - f_rod * p.R_e - p.C_theta * v[2] - p.C_eq_theta * v[2],
            "Eq. 22",
        );
        // Eq. 23
        close(
            f[3],
            f_n - p.C_xr * v[3] - p.K_rr * q[3] - p.C_eq_xr * v[3],
            "Eq. 23",
        );
        // Eq. 24
        close(
            f[4],
            -m_b - (p.C_phi_r + p.C_wk) * v[4] + p.C_wk * v[6]
                - p.K_phi_r * q[4]
                - p.K_wk * (q[4] - q[6]),
            "Eq. 24",
        );
        // Eq. 25
        close(
            f[5],
            f_drag - f_rod - p.C_y_axle * v[5] - p.K11 * q[5] - p.K12 * q[6],
            "Eq. 25",
        );
        // Eq. 26
        close(
            f[6],
            -(p.C_phi_ax + p.C_wk) * v[6] + p.C_wk * v[4] - p.K12 * q[5] - p.K22 * q[6]
                + p.K_wk * (q[4] - q[6]),
            "Eq. 26",
        );
        // Eq. 28
        close(f[7], f_rod - p.C_lug * v[7] - p.K_lug * q[7], "Eq. 28");
        // Eq. 27
        close(r[0], (-t + f_drag * p.R_r) / p.I_w, "Eq. 27");
        // Nonlinear regime: Coulomb terms become mu |F| tanh(v/eps)
        SingleWheel::forces(&p, Regime::Nonlinear, &s, &mut f, &mut r);
        let mut out2 = vec![0.0; out.len()];
        SingleWheel::outputs(&p, Regime::Nonlinear, &s, &mut out2);
        let f_n = out2[idx("F_n")];
        let coul = p.mu_s * f_rod.abs() * (v[0] / p.v_eps).tanh();
        close(
            f[0],
            p.P_net * p.A_p - f_n - p.C_xs * v[0] - coul,
            "Eq. 20 nonlinear",
        );
    }

    #[test]
    fn negative_damping_effective_damping_is_eq_1_2() {
        use num_dual::Dual64;
        use squeal_runtime::Regime;
        let p = <NegativeDamping as Model>::Params::default();
        let r_eff = 2.0 / 3.0 * (p.R_o.powi(3) - p.R_i.powi(3)) / (p.R_o.powi(2) - p.R_i.powi(2));
        for (j, expected) in [
            (0, -p.R_e * p.R_e * p.K_rod), // −K_θ
            (
                1,
                -p.C_theta + 2.0 * p.N * p.mu_nd * p.A_p * p.P_net * r_eff,
            ), // Eq. 1–2
        ] {
            let mut s = [Dual64::from(0.01), Dual64::from(0.2)];
            s[j].eps = 1.0;
            let mut f = [Dual64::from(0.0)];
            NegativeDamping::forces(&p, Regime::Linearized, &s, &mut f, &mut []);
            assert!(
                (f[0].eps - expected).abs() <= 1e-12 * expected.abs(),
                "{j}: {} vs {expected}",
                f[0].eps
            );
        }
    }

    squeal_model_dsl::model! {
        /// Cantilever axle as a beam element (test model).
        pub model BeamAxle {
            name = "beam_axle";
            params {
                /// Axle bending stiffness.
                EI: "lb*in^2" = 2.0e9 (positive),
                /// Axle length to the wheel centre.
                L: "in" = 18.0 (positive),
                /// Mass.
                m: "lb*s^2/in" = 2.0 (positive),
                /// Inertia.
                I: "lb*in*s^2" = 170.0 (positive),
            }
            dofs { y: translation, phi: rotation }
            eq y { mass m; }
            eq phi { mass I; }
            beam ground -- (y, phi) EI = EI, L = L;
        }
    }

    #[test]
    fn beam_element_reproduces_the_single_wheel_axle_block() {
        let pb = <BeamAxle as Model>::Params::default();
        let mut k = [0.0; 4];
        BeamAxle::stiffness_matrix(&pb, &mut k);
        let (ei, l) = (pb.EI, pb.L);
        assert_eq!(
            k,
            [
                12.0 * ei / l.powi(3),
                -6.0 * ei / l.powi(2),
                -6.0 * ei / l.powi(2),
                4.0 * ei / l
            ]
        );
        // the single-wheel defaults are this cantilever (EI = 2e9 lb in², L = 18 in), rounded
        let p = <SingleWheel as Model>::Params::default();
        for (a, b) in [(k[0], p.K11), (k[1], p.K12), (k[3], p.K22)] {
            assert!((a - b).abs() < 1e-3 * b.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn validate_lists_every_violation() {
        let mut p = single_wheel::SingleWheelParams {
            R_i: 10.0,
            m_s: -1.0,
            K1: f64::NAN,
            ..Default::default()
        };
        let errs = p.validate().unwrap_err();
        assert_eq!(errs.len(), 3, "{errs:?}");
        assert!(errs
            .iter()
            .any(|e| e.contains("`m_s` = -1") && e.contains("positive")));
        assert!(errs
            .iter()
            .any(|e| e.contains("`K1`") && e.contains("not a finite")));
        assert!(errs.iter().any(|e| e.contains("R_i < R_o")
            && e.contains("R_i = 10 in")
            && e.contains("R_o = 9.5 in")));
        assert_eq!(p.get("R_i"), Some(10.0));
        *p.get_mut("R_i").unwrap() = 5.5;
        assert_eq!(p.get("no_such"), None);
    }
}
