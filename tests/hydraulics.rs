//! The brake hydraulics of Appendix A (models/src/hydraulics.rs, docs/hydraulics.md) composed
//! with single_wheel (models/src/single_wheel_hydraulic.rs), multi_stage
//! (models/src/multi_stage_hydraulic.rs) and, with the supply line, multi_stage again
//! (models/src/multi_stage_hydraulic_line.rs): the steady state, the reductions to the hosts, the
//! reactions and the energy of the composites, the friction laws and their equivalent
//! resistances, the unsteady friction against Womersley's solution, per-passage orifices and
//! per-cavity volumes, the range of the time histories, and the findings of §9. The
//! Jacobian-vs-finite-differences check runs for every composite in analysis/tests/every_model/jacobian_fd.rs (every
//! model of the registry); the supply line against the transmission-line solution is in
//! models/src/supply_line.rs.

use std::ops::ControlFlow;
use std::path::Path;

use squeal_analysis::modes::ModeSet;
use squeal_analysis::simulate::{
    initial_state, primary_operating_point, simulate, NullSink, SimRequest, Start,
    MODE_START_STATE_FRACTION,
};
use squeal_analysis::state_names::state_names;
use squeal_analysis::{Silent, Study};
use squeal_models::{
    MultiStage, MultiStageHydraulic as Msh, MultiStageHydraulicLine as Mshl, SingleWheel,
    SingleWheelHydraulic as Swh,
};
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::integrate::{rk4, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::line::{womersley_impedance, Cx};
use squeal_testkit::Rng;

type P = <Swh as Model>::Params;
/// Pistons on the ring (the component's `N_p`).
const N_P: usize = 6;
/// Terms of the unsteady-friction sum (the component's `N_w`).
const N_W: usize = 5;
/// The fluid's passage velocities.
const FLOWS: [&str; 7] = ["V_01", "V[1]", "V[2]", "V[3]", "V[4]", "V[5]", "V_N0"];

fn params_file(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/params")
        .join(name)
}

fn sets(p_net: f64, mu: f64) -> Vec<(String, f64)> {
    vec![("P_net".to_string(), p_net), ("mu_brk".to_string(), mu)]
}

/// Index of a state component by name (`x_s`, `x_s_dot`, `p[3]`, `V_01`).
fn si<M: Model>(name: &str) -> usize {
    state_names::<M>()
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("{}: no state {name}", M::NAME))
}

/// An output of model `M` at `s`.
fn out<M: Model>(p: &M::Params, regime: Regime, s: &[f64], name: &str) -> f64 {
    let mut o = vec![0.0; M::output_info().len()];
    M::outputs(p, regime, s, &mut o);
    let i = M::output_info()
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("{}: no output {name}", M::NAME));
    o[i]
}

fn output(p: &P, regime: Regime, s: &[f64], name: &str) -> f64 {
    out::<Swh>(p, regime, s, name)
}

/// Set a parameter, or every element of a family (`d_or` sets `d_or[1]` … `d_or[5]`).
fn set<Q: ParamSet>(p: &mut Q, name: &str, v: f64) {
    if let Some(x) = p.get_mut(name) {
        *x = v;
        return;
    }
    let mut k = 1;
    while let Some(x) = p.get_mut(&format!("{name}[{k}]")) {
        *x = v;
        k += 1;
    }
    assert!(k > 1, "no parameter {name}");
}

/// The host's parameters taken from a composite's (shared by name).
fn host_params<H: Model, Q: ParamSet>(p: &Q) -> H::Params {
    let mut hp = H::Params::default();
    for info in H::Params::info() {
        *hp.get_mut(info.name).unwrap() = p.get(info.name).unwrap();
    }
    hp
}

fn single_wheel_params(p: &P) -> <SingleWheel as Model>::Params {
    host_params::<SingleWheel, P>(p)
}

/// Random hydraulic parameters (and pressure, friction) inside their constraints: per-passage
/// orifices and per-cavity volumes each drawn on their own.
fn random_hydraulics<Q: ParamSet + Default>(rng: &mut Rng, uneven: bool) -> Q {
    loop {
        let mut p = Q::default();
        set(&mut p, "P_net", rng.range(80.0, 3000.0));
        set(&mut p, "mu_brk", rng.range(0.1, 0.7));
        set(&mut p, "B_e", rng.range(2e4, 3e5));
        for i in 1..=N_P {
            set(&mut p, &format!("vol_cav[{i}]"), rng.range(0.5, 4.0));
        }
        set(&mut p, "c_ph", rng.range(0.0, 1e-6));
        set(&mut p, "r_p", rng.range(6.7, 8.3));
        set(&mut p, "theta_0", rng.range(0.0, 6.3));
        let dd = rng.range(0.1, 0.5);
        set(&mut p, "D_L", dd);
        set(&mut p, "L_L", rng.range(1.0, 10.0));
        for i in 1..N_P {
            set(&mut p, &format!("d_or[{i}]"), dd * rng.range(0.05, 1.0));
        }
        let dd = rng.range(0.1, 0.5);
        set(&mut p, "D_L0", dd);
        set(&mut p, "L_L0", rng.range(1.0, 10.0));
        for k in 1..=2 {
            set(&mut p, &format!("d_in[{k}]"), dd * rng.range(0.05, 1.0));
        }
        set(&mut p, "C_D", rng.range(0.5, 0.9));
        set(&mut p, "C_lam", rng.range(1.0, 100.0));
        set(&mut p, "C_zk", rng.range(0.0, 2.0));
        set(&mut p, "U_ring", rng.range(0.0, 50.0));
        set(&mut p, "U_inlet", rng.range(0.0, 50.0));
        if uneven {
            for i in 1..=N_P {
                set(&mut p, &format!("dtheta_p[{i}]"), rng.range(-0.3, 0.3));
            }
        }
        if p.validate().is_ok() {
            return p;
        }
    }
}

/// At the operating point every cavity holds the supply pressure, no fluid moves (the unsteady
/// friction states are at rest too), the pistons push with P_net·A_p (Eq. 15 recovered from A9)
/// and, for equally spaced pistons, without a yaw moment (A10); the mechanical state is
/// single_wheel's (docs/hydraulics.md §3) — for uneven spacing as well, since the housing that
/// holds the pistons yaws with the plate (φ_s) and the moments on the two cancel.
#[test]
fn steady_state_is_the_supply_pressure_at_random_parameters() {
    let mut rng = Rng(0x6879_6472_6f73_7461);
    for case in 0..12 {
        let uneven = case >= 8;
        let p: P = random_hydraulics(&mut rng, uneven);
        let p_net = p.get("P_net").unwrap();
        let a_p = p.get("A_p").unwrap();
        let mut solver = EquilibriumSolver::<Swh>::from_params(p.clone()).unwrap();
        let op = solver
            .solve_nominal(&NewtonOptions::default())
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        let s = &op.state;
        for i in 1..=N_P {
            let pi = s[si::<Swh>(&format!("p[{i}]"))];
            assert!(
                (pi - p_net).abs() <= 1e-10 * p_net,
                "case {case}: p[{i}] = {pi}, P_net = {p_net}"
            );
        }
        for (k, name) in state_names::<Swh>().iter().enumerate() {
            if FLOWS.contains(&name.as_str()) || name.starts_with("zf") {
                assert!(s[k].abs() <= 1e-9, "case {case}: {name} = {}", s[k]);
            }
        }
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let f_pist = output(&p, regime, s, "F_pist");
            assert!(
                (f_pist - p_net * a_p).abs() <= 1e-10 * p_net * a_p,
                "case {case}: F_pist = {f_pist}, P_net A_p = {}",
                p_net * a_p
            );
            assert_eq!(output(&p, regime, s, "F_hyd"), 0.0, "no external load");
            let m_hyd = output(&p, regime, s, "M_hyd");
            let r_p = p.get("r_p").unwrap();
            let expected = if uneven {
                -p_net * a_p / N_P as f64
                    * r_p
                    * (1..=N_P)
                        .map(|i| output(&p, regime, s, &format!("theta_p[{i}]")).sin())
                        .sum::<f64>()
            } else {
                0.0
            };
            assert!(
                (m_hyd - expected).abs() <= 1e-10 * p_net * a_p * r_p,
                "case {case}: M_hyd = {m_hyd}, expected {expected}"
            );
            assert_eq!(output(&p, regime, s, "Q_0"), 0.0);
        }
        // the mechanical part is single_wheel's operating point
        let sp = single_wheel_params(&p);
        let mut sw = EquilibriumSolver::<SingleWheel>::from_params(sp).unwrap();
        let q = sw.solve_nominal(&NewtonOptions::default()).unwrap().state;
        for (k, x) in q.iter().enumerate() {
            assert!(
                (s[k] - x).abs() <= 1e-8 * x.abs().max(1e-6),
                "case {case}: {} = {} vs single_wheel {x}",
                state_names::<SingleWheel>()[k],
                s[k]
            );
        }
    }
}

