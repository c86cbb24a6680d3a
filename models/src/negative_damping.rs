//! The classical one-DOF negative-damping squeal model the paper argues against (Sec. I.D,
//! Eqs. 1–2), in the squeal DSL.

squeal_model_dsl::model! {
    /// One-DOF negative-damping squeal model (Liu, Gordon & Özbek 1998, Eqs. 1–2).
    pub model NegativeDamping {
        name = "negative_damping";
        defaults = "params/negative_damping.toml";

        params {
            // [structure]
            /// Polar inertia of the non-rotating brake parts.
            I_theta: "lb*in*s^2" = 15.5 (positive),
            /// Equivalent viscous damping of bushing friction and structure.
            C_theta: "lb*in*s/rad" = 850.0 (nonneg),
            /// Brake-rod axial stiffness.
            K_rod: "lb/in" = 2.0e5 (positive),
            /// Axle-to-rod distance.
            R_e: "in" = 12.0 (positive),
            // [brake]
            /// Number of brake stages (2N friction faces).
            N: "-" = 4.0 (positive),
            /// Net piston area.
            A_p: "in^2" = 20.0 (positive),
            /// Friction-surface outer radius.
            R_o: "in" = 9.5 (positive),
            /// Friction-surface inner radius.
            R_i: "in" = 5.5 (positive),
            /// Friction coefficient at zero slip speed.
            mu_0: "-" = 0.4 (nonneg),
            /// Negative slope of the friction coefficient against slip speed.
            mu_nd: "s/rad" = 6.9e-4,
            /// Wheel speed (constant).
            Omega_w: "rad/s" = 43.48,
            /// Net brake hydraulic pressure.
            P_net: "psi" = 1000.0 (nonneg),
        }

        check R_i < R_o, "the friction annulus needs R_i < R_o";

        // What the analyses use of this model by default: pressure against the negative
        // friction slope mu_nd (Eq. 2); Re(lambda) > 0 above the line
        // 2 N mu_nd A_p P_net r_eff = C_theta (Eq. 1).
        analysis {
            map = (P_net, 100, 3000, 59), (mu_nd, 0.0, 0.0015, 31);
            sweep = (P_net, 100, 3000, 59);
            signal = theta;
        }

        dofs {
            /// Torsional rotation of the non-rotating brake parts about the axle.
            theta: rotation,
        }

        /// Friction-material effective radius (docs/errata.md E9, Eq. 1).
        let r_eff: "in" = 2.0 / 3.0 * (R_o^3 - R_i^3) / (R_o^2 - R_i^2);
        /// Torsional stiffness from the brake rod, K_theta = R_e^2 K_rod (Eq. 1).
        let K_theta: "lb*in/rad" = R_e^2 * K_rod;
        /// Linearized friction coefficient (Eq. 2).
        let mu_brk: "-" = mu_0 - mu_nd * (Omega_w - der(theta));
        /// Brake torque on the non-rotating parts.
        let T: "lb*in" = 2.0 * N * mu_brk * A_p * P_net * r_eff;

        // Eq. 1: I_theta theta'' + C_theta theta' + K_theta theta = 2 N mu_brk A_p P_net r_eff
        eq theta {
            mass I_theta;
            damper C_theta;
            spring R_e^2 * K_rod;
            force T;
        }
    }
}
