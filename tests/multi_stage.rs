//! The multi-stage brake (models/src/multi_stage.rs, docs/multi_stage.md): equilibrium facts of
//! the heat stack at random parameter sets, and its non-diagonal (consistent beam) mass matrix.
//! The Jacobian-vs-finite-differences check runs for it in analysis/tests/every_model/jacobian_fd.rs (every model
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
    assert_eq!((MultiStage::N2, MultiStage::N1), (41, 1));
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

/// An output of multi_stage at `s` (parameter-only ones at any state).
fn out_of(p: &<MultiStage as Model>::Params, s: &[f64], name: &str) -> f64 {
    let mut out = vec![0.0; MultiStage::output_info().len()];
    MultiStage::outputs(p, Regime::Linearized, s, &mut out);
    out[output(name)]
}

/// Mass properties from the parts (docs/multi_stage.md §3, "Mass properties"): the assembled
/// mass matrix's rigid-body fore-aft mass and yaw inertia of the non-rotating brake — tube,
/// what its nodes carry, the pressure plate, the stators and the backing plate, each disc at its
/// own position along the axle from the element thicknesses — equal the sums over the parts, at
/// the defaults and at random thicknesses and masses; the defaults' disc masses and inertias are
/// those of carbon discs of their thickness, and I_θ is the sum of the non-rotating parts' polar
/// inertias. Fails if the stack's fore-aft masses or their parallel-axis inertia are left out of
/// the tube nodes (as with the tube's node 4 at 0.05 lb·in·s² beside Σ m (z − z₄)²) or put at
/// the wrong node.
#[test]
fn lumped_inertias_are_the_sums_of_the_parts() {
    let n = MultiStage::N2;
    let mut rng = Rng(0x6d61_7373);
    for case in 0..5 {
        let mut p = <MultiStage as Model>::Params::default();
        if case > 0 {
            for (name, lo, hi) in [
                ("t_pp", 0.7, 1.0),
                ("t_sta", 1.0, 1.4),
                ("t_rot", 1.0, 1.5),
                ("t_bp", 0.7, 1.1),
                ("m_pp", 0.02, 0.04),
                ("m_sta", 0.03, 0.05),
                ("m_bp", 0.02, 0.05),
            ] {
                *p.get_mut(name).unwrap() = rng.range(lo, hi);
            }
        }
        let s0 = vec![0.0; MultiStage::N_STATE];
        // tube node 5 at the backing plate's centre (the model checks it lies in the plate)
        let z_bp_4 = out_of(&p, &s0, "z_bp_4");
        *p.get_mut("L_tt[4]").unwrap() = z_bp_4;
        p.validate().unwrap();
        let mut m = vec![0.0; n * n];
        MultiStage::mass_matrix(&p, &mut m);
        let g = |k: &str| p.get(k).unwrap();
        let l: Vec<f64> = (1..=4).map(|k| g(&format!("L_tt[{k}]"))).collect();
        let z: Vec<f64> = (0..5).map(|k| l[..k].iter().sum()).collect();
        let quad = |r: &[f64]| -> f64 {
            (0..n)
                .map(|i| r[i] * (0..n).map(|j| m[i * n + j] * r[j]).sum::<f64>())
                .sum()
        };
        // the parts, (mass, position z from the rod node, own yaw inertia)
        let n_rot = 5;
        let (t_pp, t_sta, t_rot, t_bp) = (g("t_pp"), g("t_sta"), g("t_rot"), g("t_bp"));
        let mut discs: Vec<(f64, f64, f64)> = vec![(g("m_pp"), t_pp / 2.0, g("I_pp"))];
        for k in 1..n_rot {
            let c = t_pp + k as f64 * t_rot + (k as f64 - 0.5) * t_sta;
            discs.push((g("m_sta"), c, g("I_sta")));
        }
        let m_spl: f64 = discs.iter().map(|d| d.0).sum();
        let c_spl = discs.iter().map(|d| d.0 * d.1).sum::<f64>() / m_spl;
        let c_bp = t_pp + n_rot as f64 * t_rot + (n_rot - 1) as f64 * t_sta + t_bp / 2.0;
        assert!((c_bp - c_spl - z_bp_4).abs() <= 1e-12 * c_bp);
        // discs placed along the axle: node 4 at the splined elements' centre of mass
        let mut parts: Vec<(f64, f64, f64)> = discs
            .iter()
            .map(|&(mi, c, i)| (mi, z[3] + c - c_spl, i))
            .collect();
        parts.push((g("m_bp"), z[3] + z_bp_4, g("I_bp")));
        for (k, zk) in z.iter().enumerate() {
            parts.push((
                g(&format!("m_tt[{}]", k + 1)),
                *zk,
                g(&format!("I_tt[{}]", k + 1)),
            ));
        }
        let rho_a = g("rhoA_tt");
        let tube_mass = rho_a * z[4];
        let tube_yaw = rho_a * z[4].powi(3) / 3.0; // ∫ ρA z² dz about the rod node
                                                   // rigid fore-aft translation of the non-rotating brake: every tube node y = 1
        let mut r = vec![0.0; n];
        for k in 1..=5 {
            r[dof(&format!("y_tt[{k}]"))] = 1.0;
        }
        let mass_m = quad(&r);
        let mass_parts = parts.iter().map(|q| q.0).sum::<f64>() + tube_mass;
        // rigid yaw about the rod node: y_tt[k] = z_k, s_tt[k] = 1, every non-rotating disc's φ = 1
        let mut r = vec![0.0; n];
        for k in 1..=5 {
            r[dof(&format!("y_tt[{k}]"))] = z[k - 1];
            r[dof(&format!("s_tt[{k}]"))] = 1.0;
        }
        for i in (1..=11).filter(|i| i % 2 == 1) {
            r[dof(&format!("phi[{i}]"))] = 1.0;
        }
        let yaw_m = quad(&r);
        let yaw_parts = parts.iter().map(|q| q.0 * q.1 * q.1 + q.2).sum::<f64>() + tube_yaw;
        eprintln!(
            "case {case}: fore-aft mass {mass_m:.6} (parts {mass_parts:.6}) lb s^2/in, yaw inertia about the rod node {yaw_m:.5} (parts {yaw_parts:.5}) lb in s^2; J_spl {:.4}",
            out_of(&p, &s0, "J_spl")
        );
        assert!(
            (mass_m - mass_parts).abs() <= 1e-12 * mass_parts,
            "case {case}"
        );
        assert!(
            (yaw_m - yaw_parts).abs() <= 1e-10 * yaw_parts,
            "case {case}"
        );
        if case == 0 {
            // the defaults: carbon discs of their thickness (0.065 lb/in^3, g = 386.09 in/s^2)
            let rho_c = 0.065 / 386.09;
            let a_stat = std::f64::consts::PI * (g("R_o").powi(2) - g("R_sp").powi(2));
            let a_rot = std::f64::consts::PI * (g("R_w").powi(2) - g("R_i").powi(2));
            for (mass, inertia, area, t, ro, ri) in [
                ("m_pp", "I_pp", a_stat, t_pp, g("R_o"), g("R_sp")),
                ("m_sta", "I_sta", a_stat, t_sta, g("R_o"), g("R_sp")),
                ("m_bp", "I_bp", a_stat, t_bp, g("R_o"), g("R_sp")),
                ("m_rot", "I_rot", a_rot, t_rot, g("R_w"), g("R_i")),
            ] {
                let mi = rho_c * area * t;
                let ii = mi * ((ro * ro + ri * ri) / 4.0 + t * t / 12.0);
                assert!(
                    (g(mass) - mi).abs() <= 2e-3 * mi,
                    "{mass} = {} vs {mi}",
                    g(mass)
                );
                assert!(
                    (g(inertia) - ii).abs() <= 2e-3 * ii,
                    "{inertia} = {} vs {ii}",
                    g(inertia)
                );
            }
            // the stators' parallel-axis yaw inertia about node 4 is carried there
            let j_spl: f64 = discs.iter().map(|d| d.0 * (d.1 - c_spl).powi(2)).sum();
            assert!((out_of(&p, &s0, "J_spl") - j_spl).abs() <= 1e-12 * j_spl);
            assert!(j_spl > 1.0, "J_spl = {j_spl}");
            // I_θ: discs (annuli R_sp..R_o), the housing ring (radius of gyration 7.75 in, its
            // polar inertia twice its diametral I_tt[1]), the tube (mean radius 5.325 in)
            let i_theta = out_of(&p, &s0, "I_theta_stack")
                + 2.0 * g("I_tt[1]")
                + tube_mass * 5.325f64.powi(2);
            assert!(
                (g("I_theta") - i_theta).abs() <= 5e-3 * i_theta,
                "I_theta = {} vs the parts' {i_theta}",
                g("I_theta")
            );
            assert!((g("m_tt[1]") * 7.75f64.powi(2) - 2.0 * g("I_tt[1]")).abs() <= 0.01);
        }
    }
}

