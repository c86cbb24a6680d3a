//! The two contact laws of a patch (docs/contact.md), end to end through the DSL: the `mode`
//! parameter (full = 0, the paper's; partial = 1, compression only), its named values, the
//! full law's bits unchanged by the `mode` key, the compression-only forces against an
//! independent quadrature, their dual-number Jacobian, the contact fraction output, and the
//! single-wheel limit cycle under both laws with the order of RK4 and the step control of
//! Dormand–Prince across the contact boundary.

use std::ops::ControlFlow;

use num_dual::Dual64;
use squeal_analysis::simulate::{
    linearize, mode_perturbation, primary_operating_point, simulate, RowSink, SimRequest, Start,
};
use squeal_analysis::Silent;
use squeal_input::params::{apply_set, load_toml};
use squeal_models::SingleWheel;
use squeal_runtime::cut_annulus::{Annulus, ContactState};
use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::fd;
use squeal_testkit::quadrature::CutAnnulusQuadrature;
use squeal_testkit::Rng;

squeal_model_dsl::model! {
    /// A rotor–stator pair with the full-contact law only (no `mode`).
    pub model PairFull {
        name = "pair_full";
        params {
            /// Inner radius.
            R_i: "in" = 5.5 (positive),
            /// Outer radius.
            R_o: "in" = 9.5 (positive),
            /// Stress at zero compression.
            K0: "psi" = 1.0,
            /// Linear stress coefficient.
            K1: "psi/in" = 900.0,
            /// Quadratic stress coefficient.
            K2: "psi/in^2" = 1200.0,
            /// Cubic stress coefficient.
            K3: "psi/in^3" = 9.0e5,
            /// Viscous stress coefficient.
            C1: "psi*s/in" = 2.0,
            /// Compression-rate stress coefficient.
            C2: "psi*s/in^2" = 300.0,
            /// Friction coefficient.
            mu: "-" = 0.4 (nonneg),
            /// Disc mass.
            m: "lb*s^2/in" = 0.2 (positive),
            /// Disc yaw inertia.
            I: "lb*in*s^2" = 8.0 (positive),
        }
        check R_i < R_o, "the annulus needs R_i < R_o";
        dofs {
            /// Stator translation.
            x_s: translation,
            /// Stator yaw.
            phi_s: rotation,
            /// Rotor translation.
            x_r: translation,
            /// Rotor yaw.
            phi_r: rotation,
        }
        /// The contact.
        contact stack {
            stator = (x_s, phi_s);
            rotor = (x_r, phi_r);
            annulus = R_i..R_o;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3 + C1 * xdot + C2 * x * xdot;
            friction = mu;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        eq x_s { mass m; force -F_n; }
        eq phi_s { mass I; force M_b; }
        eq x_r { mass m; force F_n; }
        eq phi_r { mass I; force -M_b + 0.001 * T; }
    }
}

squeal_model_dsl::model! {
    /// The same pair with a contact-law parameter and the contact-fraction output.
    pub model PairMode {
        name = "pair_mode";
        params {
            /// Inner radius.
            R_i: "in" = 5.5 (positive),
            /// Outer radius.
            R_o: "in" = 9.5 (positive),
            /// Stress at zero compression.
            K0: "psi" = 1.0,
            /// Linear stress coefficient.
            K1: "psi/in" = 900.0,
            /// Quadratic stress coefficient.
            K2: "psi/in^2" = 1200.0,
            /// Cubic stress coefficient.
            K3: "psi/in^3" = 9.0e5,
            /// Viscous stress coefficient.
            C1: "psi*s/in" = 2.0,
            /// Compression-rate stress coefficient.
            C2: "psi*s/in^2" = 300.0,
            /// Friction coefficient.
            mu: "-" = 0.4 (nonneg),
            /// Disc mass.
            m: "lb*s^2/in" = 0.2 (positive),
            /// Disc yaw inertia.
            I: "lb*in*s^2" = 8.0 (positive),
            /// Contact law: 0 full, 1 compression only.
            law: "-" = 0.0,
        }
        check R_i < R_o, "the annulus needs R_i < R_o";
        dofs {
            /// Stator translation.
            x_s: translation,
            /// Stator yaw.
            phi_s: rotation,
            /// Rotor translation.
            x_r: translation,
            /// Rotor yaw.
            phi_r: rotation,
        }
        /// The contact.
        contact stack {
            stator = (x_s, phi_s);
            rotor = (x_r, phi_r);
            annulus = R_i..R_o;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3 + C1 * xdot + C2 * x * xdot;
            friction = mu;
            normal = F_n;
            moment = M_b;
            torque = T;
            mode = law;
            fraction = phi_c;
        }
        eq x_s { mass m; force -F_n; }
        eq phi_s { mass I; force M_b; }
        eq x_r { mass m; force F_n; }
        eq phi_r { mass I; force -M_b + 0.001 * T; }
    }
}

type PF = <PairFull as Model>::Params;
type PM = <PairMode as Model>::Params;
type SW = <SingleWheel as Model>::Params;

/// A pair state (x_s, φ_s, x_r, φ_r, rates) with chord position η = a/(|b| R_o).
fn pair_state(rng: &mut Rng, eta: f64) -> [f64; 8] {
    let b = (if rng.uniform() < 0.5 { -1.0 } else { 1.0 }) * rng.range(1e-4, 5e-3);
    let a = eta * b.abs() * 9.5;
    let (xr, pr) = (rng.range(-1e-3, 1e-3), rng.range(-1e-3, 1e-3));
    let vel: [f64; 4] = std::array::from_fn(|_| rng.range(-0.05, 0.05));
    [
        a + xr,
        b + pr,
        xr,
        pr,
        vel[0],
        vel[1] * 0.1,
        vel[2],
        vel[3] * 0.1,
    ]
}

fn pair_outputs<M: Model>(p: &M::Params, s: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; M::output_info().len()];
    M::outputs(p, Regime::Nonlinear, s, &mut out);
    out
}