/// Eigenvalues of the primary operating point, `(re, im)` with im ≥ 0.
fn eigenvalues<M: Model>(file: Option<&Path>, p_net: f64, mu: f64) -> Vec<(f64, f64)> {
    let pts = Study::<M>::resolve(file, &sets(p_net, mu))
        .unwrap_or_else(|e| panic!("{}: {e}", M::NAME))
        .operating_points()
        .unwrap_or_else(|e| panic!("{}: {e}", M::NAME));
    let pt = pts.iter().find(|o| o.primary).expect("a primary point");
    pt.eigenvalues.iter().map(|e| (e.re, e.im)).collect()
}

/// Match every eigenvalue of the host in the composite's spectrum (relative distance, each match
/// used once); returns the worst relative error and the composite's unmatched eigenvalues.
fn match_spectra(host: &[(f64, f64)], mut comp: Vec<(f64, f64)>) -> (f64, Vec<(f64, f64)>) {
    let mut worst: f64 = 0.0;
    for (re, im) in host {
        let (k, err) = comp
            .iter()
            .enumerate()
            .map(|(k, (r2, i2))| (k, (re - r2).hypot(im - i2) / re.hypot(*im)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        worst = worst.max(err);
        comp.remove(k);
    }
    (worst, comp)
}

/// Whether `(re, im)` is one of the decoupled unsteady-friction roots −β_k = −4 n_k ν / D² of
/// a limit file (C_zk = 0 there: the friction states follow the flow and act on nothing).
fn is_friction_root<Q: ParamSet>(p: &Q, re: f64, im: f64) -> bool {
    let nu = p.get("nu_f").unwrap();
    let ds: Vec<f64> = ["D_L", "D_L0", "D_hose"]
        .iter()
        .filter_map(|d| p.get(d))
        .collect();
    // the roots of passages with equal diameters coincide (seven at D = 2 in); the eigenvalue
    // solver returns such a cluster with imaginary parts of ~1e-12 1/s
    (1..=N_W).any(|k| {
        let n = p.get(&format!("zk_n[{k}]")).unwrap();
        ds.iter().any(|d| {
            let beta = 4.0 * n * nu / (d * d);
            (re + beta).hypot(im) <= 1e-7 * beta
        })
    })
}

/// Reduction (docs/hydraulics.md §8): with negligible passage inertance, rigid housing, wide
/// passages and no orifice restriction (models/params/single_wheel_hydraulic_limit.toml), the
/// composite's spectrum contains every single_wheel eigenvalue to ≤ 1e-4 relative at seven
/// (P_net, μ_brk) points; the extra eigenvalues are fluid modes above 100 kHz, the decoupled
/// ring circulation at −C_lam ν / (2 D²) and the decoupled unsteady-friction roots.
#[test]
fn reduces_to_single_wheel_eigenvalues_in_the_limit() {
    let file = params_file("single_wheel_hydraulic_limit.toml");
    let lp: P = Study::<Swh>::resolve(Some(&file), &[])
        .unwrap()
        .params()
        .clone();
    assert_eq!(lp.C_zk, 0.0);
    let circulation = -lp.C_lam * lp.nu_f / (2.0 * lp.D_L * lp.D_L);
    let mut worst: f64 = 0.0;
    let points = [
        (300.0, 0.4),
        (150.0, 0.5),
        (200.0, 0.6),
        (120.0, 0.3),
        (500.0, 0.45),
        (1000.0, 0.3),
        (2000.0, 0.6),
    ];
    for (p_net, mu) in points {
        let sw = eigenvalues::<SingleWheel>(None, p_net, mu);
        let hy = eigenvalues::<Swh>(Some(&file), p_net, mu);
        assert_eq!(
            2 * hy.len() - hy.iter().filter(|e| e.1 == 0.0).count(),
            Swh::N_STATE
        );
        let (err, extra) = match_spectra(&sw, hy);
        assert!(err <= 1e-4, "P_net={p_net} mu={mu}: {err:e}");
        worst = worst.max(err);
        assert_eq!(
            extra.len(),
            6 + 1 + 7 * N_W,
            "six fluid pairs, the circulation, the friction roots"
        );
        for (re, im) in extra {
            let fluid = re.hypot(im) >= 2.0 * std::f64::consts::PI * 1e5;
            let circ = im == 0.0 && (re - circulation).abs() <= 1e-8 * circulation.abs();
            assert!(
                fluid || circ || is_friction_root(&lp, re, im),
                "P_net={p_net} mu={mu}: extra λ = {re} + {im}i is none of them"
            );
        }
    }
    eprintln!("reduction: worst relative eigenvalue error {worst:e}");
}

/// The same reduction for the multi-stage composites (their limit files): every multi_stage
/// eigenvalue — the squeal band and the tube's and axle's modes to 300 kHz — has its match in
/// multi_stage_hydraulic and in multi_stage_hydraulic_line to ≤ 1e-4 relative at five
/// (P_net, μ_brk) points, stable and unstable; the extra eigenvalues are fluid modes above
/// 100 kHz, the ring circulation and the decoupled friction roots.
#[test]
fn multi_stage_composites_reduce_to_multi_stage_in_their_limits() {
    fn check<M: Model>(file: &Path) -> f64 {
        let lp = Study::<M>::resolve(Some(file), &[])
            .unwrap()
            .params()
            .clone();
        let mut worst: f64 = 0.0;
        for (p_net, mu) in [
            (100.0, 0.45),
            (200.0, 0.3),
            (300.0, 0.4),
            (600.0, 0.2),
            (1000.0, 0.45),
        ] {
            let host = eigenvalues::<MultiStage>(None, p_net, mu);
            let comp = eigenvalues::<M>(Some(file), p_net, mu);
            let (err, extra) = match_spectra(&host, comp);
            assert!(err <= 1e-4, "{}: P_net={p_net} mu={mu}: {err:e}", M::NAME);
            worst = worst.max(err);
            let d = lp.get("D_L").unwrap();
            let circulation = -lp.get("C_lam").unwrap() * lp.get("nu_f").unwrap() / (2.0 * d * d);
            for (re, im) in extra {
                let fluid = re.hypot(im) >= 2.0 * std::f64::consts::PI * 1e5;
                let circ = im == 0.0 && (re - circulation).abs() <= 1e-6 * circulation.abs();
                assert!(
                    fluid || circ || is_friction_root(&lp, re, im),
                    "{}: P_net={p_net} mu={mu}: extra λ = {re} + {im}i",
                    M::NAME
                );
            }
        }
        worst
    }
    let w1 = check::<Msh>(&params_file("multi_stage_hydraulic_limit.toml"));
    let w2 = check::<Mshl>(&params_file("multi_stage_hydraulic_line_limit.toml"));
    eprintln!("reduction to multi_stage: worst relative eigenvalue error {w1:e} (hydraulics), {w2:e} (with the supply line)");
}

/// Reduction in time: from the same start (single_wheel's operating point, θ_s perturbed),
/// the composite in the limit follows single_wheel's nonlinear time history (Coulomb terms on).
#[test]
fn reduces_to_single_wheel_time_history_in_the_limit() {
    let file = params_file("single_wheel_hydraulic_limit.toml");
    let mut p: P = Study::<Swh>::resolve(Some(&file), &sets(150.0, 0.5))
        .unwrap()
        .params()
        .clone();
    set(&mut p, "P_net", 150.0);
    let sp = single_wheel_params(&p);
    let mut sw_solver = EquilibriumSolver::<SingleWheel>::from_params(sp.clone()).unwrap();
    let mut s_sw = sw_solver
        .solve_nominal(&NewtonOptions::default())
        .unwrap()
        .state;
    s_sw[si::<SingleWheel>("theta_s")] += 1e-4;
    let mut s_hy = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s_hy); // p = P_net, V = 0
    let n2 = SingleWheel::N2;
    s_hy[..2 * n2 + 1].copy_from_slice(&s_sw); // q, q̇ and omega_w (same order)
                                               // RK4's stability limit of the stiff limit fluid is 3.5e-7 s (docs/hydraulics.md §8)
    let opts = Rk4Options {
        dt: 2.5e-7,
        duration: 0.02,
        every: 40,
        regime: Regime::Nonlinear,
    };
    // F_rod of Eq. 16 from the DOFs both models share, in the same places
    let rod = |s: &[f64]| -> f64 {
        let g = |n: &str| s[si::<SingleWheel>(n)];
        sp.K_rod * (sp.R_e * g("theta_s") - sp.d_e * g("phi_s") + g("y_axle") - g("y_lug"))
    };
    let mut f_sw = Vec::new();
    let mut ws = Workspace::<SingleWheel>::new(sp.clone()).unwrap();
    rk4(&mut ws, &mut s_sw, 0.0, &opts, |_, s| {
        f_sw.push(rod(s));
        ControlFlow::Continue(())
    })
    .unwrap();
    let mut f_hy = Vec::new();
    let mut ws = Workspace::<Swh>::new(p.clone()).unwrap();
    rk4(&mut ws, &mut s_hy, 0.0, &opts, |_, s| {
        f_hy.push(rod(s));
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(f_sw.len(), f_hy.len());
    let (lo, hi) = f_sw
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
    let worst = f_sw
        .iter()
        .zip(&f_hy)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "reduction in time: F_rod peak-to-peak {:.4} lb, largest difference {worst:.3e} lb",
        hi - lo
    );
    assert!(hi - lo > 100.0, "the perturbation moves the rod load");
    assert!(worst <= 1e-3 * (hi - lo), "{worst} vs {}", hi - lo);
}

/// Equivalent linear resistances (docs/hydraulics.md §4): in Regime::Linearized the nonlinear
/// part of each passage loss, K V|V| + w(N_R) K_t sgn(V)|V|^1.75, is R_eq V, with R_eq
/// dissipating per cycle what that part dissipates at V = U sin ωt — checked by quadrature of the
/// model's own `dp_ring` and `dp_01` (the laminar and unsteady parts, the same in both regimes,
/// cancel) at amplitudes whose Reynolds number stays laminar (N_R ≤ 1200, where the turbulent
/// share is < 10⁻⁶); per passage, with a different orifice in each; both regimes agree at V = 0
/// and R_eq is 0 at the default U = 0.
#[test]
fn equivalent_linear_resistances_match_the_dissipation_per_cycle() {
    let mut p = P::default();
    for (i, d) in [0.0625, 0.1, 0.2, 0.04, 0.25].into_iter().enumerate() {
        set(&mut p, &format!("d_or[{}]", i + 1), d);
    }
    set(&mut p, "d_in[1]", 0.125);
    set(&mut p, "d_in[2]", 0.08);
    let mut s = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s);
    assert!(output(&p, Regime::Linearized, &s, "R_eq[2]").abs() <= 1e-9 * p.C_lam);
    for u in [0.5, 5.0, 40.0, 80.0] {
        set(&mut p, "U_ring", u);
        set(&mut p, "U_inlet", u);
        for (v, loss, r_eq) in [
            ("V[2]", "dp_ring[2]", "R_eq[2]"),
            ("V[4]", "dp_ring[4]", "R_eq[4]"),
            ("V_01", "dp_01", "R_eq0[1]"),
            ("V_N0", "dp_N0", "R_eq0[2]"),
        ] {
            let iv = si::<Swh>(v);
            let r_eq = output(&p, Regime::Linearized, &s, r_eq);
            // ∫ (loss_nonlinear − loss_linearized)·V over a period by the midpoint rule
            let n = 4000;
            let (mut diff, mut scale) = (0.0, 0.0);
            for k in 0..n {
                let vel = u * (2.0 * std::f64::consts::PI * (k as f64 + 0.5) / n as f64).sin();
                s[iv] = vel;
                let nl = output(&p, Regime::Nonlinear, &s, loss);
                let li = output(&p, Regime::Linearized, &s, loss);
                diff += (nl - li) * vel;
                scale += r_eq * vel * vel;
            }
            s[iv] = 0.0;
            assert!(
                diff.abs() <= 1e-6 * scale,
                "{v} at U = {u}: the equivalent resistance {r_eq:e} misses {diff:e} of {scale:e}"
            );
        }
    }
}

/// The passage losses from first principles (docs/hydraulics.md §2): the orifice equation
/// Q = C_D A_0 √(2Δp/ρ) (A4), Darcy–Weisbach with the laminar factor 64/N_R below Re_lam and the
/// Blasius factor C_f / N_R^0.25 above Re_turb (A11–A13, the ν^0.25 of A14 restored), blended by
/// w = ½(1 + tanh(6 (N_R − N̄)/ΔN)) between — against the model's `dp_ring` at velocities of
/// either sign from laminar to turbulent, with the unsteady friction off (C_zk = 0).
#[test]
fn passage_losses_are_orifice_darcy_blasius_and_poiseuille() {
    let mut p = P::default();
    set(&mut p, "d_or", 0.1);
    set(&mut p, "C_zk", 0.0);
    let (rho, nu, d, l) = (p.rho_f, p.nu_f, p.D_L, p.L_L);
    let a_l = std::f64::consts::PI * d * d / 4.0;
    let a_0 = std::f64::consts::PI * 0.1 * 0.1 / 4.0;
    let mut s = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s);
    let iv = si::<Swh>("V[3]");
    for v in [-900.0, -120.0, -7.5, 0.3, 2.0, 45.0, 230.0, 300.0, 2500.0] {
        s[iv] = v;
        let q = a_l * v;
        let orifice = rho * q * q.abs() / (2.0 * (p.C_D * a_0).powi(2));
        let n_r = v.abs() * d / nu;
        let w = 0.5
            + 0.5 * (6.0 * (n_r - (p.Re_lam + p.Re_turb) / 2.0) / (p.Re_turb - p.Re_lam)).tanh();
        let blasius = p.C_f / n_r.powf(0.25) * (l / d) * rho / 2.0 * v * v.abs();
        let poiseuille = 32.0 * rho * nu * l * v / (d * d);
        let model = output(&p, Regime::Nonlinear, &s, "dp_ring[3]");
        let expected = orifice + w * blasius + (1.0 - w) * poiseuille;
        assert!(
            (model - expected).abs() <= 1e-12 * expected.abs(),
            "V = {v} (N_R = {n_r:.0}, w = {w:.3}): {model} vs {expected}"
        );
        if n_r < 1000.0 {
            assert!(w < 1e-6, "laminar at N_R = {n_r}");
        } else if n_r > 6000.0 {
            assert!(w > 1.0 - 1e-6, "turbulent at N_R = {n_r}");
        }
    }
}