/// Momentum balance (docs/multi_stage.md §3): the heat stack's clamp load is reacted inside the
/// brake — F_hyd pushes the pressure plate outboard and the piston housing inboard, the faces
/// pass it to the backing plate, the torque tube (K_bx) back to the housing — so at any state at
/// rest the axial forces of every element and the housing sum to the housing support's spring
/// force −K_hx x_h alone, whatever the contact, the pressure and the friction.
#[test]
fn axial_forces_of_the_brake_sum_to_the_housing_support() {
    let mut rng = Rng(0x6d6f_6d65);
    let n = MultiStage::N2;
    let axial: Vec<usize> = MultiStage::dofs()
        .iter()
        .enumerate()
        .filter(|(_, d)| d.name.starts_with("x[") || d.name == "x_h")
        .map(|(i, _)| i)
        .collect();
    assert_eq!(axial.len(), 12);
    for case in 0..10 {
        type Ps = <MultiStage as Model>::Params;
        let p = Ps {
            P_net: rng.range(50.0, 1500.0),
            mu_brk: rng.range(0.1, 0.6),
            ..Default::default()
        };
        let mut s = vec![0.0; MultiStage::N_STATE];
        MultiStage::initial_state(&p, &mut s);
        for x in s.iter_mut().take(n) {
            *x = rng.range(-1e-3, 1e-3);
        }
        for (k, &i) in axial.iter().enumerate() {
            s[i] -= 1e-3 * k as f64;
        }
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let (mut f, mut r) = (vec![0.0; n], vec![0.0; MultiStage::N1]);
            MultiStage::forces(&p, regime, &s, &mut f, &mut r);
            let sum: f64 = axial.iter().map(|&i| f[i]).sum();
            let support = -p.K_hx * s[dof("x_h")];
            let scale = p.P_net * p.A_p;
            assert!(
                (sum - support).abs() <= 1e-9 * scale,
                "case {case} {regime:?}: Σ axial forces {sum} vs the support's {support}"
            );
        }
    }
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

