//! Checks of statements in docs/errata.md and docs/conventions.md that no other test makes,
//! through the models' public forces and outputs.
//!
//! * The sign of M_b (Eq. 10 vs Eq. 12) and the signs of F_rod (Eq. 16 = Eq. B7) in Eqs. 21,
//!   22, 25 and 28, by virtual work: without brake friction every displacement-dependent force
//!   of the model derives from a potential, so the stiffness −∂F/∂q is symmetric.
//! * Eq. 16's "K0" is K_θ = R_e² K_rod of Eq. 1: the rod's torsional stiffness on θ_s.
//! * Eq. 1's r_eff is the torque radius of a uniform stress over the annulus (Eqs. 7, 9).
//! * μ_grd(S) is the magic formula and odd in S (Eqs. 18–19).

use squeal_models::{NegativeDamping, SingleWheel, WheelPair};
use squeal_runtime::jacobian::state_jacobian;
use squeal_runtime::{Model, ParamSet, Regime};

/// `−∂F/∂q` (N2 × N2, row-major) in Regime::Linearized at `state`: the state Jacobian's
/// M⁻¹∂F/∂q block times the mass.
fn stiffness<M: Model>(p: &M::Params, state: &[f64]) -> Vec<f64> {
    let n2 = M::N2;
    let a = state_jacobian::<M>(p, Regime::Linearized, state).expect("valid parameters");
    let mut m = vec![0.0; n2];
    M::mass_diag(p, &mut m);
    let mut k = vec![0.0; n2 * n2];
    for i in 0..n2 {
        for j in 0..n2 {
            k[i * n2 + j] = -a[(n2 + i, j)] * m[i];
        }
    }
    k
}

/// Largest |K_ij − K_ji| relative to √|K_ii K_jj| (the natural scale of an off-diagonal term).
fn asymmetry(k: &[f64], n: usize) -> (f64, usize, usize) {
    let mut worst = (0.0, 0, 0);
    for i in 0..n {
        for j in 0..i {
            let scale = (k[i * n + i] * k[j * n + j]).abs().sqrt().max(1e-300);
            let d = (k[i * n + j] - k[j * n + i]).abs() / scale;
            if d > worst.0 {
                worst = (d, i, j);
            }
        }
    }
    worst
}

fn name_index<M: Model>(name: &str) -> usize {
    M::dofs()
        .iter()
        .position(|d| d.name == name)
        .unwrap_or_else(|| panic!("{}: no DOF {name}", M::NAME))
}

/// A static state of `M` (rates zero, first-order states at nominal) with every second-order
/// DOF displaced: the listed values for the listed names, small distinct values elsewhere.
fn static_state<M: Model>(p: &M::Params, set: &[(&str, f64)]) -> Vec<f64> {
    let mut s = vec![0.0; M::N_STATE];
    M::initial_state(p, &mut s);
    for (i, d) in M::dofs().iter().take(M::N2).enumerate() {
        s[i] = if d.kind == squeal_runtime::DofKind::Rotation {
            1e-5 * (1.0 + i as f64)
        } else {
            1e-4 * (1.0 + i as f64)
        };
    }
    for (name, v) in set {
        s[name_index::<M>(name)] = *v;
    }
    s
}

/// Tilted contact states (x_s, x_r, φ_s, φ_r) of one wheel: a = x_s − x_r = 0.025, 0.07,
/// 0.016 in and b = φ_s − φ_r = 1.5e-3, −2e-3, 2e-3 rad; the last has a − R_o|b| < 0 at the
/// default R_o (the law holds as written there too).
const CONTACT_STATES: [[f64; 4]; 3] = [
    [0.03, 0.005, 1e-3, -5e-4],
    [0.07, 0.0, -1.5e-3, 5e-4],
    [0.02, 0.004, 2e-3, 0.0],
];