/// Unsteady friction (docs/hydraulics.md §2): the impedance of a passage in the linearization,
/// Δp/V at s = iω, formed from the model's own state matrix (its V row and the rows of its
/// N_W friction states), equals Womersley's exact laminar impedance ρ L s / (1 − 2J₁(κ)/(κJ₀(κ)))
/// from quasi-steady to strongly unsteady flow (Womersley numbers 0.3 to 100, where the wall
/// friction is 1 to 18 times Poiseuille's): its real part (the friction) to 4 % (the accuracy
/// of the five-term exponential fit of Zielke's weighting function), the whole
/// impedance to 1 %; and the quasi-steady model (C_zk = 0) misses the friction at Wo = 34 (the
/// 200 Hz of the squeal band in a 0.25 in passage) by more than a factor of 4.
#[test]
fn unsteady_friction_is_the_laminar_pipe_impedance() {
    let impedance = |p: &P, w: f64| -> Cx {
        let mut s = vec![0.0; Swh::N_STATE];
        Swh::initial_state(p, &mut s);
        let mut ws = Workspace::<Swh>::new(p.clone()).unwrap();
        let a = squeal_runtime::linearize::state_matrix(&mut ws, &s).unwrap();
        let n = Swh::N_STATE;
        let iv = si::<Swh>("V[3]");
        // ρL V̇ = Δp_nodes + a_VV V + Σ a_Vz z,  ż = a_zV V + a_zz z  ⇒
        // Δp/V / (ρL) = s − a_VV − Σ a_Vz a_zV / (s − a_zz)
        let sw = Cx::new(0.0, w);
        let mut z = sw - Cx::real(a[iv * n + iv]);
        for k in 1..=N_W {
            let iz = si::<Swh>(&format!("zf[{}]", 2 * N_W + k));
            let (a_vz, a_zv, a_zz) = (a[iv * n + iz], a[iz * n + iv], a[iz * n + iz]);
            z = z - Cx::real(a_vz * a_zv) / (sw - Cx::real(a_zz));
        }
        z
    };
    let p = P::default();
    let (r, nu) = (p.D_L / 2.0, p.nu_f);
    let pois = 8.0 * nu / (r * r);
    let mut worst = (0.0f64, 0.0f64);
    for wo in [0.3, 1.0, 3.0, 8.0, 16.0, 34.0, 60.0, 100.0] {
        let w = wo * wo * nu / (r * r);
        let exact = womersley_impedance(Cx::new(0.0, w), r, nu);
        let model = impedance(&p, w);
        let e_re = (model.re - exact.re).abs() / exact.re;
        let e_all = (model - exact).norm() / exact.norm();
        eprintln!(
            "Wo = {wo:5.1} ({:7.1} Hz): friction {:.3} x Poiseuille (model {:.3}), error {e_re:.2e}; impedance error {e_all:.2e}",
            w / (2.0 * std::f64::consts::PI),
            exact.re / pois,
            model.re / pois
        );
        worst = (worst.0.max(e_re), worst.1.max(e_all));
        assert!(
            e_re <= 0.04 && e_all <= 0.01,
            "Wo = {wo}: {model:?} vs {exact:?}"
        );
    }
    let mut q = p.clone();
    set(&mut q, "C_zk", 0.0);
    let w = 34.0f64.powi(2) * nu / (r * r);
    let exact = womersley_impedance(Cx::new(0.0, w), r, nu);
    let steady = impedance(&q, w);
    assert!(
        exact.re > 4.0 * steady.re,
        "{exact:?} vs quasi-steady {steady:?}"
    );
    eprintln!(
        "worst relative error: friction {:.2e}, impedance {:.2e}",
        worst.0, worst.1
    );
}

