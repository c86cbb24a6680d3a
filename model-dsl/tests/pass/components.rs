//! Composition across modules: a model exported as a component (`plant`), component-only
//! models with ports (`actuator`, `damper`: `component model`, never models of their own), a
//! composite in another module taking two of them through one component macro and a `use`
//! line, and one taking all three through two `use` lines. The composite includes the parts
//! (their shared parameters `P`, `A` merged), connects the ports, replaces a `let` of the plant
//! and extends its equations; its mass, stiffness and damping matrices, initial state, forces
//! and rates equal those of the same model written out by hand.
use squeal_runtime::{Model, ParamSet, Regime};

mod plant {
    squeal_model_dsl::model! {
        /// A plate on an axial spring and a yaw spring, pushed by a constant pressure.
        pub model Plant {
            name = "plant";
            export plant_component;
            params {
                /// Supply pressure.
                P: "psi" = 300.0 (nonneg),
                /// Piston area.
                A: "in^2" = 2.0 (positive),
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Plate yaw inertia.
                I: "lb*in*s^2" = 3.0 (positive),
                /// Axial stiffness.
                k: "lb/in" = 1.0e4 (positive),
                /// Yaw stiffness.
                kt: "lb*in/rad" = 2.0e5 (positive),
                /// Axial damping.
                c: "lb*s/in" = 3.0 (nonneg),
            }
            dofs {
                /// Axial displacement.
                x: translation,
                /// Yaw.
                th: rotation,
            }
            /// Hydraulic force (constant pressure).
            let F_act: "lb" = P * A;
            eq x { mass m; damper c; spring k; force F_act; }
            eq th { mass I; spring kt; }
        }
    }
}

mod actuator {
    squeal_model_dsl::model! {
        /// N cavities around a ring, fed from the supply, each pushing the plate it reads.
        component pub model Actuator {
            export actuator_component;
            const N = 3;
            ports {
                /// Axial displacement of the plate pushed.
                x_p: translation,
                /// Its yaw.
                th_p: rotation,
            }
            params {
                /// Supply pressure (the plant's).
                P: "psi" = 300.0 (nonneg),
                /// Total piston area (the plant's).
                A: "in^2" = 2.0 (positive),
                /// Piston pitch radius.
                r: "in" = 4.0 (positive),
                /// Cavity compliance.
                C_c: "in^5/lb" = 1.0e-4 (positive),
                /// Feed conductance.
                G: "in^5/(lb*s)" = 2.0e-3 (positive),
                /// Nonlinear feed loss.
                K_l: "psi*s^1.5/in^1.5" = 0.1 (nonneg),
                /// Equivalent linear loss.
                R_l: "psi*s/in" = 0.05 (nonneg),
            }
            check C_c * N < 1.0, "the cavities are stiff enough";
            states {
                /// Cavity pressure.
                p[i in 1..=N]: "psi", init = P,
            }
            /// Angle of piston i.
            let ang[i in 1..=N]: "rad" = 2 * pi * (i - 1) / N + 0.3;
            /// Stroke rate of piston i.
            let S_dot[i in 1..=N]: "in/s" = der(x_p) - r * sin(ang[i]) * der(th_p);
            /// Force of the pistons.
            let F_pist: "lb" = sum(i in 1..=N, p[i] * A / N);
            /// Yaw moment of the pistons.
            let M_act: "lb*in" = -sum(i in 1..=N, p[i] * A / N * r * sin(ang[i]));
            eq p[i in 1..=N] {
                rate (G * (P - p[i]) - A / N * S_dot[i]) / C_c if i == 1;
                rate (G * (p[i - 1] - p[i]
                           - regime(nonlinear = K_l * sgnpow(S_dot[i], 1.5), linearized = R_l * S_dot[i]))
                      - A / N * S_dot[i]) / C_c if i > 1;
            }
        }
    }
}

mod damper {
    squeal_model_dsl::model! {
        /// A dashpot on the DOF it reads (a component with one port and no states).
        component pub model Damper {
            export damper_component;
            ports {
                /// The DOF damped.
                x_d: translation,
            }
            params {
                /// Dashpot rate.
                c2: "lb*s/in" = 7.0 (nonneg),
            }
            /// Dashpot force.
            let F_d: "lb" = -c2 * der(x_d);
        }
    }
}