#[test]
fn contact_mode_parameter_takes_full_and_partial() {
    let mut p = SW::default();
    assert_eq!(p.get("contact_mode"), Some(0.0));
    assert!(!SingleWheel::compression_only(&p));
    apply_set(&mut p, "contact_mode=partial").unwrap();
    assert_eq!(p.get("contact_mode"), Some(1.0));
    assert!(SingleWheel::compression_only(&p));
    apply_set(&mut p, "contact_mode=full").unwrap();
    assert_eq!(p.get("contact_mode"), Some(0.0));
    apply_set(&mut p, "contact_mode=1").unwrap();
    assert!(p.validate().is_ok());
    // other values: a clear error naming the parameter and the choices
    let e = apply_set(&mut p, "contact_mode=sometimes")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("contact_mode") && e.contains("full") && e.contains("partial"),
        "{e}"
    );
    apply_set(&mut p, "contact_mode=0.5").unwrap();
    let errs = p.validate().unwrap_err().join("\n");
    assert!(
        errs.contains("contact_mode") && errs.contains("0 (full") && errs.contains("1 (partial"),
        "{errs}"
    );
    // named values in parameter files too
    let q: SW = load_toml("contact_mode = \"partial\"\n", "test.toml").unwrap();
    assert_eq!(q.get("contact_mode"), Some(1.0));
    let e = load_toml::<SW>("contact_mode = \"half\"\n", "test.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("test.toml:1") && e.contains("partial"), "{e}");
    // a parameter without named values still says "not a number"
    let e = apply_set(&mut p, "K3=partial").unwrap_err().to_string();
    assert!(e.contains("not a number"), "{e}");
}

#[test]
fn full_law_is_bit_identical_to_a_patch_without_mode() {
    // The `mode` key must not change a bit of the full-contact law, in full contact, where the
    // rim separates (tension) and in full separation, for f64 and dual numbers, in `forces`,
    // `forces_prepared` and `outputs`.
    let (pf, pm) = (PF::default(), PM::default());
    let (prep_f, prep_m) = (PairFull::prepare(&pf), PairMode::prepare(&pm));
    let mut rng = Rng(0x000b_171d);
    for i in 0..300 {
        let eta = [1.5, 0.7, 0.2, -0.3, -0.8, -1.4][i % 6];
        let s = pair_state(&mut rng, eta);
        let (mut ff, mut fm) = ([0.0; 4], [0.0; 4]);
        PairFull::forces(&pf, Regime::Nonlinear, &s, &mut ff, &mut []);
        PairMode::forces(&pm, Regime::Nonlinear, &s, &mut fm, &mut []);
        assert_eq!(ff.map(f64::to_bits), fm.map(f64::to_bits), "{s:?}");
        PairMode::forces_prepared(&pm, &prep_m, Regime::Nonlinear, &s, &mut fm, &mut []);
        PairFull::forces_prepared(&pf, &prep_f, Regime::Nonlinear, &s, &mut ff, &mut []);
        assert_eq!(ff.map(f64::to_bits), fm.map(f64::to_bits), "{s:?}");
        let d: Vec<Dual64> = s
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, (k as f64 + 1.0) * 0.1))
            .collect();
        let (mut df, mut dm) = ([Dual64::from(0.0); 4], [Dual64::from(0.0); 4]);
        PairFull::forces(&pf, Regime::Linearized, &d, &mut df, &mut []);
        PairMode::forces(&pm, Regime::Linearized, &d, &mut dm, &mut []);
        for k in 0..4 {
            assert_eq!(df[k].re.to_bits(), dm[k].re.to_bits());
            assert_eq!(df[k].eps.to_bits(), dm[k].eps.to_bits());
        }
        let (of, om) = (
            pair_outputs::<PairFull>(&pf, &s),
            pair_outputs::<PairMode>(&pm, &s),
        );
        assert_eq!(of.len() + 1, om.len());
        for k in 0..of.len() {
            assert_eq!(of[k].to_bits(), om[k].to_bits());
        }
        // the fraction output: the share of the annulus with x > 0, also under the full law
        let ann = Annulus::new(5.5, 9.5);
        let phi = *om.last().unwrap();
        assert_eq!(phi, ann.compressed_fraction(s[0] - s[2], s[1] - s[3]));
        assert!((0.0..=1.0).contains(&phi));
    }
    assert_eq!(
        PairMode::output_info().last().map(|o| (o.name, o.unit)),
        Some(("phi_c", "-"))
    );
}

