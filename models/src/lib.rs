//! Brake configurations of squeal, written in the model DSL, and the list of them that tests
//! iterate and the `squeal-registry` crate opens by name for the front ends.
pub mod hydraulics;
pub mod multi_stage;
pub mod multi_stage_hydraulic;
pub mod multi_stage_hydraulic_line;
pub mod multi_stage_pair;
pub mod negative_damping;
pub mod pad_disc;
pub mod single_wheel;
pub mod single_wheel_hydraulic;
pub mod supply_line;
pub mod wheel_pair;

pub use multi_stage::MultiStage;
pub use multi_stage_hydraulic::MultiStageHydraulic;
pub use multi_stage_hydraulic_line::MultiStageHydraulicLine;
pub use multi_stage_pair::MultiStagePair;
pub use negative_damping::NegativeDamping;
pub use pad_disc::PadDisc;
pub use single_wheel::SingleWheel;
pub use single_wheel_hydraulic::SingleWheelHydraulic;
pub use wheel_pair::WheelPair;

/// A computation generic over the model type, run by [`with_model`] for a model chosen at run
/// time (the CLI's `--model NAME`).
pub trait ModelVisitor {
    type Output;
    fn visit<M: squeal_runtime::Model>(self) -> Self::Output;
}

/// The registry: [`MODELS`] and [`with_model`] for the listed model types, in listing order.
macro_rules! registry {
    ($($model:ty),+ $(,)?) => {
        /// Every model of this crate: `(name, one-line description)`, in listing order.
        pub const MODELS: &[(&str, &str)] = &[$((
            <$model as squeal_runtime::Model>::NAME,
            <$model as squeal_runtime::Model>::DOC,
        )),+];

        /// Run `v` with the model called `name`; `None` if there is no such model (see
        /// [`MODELS`]).
        pub fn with_model<V: ModelVisitor>(name: &str, v: V) -> Option<V::Output> {
            $(
                if name == <$model as squeal_runtime::Model>::NAME {
                    return Some(v.visit::<$model>());
                }
            )+
            None
        }
    };
}

// Adding a model to squeal (the CLI, the benchmarks' and tests' loops over every model) is
// adding its type here.
registry!(
    SingleWheel,
    NegativeDamping,
    WheelPair,
    MultiStage,
    SingleWheelHydraulic,
    MultiStageHydraulic,
    MultiStagePair,
    MultiStageHydraulicLine,
    PadDisc
);

/// The model used when none is named.
pub const DEFAULT_MODEL: &str = "single_wheel";

