//! Port forces and reactions (model-dsl/README.md, "Port forces and reactions"): a cavity
//! component between a plate and the housing that holds it applies its force and moment to the
//! plate and their reactions to the housing through its port equations. Composed once with a
//! housing that is a body of its own (every force lands on the DOF its port connects to, the
//! generalised forces sum to zero over a rigid motion of plate and housing) and once with the
//! housing's axial port on `ground` and its yaw port on the plate's own yaw DOF (the axial
//! reaction is dropped, the moments cancel, the stroke rate reads only the plate).
use squeal_runtime::{Model, Regime};

mod parts {
    squeal_model_dsl::model! {
        /// A plate and its housing on springs.
        pub model Frame {
            name = "frame";
            export frame_component;
            params {
                /// Plate mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Yaw inertia.
                I: "lb*in*s^2" = 3.0 (positive),
                /// Axial stiffness.
                k: "lb/in" = 1.0e4 (positive),
                /// Yaw stiffness.
                kt: "lb*in/rad" = 2.0e5 (positive),
            }
            dofs {
                /// Plate axial.
                x: translation,
                /// Plate yaw.
                th: rotation,
                /// Housing axial.
                xh: translation,
                /// Housing yaw.
                thh: rotation,
            }
            eq x { mass m; spring k to xh; }
            eq th { mass I; spring kt to thh; }
            eq xh { mass m; spring k; }
            eq thh { mass I; spring kt; }
        }
    }
    squeal_model_dsl::model! {
        /// A cavity between a plate and its housing, fed from a supply.
        component pub model Cavity {
            export cavity_component;
            ports {
                /// Plate, axial.
                x_p: translation,
                /// Plate, yaw.
                th_p: rotation,
                /// Housing, axial.
                x_h: translation,
                /// Housing, yaw.
                th_h: rotation,
            }
            params {
                /// Supply pressure.
                P: "psi" = 300.0 (nonneg),
                /// Piston area.
                A: "in^2" = 2.0 (positive),
                /// Piston lever arm.
                r: "in" = 4.0 (positive),
                /// Pressure rise per stroke rate, per second.
                B: "psi/in" = 1000.0 (positive),
                /// Relaxation rate of the cavity pressure.
                w_q: "1/s" = 1.0 (positive),
            }
            states { /** Cavity pressure. */ q: "psi", init = P }
            /// Stroke rate relative to the housing.
            let Sdot: "in/s" = der(x_p) - der(x_h) - r * (der(th_p) - der(th_h));
            /// Piston force on the plate.
            let F_q: "lb" = q * A;
            /// Piston moment on the plate.
            let M_q: "lb*in" = -q * A * r;
            eq q { rate w_q * (P - q) - B * Sdot; }
            eq x_p { force F_q; }
            eq th_p { force M_q; }
            eq x_h { force -F_q; }
            eq th_h { force -M_q; }
        }
    }
    frame_component! {
        use super::parts::cavity_component;
        /// The cavity between the plate and a housing of its own.
        pub model Free {
            name = "free";
            include Frame;
            include Cavity;
            connect x_p = x, th_p = th, x_h = xh, th_h = thh;
        }
    }
    frame_component! {
        use super::parts::cavity_component;
        /// The cavity with the housing fixed axially and yawing with the plate.
        pub model Held {
            name = "held";
            include Frame;
            include Cavity;
            connect x_p = x, th_p = th, x_h = ground, th_h = th;
        }
    }
}

mod slide {
    crate::port_forces::parts::cavity_component! {
        /// A plate and a housing that only translate: the cavity's yaw ports are on `ground`.
        pub model Slide {
            name = "slide";
            include Cavity;
            params {
                /// Mass.
                m: "lb*s^2/in" = 0.5 (positive),
                /// Axial stiffness.
                k: "lb/in" = 1.0e4 (positive),
            }
            dofs {
                /// Plate axial.
                x: translation,
                /// Housing axial.
                xh: translation,
            }
            eq x { mass m; spring k to xh; }
            eq xh { mass m; spring k; }
            connect x_p = x, x_h = xh, th_p = ground, th_h = ground;
        }
    }
}