/// The stored energy of the fluid: cavities, passage inertance, and the inertance branches of
/// the unsteady friction (each term k of a passage is a resistance R_u m_k in parallel with an
/// inertance R_u m_k / β_k, whose flow is −z_k/m_k: docs/hydraulics.md §5).
fn fluid_energy<M: Model>(p: &M::Params, regime: Regime, s: &[f64], p_in: f64) -> f64 {
    let o = |n: &str| out::<M>(p, regime, s, n);
    let g = |n: &str| p.get(n).unwrap();
    let mut e = 0.0;
    for i in 1..=N_P {
        let dp = s[si::<M>(&format!("p[{i}]"))] - p_in;
        e += 0.5 * o(&format!("C_cav[{i}]")) * dp * dp;
    }
    for (k, v) in FLOWS.iter().enumerate() {
        let inlet = k == 0 || k == FLOWS.len() - 1;
        let (a, l, r_u, beta) = if inlet {
            (o("A_L0"), g("L_L0"), o("R_u0"), "beta_zk0")
        } else {
            (o("A_L"), g("L_L"), o("R_u"), "beta_zk")
        };
        let vel = s[si::<M>(v)];
        e += 0.5 * g("rho_f") * l * a * vel * vel;
        for w in 1..=N_W {
            let z = s[si::<M>(&zf_name(k, w))];
            let m = g(&format!("zk_m[{w}]"));
            let b = o(&format!("{beta}[{w}]"));
            e += 0.5 * a * (r_u * m / b) * (z / m).powi(2);
        }
    }
    e
}

/// The friction state `w` of passage `k` of [`FLOWS`] (0 inlet, 1…5 ring, 6 return).
fn zf_name(k: usize, w: usize) -> String {
    match k {
        0 => format!("zf_01[{w}]"),
        6 => format!("zf_N0[{w}]"),
        i => format!("zf[{}]", (i - 1) * N_W + w),
    }
}

/// Energy balance of the fluid (docs/hydraulics.md §5): with E the stored energy of
/// [`fluid_energy`], the rates of A1–A7 and of the friction states give dE/dt = −Σ (p_i − P_net)
/// A_pist Ṡ'_i − Σ_j A_j V_j Δp_steady,j − Σ_j A_j Σ_k R_u m_k (y_k/m_k)², the last two the
/// dissipation of the steady and the unsteady friction — the network terms cancel because the
/// inlet is held at P_net — at random states (pressures, flows, friction states, plate
/// velocities), random hydraulic parameters and uneven piston angles, in both regimes.
#[test]
fn fluid_energy_balance_holds_at_random_states() {
    let mut rng = Rng(0x656e_6572_6779);
    let n2 = Swh::N2;
    let z = |name: &str| si::<Swh>(name) - 2 * n2; // index among the first-order rates
    for case in 0..40 {
        let p: P = random_hydraulics(&mut rng, case % 2 == 1);
        let mut s = vec![0.0; Swh::N_STATE];
        Swh::initial_state(&p, &mut s);
        for x in s.iter_mut().take(2 * n2) {
            *x = rng.range(-1e-3, 1e-3);
        }
        s[si::<Swh>("x_s_dot")] = rng.range(-3.0, 3.0);
        s[si::<Swh>("phi_s_dot")] = rng.range(-0.3, 0.3);
        for i in 1..=N_P {
            s[si::<Swh>(&format!("p[{i}]"))] += rng.range(-50.0, 50.0);
        }
        for (k, v) in FLOWS.iter().enumerate() {
            s[si::<Swh>(v)] = rng.range(-80.0, 80.0);
            for w in 1..=N_W {
                s[si::<Swh>(&zf_name(k, w))] = rng.range(-80.0, 80.0);
            }
        }
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let (mut f, mut r) = (vec![0.0; n2], vec![0.0; Swh::N1]);
            Swh::forces(&p, regime, &s, &mut f, &mut r);
            let o = |n: &str| output(&p, regime, &s, n);
            let (a_pist, p_net) = (o("A_pist"), p.P_net);
            // dE/dt by the chain rule, state by state (E is a quadratic form)
            let h = 1e-3;
            let mut de = 0.0;
            let names = state_names::<Swh>();
            for (k, name) in names.iter().enumerate().skip(2 * n2) {
                let e_of = |x: f64| {
                    let mut t = s.clone();
                    t[k] = x;
                    fluid_energy::<Swh>(&p, regime, &t, p_net)
                };
                let grad = (e_of(s[k] + h) - e_of(s[k] - h)) / (2.0 * h);
                de += grad * r[z(name)];
            }
            let (mut work, mut scale) = (0.0, 0.0);
            for i in 1..=N_P {
                let dp = s[si::<Swh>(&format!("p[{i}]"))] - p_net;
                let t = dp * a_pist * o(&format!("Sdot_rel[{i}]"));
                work -= t;
                scale += t.abs();
            }
            for (k, v) in FLOWS.iter().enumerate() {
                let inlet = k == 0 || k == FLOWS.len() - 1;
                let (a, r_u, dp_u, loss) = match k {
                    0 => (o("A_L0"), o("R_u0"), o("dp_u01"), o("dp_01")),
                    6 => (o("A_L0"), o("R_u0"), o("dp_uN0"), o("dp_N0")),
                    i => (
                        o("A_L"),
                        o("R_u"),
                        o(&format!("dp_u[{i}]")),
                        o(&format!("dp_ring[{i}]")),
                    ),
                };
                let _ = inlet;
                let vel = s[si::<Swh>(v)];
                // the steady part of the loss dissipates A V Δp_steady
                work -= a * vel * (loss - dp_u);
                scale += (a * vel * loss).abs();
                // each unsteady term dissipates A (R_u m_k) (y_k/m_k)², y_k = z_k + m_k V
                for w in 1..=N_W {
                    let m = p.get(&format!("zk_m[{w}]")).unwrap();
                    let y = s[si::<Swh>(&zf_name(k, w))] + m * vel;
                    work -= a * r_u * m * (y / m).powi(2);
                }
            }
            // the power the pistons deliver is F_pist ẋ_s: the housing yaws with the plate, so
            // the strokes are ẋ_s alone and the yaw moments cancel
            for i in 1..=N_P {
                assert!(
                    (o(&format!("Sdot_rel[{i}]")) - s[si::<Swh>("x_s_dot")]).abs() <= 1e-12,
                    "case {case}: the stroke is the plate's axial motion"
                );
            }
            assert!(
                (de - work).abs() <= 1e-6 * scale,
                "case {case} {regime:?}: dE/dt {de:e} vs {work:e} (scale {scale:e})"
            );
        }
    }
}

