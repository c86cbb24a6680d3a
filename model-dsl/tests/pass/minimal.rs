//! A small model using every implemented construct compiles and runs.
use squeal_runtime::{Model, ParamSet, Regime};

squeal_model_dsl::model! {
    /// Minimal two-mass model with a contact patch and a first-order state.
    pub model Mini {
        name = "mini";
        params {
            /// Stiffness.
            k: "lb/in" = 100.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Damping.
            c: "lb*s/in" = 0.5 (nonneg),
            /// Friction coefficient.
            mu: "-" = 0.3 (nonneg),
            /// Inner radius.
            r_i: "in" = 1.0 (positive),
            /// Outer radius.
            r_o: "in" = 2.0 (positive),
            /// Yaw inertia.
            J: "lb*in*s^2" = 1.0 (positive),
            /// Yaw stiffness.
            k_r: "lb*in/rad" = 100.0 (positive),
            /// Yaw damping.
            c_r: "lb*in*s/rad" = 0.5 (nonneg),
            /// Wheel inertia.
            I_w: "lb*in*s^2" = 100.0 (positive),
            /// Reference stiffness of the initial speed.
            k_w: "lb*s/(in*rad)" = 100.0 (positive),
            /// Contact stress coefficients: constant, x, xdot, x^2 xdot.
            K0: "psi" = 100.0,
            K1: "lb/in^3" = 100.0,
            C1: "psi*s/in" = 0.5,
            K21: "lb*s/in^5" = 100.0,
            /// Regularization speeds.
            w_eps: "rad/s" = 0.01 (positive),
        }
        check r_i < r_o, "the annulus needs r_i < r_o";
        dofs {
            /// Stator.
            q: translation, init = 0.1,
            /// Stator yaw.
            phi: rotation,
            /// Rotor.
            r: translation,
            /// Rotor yaw.
            psi: rotation,
        }
        states {
            /// Speed.
            w: "rad/s", init = 2.0 * k / k_w,
        }
        /// Spring force.
        let F_s: "lb" = k * (q - r);
        contact pad {
            stator = (q, phi);
            rotor = (r, psi);
            annulus = r_i..r_o;
            stress = K0 + K1 * x + C1 * xdot + K21 * x^2 * xdot;
            friction = mu;
            sliding = w - der(phi), eps = w_eps;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        eq q { mass m; damper c; spring k to r; coulomb mu * abs(F_s), eps = 0.01, equiv = c; force -F_n; }
        eq phi { mass J; spring k_r; force M_b; }
        eq r { mass m; spring k; force F_n; }
        eq psi { mass J; spring k_r; force -M_b; }
        eq w { rate -T / I_w; }
        damping (phi, psi) = [c_r, 0.0; 0.0, c_r];
    }
}

#[test]
fn minimal_model_compiles_and_runs() {
    let p = <Mini as Model>::Params::default();
    assert!(p.validate().is_ok());
    let mut s = [0.0; 9];
    Mini::initial_state(&p, &mut s);
    assert_eq!(s[0], 0.1);
    assert_eq!(s[8], 2.0);
    let (mut f, mut z) = ([0.0; 4], [0.0; 1]);
    Mini::forces(&p, Regime::Nonlinear, &s, &mut f, &mut z);
    assert!(f.iter().chain(z.iter()).all(|v| v.is_finite()));
    assert_eq!(Mini::output_info().len(), 4);
}
