//! The brake hydraulics of Appendix A composed with single_wheel (models/src/hydraulics.rs,
//! models/src/single_wheel_hydraulic.rs, docs/hydraulics.md): the steady state, the reduction to
//! single_wheel, the equivalent linear resistances, the whirl phasing of the pressures, the
//! effect of orifices on the limit cycle, and why the defaults do not show the 140–250 Hz squeal.
//! The Jacobian-vs-finite-differences check runs for the composite in tests/jacobian_fd.rs
//! (every model of the registry).

use std::ops::ControlFlow;
use std::path::Path;

use squeal_analysis::modes::ModeSet;
use squeal_analysis::simulate::{
    initial_state, primary_operating_point, simulate, NullSink, SimRequest, Start,
    MODE_START_STATE_FRACTION,
};
use squeal_analysis::state_names::state_names;
use squeal_analysis::{Silent, Study};
use squeal_models::{SingleWheel, SingleWheelHydraulic as Swh};
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::integrate::{rk4, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::Rng;

type P = <Swh as Model>::Params;
/// Pistons on the ring (the component's `N_p`).
const N_P: usize = 6;

fn limit_file() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models/params/single_wheel_hydraulic_limit.toml")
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

/// An output of the composite at `s`.
fn output(p: &P, regime: Regime, s: &[f64], name: &str) -> f64 {
    let mut out = vec![0.0; Swh::output_info().len()];
    Swh::outputs(p, regime, s, &mut out);
    let i = Swh::output_info()
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("no output {name}"));
    out[i]
}

fn set(p: &mut P, name: &str, v: f64) {
    *p.get_mut(name)
        .unwrap_or_else(|| panic!("no parameter {name}")) = v;
}

/// single_wheel's parameters taken from the composite's (shared by name).
fn single_wheel_params(p: &P) -> <SingleWheel as Model>::Params {
    let mut sp = <SingleWheel as Model>::Params::default();
    for info in <SingleWheel as Model>::Params::info() {
        *sp.get_mut(info.name).unwrap() = p.get(info.name).unwrap();
    }
    sp
}