/// Index of the DOF called `name` in the model's state order.
fn dof(name: &str) -> usize {
    MultiStage::dofs()
        .iter()
        .position(|d| d.name == name)
        .unwrap_or_else(|| panic!("no DOF {name}"))
}

/// Solve `K u = f` on the DOFs `free` of the row-major n2 × n2 `k` (every other DOF held at 0).
fn static_solve(k: &[f64], free: &[usize], loads: &[(usize, f64)]) -> Vec<f64> {
    let n = MultiStage::N2;
    let kf = nalgebra::DMatrix::from_fn(free.len(), free.len(), |i, j| k[free[i] * n + free[j]]);
    let mut f = nalgebra::DVector::zeros(free.len());
    for &(d, v) in loads {
        f[free
            .iter()
            .position(|&x| x == d)
            .expect("load on a free DOF")] = v;
    }
    let u = kf
        .lu()
        .solve(&f)
        .expect("the supported beam is not singular");
    let mut out = vec![0.0; n];
    for (i, &d) in free.iter().enumerate() {
        out[d] = u[i];
    }
    out
}

/// One beam of the model: its nodes' (deflection, slope) DOFs, positions z and bending stiffness.
struct Beam {
    name: &'static str,
    nodes: Vec<(usize, usize)>,
    z: Vec<f64>,
    ei: f64,
}