/// The stress of the pair models at (x, ẋ).
fn pair_stress(p: &PM, x: f64, xd: f64) -> f64 {
    p.K0 + p.K1 * x + p.K2 * x * x + p.K3 * x * x * x + p.C1 * xd + p.C2 * x * xd
}

/// (a, b, ȧ, ḃ) of a pair state.
fn rel(s: &[f64]) -> [f64; 4] {
    [s[0] - s[2], s[1] - s[3], s[4] - s[6], s[5] - s[7]]
}

/// Full-contact scales of F_n, M_b, T/μ: the stress terms' sizes at the largest |x|, |ẋ| on the
/// annulus, times its area (× R_o).
fn pair_scales(p: &PM, s: &[f64]) -> [f64; 3] {
    let [a, b, ad, bd] = rel(s);
    let (x, xd) = (a.abs() + b.abs() * p.R_o, ad.abs() + bd.abs() * p.R_o);
    let st = p.K0.abs()
        + p.K1.abs() * x
        + p.K2.abs() * x * x
        + p.K3.abs() * x.powi(3)
        + p.C1.abs() * xd
        + p.C2.abs() * x * xd;
    let f = st * Annulus::new(p.R_i, p.R_o).area();
    [f, f * p.R_o, f * p.R_o]
}

/// F_n, M_b, ∬F̂n r dA of the compression-only stress of the pair models by the testkit's
/// independent 2-D adaptive quadrature.
fn pair_reference(q: &CutAnnulusQuadrature, p: &PM, s: &[f64]) -> [f64; 3] {
    let [a, b, ad, bd] = rel(s);
    let g = |r: f64, sn: f64| {
        let y = r * sn;
        let f = pair_stress(p, a - b * y, ad - bd * y);
        [f * r, f * r * y, f * r * r]
    };
    let tol = pair_scales(p, s).map(|v| 1e-15 * v);
    q.integrate((p.R_i, p.R_o), a, b, &g, tol)
}

/// The compression-only pair (`law = partial`).
fn partial_pair() -> PM {
    let mut pm = PM::default();
    apply_set(&mut pm, "law=partial").unwrap();
    pm
}

#[test]
fn compression_only_forces_match_adaptive_quadrature() {
    // 240 random states spanning full contact (η > 1), partial contact (−1 < η < 1) and full
    // separation (η < −1), η = a/(|b| R_o), with random velocities: F_n, M_b, T within 1e-10
    // relative (1e-12 of the full-contact scale where the value is ~0).
    let pm = partial_pair();
    let q = CutAnnulusQuadrature::new();
    let ann = Annulus::new(pm.R_i, pm.R_o);
    let mut rng = Rng(0xc0_11);
    let mut seen = [0usize; 3];
    for i in 0..240 {
        let eta = match i % 8 {
            0 => rng.range(1.0, 3.0),
            7 => rng.range(-3.0, -1.0),
            6 => rng.range(-1.0, -1.0 + 1e-3),
            5 => rng.range(1.0 - 1e-3, 1.0),
            _ => rng.range(-1.0, 1.0),
        };
        let s = pair_state(&mut rng, eta);
        let o = pair_outputs::<PairMode>(&pm, &s);
        let [a, b, ..] = rel(&s);
        let state = ann.state(a, b);
        seen[match state {
            ContactState::Full => 0,
            ContactState::Partial => 1,
            ContactState::Separated => 2,
        }] += 1;
        if state == ContactState::Separated {
            assert_eq!([o[0], o[1], o[2], o[3]], [0.0; 4], "{s:?}");
            continue;
        }
        let want = pair_reference(&q, &pm, &s);
        let sc = pair_scales(&pm, &s);
        // no `sliding` key: the sliding direction is +1, T = μ ∬ F̂n r dA
        for (k, got) in [o[0], o[1], o[2] / pm.mu].into_iter().enumerate() {
            assert!(
                (got - want[k]).abs() <= 1e-10 * want[k].abs() + 1e-12 * sc[k],
                "{state:?} η = {eta}, output {k}: {got:e} vs {:e}",
                want[k]
            );
        }
        assert!((0.0..=1.0).contains(&o[3]));
    }
    eprintln!("states: {seen:?} (full, partial, separated — ContactState order)");
    assert!(seen.iter().all(|&n| n >= 30), "{seen:?}");
}