mod composite {
    crate::components::plant::plant_component! {
        use crate::components::actuator::actuator_component;

        /// The plant pushed by the actuator instead of a constant pressure.
        pub model Driven {
            name = "driven";
            include Plant;
            include Actuator;
            connect x_p = x, th_p = th;
            replace let F_act = F_pist;
            extend eq th { force M_act; }
            check A / N < 1.0, "each piston is smaller than 1 in^2";
        }
    }
}

mod three {
    // two `use` lines: the macro of the first forwards through both others
    crate::components::actuator::actuator_component! {
        use crate::components::damper::damper_component;
        use crate::components::plant::plant_component;

        /// `Driven` with a dashpot on the plate.
        pub model Damped {
            name = "damped";
            include Plant;
            include Actuator;
            include Damper;
            connect x_p = x, th_p = th, x_d = x;
            replace let F_act = F_pist;
            extend eq th { force M_act; }
            extend eq x { force F_d; }
        }
    }
}

mod by_hand {
    squeal_model_dsl::model! {
        /// `composite::Driven` written out.
        pub model DrivenByHand {
            name = "driven_by_hand";
            params {
                /// Supply pressure.
                P: "psi" = 300.0 (nonneg),
                /// Piston area.
                A: "in^2" = 2.0 (positive),
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Plate yaw inertia.
                I: "lb*in*s^2" = 3.0 (positive),
                /// Axial stiffness.
                k: "lb/in" = 1.0e4 (positive),
                /// Yaw stiffness.
                kt: "lb*in/rad" = 2.0e5 (positive),
                /// Axial damping.
                c: "lb*s/in" = 3.0 (nonneg),
                /// Piston pitch radius.
                r: "in" = 4.0 (positive),
                /// Cavity compliance.
                C_c: "in^5/lb" = 1.0e-4 (positive),
                /// Feed conductance.
                G: "in^5/(lb*s)" = 2.0e-3 (positive),
                /// Nonlinear feed loss.
                K_l: "psi*s^1.5/in^1.5" = 0.1 (nonneg),
                /// Equivalent linear loss.
                R_l: "psi*s/in" = 0.05 (nonneg),
            }
            dofs {
                /// Axial displacement.
                x: translation,
                /// Yaw.
                th: rotation,
            }
            states {
                /// Cavity pressure.
                p1: "psi", init = P,
                /// Cavity pressure.
                p2: "psi", init = P,
                /// Cavity pressure.
                p3: "psi", init = P,
            }
            /// Stroke rates.
            let S1: "in/s" = der(x) - r * sin(0.3) * der(th);
            /// Stroke rates.
            let S2: "in/s" = der(x) - r * sin(2 * pi / 3 + 0.3) * der(th);
            /// Stroke rates.
            let S3: "in/s" = der(x) - r * sin(4 * pi / 3 + 0.3) * der(th);
            eq x { mass m; damper c; spring k; force (p1 + p2 + p3) * A / 3; }
            eq th {
                mass I;
                spring kt;
                force -(p1 * sin(0.3) + p2 * sin(2 * pi / 3 + 0.3) + p3 * sin(4 * pi / 3 + 0.3)) * A / 3 * r;
            }
            eq p1 { rate (G * (P - p1) - A / 3 * S1) / C_c; }
            eq p2 {
                rate (G * (p1 - p2 - regime(nonlinear = K_l * sgnpow(S2, 1.5), linearized = R_l * S2))
                      - A / 3 * S2) / C_c;
            }
            eq p3 {
                rate (G * (p2 - p3 - regime(nonlinear = K_l * sgnpow(S3, 1.5), linearized = R_l * S3))
                      - A / 3 * S3) / C_c;
            }
        }
    }
}

use by_hand::DrivenByHand;
use composite::Driven;
use three::Damped;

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
fn names_follow_the_include_order_and_shared_parameters_merge() {
    let dofs: Vec<&str> = Driven::dofs().iter().map(|d| d.name).collect();
    assert_eq!(dofs, ["x", "th", "p[1]", "p[2]", "p[3]"]);
    let params: Vec<&str> = <Driven as Model>::Params::info()
        .iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(
        params,
        ["P", "A", "m", "I", "k", "kt", "c", "r", "C_c", "G", "K_l", "R_l"]
    );
    // the composite's check sees the included component's constant N = 3
    let mut p = <Driven as Model>::Params::default();
    assert!(p.validate().is_ok());
    p.A = 3.5;
    let errs = p.validate().unwrap_err();
    assert!(
        errs.iter().any(|e| e.contains("smaller than 1")),
        "{errs:?}"
    );
}

