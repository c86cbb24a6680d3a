//! Nested composition (model-dsl/README.md, "Nested composition"): a component that includes
//! a component. `Cavity` (N pressure states between a plate and a housing, its force on both
//! through its ports) is included by the component `Actuator`, which owns the housing as a DOF
//! of its own, passes the cavity's plate port on as its own port `x_a` and sets the cavity's
//! constant from its own (`include Cavity(N = M)`). `Rig` includes the actuator with `M = 2`
//! through the actuator's component macro alone (the macro carries the cavity's text); its
//! matrices, initial state, forces and rates equal those of the same model written by hand.
//! `Rig2` instances the actuator twice and the cavity once beside them (the cavity's text
//! arrives through two macros: one component), with qualified names two levels deep.
use squeal_runtime::{Model, ParamSet, Regime};

mod cavity {
    squeal_model_dsl::model! {
        /// N cavities between a plate and its housing, fed from a supply.
        component pub model Cavity {
            export cavity_component;
            /// Cavities.
            const N = 3 (>= 1);
            ports {
                /// Plate, axial.
                x_p: translation,
                /// Housing, axial.
                x_h: translation,
            }
            params {
                /// Supply pressure.
                P: "psi" = 300.0 (nonneg),
                /// Total piston area.
                A: "in^2" = 2.0 (positive),
                /// Pressure rise per stroke.
                B: "psi/in" = 1000.0 (positive),
                /// Relaxation rate of the cavity pressures.
                w_q: "1/s" = 40.0 (positive),
            }
            states { /** Cavity pressure. */ q[i in 1..=N]: "psi", init = P }
            /// Stroke rate relative to the housing.
            let Sdot: "in/s" = der(x_p) - der(x_h);
            /// Piston force on the plate.
            let F_q: "lb" = A * sum(i in 1..=N, q[i]) / N;
            eq q[i in 1..=N] { rate w_q * (P - q[i]) - i * B * Sdot; }
            eq x_p { force F_q; }
            eq x_h { force -F_q; }
        }
    }
}

mod actuator {
    crate::nested::cavity::cavity_component! {
        /// The cavities in a housing of their own, on a mount: the plate is the port `x_a`.
        component pub model Actuator {
            export actuator_component;
            /// Cavities of the actuator.
            const M = 3 (>= 1);
            include Cavity(N = M);
            ports {
                /// The plate the pistons push.
                x_a: translation,
            }
            params {
                /// Housing mass.
                m_h: "lb*s^2/in" = 0.2 (positive),
                /// Mount stiffness.
                k_h: "lb/in" = 5.0e3 (positive),
                /// Mount damping.
                c_h: "lb*s/in" = 1.5 (nonneg),
            }
            dofs { /** Housing, axial. */ y: translation, init = 1e-4 }
            eq y { mass m_h; spring k_h; damper c_h; }
            connect x_p = x_a, x_h = y;
            /// Piston force times the number of cavities (the include's constant `N`).
            let F_all: "lb" = F_q * N;
        }
    }
}

mod rig {
    crate::nested::actuator::actuator_component! {
        /// A plate on a spring, pushed by the actuator with two cavities.
        pub model Rig {
            name = "rig";
            include Actuator(M = 2);
            params {
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Plate stiffness.
                k: "lb/in" = 1.0e4 (positive),
            }
            dofs { /** Plate, axial. */ x: translation }
            eq x { mass m; spring k; }
            connect x_a = x;
        }
    }

    crate::nested::actuator::actuator_component! {
        use crate::nested::cavity::cavity_component;
        /// Two actuators and a cavity on ground, all pushing the plate.
        pub model Rig2 {
            name = "rig2";
            instance a = Actuator(M = 1);
            instance b = Actuator;
            instance c = Cavity(N = 2);
            params {
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Plate stiffness.
                k: "lb/in" = 1.0e4 (positive),
            }
            dofs { /** Plate, axial. */ x: translation }
            eq x { mass m; spring k; }
            connect a.x_a = x, b.x_a = x, c.x_p = x, c.x_h = ground;
            /// All piston forces on the plate.
            let F_plate: "lb" = a.F_q + b.F_q + c.F_q;
        }
    }
}