/// The forces of the pair model and their dual-number Jacobian (8 × 8, row-major).
fn pair_jacobian(pm: &PM, s: &[f64; 8]) -> ([f64; 4], Vec<f64>) {
    let mut f = [0.0; 4];
    PairMode::forces(pm, Regime::Nonlinear, s, &mut f, &mut []);
    let mut jac = vec![0.0; 4 * 8];
    for j in 0..8 {
        let d: Vec<Dual64> = s
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
            .collect();
        let mut fd = [Dual64::from(0.0); 4];
        PairMode::forces(pm, Regime::Nonlinear, &d, &mut fd, &mut []);
        for i in 0..4 {
            jac[i * 8 + j] = fd[i].eps;
        }
    }
    (f, jac)
}

#[test]
fn compression_only_jacobian_is_the_dual_numbers_exactly() {
    // ≥ 100 states in partial contact: dual numbers vs Richardson-extrapolated central
    // differences (testkit::fd), with steps small against the distance to the contact
    // boundaries (η = ±1, where the second derivative is unbounded).
    let pm = partial_pair();
    let ann = Annulus::new(pm.R_i, pm.R_o);
    let mut rng = Rng(0xd0a1);
    let mut n = 0;
    let mut worst = 0.0f64;
    while n < 120 {
        let eta = rng.range(-0.95, 0.95);
        let s = pair_state(&mut rng, eta);
        let [a, b, ..] = rel(&s);
        assert_eq!(ann.state(a, b), ContactState::Partial);
        n += 1;
        let (_, jac) = pair_jacobian(&pm, &s);
        let hb = 1e-5 * b.abs();
        let num = fd::jacobian(
            |x, out| PairMode::forces(&pm, Regime::Nonlinear, x, out, &mut []),
            &s,
            4,
            |j, _| match j {
                0 | 2 => hb * pm.R_o,
                1 | 3 => hb,
                _ => 1e-4,
            },
        );
        let sc = pair_scales(&pm, &s);
        for i in 0..4 {
            for j in 0..8 {
                // the row's scale over the column's natural length (|b|R_o for a, |b| for b,
                // 1 for the rates, whose terms are linear)
                let len = match j {
                    0 | 2 => b.abs() * pm.R_o,
                    1 | 3 => b.abs(),
                    _ => 1.0,
                };
                let scale = sc[i % 2].max(sc[0]) / len;
                let err = (jac[i * 8 + j] - num.get(i, j)).abs() / scale;
                worst = worst.max(err);
                assert!(
                    err < 1e-7,
                    "∂F[{i}]/∂s[{j}] at {s:?}: dual {:e}, fd {:e}",
                    jac[i * 8 + j],
                    num.get(i, j)
                );
            }
        }
    }
    eprintln!("{n} partial-contact states: worst scaled dual − fd difference {worst:.1e}");
}

