//! The DSL-generated contact outputs of `single_wheel` against the paper's closed forms.
//!
//! F_n, M_b, T must equal the corrected Eqs. 11–13 (docs/errata.md E1–E3), and their dual-number derivatives
//! with respect to x_s, x_r, φ_s, φ_r must equal the corrected linearized forms Eqs. 43–45
//! ((3/2)A4 K3 Bx Bφ in Eq. 43, 2 A3 Bx² in Eq. 45), with Bx = x̄_s − x̄_r, Bφ = φ̄_s − φ̄_r.

use num_dual::Dual64;
use squeal_models::SingleWheel;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::Rng;
use std::f64::consts::PI;

type P = <SingleWheel as Model>::Params;

fn idx(name: &str) -> usize {
    SingleWheel::dofs()
        .iter()
        .position(|d| d.name == name)
        .unwrap_or_else(|| panic!("no DOF {name}"))
}

fn out_idx(name: &str) -> usize {
    SingleWheel::output_info()
        .iter()
        .position(|d| d.name == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

/// Corrected Eqs. 11–13 (T without the sliding sign), written out by hand.
fn closed_forms(p: &P, a: f64, b: f64) -> (f64, f64, f64) {
    let ak = |k: i32| PI * (p.R_o.powi(k) - p.R_i.powi(k));
    let (a2, a3, a4, a5, a6) = (ak(2), ak(3), ak(4), ak(5), ak(6));
    let (k0, k1, k2, k3) = (p.K0, p.K1, p.K2, p.K3);
    // Eq. 11 (docs/errata.md E1)
    let f_n = k0 * a2
        + k1 * a2 * a
        + a2 * a * a * (k2 + k3 * a)
        + 0.25 * a4 * b * b * (k2 + 3.0 * k3 * a);
    // Eq. 12 (sign as printed, docs/errata.md E2)
    let m_b = -a4 * b * (0.25 * k1 + 0.5 * k2 * a)
        - 0.75 * k3 * a4 * a * a * b
        - 0.125 * k3 * a6 * b.powi(3);
    // Eq. 13 (docs/errata.md E3: 1/5 A5)
    let t = p.mu_brk
        * (2.0 / 3.0 * a3 * (k0 + k1 * a)
            + 2.0 / 3.0 * a3 * a * a * (k2 + k3 * a)
            + 0.2 * a5 * b * b * (k2 + 3.0 * k3 * a));
    (f_n, m_b, t)
}

/// Corrected Eqs. 43–45: (∂/∂a, ∂/∂b) of F_n, M_b and T at (Bx, Bφ) = (a, b).
fn linearized(p: &P, bx: f64, bp: f64) -> [(f64, f64); 3] {
    let ak = |k: i32| PI * (p.R_o.powi(k) - p.R_i.powi(k));
    let (a2, a3, a4, a5, a6) = (ak(2), ak(3), ak(4), ak(5), ak(6));
    let (k1, k2, k3, mu) = (p.K1, p.K2, p.K3, p.mu_brk);
    // Eq. 43 (docs/errata.md E4: 3/2 A4 K3 Bx Bφ)
    let fn_a = k1 * a2 + 2.0 * k2 * a2 * bx + k3 * (3.0 * a2 * bx * bx + 0.75 * a4 * bp * bp);
    let fn_b = 0.5 * k2 * a4 * bp + 1.5 * a4 * k3 * bx * bp;
    // Eq. 44
    let mb_b = -(0.25 * k1 * a4 + 0.5 * k2 * a4 * bx)
        - 0.75 * k3 * a4 * bx * bx
        - 0.375 * k3 * a6 * bp * bp;
    let mb_a = -a4 * bp * (0.5 * k2 + 1.5 * k3 * bx);
    // Eq. 45 (docs/errata.md E5: 2 A3 Bx²)
    let t_a = 2.0 / 3.0 * mu * a3 * (k1 + 2.0 * k2 * bx)
        + mu * k3 * (2.0 * a3 * bx * bx + 0.6 * a5 * bp * bp);
    let t_b = 0.4 * mu * k2 * a5 * bp + 1.2 * mu * k3 * a5 * bx * bp;
    [(fn_a, fn_b), (mb_a, mb_b), (t_a, t_b)]
}

fn close(x: f64, y: f64, scale: f64, what: &str) {
    assert!(
        (x - y).abs() <= 1e-10 * scale.max(x.abs()).max(y.abs()),
        "{what}: generated {x:e} vs closed form {y:e}"
    );
}

/// Random parameter sets (defaults perturbed) and random states in the compressed range.
fn random_case(rng: &mut Rng) -> (P, Vec<f64>) {
    let mut p = P::default();
    for name in ["K0", "K1", "K2", "K3", "R_i", "mu_brk"] {
        let v = p.get_mut(name).unwrap();
        *v *= rng.range(0.5, 1.5);
    }
    p.R_o = p.R_i + rng.range(1.0, 6.0);
    assert!(p.validate().is_ok());
    let mut s = vec![0.0; SingleWheel::N_STATE];
    for v in s.iter_mut() {
        *v = rng.range(-1.0, 1.0);
    }
    s[idx("x_s")] = rng.range(-0.05, 0.1);
    s[idx("x_r")] = rng.range(-0.05, 0.05);
    s[idx("phi_s")] = rng.range(-2e-3, 2e-3);
    s[idx("phi_r")] = rng.range(-2e-3, 2e-3);
    (p, s)
}

#[test]
fn contact_outputs_equal_corrected_eqs_11_to_13() {
    let mut rng = Rng(11);
    let (i_fn, i_mb, i_t) = (out_idx("F_n"), out_idx("M_b"), out_idx("T"));
    let n_out = SingleWheel::output_info().len();
    for _ in 0..60 {
        let (p, s) = random_case(&mut rng);
        let a = s[idx("x_s")] - s[idx("x_r")];
        let b = s[idx("phi_s")] - s[idx("phi_r")];
        let (f_n, m_b, t) = closed_forms(&p, a, b);
        let scale = f_n.abs().max(t.abs()).max(1.0);
        let mut out = vec![0.0; n_out];
        SingleWheel::outputs(&p, Regime::Linearized, &s, &mut out);
        close(out[i_fn], f_n, scale, "F_n (Eq. 11)");
        close(out[i_mb], m_b, scale * 1e-3, "M_b (Eq. 12)");
        close(out[i_t], t, scale, "T (Eq. 13), sliding sign +1");
        // Nonlinear regime: T carries sgn(Ω_w − θ̇_s) ≈ tanh((Ω_w − θ̇_s)/w_eps)
        SingleWheel::outputs(&p, Regime::Nonlinear, &s, &mut out);
        let slide = s[2 * SingleWheel::N2] - s[SingleWheel::N2 + idx("theta_s")];
        close(
            out[i_t],
            (slide / p.w_eps).tanh() * t,
            scale,
            "T (Eq. 9), tanh sign",
        );
        close(out[i_fn], f_n, scale, "F_n, nonlinear regime");
    }
}

#[test]
fn contact_derivatives_equal_corrected_eqs_43_to_45() {
    let mut rng = Rng(43);
    let (i_fn, i_mb, i_t) = (out_idx("F_n"), out_idx("M_b"), out_idx("T"));
    let n_out = SingleWheel::output_info().len();
    for _ in 0..60 {
        let (p, s) = random_case(&mut rng);
        let bx = s[idx("x_s")] - s[idx("x_r")];
        let bp = s[idx("phi_s")] - s[idx("phi_r")];
        let lin = linearized(&p, bx, bp);
        // (DOF, sign of ∂a or ∂b, which of a/b)
        for (dof, sign, wrt_b) in [
            ("x_s", 1.0, false),
            ("x_r", -1.0, false),
            ("phi_s", 1.0, true),
            ("phi_r", -1.0, true),
        ] {
            let mut sd: Vec<Dual64> = s.iter().map(|&v| Dual64::from(v)).collect();
            sd[idx(dof)] = Dual64::new(s[idx(dof)], 1.0);
            let mut out = vec![Dual64::from(0.0); n_out];
            SingleWheel::outputs(&p, Regime::Linearized, &sd, &mut out);
            for (k, (i, what)) in [
                (i_fn, "F_n (Eq. 43)"),
                (i_mb, "M_b (Eq. 44)"),
                (i_t, "T (Eq. 45)"),
            ]
            .into_iter()
            .enumerate()
            {
                let expected = sign * if wrt_b { lin[k].1 } else { lin[k].0 };
                // natural scale: ∂/∂b ~ R_o ∂/∂a (b multiplies r in x = a − r sinθ b)
                let scale = expected
                    .abs()
                    .max(lin[k].0.abs() * p.R_o)
                    .max(lin[k].1.abs() / p.R_o);
                let got = out[i].eps;
                assert!(
                    (got - expected).abs() <= 1e-10 * scale,
                    "∂{what}/∂{dof}: dual {got:e} vs closed form {expected:e}"
                );
            }
        }
    }
}

#[test]
fn min_contact_compression_is_a_minus_ro_abs_b() {
    let mut rng = Rng(7);
    for _ in 0..20 {
        let (p, s) = random_case(&mut rng);
        let a = s[idx("x_s")] - s[idx("x_r")];
        let b = s[idx("phi_s")] - s[idx("phi_r")];
        let got = SingleWheel::min_contact_compression(&p, &s).expect("one contact");
        assert!((got - (a - p.R_o * b.abs())).abs() < 1e-15);
    }
}