mod by_hand {
    squeal_model_dsl::model! {
        /// `rig::Rig` written out.
        pub model RigByHand {
            name = "rig_by_hand";
            params {
                /// Supply pressure.
                P: "psi" = 300.0 (nonneg),
                /// Total piston area.
                A: "in^2" = 2.0 (positive),
                /// Pressure rise per stroke.
                B: "psi/in" = 1000.0 (positive),
                /// Relaxation rate.
                w_q: "1/s" = 40.0 (positive),
                /// Housing mass.
                m_h: "lb*s^2/in" = 0.2 (positive),
                /// Mount stiffness.
                k_h: "lb/in" = 5.0e3 (positive),
                /// Mount damping.
                c_h: "lb*s/in" = 1.5 (nonneg),
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Plate stiffness.
                k: "lb/in" = 1.0e4 (positive),
            }
            dofs {
                /// Housing.
                y: translation, init = 1e-4,
                /// Plate.
                x: translation,
            }
            states {
                /// Cavity 1.
                q1: "psi", init = P,
                /// Cavity 2.
                q2: "psi", init = P,
            }
            /// Stroke rate.
            let S: "in/s" = der(x) - der(y);
            /// Piston force.
            let F: "lb" = A * (q1 + q2) / 2;
            eq y { mass m_h; spring k_h; damper c_h; force -F; }
            eq x { mass m; spring k; force F; }
            eq q1 { rate w_q * (P - q1) - B * S; }
            eq q2 { rate w_q * (P - q2) - 2 * B * S; }
        }
    }
}

use by_hand::RigByHand;
use rig::{Rig, Rig2};

fn close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * (1.0 + x.abs().max(y.abs())),
            "{what}[{k}]: {x} vs {y}"
        );
    }
}

#[test]
fn a_component_including_a_component_equals_the_flat_model() {
    let dofs: Vec<&str> = Rig::dofs().iter().map(|d| d.name).collect();
    assert_eq!(dofs, ["y", "x", "q[1]", "q[2]"]);
    let params: Vec<&str> = <Rig as Model>::Params::info()
        .iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(
        params,
        ["P", "A", "B", "w_q", "m_h", "k_h", "c_h", "m", "k"]
    );
    assert_eq!((Rig::N2, Rig::N1), (RigByHand::N2, RigByHand::N1));
    let (n2, n1) = (Rig::N2, Rig::N1);
    let pc = <Rig as Model>::Params::default();
    let ph = <RigByHand as Model>::Params::default();
    let mat = |f: fn(&<Rig as Model>::Params, &mut [f64]),
               g: fn(&<RigByHand as Model>::Params, &mut [f64]),
               len: usize,
               what: &str| {
        let (mut a, mut b) = (vec![0.0; len], vec![0.0; len]);
        f(&pc, &mut a);
        g(&ph, &mut b);
        close(&a, &b, what);
    };
    mat(Rig::mass_diag, RigByHand::mass_diag, n2, "M");
    mat(
        Rig::stiffness_matrix,
        RigByHand::stiffness_matrix,
        n2 * n2,
        "K",
    );
    mat(Rig::damping_matrix, RigByHand::damping_matrix, n2 * n2, "C");
    mat(
        Rig::initial_state,
        RigByHand::initial_state,
        2 * n2 + n1,
        "x0",
    );
    for s in [
        [0.0, 0.0, 0.0, 0.0, 300.0, 300.0],
        [2e-4, 1e-3, -0.4, 0.9, 310.0, 285.0],
        [-1e-3, 3e-4, 1.2, -0.3, 250.0, 340.0],
    ] {
        for regime in [Regime::Nonlinear, Regime::Linearized] {
            let (mut fa, mut ra, mut fb, mut rb) =
                (vec![0.0; n2], vec![0.0; n1], vec![0.0; n2], vec![0.0; n1]);
            Rig::forces(&pc, regime, &s, &mut fa, &mut ra);
            RigByHand::forces(&ph, regime, &s, &mut fb, &mut rb);
            close(&fa, &fb, "forces");
            close(&ra, &rb, "rates");
        }
    }
    // the actuator's own output sees its include's constant N = M = 2
    let s = [2e-4, 1e-3, -0.4, 0.9, 310.0, 285.0];
    let mut out = vec![0.0; Rig::output_info().len()];
    Rig::outputs(&pc, Regime::Nonlinear, &s, &mut out);
    let at = |n: &str| Rig::output_info().iter().position(|o| o.name == n).unwrap();
    let f_q: f64 = 2.0 * (310.0 + 285.0) / 2.0;
    assert!((out[at("F_q")] - f_q).abs() <= 1e-12 * f_q);
    assert!((out[at("F_all")] - 2.0 * f_q).abs() <= 1e-12 * f_q);
}