#[test]
fn forces_and_first_derivatives_are_continuous_across_the_contact_boundaries() {
    // At the full/partial boundary (η = 1) and the partial/separated one (η = −1), the forces
    // and their dual-number Jacobian on either side at η = ±1 ± δ agree to O(δ^{3/2}) and
    // O(δ^{1/2}) of their scales: they are C¹ with an unbounded second derivative.
    let pm = partial_pair();
    let ann = Annulus::new(pm.R_i, pm.R_o);
    let mut rng = Rng(0xb0_4d);
    for _ in 0..20 {
        let base = pair_state(&mut rng, 1.0);
        let [_, b, ..] = rel(&base);
        for edge in [1.0, -1.0] {
            let mut gaps = Vec::new();
            for e in [4, 6, 8, 10] {
                let d = 10f64.powi(-e);
                let at = |eta: f64| {
                    let mut s = base;
                    s[0] = s[2] + eta * b.abs() * pm.R_o;
                    s
                };
                let (sp, sm) = (at(edge + d), at(edge - d));
                let states = (ann.state(rel(&sp)[0], b), ann.state(rel(&sm)[0], b));
                let want = if edge > 0.0 {
                    (ContactState::Full, ContactState::Partial)
                } else {
                    (ContactState::Partial, ContactState::Separated)
                };
                assert_eq!(states, want);
                let ((fp, jp), (fm, jm)) = (pair_jacobian(&pm, &sp), pair_jacobian(&pm, &sm));
                let sc = pair_scales(&pm, &sp);
                // the jump left after the trapezoid rule with the one-sided slopes: O(δ^{3/2})
                // for C¹ forces (O(δ) if the slopes jumped, O(1) if the values did)
                let da = rel(&sp)[0] - rel(&sm)[0];
                let gf = (0..4)
                    .map(|i| {
                        let trap = 0.5 * (jp[i * 8] + jm[i * 8]) * da;
                        (fp[i] - fm[i] - trap).abs() / sc[i % 2].max(sc[0])
                    })
                    .fold(0.0, f64::max);
                // ∂/∂a of the forces, scaled by the natural length |b|R_o
                let gj = (0..4)
                    .map(|i| {
                        (jp[i * 8] - jm[i * 8]).abs() * b.abs() * pm.R_o / sc[i % 2].max(sc[0])
                    })
                    .fold(0.0, f64::max);
                assert!(
                    gf < 10.0 * d.powf(1.5) + 1e-14,
                    "η = {edge} ± {d:e}: force gap {gf:e}"
                );
                assert!(
                    gj < 10.0 * d.sqrt() + 1e-12,
                    "η = {edge} ± {d:e}: slope gap {gj:e}"
                );
                gaps.push((d, gf, gj));
            }
            if edge > 0.0 && b > 0.0 && gaps[0].1 > 0.0 {
                let g: Vec<String> = gaps
                    .iter()
                    .map(|(d, f, j)| format!("δ {d:.0e}: {f:.1e}, {j:.1e}"))
                    .collect();
                eprintln!("η = {edge}: scaled force and slope gaps {}", g.join("; "));
            }
        }
    }
}

#[test]
fn partial_law_equals_the_closed_forms_in_full_contact() {
    // In full contact the compression-only law is the paper's closed forms to rounding: the
    // cut-annulus moments of a complete annulus equal the closed-form moments (Eqs. 11–13),
    // and the generated forces are the full law's bits.
    let (pf, pm) = (PF::default(), partial_pair());
    let ann = Annulus::new(pm.R_i, pm.R_o);
    let mut rng = Rng(0xf0_11);
    for _ in 0..100 {
        let eta = rng.range(1.0 + 1e-9, 4.0);
        let s = pair_state(&mut rng, eta);
        let (mut ff, mut fm) = ([0.0; 4], [0.0; 4]);
        PairFull::forces(&pf, Regime::Nonlinear, &s, &mut ff, &mut []);
        PairMode::forces(&pm, Regime::Nonlinear, &s, &mut fm, &mut []);
        assert_eq!(ff.map(f64::to_bits), fm.map(f64::to_bits), "{s:?}");
        // the moments the partial law uses, at a full-contact state, against the closed forms
        let [a, b, ..] = rel(&s);
        let m = ann.moments::<f64, 6>(a, b);
        let ro = |n: i32| pm.R_o.powi(n) - pm.R_i.powi(n);
        let pi = std::f64::consts::PI;
        let want_y = [
            pi * ro(2),
            0.0,
            pi / 4.0 * ro(4),
            0.0,
            pi / 8.0 * ro(6),
            0.0,
        ];
        let want_z = [
            2.0 * pi / 3.0 * ro(3),
            0.0,
            pi / 5.0 * ro(5),
            0.0,
            pi / 7.0 * 0.75 * ro(7),
            0.0,
        ];
        for k in 0..6 {
            let sy = pi * pm.R_o.powi(k as i32 + 2);
            assert!(
                (m.area[k] - want_y[k]).abs() <= 1e-14 * sy,
                "Y_{k}: {} vs {}",
                m.area[k],
                want_y[k]
            );
            assert!(
                (m.radial[k] - want_z[k]).abs() <= 1e-14 * sy * pm.R_o,
                "Z_{k}: {} vs {}",
                m.radial[k],
                want_z[k]
            );
        }
    }
}
// ---------------------------------------------------------------------------------------------
// The single-wheel limit cycle under both laws

/// Time-history rows of the columns the test needs.
struct Capture {
    names: Vec<String>,
    rows: Vec<(f64, Vec<f64>)>,
}

