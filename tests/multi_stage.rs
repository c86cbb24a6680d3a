//! The multi-stage brake (models/src/multi_stage.rs, docs/multi_stage.md): equilibrium facts of
//! the heat stack at random parameter sets, and its non-diagonal (consistent beam) mass matrix.
//! The Jacobian-vs-finite-differences check runs for it in tests/jacobian_fd.rs (every model
//! of the registry).

use squeal_models::MultiStage;
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::Rng;

fn output(name: &str) -> usize {
    MultiStage::output_info()
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

/// At the operating point every face carries the hydraulic force (the stack is a chain of
/// elements in axial equilibrium, docs/multi_stage.md §3 "Equilibrium facts") and the brake
/// torque is the sum of the ten face torques — at random pressures, friction levels and
/// per-face contact stiffnesses.
#[test]
fn every_face_carries_the_hydraulic_force_and_the_torque_is_their_sum() {
    let mut rng = Rng(0x6d75_6c74_6973_7467);
    let n_f = (1..)
        .take_while(|j| {
            MultiStage::output_info()
                .iter()
                .any(|o| o.name == format!("face[{j}].F_n"))
        })
        .count();
    assert_eq!(n_f, 10, "N_rot = 5: ten friction faces");
    for case in 0..6 {
        let mut p = <MultiStage as Model>::Params::default();
        if case > 0 {
            *p.get_mut("P_net").unwrap() = rng.range(80.0, 700.0);
            *p.get_mut("mu_brk").unwrap() = rng.range(0.1, 0.5);
            for j in 1..=n_f {
                *p.get_mut(&format!("K1[{j}]")).unwrap() *= rng.range(0.5, 2.0);
                *p.get_mut(&format!("mu_scale[{j}]")).unwrap() = rng.range(0.8, 1.2);
            }
        }
        let mut solver = EquilibriumSolver::<MultiStage>::from_params(p.clone()).unwrap();
        let op = solver
            .solve_nominal(&NewtonOptions::default())
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        let mut out = vec![0.0; MultiStage::output_info().len()];
        MultiStage::outputs(&p, Regime::Linearized, &op.state, &mut out);
        let f_hyd: f64 = out[output("F_hyd")];
        assert!(f_hyd > 0.0);
        let mut t_sum = 0.0f64;
        for j in 1..=n_f {
            let f_n: f64 = out[output(&format!("face[{j}].F_n"))];
            assert!(
                (f_n - f_hyd).abs() <= 1e-7 * f_hyd,
                "case {case}: face[{j}].F_n = {f_n}, F_hyd = {f_hyd}"
            );
            t_sum += out[output(&format!("face[{j}].T"))];
        }
        let t: f64 = out[output("T")];
        assert!(
            (t - t_sum).abs() <= 1e-12 * t.abs(),
            "case {case}: T = {t} vs Σ = {t_sum}"
        );
        assert!(
            t > 0.0,
            "case {case}: the brake torque opposes the wheel's rotation"
        );
    }
}

/// The torque tube and axle have consistent beam mass: M is symmetric, not diagonal, and
/// positive definite (the runtime factors it), and the text's families unrolled to 40 DOFs.
#[test]
fn mass_matrix_is_symmetric_positive_definite_and_not_diagonal() {
    const { assert!(!MultiStage::MASS_DIAGONAL) };
    assert_eq!((MultiStage::N2, MultiStage::N1), (40, 1));
    let p = <MultiStage as Model>::Params::default();
    let n = MultiStage::N2;
    let mut m = vec![0.0; n * n];
    MultiStage::mass_matrix(&p, &mut m);
    let mut d = vec![0.0; n];
    MultiStage::mass_diag(&p, &mut d);
    let mut off = 0;
    for i in 0..n {
        assert_eq!(m[i * n + i], d[i]);
        for j in 0..n {
            assert_eq!(m[i * n + j], m[j * n + i], "M[{i}][{j}]");
            off += usize::from(i != j && m[i * n + j] != 0.0);
        }
    }
    assert!(off > 0);
    squeal_runtime::jacobian::Workspace::<MultiStage>::new(p).expect("M is positive definite");
}

/// The paper's primary squeal (Sec. IV.A, Fig. 4) at the embedded defaults
/// (models/params/multi_stage.toml): at low pressure and high friction the primary operating
/// point has an unstable mode at 140–250 Hz dominated by the piston-housing torsion θ_s, and at
/// high pressure the same friction level is stable. Fails if the defaults, the stack coupling or
/// the mass matrix move the squeal mode out of the band or make it another DOF's.
#[test]
fn defaults_show_primary_squeal_at_low_pressure_and_stability_at_high_pressure() {
    use squeal_analysis::Study;
    let at = |p_net: f64, mu: f64| {
        Study::<MultiStage>::resolve(
            None,
            &[("P_net".to_string(), p_net), ("mu_brk".to_string(), mu)],
        )
        .unwrap()
    };
    for (p_net, mu) in [(200.0, 0.4), (150.0, 0.3), (300.0, 0.6)] {
        let sets = at(p_net, mu).modes().unwrap();
        let primary = sets
            .iter()
            .find(|s| s.point.primary)
            .expect("a primary point");
        let unstable: Vec<_> = primary.modes.iter().filter(|m| m.eigen.re > 0.0).collect();
        assert_eq!(
            unstable.len(),
            1,
            "P_net={p_net} mu={mu}: {} unstable",
            unstable.len()
        );
        let m = unstable[0];
        assert!(
            (140.0..=250.0).contains(&m.eigen.freq_hz),
            "P_net={p_net} mu={mu}: {} Hz",
            m.eigen.freq_hz
        );
        assert_eq!(
            m.dominant_dofs(&primary.dofs).first().map(String::as_str),
            Some("theta_s"),
            "P_net={p_net} mu={mu}"
        );
    }
    for (p_net, mu) in [(800.0, 0.3), (600.0, 0.2)] {
        let sets = at(p_net, mu).modes().unwrap();
        let primary = sets
            .iter()
            .find(|s| s.point.primary)
            .expect("a primary point");
        assert!(
            primary.modes.iter().all(|m| m.eigen.re < 0.0),
            "P_net={p_net} mu={mu} should be stable"
        );
    }
}