/// The generalised forces the hydraulics add to a composite: the composite's forces minus the
/// host's with no brake pressure (the host's only use of P_net is Eq. 15's F_hyd).
fn hydraulic_forces<C: Model, H: Model>(p: &C::Params, regime: Regime, s: &[f64]) -> Vec<f64> {
    let mut hp = host_params::<H, C::Params>(p);
    *hp.get_mut("P_net").unwrap() = 0.0;
    let (n2, h1) = (H::N2, H::N1);
    let sh: Vec<f64> = s[..2 * n2 + h1].to_vec();
    let (mut f, mut r) = (vec![0.0; C::N2], vec![0.0; C::N1]);
    C::forces(p, regime, s, &mut f, &mut r);
    let (mut fh, mut rh) = (vec![0.0; n2], vec![0.0; h1]);
    H::forces(&hp, regime, &sh, &mut fh, &mut rh);
    f.iter().zip(&fh).map(|(a, b)| a - b).collect()
}

/// Reactions and relative motion (docs/hydraulics.md §2, "Which body holds the pistons"): at
/// random states and parameters, the generalised forces of the hydraulics (i) act only on the
/// plate and on the housing — on multi_stage_hydraulic F_pist on x[1] and −F_pist on x_h,
/// M_hyd on phi[1] and −M_hyd on the housing's yaw s_tt[1]; on single_wheel_hydraulic F_pist
/// on x_s and nothing on φ_s, where plate and housing yaw together — so they sum to zero over a
/// rigid motion of plate and housing (momentum balance of the internal coupling); (ii) deliver
/// the pistons' power Σ c_i p_i A_pist Ṡ'_i with the strokes relative to the housing, computed
/// here from the geometry; and (iii) the fluid's rates do not change when plate and housing get
/// the same velocity. The composite as it was (strokes against a housing that never yaws, M_hyd
/// on the plate alone) fails (i) and (iii) on multi_stage_hydraulic and single_wheel_hydraulic.
#[test]
fn hydraulic_forces_balance_and_follow_the_housing() {
    fn check<C: Model, H: Model>(
        case: usize,
        p: &C::Params,
        s: &[f64],
        plate: [&str; 2],
        housing: [Option<&str>; 2],
    ) {
        let dof = |n: &str| C::dofs().iter().position(|d| d.name == n).unwrap();
        let n2 = C::N2;
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let g = hydraulic_forces::<C, H>(p, regime, s);
            let o = |n: &str| out::<C>(p, regime, s, n);
            let (f_pist, m_hyd) = (o("F_pist"), o("M_hyd"));
            let scale = f_pist.abs() * 10.0;
            let mut expect = vec![0.0; n2];
            expect[dof(plate[0])] += f_pist;
            expect[dof(plate[1])] += m_hyd;
            if let Some(h) = housing[0] {
                expect[dof(h)] -= f_pist;
            }
            expect[dof(housing[1].unwrap())] -= m_hyd;
            for k in 0..n2 {
                assert!(
                    (g[k] - expect[k]).abs() <= 1e-9 * scale,
                    "{} case {case} {regime:?}: {} gets {} from the hydraulics, expected {}",
                    C::NAME,
                    C::dofs()[k].name,
                    g[k],
                    expect[k]
                );
            }
            // (i) zero net work on rigid motions of plate + housing
            let yaw: f64 = g[dof(plate[1])] + g[dof(housing[1].unwrap())];
            assert!(
                yaw.abs() <= 1e-9 * scale,
                "{} case {case}: rigid yaw {yaw}",
                C::NAME
            );
            if let Some(h) = housing[0] {
                let ax = g[dof(plate[0])] + g[dof(h)];
                assert!(
                    ax.abs() <= 1e-9 * scale,
                    "{} case {case}: rigid axial {ax}",
                    C::NAME
                );
            }
            // (ii) power with strokes relative to the housing, from the geometry
            let v = |n: &str| s[n2 + dof(n)];
            let (xd, phd) = (v(plate[0]), v(plate[1]));
            let xh = housing[0].map_or(0.0, v);
            let thd = v(housing[1].unwrap());
            let r_p = p.get("r_p").unwrap();
            let a_pist = o("A_pist");
            let power: f64 = (1..=N_P)
                .map(|i| {
                    let th = o(&format!("theta_p[{i}]"));
                    let sdot = (xd - xh) - r_p * th.sin() * (phd - thd);
                    o(&format!("c_pist[{i}]")) * s[si::<C>(&format!("p[{i}]"))] * a_pist * sdot
                })
                .sum();
            let gq: f64 = (0..n2).map(|k| g[k] * s[n2 + k]).sum();
            let pscale: f64 = scale * (xd.abs() + r_p * (phd.abs() + thd.abs()) + xh.abs());
            assert!(
                (gq - power).abs() <= 1e-9 * pscale,
                "{} case {case} {regime:?}: q̇·g = {gq} vs Σ p A Ṡ' = {power}",
                C::NAME
            );
            // (iii) a common velocity of plate and housing leaves the fluid's rates unchanged
            let rates = |s: &[f64]| {
                let (mut f, mut r) = (vec![0.0; n2], vec![0.0; C::N1]);
                C::forces(p, regime, s, &mut f, &mut r);
                r
            };
            let mut t = s.to_vec();
            t[n2 + dof(plate[1])] += 0.37;
            t[n2 + dof(housing[1].unwrap())] += 0.37;
            if let Some(h) = housing[0] {
                t[n2 + dof(plate[0])] += 2.1;
                t[n2 + dof(h)] += 2.1;
            }
            let (r0, r1) = (rates(s), rates(&t));
            for k in 0..C::N1 {
                assert!(
                    (r0[k] - r1[k]).abs() <= 1e-9 * r0[k].abs().max(1.0),
                    "{} case {case}: rate of {} changes with a rigid velocity",
                    C::NAME,
                    state_names::<C>()[2 * n2 + k]
                );
            }
        }
    }
    let mut rng = Rng(0x7265_6163);
    for case in 0..16 {
        let uneven = case % 2 == 1;
        // single_wheel_hydraulic: housing fixed axially, yawing with the plate
        let p: P = random_hydraulics(&mut rng, uneven);
        let mut s = vec![0.0; Swh::N_STATE];
        Swh::initial_state(&p, &mut s);
        for x in s.iter_mut().take(2 * Swh::N2) {
            *x = rng.range(-1e-3, 1e-3);
        }
        for i in 1..=N_P {
            s[si::<Swh>(&format!("p[{i}]"))] += rng.range(-60.0, 60.0);
        }
        check::<Swh, SingleWheel>(case, &p, &s, ["x_s", "phi_s"], [None, Some("phi_s")]);
        // multi_stage_hydraulic: the housing is x_h axially and tube node 1 in yaw
        let q: <Msh as Model>::Params = random_hydraulics(&mut rng, uneven);
        let mut s = vec![0.0; Msh::N_STATE];
        Msh::initial_state(&q, &mut s);
        for (k, x) in s.iter_mut().take(2 * Msh::N2).enumerate() {
            *x = rng.range(-1e-3, 1e-3) * if k >= Msh::N2 { 1e3 } else { 1.0 };
        }
        for i in 1..=N_P {
            s[si::<Msh>(&format!("p[{i}]"))] += rng.range(-60.0, 60.0);
        }
        check::<Msh, MultiStage>(
            case,
            &q,
            &s,
            ["x[1]", "phi[1]"],
            [Some("x_h"), Some("s_tt[1]")],
        );
    }
}