impl RowSink for Capture {
    fn begin(&mut self, columns: &[(String, String)]) -> Result<(), squeal_analysis::Error> {
        self.names = columns.iter().map(|c| c.0.clone()).collect();
        Ok(())
    }
    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), squeal_analysis::Error> {
        self.rows.push((t, values.to_vec()));
        Ok(())
    }
    fn finish(&mut self) -> Result<(), squeal_analysis::Error> {
        Ok(())
    }
}

impl Capture {
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self.names.iter().position(|n| n == name).expect(name);
        self.rows.iter().map(|r| r.1[i]).collect()
    }
}

fn sw(sets: &[(&str, f64)]) -> SW {
    let mut p = SW::default();
    for (k, v) in sets {
        *p.get_mut(k).unwrap() = *v;
    }
    p.validate().unwrap();
    p
}

/// Peak-to-peak half range, mean and smallest contact fraction of the F_rod record over
/// `[t0, t1)`, and the fraction of its rows with no contact at all.
fn window_stats(cap: &Capture, t0: f64, t1: f64) -> (f64, f64, f64, f64) {
    let (sig, phi) = (cap.column("F_rod"), cap.column("contact_fraction"));
    let rows: Vec<usize> = (0..cap.rows.len())
        .filter(|&k| cap.rows[k].0 >= t0 && cap.rows[k].0 < t1)
        .collect();
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &k| {
            (l.min(sig[k]), h.max(sig[k]))
        });
    let mean = rows.iter().map(|&k| sig[k]).sum::<f64>() / rows.len() as f64;
    let phi_min = rows.iter().map(|&k| phi[k]).fold(1.0, f64::min);
    let open = rows.iter().filter(|&&k| phi[k] == 0.0).count() as f64 / rows.len() as f64;
    (0.5 * (hi - lo), mean, phi_min, open)
}

#[test]
fn default_limit_cycle_under_both_contact_laws() {
    // `squeal simulate --t-end 0.5 --mode-amplitude 1e-2` under the full law (today's result)
    // and with `--set contact_mode=partial` (run to 1 s: it takes longer to settle, if at all).
    let mut caps = Vec::new();
    let mut sums = Vec::new();
    for (law, t_end) in [(0.0, 0.5), (1.0, 1.0)] {
        let mut req = SimRequest::new(t_end, 1e-5);
        req.start = Start::ModeAmplitude(1e-2);
        req.every = Some(1);
        let p = sw(&[("contact_mode", law)]);
        let mut cap = Capture {
            names: Vec::new(),
            rows: Vec::new(),
        };
        let s = simulate::<SingleWheel>(&p, &req, &mut cap, &Silent, false)
            .unwrap()
            .summary;
        let phi = cap.column("contact_fraction");
        let f_n = cap.column("F_n");
        let t = cap.column("T");
        assert_eq!(s.compression_only, law == 1.0);
        assert!(phi.iter().all(|v| (0.0..=1.0).contains(v)));
        assert!(s.rim_separation.is_some());
        for k in [0.1, 0.2, 0.3, 0.4] {
            let (amp, mean, phi_min, open) =
                window_stats(&cap, k * t_end / 0.4 - 0.1 * t_end / 0.4, k * t_end / 0.4);
            eprintln!(
                "contact_mode = {law}, t < {:.2} s: F_rod amplitude {amp:.0} lb about {mean:.0} lb, contact fraction ≥ {phi_min:.3}, no contact in {:.1} % of the steps",
                k * t_end / 0.4,
                100.0 * open
            );
        }
        eprintln!(
            "contact_mode = {law}: limit cycle {:?}, amplitude {:.0} lb, dominant {:.2} Hz, rim separation {:?}, full separation {:?}",
            s.limit_cycle, s.signal_amplitude, s.dominant_freq_hz, s.rim_separation, s.full_separation
        );
        if law == 1.0 {
            // compression only: no tension anywhere, so the integrals never go negative and the
            // torque is bounded by μ R_o F_n
            assert!(f_n.iter().all(|&v| v >= 0.0));
            for (&tk, &fk) in t.iter().zip(&f_n) {
                assert!(
                    tk.abs() <= p.mu_brk * p.R_o * fk * (1.0 + 1e-12),
                    "T {tk} F_n {fk}"
                );
            }
            // full separation is an event with exact zeros, not a NaN
            let ts = s.full_separation.expect("the patch separates completely");
            let k = cap.rows.iter().position(|r| r.0 >= ts).unwrap();
            assert_eq!((phi[k], f_n[k], t[k]), (0.0, 0.0, 0.0), "at t = {ts}");
            assert!(cap.rows.iter().all(|r| r.1.iter().all(|v| v.is_finite())));
        } else {
            assert!(s.full_separation.is_none());
        }
        caps.push(cap);
        sums.push(s);
    }
    let full = sums[0].limit_cycle.expect("the full-contact limit cycle");
    // today's full-contact result is unchanged (tests/simulate.rs: 3878 lb at 211.75 Hz)
    assert!((full.amplitude - 3878.0).abs() < 0.02 * 3878.0, "{full:?}");
    assert!((full.freq_hz - 211.75).abs() < 0.005 * 211.75, "{full:?}");
    // Without the tension that held the rim on under the full law, the oscillation grows past
    // the full-contact limit cycle, until the patch opens completely every cycle.
    let (amp_p, _, phi_p, open_p) = window_stats(&caps[1], 0.75, 1.0);
    let (amp_f, _, phi_f, _) = window_stats(&caps[0], 0.375, 0.5);
    assert!(amp_p > 1.5 * amp_f, "{amp_p} vs {amp_f}");
    assert!(phi_f > 0.5 && phi_p == 0.0 && open_p > 0.0);
}