use parts::{Free, Held};
use slide::Slide;

fn forces<M: Model>(s: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let p = M::Params::default();
    let (mut f, mut r) = (vec![0.0; M::N2], vec![0.0; M::N1]);
    M::forces(&p, Regime::Nonlinear, s, &mut f, &mut r);
    (f, r)
}

#[test]
fn port_forces_land_on_both_bodies_and_balance() {
    // state: x, th, xh, thh, their rates, q
    let s = [1e-3, 2e-4, -3e-4, 5e-5, 0.7, -0.2, 0.3, 0.05, 310.0];
    let (f, r) = forces::<Free>(&s);
    let (k, kt) = (1.0e4, 2.0e5);
    let (fq, mq) = (310.0 * 2.0, -310.0 * 2.0 * 4.0);
    let expect = [
        -k * (s[0] - s[2]) + fq,
        -kt * (s[1] - s[3]) + mq,
        k * (s[0] - s[2]) - k * s[2] - fq,
        kt * (s[1] - s[3]) - kt * s[3] - mq,
    ];
    for (i, e) in expect.iter().enumerate() {
        assert!(
            (f[i] - e).abs() <= 1e-9 * e.abs().max(1.0),
            "row {i}: {} vs {e}",
            f[i]
        );
    }
    // the cavity's generalised forces (F_q, M_q on the plate, −F_q, −M_q on the housing) do no
    // work on a rigid motion of plate and housing together
    let g = [fq, mq, -fq, -mq];
    assert_eq!(g[0] + g[2], 0.0);
    assert_eq!(g[1] + g[3], 0.0);
    let sdot = (0.7 - 0.3) - 4.0 * (-0.2 - 0.05);
    assert!((r[0] - (300.0 - 310.0 - 1000.0 * sdot)).abs() <= 1e-9);
}

#[test]
fn a_grounded_port_drops_its_reaction_and_reads_zero_motion() {
    assert_eq!((Held::N2, Held::N1), (4, 1));
    let s = [1e-3, 2e-4, -3e-4, 5e-5, 0.7, -0.2, 0.3, 0.05, 310.0];
    let (f, r) = forces::<Held>(&s);
    let (k, kt) = (1.0e4, 2.0e5);
    let fq = 310.0 * 2.0;
    // x gets F_q; th gets M_q − M_q = 0; the housing DOFs of Frame get nothing from the cavity
    let expect = [
        -k * (s[0] - s[2]) + fq,
        -kt * (s[1] - s[3]),
        k * (s[0] - s[2]) - k * s[2],
        kt * (s[1] - s[3]) - kt * s[3],
    ];
    for (i, e) in expect.iter().enumerate() {
        assert!(
            (f[i] - e).abs() <= 1e-9 * e.abs().max(1.0),
            "row {i}: {} vs {e}",
            f[i]
        );
    }
    // the stroke reads x only: der(x_h) = 0 (ground), der(th_p) − der(th_h) = 0 (one DOF)
    assert!((r[0] - (300.0 - 310.0 - 1000.0 * 0.7)).abs() <= 1e-9);
}

#[test]
fn a_host_without_rotation_grounds_the_yaw_ports() {
    // the stroke rate `der(x_p) - der(x_h) - r * (der(th_p) - der(th_h))` reads the axial
    // motion only (its grounded yaw rates are zeros of their dimension), the moments go into
    // the fixed frame, the axial force and its reaction land on the two bodies
    assert_eq!((Slide::N2, Slide::N1), (2, 1));
    let s = [1e-3, -3e-4, 0.7, 0.3, 310.0];
    let (f, r) = forces::<Slide>(&s);
    let k = 1.0e4;
    let fq = 310.0 * 2.0;
    let expect = [-k * (s[0] - s[1]) + fq, k * (s[0] - s[1]) - k * s[1] - fq];
    for (i, e) in expect.iter().enumerate() {
        assert!(
            (f[i] - e).abs() <= 1e-9 * e.abs().max(1.0),
            "row {i}: {} vs {e}",
            f[i]
        );
    }
    assert!((r[0] - (300.0 - 310.0 - 1000.0 * (0.7 - 0.3))).abs() <= 1e-9);
}