/// Energy of the complete composite (fluid + structure; docs/hydraulics.md §5): with friction
/// (μ_brk and every Coulomb term), every damper, the drag and every fluid loss off, the
/// multi-stage brake with its hydraulics conserves H = ½ q̇ᵀMq̇ + ½ qᵀKq + V_nl(q) + E_fluid −
/// P_net A_pist Σ_i S'_i(q), the last term the supply's work through the relative strokes
/// S'_i = (x[1] − x_h) − r_p sin θ_i (φ[1] − s_tt[1]). At 6 random states (displacements,
/// velocities, pressures, flows) dH/dt along the model's own rates (q̈ = M⁻¹F) is 0 to 10⁻⁸ of
/// the largest of its terms. Fails if a reaction is missing or a stroke is not relative to the
/// body that takes the reaction: H with the strokes taken against a fixed housing has a rate of
/// order 1 of its terms at the same states (asserted, so the test can fail).
#[test]
fn composite_conserves_energy_without_friction_and_losses() {
    let mut p = <Msh as Model>::Params::default();
    for info in <MultiStage as Model>::Params::info() {
        let name = info.name;
        if name.starts_with("C_") || name.starts_with("beta_") || name.starts_with("mu_") {
            *p.get_mut(name).unwrap() = 0.0;
        }
    }
    p.W = 1e-12;
    for (name, v) in [
        ("C_lam", 0.0),
        ("C_f", 0.0),
        ("C_zk", 0.0),
        ("C_D", 1e8),
        ("U_ring", 1.0),
    ] {
        set(&mut p, name, v);
    }
    let n = Msh::N2;
    let hp = host_params::<MultiStage, _>(&p);
    let mut hp0 = hp.clone();
    hp0.P_net = 0.0;
    let (mut m, mut k) = (vec![0.0; n * n], vec![0.0; n * n]);
    Msh::mass_matrix(&p, &mut m);
    Msh::stiffness_matrix(&p, &mut k);
    let quad = |a: &[f64], x: &[f64]| -> f64 {
        (0..n)
            .map(|i| x[i] * (0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>())
            .sum()
    };
    let dof = |name: &str| Msh::dofs().iter().position(|d| d.name == name).unwrap();
    let energy = |s: &[f64]| -> f64 {
        let (q, qd) = (&s[..n], &s[n..2 * n]);
        // the structure's nonlinear potential (contact, rod) from the host without pressure
        let mut v_nl = 0.0;
        for (x, w) in squeal_testkit::quadrature::gauss_legendre(4) {
            let t = 0.5 * (x + 1.0);
            let mut st = vec![0.0; 2 * n + 1];
            for i in 0..n {
                st[i] = t * q[i];
            }
            st[2 * n] = s[2 * n];
            let (mut f, mut r) = (vec![0.0; n], vec![0.0; 1]);
            MultiStage::forces(&hp0, Regime::Nonlinear, &st, &mut f, &mut r);
            let work: f64 = (0..n)
                .map(|i| (f[i] + (0..n).map(|j| k[i * n + j] * st[j]).sum::<f64>()) * q[i])
                .sum();
            v_nl -= 0.5 * w * work;
        }
        let a_pist = p.A_p / N_P as f64;
        let supply: f64 = (1..=N_P)
            .map(|i| {
                let th = out::<Msh>(&p, Regime::Nonlinear, s, &format!("theta_p[{i}]"));
                (q[dof("x[1]")] - q[dof("x_h")])
                    - p.r_p * th.sin() * (q[dof("phi[1]")] - q[dof("s_tt[1]")])
            })
            .sum::<f64>()
            * a_pist
            * p.P_net;
        0.5 * quad(&m, qd)
            + 0.5 * quad(&k, q)
            + v_nl
            + fluid_energy::<Msh>(&p, Regime::Nonlinear, s, p.P_net)
            - supply
    };
    let mut rng = Rng(0x636f_6d70);
    let mut ws = Workspace::<Msh>::new(p.clone()).unwrap();
    let a_pist = p.A_p / N_P as f64;
    for case in 0..6 {
        let mut s0 = vec![0.0; Msh::N_STATE];
        Msh::initial_state(&p, &mut s0);
        for i in 0..n {
            let rotation = Msh::dofs()[i].kind == squeal_runtime::DofKind::Rotation;
            let scale = if rotation { 1e-5 } else { 1e-4 };
            s0[i] = scale * rng.range(-1.0, 1.0);
            s0[n + i] = 1e3 * scale * rng.range(-1.0, 1.0);
        }
        for (i, d) in Msh::dofs().iter().enumerate() {
            if d.name.starts_with("x[") {
                s0[i] += -2e-3 * i as f64;
            }
        }
        for i in 1..=N_P {
            s0[si::<Msh>(&format!("p[{i}]"))] += rng.range(-30.0, 30.0);
        }
        for v in FLOWS {
            s0[si::<Msh>(v)] = rng.range(-20.0, 20.0);
        }
        // the model's rates: q̇, q̈ = M⁻¹ F (F with its linear part −Kq), ż
        let mut rhs = vec![0.0; Msh::N_STATE];
        ws.rhs(Regime::Nonlinear, &s0, &mut rhs);
        let h = 1e-7;
        let along = |e: &dyn Fn(&[f64]) -> f64, k: Option<usize>| -> f64 {
            let shifted = |sign: f64| -> Vec<f64> {
                s0.iter()
                    .zip(&rhs)
                    .enumerate()
                    .map(|(i, (a, b))| {
                        if k.is_none_or(|k| k == i) {
                            a + sign * h * b
                        } else {
                            *a
                        }
                    })
                    .collect()
            };
            (e(&shifted(1.0)) - e(&shifted(-1.0))) / (2.0 * h)
        };
        let dh = along(&energy, None);
        let largest = (0..Msh::N_STATE)
            .map(|k| along(&energy, Some(k)).abs())
            .fold(0.0, f64::max);
        eprintln!("case {case}: dH/dt = {dh:e}, largest term {largest:e}");
        assert!(
            dh.abs() <= 1e-8 * largest,
            "case {case}: dH/dt = {dh:e} (terms up to {largest:e})"
        );
        // the same H with the strokes against a housing that does not move
        let fixed = |s: &[f64]| -> f64 {
            let q = &s[..n];
            let wrong: f64 = (1..=N_P)
                .map(|i| {
                    let th = out::<Msh>(&p, Regime::Nonlinear, s, &format!("theta_p[{i}]"));
                    q[dof("x_h")] - p.r_p * th.sin() * q[dof("s_tt[1]")]
                })
                .sum::<f64>()
                * a_pist
                * p.P_net;
            energy(s) - wrong
        };
        let dw = along(&fixed, None);
        assert!(
            dw.abs() >= 1e-3 * largest,
            "case {case}: {dw:e} vs {largest:e}"
        );
    }
}

/// Per-passage orifices and per-cavity volumes (docs/hydraulics.md §6): an insert in one
/// passage (the paper's whirl remedy, "orifices between pistons") changes that passage's loss
/// alone, by the orifice equation; one cavity's volume changes that cavity's compliance alone;
/// the family keys `d_or` and `vol_cav` still set every element.
#[test]
fn per_passage_orifices_and_per_cavity_volumes() {
    let base = P::default();
    let mut p = base.clone();
    set(&mut p, "d_or[3]", 0.05);
    set(&mut p, "vol_cav[5]", 3.5);
    let mut s = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s);
    for i in 1..N_P {
        s[si::<Swh>(&format!("V[{i}]"))] = 30.0;
    }
    let a_l = std::f64::consts::PI * p.D_L * p.D_L / 4.0;
    for i in 1..N_P {
        let d = output(&p, Regime::Nonlinear, &s, &format!("dp_ring[{i}]"))
            - output(&base, Regime::Nonlinear, &s, &format!("dp_ring[{i}]"));
        if i == 3 {
            let k = |d0: f64| {
                p.rho_f * a_l * a_l / (2.0 * (p.C_D * std::f64::consts::PI * d0 * d0 / 4.0).powi(2))
            };
            let want = (k(0.05) - k(0.25)) * 30.0 * 30.0;
            assert!((d - want).abs() <= 1e-10 * want, "{d} vs {want}");
        } else {
            assert_eq!(d, 0.0, "passage {i}");
        }
    }
    for i in 1..=N_P {
        let c = output(&p, Regime::Linearized, &s, &format!("C_cav[{i}]"));
        let vol = if i == 5 { 3.5 } else { 2.0 };
        let want = vol / p.B_e + p.c_ph * (p.A_p / N_P as f64).powi(2);
        assert!((c - want).abs() <= 1e-15, "cavity {i}: {c} vs {want}");
    }
    let q: P = Study::<Swh>::resolve(None, &[("d_or".into(), 0.04), ("vol_cav".into(), 3.0)])
        .unwrap()
        .params()
        .clone();
    for i in 1..N_P {
        assert_eq!(q.get(&format!("d_or[{i}]")), Some(0.04));
    }
    for i in 1..=N_P {
        assert_eq!(q.get(&format!("vol_cav[{i}]")), Some(3.0));
    }
}