// ---------------------------------------------------------------------------------------------
// RK4 order and Dormand–Prince step control across the contact boundary

/// Which closed form the contact is on: the state of the chord and whether it cuts the inner
/// circle (the moments change form at h = ±R_o and h = ±R_i).
fn branch(p: &SW, s: &[f64]) -> (ContactState, bool) {
    let idx = |n: &str| {
        SingleWheel::dofs()
            .iter()
            .position(|d| d.name == n)
            .unwrap()
    };
    let a = s[idx("x_s")] - s[idx("x_r")];
    let b = s[idx("phi_s")] - s[idx("phi_r")];
    let ann = Annulus::new(p.R_i, p.R_o);
    (ann.state(a, b), b != 0.0 && (a / b).abs() < p.R_i)
}

fn rk4_run(p: &SW, s0: &[f64], dt: f64, t: f64, mut obs: impl FnMut(&[f64])) -> Vec<f64> {
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut s = s0.to_vec();
    let opts = Rk4Options {
        dt,
        duration: t,
        every: 1,
        regime: Regime::Nonlinear,
    };
    rk4(&mut ws, &mut s, 0.0, &opts, |_, st| {
        obs(st);
        ControlFlow::Continue(())
    })
    .unwrap();
    s
}

/// `1.2e-8, 7.4e-10`: a list of numbers in scientific notation.
fn sci(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    s.join(", ")
}

fn max_scaled(a: &[f64], b: &[f64], scale: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(scale)
        .map(|((x, y), s)| (x - y).abs() / s)
        .fold(0.0, f64::max)
}