/// Every model's instance names, `(model, instances)` (empty for a plain model): the
/// parameter-file loader's `squeal_input::params::Catalog`, so that a table named after an
/// instance of another model (`[fore]` in a file loaded for `single_wheel`) is recognized.
pub fn instance_catalog() -> Vec<(&'static str, &'static [&'static str])> {
    struct Instances;
    impl ModelVisitor for Instances {
        type Output = (&'static str, &'static [&'static str]);
        fn visit<M: squeal_runtime::Model>(self) -> Self::Output {
            use squeal_runtime::ParamSet as _;
            (M::NAME, M::Params::instances())
        }
    }
    MODELS
        .iter()
        .filter_map(|(name, _)| with_model(name, Instances))
        .collect()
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
        assert_eq!(with_model("single_wheel", Describe), Some((8, 1, 56)));
        assert_eq!(with_model("negative_damping", Describe), Some((1, 0, 12)));
        // 2 × 7 wheel DOFs + the shared y_lug; 2 wheel speeds; 56 − 3 shared + 2 × 3 own
        assert_eq!(with_model("wheel_pair", Describe), Some((15, 2, 59)));
        assert_eq!(with_model("no_such_model", Describe), None);
        let catalog = instance_catalog();
        assert_eq!(catalog.len(), MODELS.len());
        assert!(catalog.contains(&("wheel_pair", &["fore", "aft"][..])));
        assert!(catalog.contains(&("single_wheel", &[][..])));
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
            if k == squeal_input::params::MODEL_KEY {
                assert_eq!(v.as_str(), Some(M::NAME), "the file names its model");
                continue;
            }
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

    /// The wheel pair's defaults: the embedded (resolved) text, the source file with its `base`
    /// chain, and `Default` are the same parameter set; the lug is wheel_pair.toml's, the rest
    /// single_wheel.toml's.
    #[test]
    fn wheel_pair_defaults_resolve_base_and_instance_tables() {
        use squeal_input::params;
        let d = <WheelPair as Model>::Params::default();
        let text = WheelPair::default_toml().expect("embedded defaults");
        assert!(
            !text.lines().any(|l| l.trim_start().starts_with("base")),
            "self-contained (no `base` key): {text}"
        );
        let from_text: wheel_pair::WheelPairParams =
            params::load_toml(text, "embedded").expect("embedded text loads");
        assert_eq!(from_text, d);
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("params");
        let from_file: wheel_pair::WheelPairParams =
            params::load_toml_file(dir.join("wheel_pair.toml")).expect("file loads");
        assert_eq!(from_file, d);
        let sw = <SingleWheel as Model>::Params::default();
        assert_eq!((d.m_lug, d.C_lug, d.K_lug), (0.2, 20.0, 8.0e5));
        assert_eq!(d.get("fore.d_e"), Some(sw.d_e));
        assert_eq!(d.get("aft.K_rod"), Some(sw.K_rod));
        assert_eq!(d.get("d_e"), None, "d_e exists per instance only");
        assert_eq!(d.get("mu_brk"), Some(sw.mu_brk));
        // instance tables override the shared value, whatever the order in the file
        let mut p = d.clone();
        params::apply_toml_text(
            &mut p,
            "[aft]\nd_e = 7.0\n[geometry]\nd_e = 9.0\n",
            "t",
            None,
        )
        .unwrap();
        assert_eq!(
            (p.get("fore.d_e"), p.get("aft.d_e")),
            (Some(9.0), Some(7.0))
        );
        params::apply_set(&mut p, "d_e=6.5").unwrap();
        assert_eq!(
            (p.get("fore.d_e"), p.get("aft.d_e")),
            (Some(6.5), Some(6.5))
        );
        params::apply_set(&mut p, "aft.d_e=7.25").unwrap();
        assert_eq!(
            (p.get("fore.d_e"), p.get("aft.d_e")),
            (Some(6.5), Some(7.25))
        );
        let e = params::apply_toml_text(&mut p, "[aft]\nK_lug = 1.0\n", "t.toml", None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.toml:2")
                && e.contains("`K_lug` cannot be set for instance `aft`")
                && e.contains("R_e, d_e, K_rod"),
            "{e}"
        );
        // the stamped full set reads back
        let back: wheel_pair::WheelPairParams =
            params::load_toml(&params::to_toml(&p), "stamp").unwrap();
        assert_eq!(back, p);
    }

    /// Composition is exact: every row of the wheel pair's forces is the single-wheel row of
    /// its instance (with that instance's own parameters and the shared y_lug), and the lug row
    /// is Eq. 28 with both rod loads.
    #[test]
    fn wheel_pair_rows_are_single_wheel_rows() {
        use squeal_runtime::Regime;
        let mut p = <WheelPair as Model>::Params::default();
        *p.get_mut("aft.d_e").unwrap() = 6.0;
        *p.get_mut("fore.K_rod").unwrap() = 2.5e5;
        let names: Vec<&str> = WheelPair::dofs().iter().map(|d| d.name).collect();
        assert_eq!(names[0], "fore.x_s");
        assert_eq!(names[7], "aft.x_s");
        assert_eq!(names[14], "y_lug");
        assert_eq!(&names[15..], &["fore.omega_w", "aft.omega_w"]);
        let mut s = vec![0.0; WheelPair::N_STATE];
        for (i, x) in s.iter_mut().enumerate() {
            *x = 1e-3 * ((i * 7919 % 13) as f64 - 6.0);
        }
        s[30] = 41.0;
        s[31] = 42.5;
        let (mut f, mut r) = (vec![0.0; 15], vec![0.0; 2]);
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            WheelPair::forces(&p, regime, &s, &mut f, &mut r);
            let mut lug = -p.C_lug * s[15 + 14] - p.K_lug * s[14];
            for (k, inst) in ["fore", "aft"].into_iter().enumerate() {
                let mut sp = <SingleWheel as Model>::Params::default();
                for info in <SingleWheel as Model>::Params::info() {
                    let v = p
                        .get(info.name)
                        .or_else(|| p.get(&format!("{inst}.{}", info.name)))
                        .unwrap();
                    *sp.get_mut(info.name).unwrap() = v;
                }
                let mut ss = vec![0.0; 17];
                for j in 0..7 {
                    ss[j] = s[7 * k + j];
                    ss[8 + j] = s[15 + 7 * k + j];
                }
                ss[7] = s[14];
                ss[15] = s[29];
                ss[16] = s[30 + k];
                let (mut fs, mut rs) = (vec![0.0; 8], vec![0.0; 1]);
                SingleWheel::forces(&sp, regime, &ss, &mut fs, &mut rs);
                for j in 0..7 {
                    assert!(
                        (f[7 * k + j] - fs[j]).abs() <= 1e-12 * fs[j].abs().max(1.0),
                        "{inst} row {j}: {} vs {}",
                        f[7 * k + j],
                        fs[j]
                    );
                }
                assert!((r[k] - rs[0]).abs() <= 1e-12 * rs[0].abs().max(1.0));
                let mut out = vec![0.0; SingleWheel::output_info().len()];
                SingleWheel::outputs(&sp, regime, &ss, &mut out);
                let i_rod = SingleWheel::output_info()
                    .iter()
                    .position(|o| o.name == "F_rod")
                    .unwrap();
                lug += out[i_rod];
            }
            assert!(
                (f[14] - lug).abs() <= 1e-9 * lug.abs().max(1.0),
                "Eq. 28: {} vs {lug}",
                f[14]
            );
        }
        let outs: Vec<&str> = WheelPair::output_info().iter().map(|o| o.name).collect();
        assert!(
            outs.contains(&"fore.F_rod") && outs.contains(&"aft.F_n"),
            "{outs:?}"
        );
    }

    /// Each model declares what the analyses use of it (`analysis { ... }` in its text).
    #[test]
    fn models_declare_their_analysis_defaults() {
        use squeal_runtime::{AxisDefault, Regime};
        let a = SingleWheel::analysis();
        let ax = |name, start, stop, count| AxisDefault {
            name,
            start,
            stop,
            count,
        };
        assert_eq!(
            a.map,
            Some([ax("P_net", 100.0, 3000.0, 59), ax("mu_brk", 0.1, 0.7, 49)])
        );
        assert_eq!(a.sweep, Some(ax("P_net", 100.0, 3000.0, 59)));
        assert_eq!(a.signal, Some("F_rod"));
        assert_eq!(
            a.columns,
            [
                "F_rod",
                "F_n",
                "T",
                "M_b",
                "F_drag",
                "S",
                "contact_fraction"
            ]
        );
        assert!(a.pair.is_none());
        assert_eq!(
            (a.hints[0].lhs, a.hints[0].op, a.hints[0].rhs),
            ("T", ">", "F_drag * R_r")
        );
        assert_eq!(<SingleWheel as Model>::Params::MODEL, "single_wheel");
        assert!(<SingleWheel as Model>::Params::instances().is_empty());

        // hint_sides evaluates both sides at a state, as the outputs do
        let p = <SingleWheel as Model>::Params::default();
        let mut s = vec![0.0; SingleWheel::N_STATE];
        SingleWheel::initial_state(&p, &mut s);
        s[0] = 0.03;
        s[16] = 40.0;
        let mut out = vec![0.0; SingleWheel::output_info().len()];
        SingleWheel::outputs(&p, Regime::Linearized, &s, &mut out);
        let o = |n: &str| {
            out[SingleWheel::output_info()
                .iter()
                .position(|x| x.name == n)
                .unwrap()]
        };
        assert_eq!(
            (a.hints[1].lhs, a.hints[1].op, a.hints[1].rhs),
            ("F_hyd", "<=", "0")
        );
        let mut sides = [0.0; 4];
        SingleWheel::hint_sides(&p, Regime::Linearized, &s, &mut sides);
        assert_eq!((sides[2], sides[3]), (p.P_net * p.A_p, 0.0));
        assert_eq!(sides[..2], [o("T"), o("F_drag") * p.R_r]);
        assert_eq!(a.hints[0].holds(sides[0], sides[1]), sides[0] > sides[1]);

        let w = WheelPair::analysis();
        assert_eq!(w.signal, Some("fore.F_rod"));
        let pr = w.pair.expect("wheel_pair declares its pair");
        assert_eq!(
            (pr.instances, pr.phase, pr.load),
            (["fore", "aft"], "theta_s", Some("F_rod"))
        );
        assert_eq!(w.hints.len(), 2);
        assert_eq!(<WheelPair as Model>::Params::instances(), ["fore", "aft"]);
        assert_eq!(<WheelPair as Model>::Params::MODEL, "wheel_pair");

        let n = NegativeDamping::analysis();
        assert_eq!(
            n.map.map(|[x, y]| (x.name, y.name)),
            Some(("P_net", "mu_nd"))
        );
        assert_eq!(n.signal, Some("theta"));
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
        let f_rod = p.K_rod * (p.R_e * q[2] - p.d_e * q[1] + q[5] - q[7]); // Eq. 16 (docs/errata.md E6)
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