/// Cantilever and propped-cantilever deflections of the beam `b` under the model's stiffness
/// matrix `k`, against the closed forms (Euler–Bernoulli; Hermite elements are exact at the nodes
/// under nodal loads). `clamped` is the node index held in y and s (None: the beam's own ground
/// end, at z = 0), the prop is the last node (y = 0).
fn check_beam_statics(k: &[f64], b: &Beam, clamped: Option<usize>) {
    let (p, m) = (1.0e3, 2.0e4);
    let last = b.nodes.len() - 1;
    let l = b.z[last];
    let ei = b.ei;
    let free: Vec<usize> = (0..b.nodes.len())
        .filter(|&i| Some(i) != clamped)
        .flat_map(|i| [b.nodes[i].0, b.nodes[i].1])
        .collect();
    let propped: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&d| d != b.nodes[last].0)
        .collect();
    // point load p at z = a on a cantilever: deflection and slope at z
    let y_p = |a: f64, z: f64| {
        if z <= a {
            p * z * z * (3.0 * a - z) / (6.0 * ei)
        } else {
            p * a * a * (3.0 * z - a) / (6.0 * ei)
        }
    };
    let s_p = |a: f64, z: f64| {
        if z <= a {
            p * (2.0 * a * z - z * z) / (2.0 * ei)
        } else {
            p * a * a / (2.0 * ei)
        }
    };
    let a_mid = b.z[last / 2 + usize::from(clamped.is_some())];
    let i_mid = b.z.iter().position(|&z| z == a_mid).unwrap();
    // the prop's reaction to a load at a_mid (compatibility at z = L)
    let r_prop = p * a_mid * a_mid * (3.0 * l - a_mid) / (2.0 * l.powi(3));
    // (case, free DOFs, nodal loads, closed-form (y, s) at z)
    type Closed<'a> = Box<dyn Fn(f64) -> (f64, f64) + 'a>;
    type Case<'a> = (&'a str, &'a [usize], Vec<(usize, f64)>, Closed<'a>);
    let cases: [Case; 4] = [
        (
            "cantilever, end load",
            &free,
            vec![(b.nodes[last].0, p)],
            Box::new(|z| (y_p(l, z), s_p(l, z))),
        ),
        (
            "cantilever, end moment",
            &free,
            vec![(b.nodes[last].1, m)],
            Box::new(|z| (m * z * z / (2.0 * ei), m * z / ei)),
        ),
        (
            "propped, end moment",
            &propped,
            vec![(b.nodes[last].1, m)],
            Box::new(|z| {
                (
                    m * z * z * (z - l) / (4.0 * ei * l),
                    m * (3.0 * z * z - 2.0 * l * z) / (4.0 * ei * l),
                )
            }),
        ),
        (
            "propped, load at an inner node",
            &propped,
            vec![(b.nodes[i_mid].0, p)],
            Box::new(|z| {
                (
                    y_p(a_mid, z) - r_prop * z * z * (3.0 * l - z) / (6.0 * ei),
                    s_p(a_mid, z) - r_prop * z * (2.0 * l - z) / (2.0 * ei),
                )
            }),
        ),
    ];
    for (what, free, loads, closed) in cases {
        let u = static_solve(k, free, &loads);
        let scale =
            b.z.iter()
                .map(|&z| closed(z).0.abs().max(closed(z).1.abs() * l))
                .fold(0.0, f64::max);
        for (i, &(iy, is)) in b.nodes.iter().enumerate() {
            let (y, s) = closed(b.z[i]);
            assert!(
                (u[iy] - y).abs() <= 1e-10 * scale && (u[is] - s).abs() * l <= 1e-10 * scale,
                "{} {what}, node {i}: y = {} vs {y}, s = {} vs {s}",
                b.name,
                u[iy],
                u[is]
            );
        }
    }
}