/// Random hydraulic parameters (and pressure, friction) inside their constraints.
fn random_hydraulics(rng: &mut Rng, uneven: bool) -> P {
    loop {
        let mut p = P::default();
        set(&mut p, "P_net", rng.range(80.0, 3000.0));
        set(&mut p, "mu_brk", rng.range(0.1, 0.7));
        set(&mut p, "B_e", rng.range(2e4, 3e5));
        set(&mut p, "vol_cav", rng.range(0.5, 4.0));
        set(&mut p, "c_ph", rng.range(0.0, 1e-6));
        set(&mut p, "r_p", rng.range(6.7, 8.3));
        set(&mut p, "theta_0", rng.range(0.0, 6.3));
        for (d, l, o) in [("D_L", "L_L", "d_or"), ("D_L0", "L_L0", "d_in")] {
            let dd = rng.range(0.1, 0.5);
            set(&mut p, d, dd);
            set(&mut p, l, rng.range(1.0, 10.0));
            set(&mut p, o, dd * rng.range(0.05, 1.0));
        }
        set(&mut p, "C_D", rng.range(0.5, 0.9));
        set(&mut p, "C_lam", rng.range(1.0, 100.0));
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

/// At the operating point every cavity holds the supply pressure, no fluid moves, the pistons
/// push with P_net·A_p (Eq. 15 recovered from A9) and, for equally spaced pistons, without a
/// yaw moment (A10); the mechanical state is single_wheel's (docs/hydraulics.md §3). For
/// uneven spacing M_hyd = −P_net A_p/N_p r_p Σ sin θ_i, and the pressures are still P_net.
#[test]
fn steady_state_is_the_supply_pressure_at_random_parameters() {
    let mut rng = Rng(0x6879_6472_6f73_7461);
    for case in 0..12 {
        let uneven = case >= 8;
        let p = random_hydraulics(&mut rng, uneven);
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
        let flows = ["V_01", "V[1]", "V[2]", "V[3]", "V[4]", "V[5]", "V_N0"];
        for v in flows {
            let x = s[si::<Swh>(v)];
            assert!(x.abs() <= 1e-9, "case {case}: {v} = {x}");
        }
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let f_hyd = output(&p, regime, s, "F_hyd");
            assert!(
                (f_hyd - p_net * a_p).abs() <= 1e-10 * p_net * a_p,
                "case {case}: F_hyd = {f_hyd}, P_net A_p = {}",
                p_net * a_p
            );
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
        if !uneven {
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
}

/// Eigenvalues of the primary operating point, `(re, im)` with im ≥ 0.
fn eigenvalues<M: Model>(file: Option<&Path>, p_net: f64, mu: f64) -> Vec<(f64, f64)> {
    let pts = Study::<M>::resolve(file, &sets(p_net, mu))
        .unwrap()
        .operating_points()
        .unwrap();
    let pt = pts.iter().find(|o| o.primary).expect("a primary point");
    pt.eigenvalues.iter().map(|e| (e.re, e.im)).collect()
}

/// Reduction (docs/hydraulics.md §8): with negligible passage inertance, rigid housing, wide
/// passages and no orifice restriction (models/params/single_wheel_hydraulic_limit.toml), the
/// composite's spectrum contains every single_wheel eigenvalue to ≤ 1e-4 relative at seven
/// (P_net, μ_brk) points; the extra eigenvalues are fluid modes above 100 kHz and the
/// decoupled ring circulation at exactly −C_lam ν / (2 D²).
#[test]
fn reduces_to_single_wheel_eigenvalues_in_the_limit() {
    let file = limit_file();
    let lp: P = squeal_input::params::load_toml_file(&file).unwrap();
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
        let mut hy = eigenvalues::<Swh>(Some(&file), p_net, mu);
        assert_eq!(
            2 * hy.len() - hy.iter().filter(|e| e.1 == 0.0).count(),
            Swh::N_STATE
        );
        for (re, im) in &sw {
            let (k, err) = hy
                .iter()
                .enumerate()
                .map(|(k, (r2, i2))| (k, (re - r2).hypot(im - i2) / re.hypot(*im)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(
                err <= 1e-4,
                "P_net={p_net} mu={mu}: single_wheel λ = {re} + {im}i unmatched ({err:e})"
            );
            worst = worst.max(err);
            hy.remove(k);
        }
        assert_eq!(hy.len(), 7, "six fluid pairs and the circulation mode");
        for (re, im) in hy {
            let fluid = re.hypot(im) >= 2.0 * std::f64::consts::PI * 1e5;
            let circ = im == 0.0 && (re - circulation).abs() <= 1e-9 * circulation.abs();
            assert!(
                fluid || circ,
                "P_net={p_net} mu={mu}: extra λ = {re} + {im}i is neither"
            );
        }
    }
    eprintln!("reduction: worst relative eigenvalue error {worst:e}");
}

/// Reduction in time: from the same start (single_wheel's operating point, θ_s perturbed),
/// the composite in the limit follows single_wheel's nonlinear time history (Coulomb terms on).
#[test]
fn reduces_to_single_wheel_time_history_in_the_limit() {
    let file = limit_file();
    let mut p: P = squeal_input::params::load_toml_file(&file).unwrap();
    set(&mut p, "P_net", 150.0);
    set(&mut p, "mu_brk", 0.5);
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

/// Equivalent linear resistances (docs/hydraulics.md §4): in Regime::Linearized each passage
/// loss is R_lam V + R_eq V, with R_eq dissipating per cycle what the nonlinear loss
/// K V|V| + K_t sgn(V)|V|^1.75 dissipates at V = U sin ωt — checked by quadrature against the
/// model's own `dp_ring` and `dp_01` at several amplitudes; both regimes agree at V = 0 and R_eq
/// is 0 at the default U = 0.
#[test]
fn equivalent_linear_resistances_match_the_dissipation_per_cycle() {
    let mut p = P::default();
    set(&mut p, "d_or", 0.0625);
    set(&mut p, "d_in", 0.125);
    let mut s = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s);
    assert_eq!(output(&p, Regime::Linearized, &s, "R_eq"), 0.0);
    for u in [0.5, 5.0, 40.0, 150.0] {
        set(&mut p, "U_ring", u);
        set(&mut p, "U_inlet", u);
        for (v, loss, r_lam) in [("V[2]", "dp_ring[2]", "R_lam"), ("V_01", "dp_01", "R_lam0")] {
            let iv = si::<Swh>(v);
            let r_lam = output(&p, Regime::Linearized, &s, r_lam);
            // ∫ loss·V over a period by the midpoint rule (periodic integrand)
            let n = 4000;
            let (mut nonlinear, mut linear) = (0.0, 0.0);
            for k in 0..n {
                let vel = u * (2.0 * std::f64::consts::PI * (k as f64 + 0.5) / n as f64).sin();
                s[iv] = vel;
                nonlinear += (output(&p, Regime::Nonlinear, &s, loss) - r_lam * vel) * vel;
                linear += (output(&p, Regime::Linearized, &s, loss) - r_lam * vel) * vel;
            }
            s[iv] = 0.0;
            assert!(
                (nonlinear - linear).abs() <= 1e-6 * nonlinear,
                "{v} at U = {u}: nonlinear {nonlinear:e} vs equivalent {linear:e}"
            );
        }
    }
}

/// The most unstable mode of the primary point.
fn most_unstable(sets: &[ModeSet]) -> (&ModeSet, &squeal_analysis::modes::Mode) {
    let ps = sets.iter().find(|s| s.point.primary).unwrap();
    let m = ps
        .modes
        .iter()
        .filter(|m| m.eigen.im > 0.0)
        .max_by(|a, b| a.eigen.re.total_cmp(&b.eigen.re))
        .unwrap();
    (ps, m)
}

/// Whirl phasing (paper Sec. I; docs/hydraulics.md §9 c): at the defaults the unstable mode at
/// low pressure is a 41–45 Hz hydraulic-yaw mode (φ_s the largest kinetic-energy share), and
/// in it the pressure phase lags monotonically from piston 1 to piston 6 (θ = 30°, 90°, …,
/// 330°): a pressure wave travelling round the ring away from the inlet, with a forward first
/// circumferential harmonic larger than the backward one (travelling-wave index
/// (|F| − |B|)/(|F| + |B|) between 0.1 and 0.35: mostly the standing sin θ pattern of yaw).
#[test]
fn pressure_phase_advances_from_piston_to_piston_in_the_yaw_mode() {
    for (p_net, mu) in [(100.0, 0.5), (150.0, 0.5), (200.0, 0.6), (120.0, 0.4)] {
        let study = Study::<Swh>::resolve(None, &sets(p_net, mu)).unwrap();
        let all = study.modes().unwrap();
        let (ps, m) = most_unstable(&all);
        assert!(m.eigen.re > 0.0, "P_net={p_net} mu={mu}: unstable");
        assert!(
            (40.0..=46.0).contains(&m.eigen.freq_hz),
            "P_net={p_net} mu={mu}: {} Hz",
            m.eigen.freq_hz
        );
        assert_eq!(
            m.dominant_dofs(&ps.dofs).first().map(String::as_str),
            Some("phi_s"),
            "P_net={p_net} mu={mu}"
        );
        let (amp, phase) = m.polar().unwrap();
        let idx = |i: usize| {
            ps.dofs
                .iter()
                .position(|d| d.0 == format!("p[{i}]"))
                .unwrap()
        };
        let mut lag = vec![0.0];
        for i in 2..=N_P {
            let mut step = phase[idx(i)] - phase[idx(i - 1)];
            step -= 360.0 * (step / 360.0).round();
            assert!(
                step < 0.0,
                "P_net={p_net} mu={mu}: phase p[{i}] − p[{}] = {step}°",
                i - 1
            );
            lag.push(lag[i - 2] + step);
        }
        assert!(lag[N_P - 1] < -90.0, "{lag:?}");
        // first circumferential harmonic of the complex pressure amplitudes
        let p = study.params();
        let s0 = &ps.point.state;
        let state: Vec<f64> = s0.iter().map(|x| x.1).collect();
        let (mut f, mut b) = ((0.0, 0.0), (0.0, 0.0));
        for i in 1..=N_P {
            let th = output(p, Regime::Linearized, &state, &format!("theta_p[{i}]"));
            let (a, ph) = (amp[idx(i)], phase[idx(i)].to_radians());
            // c_i e^{+iθ} (forward, p ∝ cos(ωt − θ)) and c_i e^{−iθ} (backward)
            f.0 += a * (ph + th).cos();
            f.1 += a * (ph + th).sin();
            b.0 += a * (ph - th).cos();
            b.1 += a * (ph - th).sin();
        }
        let (ff, bb) = (f64::hypot(f.0, f.1), f64::hypot(b.0, b.1));
        let index = (ff - bb) / (ff + bb);
        eprintln!(
            "P_net={p_net} mu={mu}: {:.2} Hz re {:+.3}, phase lag from p[1] {:?}°, |p| {:?}, travelling-wave index {index:.3}",
            m.eigen.freq_hz,
            m.eigen.re,
            lag.iter().map(|x| x.round()).collect::<Vec<_>>(),
            (1..=N_P)
                .map(|i| (100.0 * amp[idx(i)]).round() / 100.0)
                .collect::<Vec<_>>()
        );
        assert!((0.1..=0.35).contains(&index), "index {index}");
    }
}

/// Orifices between the pistons (paper Sec. I: "a common remedy for whirl"; docs/hydraulics.md
/// §9 d): in nonlinear time histories of the unstable hydraulic-yaw mode (defaults at 150 psi,
/// μ_brk 0.5, Coulomb terms off), smaller orifices lower the limit-cycle rod-load amplitude by
/// more than an order of magnitude each, while the linear growth rate is the same — the
/// linearization does not see the orifice (§4).
#[test]
fn smaller_orifices_lower_the_limit_cycle() {
    let mut amps = Vec::new();
    let mut growth = Vec::new();
    for d_or in [0.25, 0.0625, 0.02] {
        let mut p = P::default();
        for (n, v) in [
            ("P_net", 150.0),
            ("mu_brk", 0.5),
            ("mu_s", 0.0),
            ("mu_ph", 0.0),
            ("mu_r", 0.0),
            ("d_or", d_or),
        ] {
            set(&mut p, n, v);
        }
        let mut req = SimRequest::new(3.0, 5e-5);
        req.start = Start::ModeAmplitude(1e-7);
        let sim = simulate::<Swh>(&p, &req, &mut NullSink, &Silent, false).unwrap();
        let sm = &sim.summary;
        assert!(sm.stopped.is_none());
        eprintln!(
            "d_or = {d_or} in: F_rod amplitude {:.4e} lb at {:.2} Hz, linear growth {:+.4} 1/s, limit cycle {:?}",
            sm.signal_amplitude, sm.dominant_freq_hz, sm.linear_growth_rate, sm.limit_cycle
        );
        amps.push(sm.signal_amplitude);
        growth.push(sm.linear_growth_rate);
    }
    assert!(growth[0] > 7.0, "the mode is unstable: {growth:?}");
    assert!(growth.iter().all(|g| *g == growth[0]), "{growth:?}");
    assert!(amps[0] > 10.0, "{amps:?}");
    for w in amps.windows(2) {
        assert!(w[1] < 0.1 * w[0], "{amps:?}");
    }
}

/// Why the defaults show no 140–250 Hz squeal (docs/hydraulics.md §9 a, a finding): where
/// single_wheel's θ_s squeal mode is unstable at low pressure, the same band is stable in the
/// composite, because the fluid clamps the stator's axial motion x_s — single_wheel's squeal
/// mode has a third of its kinetic energy in x_s, the composite's modes in the band almost none.
/// The composite keeps the paper's trend (unstable at low pressure, stable at high pressure)
/// through the 41–45 Hz hydraulic-yaw mode.
#[test]
fn fluid_clamps_the_stator_and_stabilises_the_squeal_band_at_the_defaults() {
    let band = 140.0..=250.0;
    for (p_net, mu) in [(100.0, 0.5), (150.0, 0.5), (200.0, 0.6), (300.0, 0.6)] {
        let sw = Study::<SingleWheel>::resolve(None, &sets(p_net, mu))
            .unwrap()
            .modes()
            .unwrap();
        let (sps, sm) = most_unstable(&sw);
        assert!(sm.eigen.re > 0.0 && band.contains(&sm.eigen.freq_hz));
        let ix = sps.dofs.iter().position(|d| d.0 == "x_s").unwrap();
        assert!(
            sm.energy[ix] > 0.25,
            "single_wheel x_s share {}",
            sm.energy[ix]
        );
        let hy = Study::<Swh>::resolve(None, &sets(p_net, mu))
            .unwrap()
            .modes()
            .unwrap();
        let hps = hy.iter().find(|s| s.point.primary).unwrap();
        let ihx = hps.dofs.iter().position(|d| d.0 == "x_s").unwrap();
        for m in hps
            .modes
            .iter()
            .filter(|m| m.eigen.im > 0.0 && band.contains(&m.eigen.freq_hz))
        {
            assert!(
                m.eigen.re < 0.0,
                "P_net={p_net} mu={mu}: {} Hz re {}",
                m.eigen.freq_hz,
                m.eigen.re
            );
            assert!(
                m.energy[ihx] < 0.1,
                "P_net={p_net} mu={mu}: x_s share {} at {} Hz",
                m.energy[ihx],
                m.eigen.freq_hz
            );
        }
        let (_, hm) = most_unstable(&hy);
        if p_net <= 200.0 {
            assert!(hm.eigen.re > 0.0 && (40.0..=46.0).contains(&hm.eigen.freq_hz));
        } else {
            assert!(
                hm.eigen.re < 0.0,
                "P_net={p_net}: stable, re {}",
                hm.eigen.re
            );
        }
    }
}

/// The passage losses from first principles (docs/hydraulics.md §2): the orifice equation
/// Q = C_D A_0 √(2Δp/ρ) (A4), Darcy–Weisbach with the Blasius factor f = C_f / N_R^0.25 and
/// N_R = V D/ν (A11–A13, the ν^0.25 of A14 restored), and Hagen–Poiseuille 32 ρν L V / D²
/// (the laminar branch) — against the model's `dp_ring` at several velocities of either sign.
#[test]
fn passage_losses_are_orifice_darcy_blasius_and_poiseuille() {
    let mut p = P::default();
    set(&mut p, "d_or", 0.1);
    let (rho, nu, d, l) = (p.rho_f, p.nu_f, p.D_L, p.L_L);
    let a_l = std::f64::consts::PI * d * d / 4.0;
    let a_0 = std::f64::consts::PI * p.d_or * p.d_or / 4.0;
    let mut s = vec![0.0; Swh::N_STATE];
    Swh::initial_state(&p, &mut s);
    let iv = si::<Swh>("V[3]");
    for v in [-120.0, -7.5, 0.3, 2.0, 45.0, 300.0] {
        s[iv] = v;
        let q = a_l * v;
        let orifice = rho * q * q.abs() / (2.0 * (p.C_D * a_0).powi(2));
        let n_r = v.abs() * d / nu;
        let darcy = p.C_f / n_r.powf(0.25) * (l / d) * rho / 2.0 * v * v.abs();
        let poiseuille = 32.0 * rho * nu * l * v / (d * d);
        let model = output(&p, Regime::Nonlinear, &s, "dp_ring[3]");
        let expected = orifice + darcy + poiseuille;
        assert!(
            (model - expected).abs() <= 1e-12 * expected.abs(),
            "V = {v}: {model} vs {expected}"
        );
    }
}

/// Energy balance of the fluid (docs/hydraulics.md §5): with E = Σ ½ C_cav (p_i − P_net)² +
/// Σ ½ ρ L_j A_j V_j², the rates of A1–A7 give dE/dt = −Σ (p_i − P_net) A_pist Ṡ'_i −
/// Σ A_j V_j Δp_loss,j — the network terms cancel because the inlet is held at P_net — and the
/// pistons' power Σ p_i A_pist Ṡ'_i is F_hyd ẋ_s + M_hyd φ̇_s (A8, A9, A10 in Eq. 5's frame),
/// at random states (pressures, flows, plate velocities), random hydraulic parameters and uneven
/// piston angles, in both regimes.
#[test]
fn fluid_energy_balance_holds_at_random_states() {
    let mut rng = Rng(0x656e_6572_6779);
    let n2 = Swh::N2;
    let z = |name: &str| si::<Swh>(name) - 2 * n2; // index among the first-order rates
    for case in 0..40 {
        let p = random_hydraulics(&mut rng, case % 2 == 1);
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
        let flows = ["V_01", "V[1]", "V[2]", "V[3]", "V[4]", "V[5]", "V_N0"];
        for v in flows {
            s[si::<Swh>(v)] = rng.range(-80.0, 80.0);
        }
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let (mut f, mut r) = (vec![0.0; n2], vec![0.0; Swh::N1]);
            Swh::forces(&p, regime, &s, &mut f, &mut r);
            let o = |n: &str| output(&p, regime, &s, n);
            let (c_cav, a_pist, p_net) = (o("C_cav"), o("A_pist"), p.P_net);
            let (mut de, mut work, mut scale) = (0.0, 0.0, 0.0);
            for i in 1..=N_P {
                let name = format!("p[{i}]");
                let dp = s[si::<Swh>(&name)] - p_net;
                let t = dp * a_pist * o(&format!("Sdot_rel[{i}]"));
                de += c_cav * dp * r[z(&name)];
                work -= t;
                scale += t.abs();
            }
            for (k, v) in flows.iter().enumerate() {
                let inlet = k == 0 || k == flows.len() - 1;
                let (a, l) = if inlet {
                    (o("A_L0"), p.L_L0)
                } else {
                    (o("A_L"), p.L_L)
                };
                let loss = if k == 0 {
                    o("dp_01")
                } else if k == flows.len() - 1 {
                    o("dp_N0")
                } else {
                    o(&format!("dp_ring[{k}]"))
                };
                let vel = s[si::<Swh>(v)];
                de += p.rho_f * l * a * vel * r[z(v)];
                work -= a * vel * loss;
                scale += (a * vel * loss).abs() + (p.rho_f * l * a * vel * r[z(v)]).abs();
            }
            // the power the pistons deliver to the plate is F_hyd ẋ_s + M_hyd φ̇_s (A8 and A10
            // in the same frame, the virtual work of Eq. 21's M_b)
            let piston_power: f64 = (1..=N_P)
                .map(|i| s[si::<Swh>(&format!("p[{i}]"))] * a_pist * o(&format!("Sdot_rel[{i}]")))
                .sum();
            let plate_power =
                o("F_hyd") * s[si::<Swh>("x_s_dot")] + o("M_hyd") * s[si::<Swh>("phi_s_dot")];
            assert!(
                (piston_power - plate_power).abs() <= 1e-12 * o("F_hyd").abs() * 3.0,
                "case {case}: {piston_power} vs {plate_power}"
            );
            assert!(
                (de - work).abs() <= 1e-9 * scale,
                "case {case} {regime:?}: dE/dt {de:e} vs {work:e} (scale {scale:e})"
            );
        }
    }
}

/// The same hydraulics text on the multi-stage brake (models/src/multi_stage_hydraulic.rs): its
/// operating point is multi_stage's with every cavity at P_net and no flow, and at any state the
/// composite's forces are multi_stage's plus A9 − Eq. 15 on the pressure plate x[1] and A10 on
/// phi[1], every other row unchanged.
#[test]
fn multi_stage_takes_the_same_hydraulics_on_its_pressure_plate() {
    use squeal_models::{MultiStage, MultiStageHydraulic as Msh};
    let mut rng = Rng(0x6d73_6879);
    let n2 = MultiStage::N2;
    assert_eq!((Msh::N2, Msh::N1), (n2, MultiStage::N1 + 13));
    let mut p = <Msh as Model>::Params::default();
    *p.get_mut("P_net").unwrap() = 250.0;
    let mut sp = <MultiStage as Model>::Params::default();
    for info in <MultiStage as Model>::Params::info() {
        *sp.get_mut(info.name).unwrap() = p.get(info.name).unwrap();
    }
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
    let mut out = vec![0.0; Msh::output_info().len()];
    let o =
        |out: &[f64], n: &str| out[Msh::output_info().iter().position(|x| x.name == n).unwrap()];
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
        Msh::outputs(&p, Regime::Nonlinear, &s, &mut out);
        let (ix, iphi) = (si::<Msh>("x[1]"), si::<Msh>("phi[1]"));
        for k in 0..n2 {
            let extra = if k == ix {
                o(&out, "F_pist") - 250.0 * p.get("A_p").unwrap()
            } else if k == iphi {
                o(&out, "M_hyd")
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
            o(&out, "M_hyd").abs() > 1.0,
            "the perturbed pressures give a moment"
        );
        assert_eq!(r[0], rm[0], "omega_w");
    }
}

/// At the defaults the least stable mode is a fluid mode of the ring (pressures alternating
/// from piston to piston) with almost no displacement: scaled by its largest displacement, the
/// default mode start put 4e13 psi into the cavities and RK4 failed at the second step. The
/// start is now bounded by the cavities' nominal pressure, says so, and the default run works.
#[test]
fn default_mode_start_of_a_fluid_mode_is_bounded_and_runs() {
    let p = P::default();
    let op = primary_operating_point::<Swh>(&p).unwrap();
    let mut warnings = Vec::new();
    let (s, _) = initial_state::<Swh>(&p, &Start::ModeAmplitude(1e-6), &mut warnings).unwrap();
    let names = state_names::<Swh>();
    let p_net = p.get("P_net").unwrap();
    let mut largest: f64 = 0.0;
    for (i, n) in names.iter().enumerate() {
        if n.starts_with("p[") {
            largest = largest.max((s[i] - op[i]).abs() / p_net);
        }
    }
    assert!(
        largest > 0.5 * MODE_START_STATE_FRACTION
            && largest <= MODE_START_STATE_FRACTION * (1.0 + 1e-12),
        "largest cavity pressure move {largest} of P_net"
    );
    let w: Vec<String> = warnings.iter().map(|m| m.to_string()).collect();
    assert!(
        w.iter().any(|m| m.contains("mode_amplitude `1e-6`")
            && m.contains("scaled by")
            && m.contains("`p[")),
        "{w:?}"
    );
    let req = SimRequest::new(0.05, 1e-5);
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