#[test]
fn instances_of_a_nested_component_are_prefixed_at_every_level() {
    let dofs: Vec<&str> = Rig2::dofs().iter().map(|d| d.name).collect();
    assert_eq!(
        dofs,
        ["a.y", "b.y", "x", "a.q[1]", "b.q[1]", "b.q[2]", "b.q[3]", "c.q[1]", "c.q[2]"]
    );
    let p = <Rig2 as Model>::Params::default();
    assert_eq!(p.get("m_h"), Some(0.2));
    // state: a.y, b.y, x, their rates, then the pressures
    let mut s = vec![0.0; 2 * Rig2::N2 + Rig2::N1];
    s[..3].copy_from_slice(&[1e-4, -2e-4, 5e-4]);
    s[3..6].copy_from_slice(&[0.1, -0.3, 0.6]);
    let q = [320.0, 290.0, 305.0, 315.0, 280.0, 330.0];
    s[6..].copy_from_slice(&q);
    let (mut f, mut r) = (vec![0.0; Rig2::N2], vec![0.0; Rig2::N1]);
    Rig2::forces(&p, Regime::Nonlinear, &s, &mut f, &mut r);
    let a = 2.0;
    let (fa, fb, fc) = (
        a * q[0],
        a * (q[1] + q[2] + q[3]) / 3.0,
        a * (q[4] + q[5]) / 2.0,
    );
    let (k, kh, ch) = (1.0e4, 5.0e3, 1.5);
    let expect = [
        -kh * s[0] - ch * s[3] - fa,
        -kh * s[1] - ch * s[4] - fb,
        -k * s[2] + fa + fb + fc,
    ];
    close(&f, &expect, "forces");
    // cavity pressures: the instance's stroke is relative to its own housing; c's housing is
    // on ground
    let (w, bb, pp) = (40.0, 1000.0, 300.0);
    let rate = |qi: f64, i: f64, sdot: f64| w * (pp - qi) - i * bb * sdot;
    let expect_r = [
        rate(q[0], 1.0, 0.6 - 0.1),
        rate(q[1], 1.0, 0.6 + 0.3),
        rate(q[2], 2.0, 0.6 + 0.3),
        rate(q[3], 3.0, 0.6 + 0.3),
        rate(q[4], 1.0, 0.6),
        rate(q[5], 2.0, 0.6),
    ];
    close(&r, &expect_r, "rates");
    let mut out = vec![0.0; Rig2::output_info().len()];
    Rig2::outputs(&p, Regime::Nonlinear, &s, &mut out);
    let at = |n: &str| {
        Rig2::output_info()
            .iter()
            .position(|o| o.name == n)
            .unwrap_or_else(|| panic!("no output {n}"))
    };
    close(&[out[at("F_plate")]], &[fa + fb + fc], "F_plate");
    close(&[out[at("b.F_all")]], &[3.0 * fb], "b.F_all");
}