/// Statics of the torque tube (Eqs. B1–B2) and the axle (Eqs. B4–B5) from the model's own
/// stiffness matrix, with every coupling to the rest of the model off (bushings, splines, keys,
/// backing plate, rod pin): cantilever and propped cantilever under end loads, end moments and
/// an inner load reproduce the closed-form Euler–Bernoulli deflections and slopes at every node.
/// Fails if an element is assembled over the wrong DOFs or length, a slope sign is flipped, or
/// a coupling leaks into the beams.
#[test]
fn torque_tube_and_axle_stiffness_reproduce_closed_form_beam_statics() {
    let mut p = <MultiStage as Model>::Params::default();
    for name in [
        "K_FPH", "K_MPH", "K_FTP", "K_MTP", "K_sp", "K_bk", "K_bp", "K_pin",
    ] {
        *p.get_mut(name).unwrap() = 0.0;
    }
    // unequal elements, so that a length assigned to the wrong element shows
    for (k, l) in [3.0, 2.5, 4.0, 6.5].into_iter().enumerate() {
        *p.get_mut(&format!("L_tt[{}]", k + 1)).unwrap() = l;
    }
    let n = MultiStage::N2;
    let mut k = vec![0.0; n * n];
    MultiStage::stiffness_matrix(&p, &mut k);
    let nodes = |y: &str, s: &str, count: usize| -> Vec<(usize, usize)> {
        (1..=count)
            .map(|i| (dof(&format!("{y}[{i}]")), dof(&format!("{s}[{i}]"))))
            .collect()
    };
    let cumulative = |ls: &[f64], start: f64| -> Vec<f64> {
        let mut z = vec![start];
        for l in ls {
            z.push(z.last().unwrap() + l);
        }
        z
    };
    let l_tt: Vec<f64> = (1..=4)
        .map(|k| p.get(&format!("L_tt[{k}]")).unwrap())
        .collect();
    let l_ax: Vec<f64> = (1..=3)
        .map(|k| p.get(&format!("L_ax[{k}]")).unwrap())
        .collect();
    let tube = Beam {
        name: "torque tube",
        nodes: nodes("y_tt", "s_tt", 5),
        z: cumulative(&l_tt, 0.0),
        ei: p.EI_tt,
    };
    let axle = Beam {
        name: "axle",
        nodes: nodes("y_ax", "s_ax", 3),
        z: cumulative(&l_ax, 0.0)[1..].to_vec(),
        ei: p.EI_ax,
    };
    for b in [&tube, &axle] {
        let own: Vec<usize> = b.nodes.iter().flat_map(|&(y, s)| [y, s]).collect();
        for &i in &own {
            for j in (0..n).filter(|j| !own.contains(j)) {
                assert_eq!(k[i * n + j], 0.0, "{}: K couples {i} to {j}", b.name);
            }
        }
    }
    // the tube clamped at its rod node (node 1) and propped at the backing plate (node 5); the
    // axle clamped at the truck beam (its ground end) and propped at the wheel centre (node 3)
    check_beam_statics(&k, &tube, Some(0));
    check_beam_statics(&k, &axle, None);
}