/// `(prefix + name, value)` of the contact DOFs x_s, x_r, φ_s, φ_r of every wheel.
fn contact_dofs(prefixes: &[&str], c: [f64; 4]) -> Vec<(String, f64)> {
    prefixes
        .iter()
        .flat_map(|pre| {
            ["x_s", "x_r", "phi_s", "phi_r"]
                .iter()
                .zip(c)
                .map(move |(name, v)| (format!("{pre}{name}"), v))
        })
        .collect()
}

/// The stiffness of `M` at contact state `c` of every wheel.
fn stiffness_at<M: Model>(p: &M::Params, prefixes: &[&str], c: [f64; 4]) -> Vec<f64> {
    let set = contact_dofs(prefixes, c);
    let set: Vec<(&str, f64)> = set.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    stiffness::<M>(p, &static_state::<M>(p, &set))
}

fn assert_conservative_without_brake_friction<M: Model>(prefixes: &[&str]) {
    let mut p = M::Params::default();
    *p.get_mut("mu_brk").unwrap() = 0.0;
    let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
    for c in CONTACT_STATES {
        let k = stiffness_at::<M>(&p, prefixes, c);
        let (d, i, j) = asymmetry(&k, M::N2);
        assert!(
            d <= 1e-12,
            "{}, state {c:?}: K[{}][{}] = {:e} but K[{}][{}] = {:e}",
            M::NAME,
            names[i],
            names[j],
            k[i * M::N2 + j],
            names[j],
            names[i],
            k[j * M::N2 + i]
        );
    }
    // Control: brake friction (T depends on a and b, and acts on θ_s only) breaks the symmetry,
    // so the check above can fail.
    let k = stiffness_at::<M>(&M::Params::default(), prefixes, CONTACT_STATES[0]);
    let (d, _, _) = asymmetry(&k, M::N2);
    assert!(
        d > 1e-3,
        "{}: mu_brk > 0 should be asymmetric: {d:e}",
        M::NAME
    );
}

#[test]
fn contact_and_rod_forces_derive_from_a_potential_without_brake_friction() {
    assert_conservative_without_brake_friction::<SingleWheel>(&[""]);
    assert_conservative_without_brake_friction::<WheelPair>(&["fore.", "aft."]);
}

#[test]
fn brake_rod_torsional_stiffness_is_k_theta_of_eq_1() {
    // Contact off (K1 = K2 = K3 = 0 leaves only the constant stress K0, no stiffness):
    // the θ_s row's stiffness is the rod's alone, R_e² K_rod, and the rod couples θ_s to
    // φ_s, y_axle, y_lug by −R_e d_e K_rod, R_e K_rod, −R_e K_rod (Eq. 16 = Eq. B7 in Eq. 22).
    let mut p = <SingleWheel as Model>::Params::default();
    for k in ["K1", "K2", "K3", "mu_brk"] {
        *p.get_mut(k).unwrap() = 0.0;
    }
    let s = static_state::<SingleWheel>(&p, &[]);
    let k = stiffness::<SingleWheel>(&p, &s);
    let n = SingleWheel::N2;
    let row = name_index::<SingleWheel>("theta_s");
    let g = |name: &str| p.get(name).unwrap();
    let (re, de, kr) = (g("R_e"), g("d_e"), g("K_rod"));
    for (col, expected) in [
        ("theta_s", re * re * kr),
        ("phi_s", -re * de * kr),
        ("y_axle", re * kr),
        ("y_lug", -re * kr),
        ("x_s", 0.0),
        ("x_r", 0.0),
    ] {
        let got = k[row * n + name_index::<SingleWheel>(col)];
        assert!(
            (got - expected).abs() <= 1e-12 * re * re * kr,
            "K[theta_s][{col}] = {got:e}, expected {expected:e}"
        );
    }
}

