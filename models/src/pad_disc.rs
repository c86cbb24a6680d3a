//! The two-DOF mode-coupling pad–disc model of automotive brake squeal (Hoffmann, Fischer,
//! Allgaier & Gaul 2002), written with the DSL's point contact (docs/pad_disc.md).

squeal_model_dsl::model! {
    /// Two-DOF pad-disc mode-coupling squeal model (Hoffmann et al. 2002): a pad on two inclined springs, pressed onto the sliding disc through a point contact with friction.
    pub model PadDisc {
        name = "pad_disc";
        defaults = "params/pad_disc.toml";

        params {
            // [pad]
            /// Pad mass (moves tangentially, x, and normal to the disc, y).
            m: "lb*s^2/in" = 1.0e-3 (positive),
            /// Stiffness of the first support spring.
            k_1: "lb/in" = 1.0e4 (nonneg),
            /// Inclination of the first support spring to the disc surface.
            alpha_1: "rad" = 0.75,
            /// Stiffness of the second support spring.
            k_2: "lb/in" = 4.0e4 (nonneg),
            /// Inclination of the second support spring to the disc surface.
            alpha_2: "rad" = 0.3490658503988659,
            /// Tangential viscous damping of the support.
            c_x: "lb*s/in" = 0.05 (nonneg),
            /// Normal viscous damping of the support.
            c_y: "lb*s/in" = 0.05 (nonneg),
            // [contact]
            /// Normal contact stiffness of the pad lining.
            k_3: "lb/in" = 3.0e4 (positive),
            /// Pad-disc friction coefficient.
            mu: "-" = 0.3 (nonneg),
            /// Contact law: 0 = full (the linear lining in tension too), 1 = compression only.
            contact_mode: "-" = 0.0,
            // [operation]
            /// Brake force pressing the pad onto the disc.
            F_N: "lb" = 200.0 (nonneg),
            /// Sliding speed of the disc surface under the pad.
            V: "in/s" = 400.0,
            /// Regularization speed of the friction direction, tanh(v/v_eps).
            v_eps: "in/s" = 1.0 (positive),
        }

        // What the analyses use of this model by default: brake force against friction
        // coefficient. The undamped modes coalesce and flutter for mu above
        // mu_c = ((k_11 - k_22 - k_3)^2 + 4 k_12^2) / (4 k_12 k_3) (docs/pad_disc.md), 0.5956
        // with the defaults, whatever the brake force.
        analysis {
            map = (F_N, 20, 1000, 50), (mu, 0.0, 1.0, 51);
            sweep = (mu, 0.0, 1.0, 101);
            signal = N;
            columns = N, F_f, x, y;
        }

        dofs {
            /// Tangential displacement of the pad (along the disc's sliding direction).
            x: translation,
            /// Normal displacement of the pad towards the disc (compression of the lining).
            y: translation,
        }

        /// Sliding speed of the disc relative to the pad.
        let v_slip: "in/s" = V - der(x);

        /// Pad-disc lining contact.
        // the lining: a linear spring between the pad and the disc surface (the fixed frame),
        // friction mu N along the sliding direction
        contact lining {
            point;
            faces = (y), (ground);
            law = k_3 * x;
            friction = mu;
            sliding = v_slip, eps = v_eps;
            normal = N;
            friction_force = F_f;
            mode = contact_mode;
            fraction = in_contact;
        }

        // m x'' + c_x x' + k_11 x + k_12 y = F_f = sgn(v_slip) mu N
        eq x {
            mass m;
            damper c_x;
            force F_f;
        }
        // m y'' + c_y y' + k_12 x + k_22 y = F_N - N
        eq y {
            mass m;
            damper c_y;
            force F_N - N;
        }
        // two support springs along (cos alpha_i, sin alpha_i): k_i e_i e_i^T
        stiffness (x, y) = [
            k_1 * cos(alpha_1)^2 + k_2 * cos(alpha_2)^2,
            k_1 * cos(alpha_1) * sin(alpha_1) + k_2 * cos(alpha_2) * sin(alpha_2);
            k_1 * cos(alpha_1) * sin(alpha_1) + k_2 * cos(alpha_2) * sin(alpha_2),
            k_1 * sin(alpha_1)^2 + k_2 * sin(alpha_2)^2
        ];
    }
}