/// Mechanical energy of the model at `s` with friction, damping and drag off:
/// ½ q̇ᵀ M q̇ + ½ qᵀ K q + V_nl(q), M and K the model's matrices and V_nl the potential of the
/// remaining (contact, rod, hydraulic) forces, −∫₀¹ F_nl(t q)·q dt with F_nl = F + K q at rest
/// (Gauss–Legendre, exact: F_nl is a cubic polynomial in q). Path-independent only if those
/// forces are conservative, which the test below relies on.
fn mechanical_energy(p: &<MultiStage as Model>::Params, m: &[f64], k: &[f64], s: &[f64]) -> f64 {
    let n = MultiStage::N2;
    let (q, qd) = (&s[..n], &s[n..2 * n]);
    let quad = |a: &[f64], x: &[f64]| -> f64 {
        (0..n)
            .map(|i| x[i] * (0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>())
            .sum()
    };
    let mut v_nl = 0.0;
    for (x, w) in squeal_testkit::quadrature::gauss_legendre(4) {
        let t = 0.5 * (x + 1.0);
        let mut st = s.to_vec();
        for i in 0..n {
            st[i] = t * q[i];
            st[n + i] = 0.0;
        }
        let (mut f, mut r) = (vec![0.0; n], vec![0.0; MultiStage::N1]);
        MultiStage::forces(p, Regime::Nonlinear, &st, &mut f, &mut r);
        let work: f64 = (0..n)
            .map(|i| (f[i] + (0..n).map(|j| k[i * n + j] * st[j]).sum::<f64>()) * q[i])
            .sum();
        v_nl -= 0.5 * w * work;
    }
    0.5 * quad(m, qd) + 0.5 * quad(k, q) + v_nl
}

/// With friction (μ_brk, the spline, key and bushing Coulomb terms), every damper and the tire
/// drag off, the model is conservative: RK4 (the runtime's integrator, M⁻¹ through the
/// Cholesky factor) conserves ½ q̇ᵀ M q̇ + V to O(dt⁴): the energy error after a fixed time
/// falls at least 16-fold per halving of dt. (Measured: 32-fold, order 5.0 — RK4's order for the
/// energy of a near-linear oscillator, whose amplification factor per step is
/// |R(iωh)|² = 1 − (ωh)⁶/72 + …, so (ωh)⁵ over a fixed time; the bound O(dt⁴) is what holds
/// for any smooth system.) Fails if M in the right-hand side differs from the model's mass
/// matrix (the error then stays O(1) as dt falls), or if any structural coupling (bushings,
/// splines, keys, rod, contact) is not symmetric (the potential is then path-dependent).
#[test]
fn rk4_conserves_mechanical_energy_to_fourth_order_without_friction_damping_and_drag() {
    use squeal_runtime::integrate::Rk4Buffers;
    use squeal_runtime::jacobian::Workspace;
    let mut p = <MultiStage as Model>::Params::default();
    for info in <MultiStage as Model>::Params::info() {
        let name = info.name;
        if name.starts_with("C_") || name.starts_with("beta_") || name.starts_with("mu_") {
            *p.get_mut(name).unwrap() = 0.0;
        }
    }
    // drag off: W must be positive, so a weight that makes F_drag negligible (≤ 1e-12 lb)
    p.W = 1e-12;
    let n = MultiStage::N2;
    let (mut m, mut k, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    MultiStage::mass_matrix(&p, &mut m);
    MultiStage::stiffness_matrix(&p, &mut k);
    MultiStage::damping_matrix(&p, &mut c);
    assert!(c.iter().all(|&x| x == 0.0), "every damper is off");
    // a compressed, yawed, moving state (deterministic): faces closed by 1–3 mil, so the
    // cubic contact law is active
    let mut rng = Rng(0x656e_6572_6779);
    let mut s0 = vec![0.0; MultiStage::N_STATE];
    MultiStage::initial_state(&p, &mut s0);
    for i in 0..n {
        let rotation = MultiStage::dofs()[i].kind == squeal_runtime::DofKind::Rotation;
        let scale = if rotation { 1e-5 } else { 1e-4 };
        s0[i] = scale * rng.range(-1.0, 1.0);
        s0[n + i] = 1e3 * scale * rng.range(-1.0, 1.0);
    }
    // the stack's axial DOFs x[1], x[2], … are the first of the state
    for (i, d) in MultiStage::dofs().iter().enumerate() {
        if d.name.starts_with("x[") {
            assert_eq!(d.name, format!("x[{}]", i + 1));
            s0[i] += -2e-3 * i as f64;
        }
    }
    let e0 = mechanical_energy(&p, &m, &k, &s0);
    let duration = 2e-3;
    let mut ws = Workspace::<MultiStage>::new(p.clone()).unwrap();
    let mut errors = Vec::new();
    for steps in [4000u32, 8000, 16000] {
        let h = duration / f64::from(steps);
        let mut s = s0.clone();
        let mut buf = Rk4Buffers::new(s.len());
        for _ in 0..steps {
            buf.step(&mut ws, Regime::Nonlinear, &mut s, h);
        }
        let e = mechanical_energy(&p, &m, &k, &s);
        errors.push(((e - e0) / e0).abs());
    }
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("E0 = {e0:e} lb in; relative energy errors {:.3e} {:.3e} {:.3e} at dt = T/4000, T/8000, T/16000; observed orders {orders:.2?}", errors[0], errors[1], errors[2]);
    for o in &orders {
        assert!(
            (3.8..=5.5).contains(o),
            "energy error order {o} (errors {errors:?})"
        );
    }
    assert!(errors[2] < 1e-6, "{errors:?}");
}

/// The fore-aft pair of multi-stage brakes sharing the centre lug (models/src/multi_stage_pair.rs).
/// Its Jacobian is checked against finite differences with every registered model in
/// analysis/tests/every_model/jacobian_fd.rs.
mod pair {
    use super::*;
    use squeal_models::MultiStagePair;
    use squeal_runtime::eigen::{eigenvalues, C64};
    use squeal_runtime::jacobian::Workspace;
    use squeal_runtime::linearize::state_matrix;

    type PairParams = <MultiStagePair as Model>::Params;
    type SingleParams = <MultiStage as Model>::Params;

    const AT: [(&str, f64); 2] = [("P_net", 150.0), ("mu_brk", 0.5)];

    fn pair_params() -> PairParams {
        let mut p = PairParams::default();
        for (k, v) in AT {
            *p.get_mut(k).unwrap() = v;
        }
        p
    }

    /// Instance `inst` of `p` as a single-brake set, with the lug scaled by `lug` (m, C, K).
    fn single_of(p: &PairParams, inst: &str, lug: f64) -> SingleParams {
        let mut s = SingleParams::default();
        for info in SingleParams::info() {
            let v = p
                .get(info.name)
                .or_else(|| p.get(&format!("{inst}.{}", info.name)))
                .expect("every multi_stage parameter is shared or per-instance");
            *s.get_mut(info.name).unwrap() = v;
        }
        s.m_lug *= lug;
        s.C_lug *= lug;
        s.K_lug *= lug;
        s
    }

    fn op<M: Model>(p: &M::Params) -> Vec<f64> {
        EquilibriumSolver::<M>::from_params(p.clone())
            .unwrap()
            .solve_nominal(&NewtonOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", M::NAME))
            .state
    }

    /// With identical brakes the pair's operating point is each brake's with half the lug (both
    /// rod loads press on one lug, Eq. 28): every DOF of both instances, the lug and the wheel
    /// speeds agree.
    #[test]
    fn operating_point_is_each_brakes_with_half_the_lug() {
        let p = pair_params();
        let pair = op::<MultiStagePair>(&p);
        let single = op::<MultiStage>(&single_of(&p, "fore", 0.5));
        let names: Vec<&str> = MultiStagePair::dofs().iter().map(|d| d.name).collect();
        assert_eq!(
            (MultiStagePair::N2, MultiStagePair::N1),
            (2 * MultiStage::N2 - 1, 2)
        );
        for (i, d) in MultiStage::dofs().iter().enumerate() {
            let want = single[if i < MultiStage::N2 {
                i
            } else {
                2 * MultiStage::N2 + i - MultiStage::N2
            }];
            for inst in ["fore", "aft"] {
                let name = if d.name == "y_lug" {
                    "y_lug".to_string()
                } else {
                    format!("{inst}.{}", d.name)
                };
                let j = names.iter().position(|n| *n == name).unwrap();
                let j = if j < MultiStagePair::N2 {
                    j
                } else {
                    2 * MultiStagePair::N2 + j - MultiStagePair::N2
                };
                let got = pair[j];
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1e-6),
                    "{name}: pair {got:e}, single brake {want:e}"
                );
            }
        }
    }

    /// Eigenvalues (im > 0) of the single brake `s`.
    fn single_spectrum(s: SingleParams) -> Vec<C64> {
        let o = op::<MultiStage>(&s);
        let mut ws = Workspace::<MultiStage>::new(s).unwrap();
        let a = state_matrix(&mut ws, &o).unwrap();
        let mut e = eigenvalues(&a, MultiStage::N_STATE).unwrap();
        e.retain(|z| z.im > 0.0);
        e
    }

    fn nearest(z: C64, set: &[C64]) -> f64 {
        set.iter()
            .map(|w| (w - z).norm() / z.norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// The pair's spectrum splits into the in-phase family — θ_s in phase, rod loads adding on
    /// the lug: the single brake with half the lug (m_lug/2, C_lug/2, K_lug/2) — and the
    /// out-of-phase family — θ_s 180° apart, rod loads cancelling, lug at rest: the single brake
    /// with a rigid lug (K_lug = 10¹², its own lug mode left out). With identical brakes the
    /// swap symmetry makes this exact: every eigenvalue of the pair is one of the two. At
    /// 150 psi, μ_brk 0.5 both families squeal: out of phase at ≈ 162 Hz (+59.5 1/s), in phase
    /// at ≈ 146 Hz (+2.0 1/s; the compliant lug lowers it). (The families are told apart by
    /// eigenvalue here; the eigenvector labels are the next test's.)
    #[test]
    fn spectrum_splits_into_in_phase_and_out_of_phase_families() {
        let p = pair_params();
        let half = single_spectrum(single_of(&p, "fore", 0.5));
        let mut rigid_lug = single_of(&p, "fore", 1.0);
        rigid_lug.K_lug = 1e12;
        let lug_rad_s = (rigid_lug.K_lug / rigid_lug.m_lug).sqrt();
        let rigid: Vec<C64> = single_spectrum(rigid_lug)
            .into_iter()
            .filter(|z| z.im < 0.1 * lug_rad_s)
            .collect();
        let o = op::<MultiStagePair>(&p);
        let mut ws = Workspace::<MultiStagePair>::new(p.clone()).unwrap();
        let a = state_matrix(&mut ws, &o).unwrap();
        let mut pair = eigenvalues(&a, MultiStagePair::N_STATE).unwrap();
        pair.retain(|z| z.im > 0.0);
        assert_eq!(pair.len(), half.len() + rigid.len(), "{pair:?}");
        let (mut n_in, mut n_out) = (0, 0);
        let mut unstable = Vec::new();
        for z in &pair {
            let (d_in, d_out) = (nearest(*z, &half), nearest(*z, &rigid));
            assert!(
                d_in.min(d_out) <= 1e-5,
                "{z}: {d_in:e} from the half-lug brake, {d_out:e} from the rigid-lug brake"
            );
            // a mode of both families at once (a mode without lug motion whose two copies
            // coincide) counts for neither
            if d_in.max(d_out) <= 1e-5 {
                continue;
            }
            let in_phase = d_in <= 1e-5;
            if in_phase {
                n_in += 1;
            } else {
                n_out += 1;
            }
            if z.re > 0.0 {
                unstable.push((z.im / (2.0 * std::f64::consts::PI), in_phase));
            }
        }
        assert!(
            n_in >= 8 && n_out >= 8,
            "{n_in} in-phase, {n_out} out-of-phase"
        );
        unstable.sort_by(|a, b| a.0.total_cmp(&b.0));
        assert_eq!(unstable.len(), 2, "{unstable:?}");
        assert!(unstable[0].1 && !unstable[1].1, "{unstable:?}");
        assert!(
            (140.0..155.0).contains(&unstable[0].0) && (155.0..175.0).contains(&unstable[1].0),
            "{unstable:?}"
        );
    }

    /// The families `squeal modes` prints come from the eigenvectors: at 150 psi, μ_brk 0.5 the
    /// two unstable modes are labelled as their eigenvalues place them (the ≈ 146 Hz mode in
    /// phase, the ≈ 162 Hz mode 180° out of phase with equal θ_s amplitudes). With inverse
    /// iteration shifted by 1e-10·‖A‖∞ (≈ the mode spacing here) both came out "in-phase".
    #[test]
    fn mode_shapes_label_the_families_as_the_eigenvalues_do() {
        use squeal_analysis::{Family, Study};
        let sets = Study::<MultiStagePair>::new(pair_params())
            .unwrap()
            .modes()
            .unwrap();
        let mut unstable: Vec<_> = sets[0]
            .modes
            .iter()
            .filter(|m| m.eigen.re > 0.0 && m.eigen.im > 0.0)
            .collect();
        unstable.sort_by(|a, b| a.eigen.freq_hz.total_cmp(&b.eigen.freq_hz));
        assert_eq!(unstable.len(), 2);
        let fam = |m: &squeal_analysis::Mode| m.family.clone().expect("a pair model's mode family");
        let (low, high) = (fam(unstable[0]), fam(unstable[1]));
        assert_eq!(low.family, Family::InPhase, "{low:?}");
        assert_eq!(high.family, Family::OutOfPhase, "{high:?}");
        assert!((high.phase_deg.abs() - 180.0).abs() < 1.0, "{high:?}");
        let [a, b] = high.phase_amplitude;
        assert!((a - b).abs() <= 1e-3 * a.max(b), "{high:?}");
    }
}