#[test]
fn effective_radius_is_the_torque_radius_of_a_uniform_stress() {
    // negative_damping's r_eff against T / (μ F_n) of single_wheel's contact integrals with a
    // uniform stress K0 (K1 = K2 = K3 = 0), on the same annulus (not the default one).
    let (ri, ro) = (4.0, 8.5);
    let mut nd = <NegativeDamping as Model>::Params::default();
    *nd.get_mut("R_i").unwrap() = ri;
    *nd.get_mut("R_o").unwrap() = ro;
    let s = vec![0.01, 0.2];
    let mut out = vec![0.0; NegativeDamping::output_info().len()];
    NegativeDamping::outputs(&nd, Regime::Linearized, &s, &mut out);
    let r_eff = out[NegativeDamping::output_info()
        .iter()
        .position(|o| o.name == "r_eff")
        .expect("r_eff output")];

    let mut sw = <SingleWheel as Model>::Params::default();
    for (k, v) in [
        ("K1", 0.0),
        ("K2", 0.0),
        ("K3", 0.0),
        ("R_i", ri),
        ("R_o", ro),
    ] {
        *sw.get_mut(k).unwrap() = v;
    }
    let st = static_state::<SingleWheel>(&sw, &[("x_s", 0.03), ("phi_s", 1e-3)]);
    let names: Vec<&str> = SingleWheel::output_info().iter().map(|o| o.name).collect();
    let mut o = vec![0.0; names.len()];
    SingleWheel::outputs(&sw, Regime::Linearized, &st, &mut o);
    let at = |n: &str| o[names.iter().position(|x| *x == n).unwrap()];
    let torque_radius = at("T") / (sw.get("mu_brk").unwrap() * at("F_n"));
    assert!(
        (r_eff - torque_radius).abs() <= 1e-14 * r_eff,
        "r_eff = {r_eff} in, T/(μ F_n) = {torque_radius} in"
    );
    // and it is not the mean radius (the test can tell the two apart)
    assert!((r_eff - 0.5 * (ri + ro)).abs() > 0.05);
}

#[test]
fn tire_friction_is_the_magic_formula_and_odd_in_slip() {
    let mut p = <SingleWheel as Model>::Params::default();
    *p.get_mut("tire_E").unwrap() = 0.3; // exercise every term of the formula
    let g = |name: &str| p.get(name).unwrap();
    let (b, c, d, e) = (g("tire_B"), g("tire_C"), g("tire_D"), g("tire_E"));
    let (v, rr, w) = (g("v"), g("R_r"), g("W"));
    let names: Vec<&str> = SingleWheel::output_info().iter().map(|o| o.name).collect();
    let at = |o: &[f64], n: &str| o[names.iter().position(|x| *x == n).unwrap()];
    let iw = 2 * SingleWheel::N2; // omega_w, the first-order state
    let mut out = vec![0.0; names.len()];
    let mut neg = vec![0.0; names.len()];
    for slip in [0.02, 0.14, 0.4, 1.0] {
        // Eq. 17 with ẏ_axle = 0: S = 1 − Ω_w R_r / v
        let mut s = static_state::<SingleWheel>(&p, &[]);
        s[iw] = (1.0 - slip) * v / rr;
        SingleWheel::outputs(&p, Regime::Linearized, &s, &mut out);
        s[iw] = (1.0 + slip) * v / rr;
        SingleWheel::outputs(&p, Regime::Linearized, &s, &mut neg);
        let bs = b * at(&out, "S");
        let magic = d * (c * (bs - e * (bs - bs.atan())).atan()).sin();
        assert!((at(&out, "S") - slip).abs() < 1e-12);
        assert!(
            (at(&out, "mu_grd") - magic).abs() <= 1e-14,
            "S = {slip}: {} vs {magic}",
            at(&out, "mu_grd")
        );
        assert!(
            (at(&neg, "mu_grd") + at(&out, "mu_grd")).abs() <= 1e-14,
            "Eq. 19: mu_grd(−{slip}) = {} vs −{}",
            at(&neg, "mu_grd"),
            at(&out, "mu_grd")
        );
        assert!((at(&out, "F_drag") - w * at(&out, "mu_grd")).abs() <= 1e-12 * w);
        // Eq. 18
    }
}