/// The range of the time histories (docs/hydraulics.md §10): in
/// Regime::Nonlinear a piston whose net pressure falls below 0 leaves the plate (c_pist → 0: it
/// neither pushes nor pumps), and a cavity at the vapour pressure p_vap stops falling
/// (s_cav → 0); at the operating point both are exactly 1, and the linearization has them at 1
/// everywhere. An RK4 run started with the pressures driven far below the floor keeps every
/// cavity above p_vap − 4 dp_vap and every piston force ≥ −A_pist dp_c.
#[test]
fn cavitation_floor_and_piston_contact_in_time_histories() {
    let p = P::default();
    let op = primary_operating_point::<Swh>(&p).unwrap();
    for i in 1..=N_P {
        assert_eq!(
            output(&p, Regime::Nonlinear, &op, &format!("c_pist[{i}]")),
            1.0
        );
        assert_eq!(
            output(&p, Regime::Nonlinear, &op, &format!("s_cav[{i}]")),
            1.0
        );
    }
    let mut s = op.clone();
    s[si::<Swh>("p[2]")] = -60.0;
    s[si::<Swh>("p[4]")] = -10.0;
    let o = |s: &[f64], n: &str, r: Regime| output(&p, r, s, n);
    assert!(o(&s, "c_pist[2]", Regime::Nonlinear) < 1e-20);
    assert!(o(&s, "s_cav[2]", Regime::Nonlinear) < 1e-15);
    assert!(o(&s, "c_pist[4]", Regime::Nonlinear) < 1e-4);
    assert!(o(&s, "s_cav[4]", Regime::Nonlinear) > 0.99);
    assert_eq!(o(&s, "c_pist[2]", Regime::Linearized), 1.0);
    // a start that pulls the plate away from the pistons (outboard) at 40 in/s
    let mut s = op.clone();
    s[si::<Swh>("x_s_dot")] = 40.0;
    let opts = Rk4Options {
        dt: 2e-7,
        duration: 0.01,
        every: 10,
        regime: Regime::Nonlinear,
    };
    let (mut p_min, mut f_min) = (f64::INFINITY, f64::INFINITY);
    let mut ws = Workspace::<Swh>::new(p.clone()).unwrap();
    let a_pist = p.A_p / N_P as f64;
    rk4(&mut ws, &mut s, 0.0, &opts, |_, s| {
        for i in 1..=N_P {
            let pi = s[si::<Swh>(&format!("p[{i}]"))];
            p_min = p_min.min(pi);
            f_min = f_min.min(o(s, &format!("c_pist[{i}]"), Regime::Nonlinear) * pi * a_pist);
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    eprintln!(
        "lowest cavity pressure {p_min:.2} psi (floor {}), lowest piston force {f_min:.3} lb",
        p.p_vap
    );
    assert!(p_min < 0.0, "the start cavitates: {p_min}");
    assert!(p_min >= p.p_vap - 4.0 * p.dp_vap, "{p_min}");
    assert!(f_min >= -a_pist * p.dp_c, "{f_min}");
}

/// The same hydraulics text on the multi-stage brake (models/src/multi_stage_hydraulic.rs): its
/// operating point is multi_stage's with every cavity at P_net and no flow, and at any state the
/// composite's forces are multi_stage's with F_pist − P_net A_p on the pressure plate x[1] and
/// its negative on the housing x_h, M_hyd on phi[1] and its negative on the housing's yaw
/// s_tt[1], every other row unchanged.
#[test]
fn multi_stage_takes_the_same_hydraulics_on_its_pressure_plate() {
    let mut rng = Rng(0x6d73_6879);
    let n2 = MultiStage::N2;
    assert_eq!((Msh::N2, Msh::N1), (n2, MultiStage::N1 + 13 + 7 * N_W));
    let mut p = <Msh as Model>::Params::default();
    *p.get_mut("P_net").unwrap() = 250.0;
    let sp = host_params::<MultiStage, _>(&p);
    let op = EquilibriumSolver::<Msh>::from_params(p.clone())
        .unwrap()
        .solve_nominal(&NewtonOptions::default())
        .unwrap()
        .state;
    let op_ms = EquilibriumSolver::<MultiStage>::from_params(sp.clone())
        .unwrap()
        .solve_nominal(&NewtonOptions::default())
        .unwrap()
        .state;
    for (k, x) in op_ms.iter().enumerate() {
        assert!((op[k] - x).abs() <= 1e-8 * x.abs().max(1e-6), "state {k}");
    }
    for i in 1..=N_P {
        assert!((op[si::<Msh>(&format!("p[{i}]"))] - 250.0).abs() <= 1e-9);
    }
    let o = |s: &[f64], n: &str| out::<Msh>(&p, Regime::Nonlinear, s, n);
    let dof = |name: &str| Msh::dofs().iter().position(|d| d.name == name).unwrap();
    for _ in 0..5 {
        let mut s = op.clone();
        for i in 1..=N_P {
            s[si::<Msh>(&format!("p[{i}]"))] += rng.range(-40.0, 40.0);
        }
        s[si::<Msh>("phi[1]_dot")] = rng.range(-0.1, 0.1);
        let s_ms: Vec<f64> = s[..2 * n2 + MultiStage::N1].to_vec();
        let (mut f, mut r) = (vec![0.0; n2], vec![0.0; Msh::N1]);
        let (mut fm, mut rm) = (vec![0.0; n2], vec![0.0; MultiStage::N1]);
        Msh::forces(&p, Regime::Nonlinear, &s, &mut f, &mut r);
        MultiStage::forces(&sp, Regime::Nonlinear, &s_ms, &mut fm, &mut rm);
        let df = o(&s, "F_pist") - 250.0 * p.get("A_p").unwrap();
        for k in 0..n2 {
            let extra = if k == dof("x[1]") {
                df
            } else if k == dof("x_h") {
                -df
            } else if k == dof("phi[1]") {
                o(&s, "M_hyd")
            } else if k == dof("s_tt[1]") {
                -o(&s, "M_hyd")
            } else {
                0.0
            };
            assert!(
                (f[k] - fm[k] - extra).abs() <= 1e-9 * fm[k].abs().max(1e3),
                "row {k}: {} vs {} + {extra}",
                f[k],
                fm[k]
            );
        }
        assert!(
            o(&s, "M_hyd").abs() > 1.0,
            "the perturbed pressures give a moment"
        );
        assert_eq!(r[0], rm[0], "omega_w");
    }
}

/// The default start of a time history is a mode start. At the defaults the least stable
/// mode of single_wheel_hydraulic is the ring circulation (a real eigenvalue near −6.35 1/s
/// whose mode moves the passage flows and barely the structure: docs/hydraulics.md §2, "Which
/// body holds the pistons"). Scaled by its largest displacement it would start the passages at
/// ~10¹⁰ in/s and force a step of 10⁻¹⁴ s; the start excites the least stable oscillatory
/// mode instead (`Linearization::start_lambda`, analysis/src/simulate/start.rs), within the
/// bound on first-order states, and the run with the library's automatic step goes.
#[test]
fn default_mode_start_excites_an_oscillatory_mode_and_runs() {
    let p = P::default();
    let mut warnings = Vec::new();
    let (s, lin) = initial_state::<Swh>(&p, &Start::ModeAmplitude(1e-6), &mut warnings).unwrap();
    let lin = lin.expect("an operating point at the defaults");
    assert!(lin.start_lambda.im > 0.0, "{:?}", lin.start_lambda);
    assert!(lin.start_lambda.re <= lin.lambda.re);
    let op = primary_operating_point::<Swh>(&p).unwrap();
    let names = state_names::<Swh>();
    let p_net = p.get("P_net").unwrap();
    for (i, n) in names.iter().enumerate() {
        assert!(s[i].is_finite(), "{n}");
        if n.starts_with("p[") {
            let moved = (s[i] - op[i]).abs() / p_net;
            assert!(
                moved <= MODE_START_STATE_FRACTION * (1.0 + 1e-12),
                "{n}: {moved}"
            );
        }
    }
    let mut req = SimRequest::new(0.01, 1e-5);
    Study::<Swh>::new(p.clone())
        .unwrap()
        .choose_step(&mut req)
        .unwrap();
    // the flow-only start forced 2e-14 s
    assert!(req.dt >= 1e-8, "automatic step {}", req.dt);
    let sim = simulate::<Swh>(&p, &req, &mut NullSink, &Silent, false).unwrap();
    assert!(sim.summary.stopped.is_none(), "{:?}", sim.summary.stopped);
    // a squeal-mode start of single_wheel is not touched (its wheel speed moves 2e-8 of nominal)
    let mut w1 = Vec::new();
    let ps = <SingleWheel as Model>::Params::default();
    initial_state::<SingleWheel>(&ps, &Start::ModeAmplitude(1e-2), &mut w1).unwrap();
    assert!(
        w1.iter().all(|m| !m.to_string().contains("scaled by")),
        "{w1:?}"
    );
}

/// The θ_s-led band modes (140–250 Hz, θ_s the largest kinetic-energy share) of the primary
/// point, as (growth rate 1/s, frequency Hz, θ_s share).
fn theta_band_modes(sets: &[ModeSet]) -> Vec<(f64, f64, f64)> {
    let ps = sets.iter().find(|s| s.point.primary).unwrap();
    let it = ps.dofs.iter().position(|(n, _)| n == "theta_s").unwrap();
    ps.modes
        .iter()
        .filter(|m| m.eigen.im > 0.0 && (140.0..=250.0).contains(&m.eigen.freq_hz))
        .filter(|m| m.energy.iter().all(|e| *e <= m.energy[it]))
        .map(|m| (m.eigen.re, m.eigen.freq_hz, m.energy[it]))
        .collect()
}

/// The finding of docs/hydraulics.md §9 for the complete model: at its defaults
/// multi_stage_hydraulic has its θ_s-led band mode at 180–190 Hz (θ_s > 0.75 of the kinetic
/// energy), stable, with a growth rate within 1.5 1/s of the bare torsion damping −C_θ/(2 I_θ)
/// at low and high pressure and at carbon–carbon friction (P_net 100–1000 psi, μ_brk 0.3 and
/// 0.45) — the fluid decouples the housing torsion from the stack, through which the friction
/// feeds back — while multi_stage, the same structure under Eq. 15's constant force, squeals
/// in the band at 150 psi, μ_brk 0.45.
#[test]
fn complete_model_band_mode_is_the_damped_housing_torsion_at_the_defaults() {
    let p = <Msh as Model>::Params::default();
    let bare = -p.get("C_theta").unwrap() / (2.0 * p.get("I_theta").unwrap());
    for (p_net, mu) in [(100.0, 0.3), (200.0, 0.45), (600.0, 0.45), (1000.0, 0.45)] {
        let study = Study::<Msh>::resolve(None, &sets(p_net, mu)).unwrap();
        let band = theta_band_modes(&study.modes().unwrap());
        eprintln!(
            "multi_stage_hydraulic {p_net} psi, mu {mu}: {band:?} (bare torsion {bare:.2} 1/s)"
        );
        assert_eq!(band.len(), 1, "{band:?}");
        let (re, hz, share) = band[0];
        assert!((180.0..190.0).contains(&hz) && share > 0.75, "{band:?}");
        assert!(re < 0.0 && (re - bare).abs() < 1.5, "{re} vs {bare}");
    }
    let host = Study::<MultiStage>::resolve(None, &sets(150.0, 0.45)).unwrap();
    let band = theta_band_modes(&host.modes().unwrap());
    eprintln!("multi_stage 150 psi, mu 0.45: {band:?}");
    assert!(band.iter().any(|(re, _, _)| *re > 10.0), "{band:?}");
}

/// The calibrated set models/params/multi_stage_hydraulic_squeal.toml (docs/hydraulics.md §9)
/// shows the paper's primary squeal: the largest growth rate of its θ_s-led band modes
/// (140–250 Hz) is positive at low pressure — (100, 0.3), (200, 0.3), (200, 0.45), (400, 0.45),
/// at 225–240 Hz — falls with pressure at μ_brk 0.3 (100 → 200 → 400 → 600 psi) and is negative
/// from 400 psi at μ_brk 0.3 and at 1000 psi for μ_brk 0.3 and 0.45.
#[test]
fn calibrated_complete_model_squeals_at_low_pressure_in_the_band() {
    let file = params_file("multi_stage_hydraulic_squeal.toml");
    let growth = |p_net: f64, mu: f64| -> (f64, f64) {
        let study = Study::<Msh>::resolve(Some(&file), &sets(p_net, mu)).unwrap();
        let band = theta_band_modes(&study.modes().unwrap());
        let best = band
            .iter()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .copied()
            .unwrap_or((f64::NEG_INFINITY, 0.0, 0.0));
        eprintln!(
            "{p_net} psi, mu {mu}: theta_s-led band growth {:+.2} 1/s at {:.1} Hz (theta_s {:.2})",
            best.0, best.1, best.2
        );
        (best.0, best.1)
    };
    for (p_net, mu) in [(100.0, 0.3), (200.0, 0.3), (200.0, 0.45), (400.0, 0.45)] {
        let (re, hz) = growth(p_net, mu);
        assert!(
            re > 0.0 && (225.0..240.0).contains(&hz),
            "{p_net}, {mu}: {re} at {hz} Hz"
        );
    }
    let at_03: Vec<f64> = [100.0, 200.0, 400.0, 600.0]
        .iter()
        .map(|p| growth(*p, 0.3).0)
        .collect();
    assert!(at_03.windows(2).all(|w| w[1] < w[0]), "{at_03:?}");
    assert!(at_03[2] < 0.0 && at_03[3] < 0.0, "{at_03:?}");
    for mu in [0.3, 0.45] {
        assert!(growth(1000.0, mu).0 < 0.0);
    }
}