#[test]
fn composite_equals_the_model_written_by_hand() {
    assert_eq!(
        (Driven::N2, Driven::N1),
        (DrivenByHand::N2, DrivenByHand::N1)
    );
    let mut pc = <Driven as Model>::Params::default();
    let mut ph = <DrivenByHand as Model>::Params::default();
    for (name, v) in [("P", 450.0), ("A", 2.5), ("K_l", 0.3), ("R_l", 0.2)] {
        *pc.get_mut(name).unwrap() = v;
        *ph.get_mut(name).unwrap() = v;
    }
    let (n2, n1) = (Driven::N2, Driven::N1);
    let mat = |f: fn(&<Driven as Model>::Params, &mut [f64]),
               g: fn(&<DrivenByHand as Model>::Params, &mut [f64]),
               len: usize,
               what: &str| {
        let (mut a, mut b) = (vec![0.0; len], vec![0.0; len]);
        f(&pc, &mut a);
        g(&ph, &mut b);
        close(&a, &b, what);
    };
    mat(Driven::mass_diag, DrivenByHand::mass_diag, n2, "M");
    mat(
        Driven::stiffness_matrix,
        DrivenByHand::stiffness_matrix,
        n2 * n2,
        "K",
    );
    mat(
        Driven::damping_matrix,
        DrivenByHand::damping_matrix,
        n2 * n2,
        "C",
    );
    mat(
        Driven::initial_state,
        DrivenByHand::initial_state,
        2 * n2 + n1,
        "x0",
    );
    let states: [[f64; 7]; 3] = [
        [0.0, 0.0, 0.0, 0.0, 450.0, 450.0, 450.0],
        [1e-3, -2e-4, 0.3, -1.5, 455.0, 440.0, 470.0],
        [-4e-3, 1e-3, -2.0, 0.7, 300.0, 520.0, 410.0],
    ];
    for s in &states {
        for regime in [Regime::Nonlinear, Regime::Linearized] {
            let (mut fa, mut ra, mut fb, mut rb) =
                (vec![0.0; n2], vec![0.0; n1], vec![0.0; n2], vec![0.0; n1]);
            Driven::forces(&pc, regime, s, &mut fa, &mut ra);
            DrivenByHand::forces(&ph, regime, s, &mut fb, &mut rb);
            close(&fa, &fb, "forces");
            close(&ra, &rb, "rates");
        }
    }
    // the nonlinear and linearized feed losses differ away from rest: the rates see `regime`
    let s = &states[1];
    let (mut f, mut rn, mut rl) = (vec![0.0; n2], vec![0.0f64; n1], vec![0.0f64; n1]);
    Driven::forces(&pc, Regime::Nonlinear, s, &mut f, &mut rn);
    Driven::forces(&pc, Regime::Linearized, s, &mut f, &mut rl);
    assert!((rn[1] - rl[1]).abs() > 1.0, "{rn:?} {rl:?}");
}

#[test]
fn three_components_through_two_use_lines() {
    let dofs: Vec<&str> = Damped::dofs().iter().map(|d| d.name).collect();
    assert_eq!(dofs, ["x", "th", "p[1]", "p[2]", "p[3]"]);
    let pd = <Damped as Model>::Params::default();
    let pc = <Driven as Model>::Params::default();
    assert_eq!(pd.get("c2"), Some(7.0));
    let s = [1e-3, -2e-4, 0.3, -1.5, 305.0, 290.0, 310.0];
    let (mut fd, mut rd, mut fc, mut rc) = ([0.0; 2], [0.0; 3], [0.0; 2], [0.0; 3]);
    Damped::forces(&pd, Regime::Nonlinear, &s, &mut fd, &mut rd);
    Driven::forces(&pc, Regime::Nonlinear, &s, &mut fc, &mut rc);
    // the dashpot adds -c2 * der(x) to the plate's equation, nothing else changes
    close(&[fd[0], fd[1]], &[fc[0] - 7.0 * 0.3, fc[1]], "forces");
    close(&rd, &rc, "rates");
}