#[test]
fn rk4_order_and_dopri_step_control_across_the_contact_boundary() {
    // Compression-only law, Coulomb friction off (its tanh terms are stiff and delay the
    // asymptotic regime, tests/simulate.rs), on the limit cycle.
    let p = sw(&[
        ("contact_mode", 1.0),
        ("mu_s", 0.0),
        ("mu_ph", 0.0),
        ("mu_r", 0.0),
    ]);
    let op = primary_operating_point::<SingleWheel>(&p).unwrap();
    let lin = linearize::<SingleWheel>(&p, &op).unwrap();
    let d = mode_perturbation::<SingleWheel>(&lin.a, lin.lambda, 1e-2).unwrap();
    let s0: Vec<f64> = op.iter().zip(&d).map(|(x, dx)| x + dx).collect();
    let s_lc = rk4_run(&p, &s0, 1e-6, 0.3, |_| {});
    // Windows of 0.5 ms along one period from s_lc: with or without a change of closed form.
    let (win, dt_ref) = (5e-4, 1e-8);
    let mut smooth = None;
    let mut crossing = None;
    let mut start = s_lc.clone();
    for _ in 0..12 {
        let mut branches = Vec::new();
        let end = rk4_run(&p, &start, 1e-7, win, |st| branches.push(branch(&p, st)));
        let changes = branches.windows(2).filter(|w| w[0] != w[1]).count();
        if changes == 0 && smooth.is_none() {
            smooth = Some(start.clone());
        }
        if changes > 0 && crossing.is_none() {
            crossing = Some((start.clone(), changes));
        }
        start = end;
    }
    let smooth = smooth.expect("a window without a change of contact form");
    let (crossing, n_cross) = crossing.expect("a window crossing the contact boundary");
    let order = |s: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let reference = rk4_run(&p, s, dt_ref, win, |_| {});
        let scale: Vec<f64> = reference
            .iter()
            .zip(s)
            .map(|(r, x)| (r - x).abs().max(1e-12 * x.abs()).max(1e-300))
            .collect();
        let errs: Vec<f64> = [8e-6, 4e-6, 2e-6, 1e-6]
            .iter()
            .map(|&dt| max_scaled(&rk4_run(&p, s, dt, win, |_| {}), &reference, &scale))
            .collect();
        let orders = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        (errs, orders)
    };
    let (e_s, o_s) = order(&smooth);
    let (e_c, o_c) = order(&crossing);
    eprintln!(
        "RK4, no change of contact form: errors [{}], orders {o_s:.2?}",
        sci(&e_s)
    );
    eprintln!(
        "RK4, {n_cross} change(s) of contact form: errors [{}], orders {o_c:.2?}",
        sci(&e_c)
    );
    // away from the boundary: 4th order
    for o in &o_s {
        assert!((3.7..4.4).contains(o), "orders {o_s:?} (errors {e_s:?})");
    }
    // across it the forces are C¹ with a δ^{-1/2} second derivative: the order over the whole
    // range of steps drops, but stays ≥ 2
    let mean_order = (e_c[0] / e_c[e_c.len() - 1]).log2() / (e_c.len() - 1) as f64;
    eprintln!("RK4 across the boundary: mean order {mean_order:.2}");
    assert!(mean_order > 2.0, "orders {o_c:?} (errors {e_c:?})");
    // Dormand–Prince with plain error-per-step control: the right-hand side is continuous with
    // continuous first derivatives, so it never fails, and away from the boundary its error
    // follows the tolerance. A step across the boundary meets the δ^{-1/2} second derivative
    // that the embedded 4th-order estimate does not see: the error there is some 250 × rtol
    // (measured; the bound below is 1000 ×). Tracking the tolerance across it would need the
    // crossing located as an event (a ∓ R_o|b| = 0) and the step restarted there.
    for (what, s) in [("smooth", &smooth), ("crossing", &crossing)] {
        let reference = rk4_run(&p, s, dt_ref, win, |_| {});
        let scale: Vec<f64> = reference
            .iter()
            .zip(s.iter())
            .map(|(r, x)| (r - x).abs().max(1e-12 * x.abs()).max(1e-300))
            .collect();
        for rtol in [1e-7, 1e-9] {
            let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
            let mut st = s.to_vec();
            let mut opts = DopriOptions::new(win);
            opts.rtol = rtol;
            opts.atol = rtol * 1e-4;
            let sum = dopri5(&mut ws, &mut st, 0.0, &opts, |_, _| {
                ControlFlow::Continue(())
            })
            .unwrap();
            let e = max_scaled(&st, &reference, &scale);
            eprintln!(
                "DOPRI {what}, rtol {rtol:e}: {} steps, {} rejected, scaled error {e:.2e}",
                sum.steps, sum.rejected
            );
            let bound = if what == "smooth" { 10.0 } else { 1000.0 };
            assert!(e < bound * rtol, "{what} rtol {rtol}: error {e}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The command line

#[test]
fn cli_selects_the_contact_law_by_name() {
    use squeal_testkit::cli::{data_rows, read, scratch, text};
    use squeal_testkit::squeal;
    let out = scratch("contact_partial").join("sim");
    let o = squeal!(&[
        "simulate",
        "--set",
        "contact_mode=partial",
        "--t-end",
        "0.12",
        "--mode-amplitude",
        "1e-2",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["compression_only"], true);
    let ts = j["full_separation"].as_f64().expect("full separation time");
    assert!(
        ts > j["rim_separation"].as_f64().unwrap() && ts < 0.12,
        "{j}"
    );
    let csv = read(&out.join("time_history.csv"));
    let rows = data_rows(&csv);
    let k = rows[0]
        .iter()
        .position(|c| c == "contact_fraction")
        .unwrap();
    let phi: Vec<f64> = rows[1..].iter().map(|r| r[k].parse().unwrap()).collect();
    assert!(phi.iter().all(|v| (0.0..=1.0).contains(v)) && phi.contains(&0.0));
    // an unknown law: a usage error naming the parameter and the choices
    let o = squeal!(&[
        "simulate",
        "--set",
        "contact_mode=sometimes",
        "--t-end",
        "0.01"
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("contact_mode") && e.contains("full (= 0)") && e.contains("partial (= 1)"),
        "{e}"
    );
    // the operating point under the partial law: the same point (full contact there), flagged
    let o = squeal!(&["point", "--set", "contact_mode=partial", "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let s = j.to_string();
    assert!(
        s.contains("\"compression_only\":true") && s.contains("\"partial_contact\":false"),
        "{s}"
    );
}
