//! The brake hydraulics of Liu, Gordon & Özbek (1998), Appendix A (Eqs. A1–A14), as a component.
//! It has one cavity per piston, passages between neighbours, and a ring closed through the inlet.
//! The inlet is held at the supply pressure P_net. The derivation, the sign conventions, the
//! laminar branch, the equivalent linear resistances and the default values are in
//! docs/hydraulics.md.
//!
//! The component reads the pressure-plate DOFs through its ports `x_p` (axial, outboard +) and
//! `phi_p` (yaw, Eq. 5 sign). It gives back the force `F_pist` (A9) and the generalised yaw moment
//! `M_hyd` (A10) for the model that includes it to apply (see `single_wheel_hydraulic.rs`).
//!
//! States: `p[1..=N_p]` (psi), then `V_01`, `V[1..=N_p-1]`, `V_N0` (in/s), in this order.
//!
//! A component only (it has ports): `models/src/single_wheel_hydraulic.rs` composes it with
//! single_wheel through `use crate::hydraulics::hydraulics_component;`, and any brake model with
//! a pressure plate (x, φ) can include it the same way.

squeal_model_dsl::model! {
    /// Brake hydraulics, Appendix A: per-piston pressures, orifice and line losses, fluid inertia.
    component pub model Hydraulics {
        export hydraulics_component;

        /// Number of pistons on the ring (A9 and A10 sum over 6).
        const N_p = 6;

        ports {
            /// Axial displacement of the pressure plate the pistons push (outboard +).
            x_p: translation,
            /// Yaw of that plate; a point at angle θ moves axially by −r sin θ · phi_p (Eq. 5).
            phi_p: rotation,
        }

        params {
            // [supply and pistons]: the same names as single_wheel's, so an include shares them
            /// Supply pressure held at the inlet node (net of the piston return springs).
            P_net: "psi" = 300.0 (nonneg),
            /// Total net piston area; each of the N_p pistons has A_p / N_p.
            A_p: "in^2" = 20.0 (positive),
            /// Piston pitch radius.
            r_p: "in" = 7.5 (positive),
            /// Angle of piston 1 (Eq. 5 frame); the inlet sits between piston N_p and piston 1.
            theta_0: "rad" = 0.5235987755982988,
            /// Offset of piston i from equal spacing.
            dtheta_p[i in 1..=N_p]: "rad" = 0.0,
            // [fluid]
            /// Fluid density.
            rho_f: "lb*s^2/in^4" = 9.357e-5 (positive),
            /// Fluid kinematic viscosity (ν = μ_d / ρ, Eq. A13).
            nu_f: "in^2/s" = 0.0171 (positive),
            /// Effective bulk modulus of a cavity (fluid, entrained air, seals, bore dilation).
            B_e: "psi" = 1.0e5 (positive),
            // [cavities]
            /// Fluid volume of one piston cavity.
            vol_cav: "in^3" = 2.0 (positive),
            /// Axial compliance of the piston housing at one piston (massless, in series).
            c_ph: "in/lb" = 5.0e-7 (nonneg),
            // [passages]
            /// Diameter of a passage between neighbouring pistons.
            D_L: "in" = 0.25 (positive),
            /// Length of a passage between neighbouring pistons.
            L_L: "in" = 7.5 (positive),
            /// Diameter of the two inlet passages (inlet to piston 1, piston N_p to inlet).
            D_L0: "in" = 0.25 (positive),
            /// Length of each inlet passage.
            L_L0: "in" = 3.75 (positive),
            // [orifices]
            /// Orifice diameter in each passage between pistons (= D_L: no insert).
            d_or: "in" = 0.25 (positive),
            /// Orifice diameter in each inlet passage.
            d_in: "in" = 0.25 (positive),
            /// Orifice discharge coefficient.
            C_D: "-" = 0.61 (positive),
            // [friction]
            /// Turbulent (Blasius) friction constant, f = C_f / N_R^0.25 (Eq. A12).
            C_f: "-" = 0.3164 (nonneg),
            /// Laminar friction constant, f = C_lam / N_R (Hagen–Poiseuille; added, docs/hydraulics.md §2).
            C_lam: "-" = 64.0 (nonneg),
            // [linearization]
            /// Passage velocity amplitude at which the ring losses are linearised (Regime::Linearized).
            U_ring: "in/s" = 0.0 (nonneg),
            /// Passage velocity amplitude at which the inlet losses are linearised.
            U_inlet: "in/s" = 0.0 (nonneg),
        }

        check d_or <= D_L, "an orifice cannot be wider than its passage (d_or <= D_L)";
        check d_in <= D_L0, "an orifice cannot be wider than its passage (d_in <= D_L0)";
        // Without a linear resistance the flow circulating round the ring has a zero eigenvalue,
        // and the operating point's Jacobian is singular (docs/hydraulics.md §4).
        check C_lam + U_ring + U_inlet > 0,
            "the ring needs a linear resistance: C_lam > 0 (laminar friction) or U_ring, U_inlet > 0";

        states {
            /// Pressure in the cavity of piston i.
            p[i in 1..=N_p]: "psi", init = P_net,
            /// Fluid velocity in the inlet passage, inlet → piston 1 (V_01).
            V_01: "in/s", init = 0.0,
            /// Fluid velocity in the passage piston i → piston i+1 (V_i,i+1).
            V[i in 1..=N_p - 1]: "in/s", init = 0.0,
            /// Fluid velocity in the return passage, piston N_p → inlet (V_60 ≡ V_67, Eq. A3).
            V_N0: "in/s", init = 0.0,
        }

        // ---- geometry (parameter-only)
        /// Angle of piston i (Eq. 5 frame).
        let theta_p[i in 1..=N_p]: "rad" = theta_0 + 2 * pi * (i - 1) / N_p + dtheta_p[i];
        /// Area of one piston (equal pistons: Σ A_pist = A_p, so the steady F_pist = P_net A_p).
        let A_pist: "in^2" = A_p / N_p;
        /// Compliance of one cavity: fluid V/B (A1) plus the massless housing in series (A8's x_ph).
        let C_cav: "in^5/lb" = vol_cav / B_e + c_ph * A_pist^2;
        /// Cross-section of a passage between pistons.
        let A_L: "in^2" = pi * D_L^2 / 4;
        /// Cross-section of an inlet passage.
        let A_L0: "in^2" = pi * D_L0^2 / 4;

        // ---- loss coefficients (parameter-only)
        /// Orifice coefficient between pistons, ρ A_L² / (2 (C_D A_0)²).
        let K_or: "psi*s^2/in^2" = rho_f * A_L^2 / (2 * (C_D * pi * d_or^2 / 4)^2);       // A4
        /// Orifice coefficient of an inlet passage.
        let K_in: "psi*s^2/in^2" = rho_f * A_L0^2 / (2 * (C_D * pi * d_in^2 / 4)^2);      // A6, A7
        /// Turbulent line friction between pistons, ρ C_f ν^0.25 L / (2 D^1.25).
        let K_t: "psi*s^1.75/in^1.75" =
            rho_f * C_f * sqrt(sqrt(nu_f)) * L_L / (2 * D_L * sqrt(sqrt(D_L)));           // A14 (ν^0.25 restored)
        /// Turbulent line friction of an inlet passage.
        let K_t0: "psi*s^1.75/in^1.75" =
            rho_f * C_f * sqrt(sqrt(nu_f)) * L_L0 / (2 * D_L0 * sqrt(sqrt(D_L0)));        // A14
        /// Laminar line resistance between pistons, C_lam ρ ν L / (2 D²).
        let R_lam: "psi*s/in" = C_lam * rho_f * nu_f * L_L / (2 * D_L^2);                  // A11 with f = C_lam / N_R
        /// Laminar line resistance of an inlet passage.
        let R_lam0: "psi*s/in" = C_lam * rho_f * nu_f * L_L0 / (2 * D_L0^2);
        /// Equivalent linear resistance of the ring losses at amplitude U_ring (describing function).
        let R_eq: "psi*s/in" =
            8 / (3 * pi) * K_or * U_ring + 0.8802151540618396 * K_t * sqrt(U_ring) * sqrt(sqrt(U_ring));
        /// Equivalent linear resistance of the inlet losses at amplitude U_inlet.
        let R_eq0: "psi*s/in" =
            8 / (3 * pi) * K_in * U_inlet + 0.8802151540618396 * K_t0 * sqrt(U_inlet) * sqrt(sqrt(U_inlet));
        // 0.8802… = 2 Γ(15/8) / (√π Γ(19/8)): equal dissipation per cycle for sgn(V)|V|^1.75

        // ---- kinematics and outputs
        /// Stroke rate of piston i relative to the undeflected housing, ẋ_p − r_p sin θ_i φ̇_p.
        let Sdot_rel[i in 1..=N_p]: "in/s" = der(x_p) - r_p * sin(theta_p[i]) * der(phi_p);  // A8 (Eq. 5 frame)
        /// Axial deflection of the housing at piston i (outboard +; pushed inboard by p_i).
        let x_ph[i in 1..=N_p]: "in" = -c_ph * A_pist * p[i];                              // A8's x_ph, massless
        /// Flow delivered by the supply.
        let Q_0: "in^3/s" = A_L0 * (V_01 - V_N0);                                           // A5
        /// Hydraulic force of the pistons on the pressure plate.
        let F_pist: "lb" = sum(i in 1..=N_p, p[i] * A_pist);                                // A9
        /// Generalised yaw moment of the pistons on phi_p (virtual work through A8).
        let M_hyd: "lb*in" = -sum(i in 1..=N_p, p[i] * A_pist * r_p * sin(theta_p[i]));      // A10 (Eq. 5 frame)

        // ---- passage losses: orifice (A4/A6/A7) + line friction (A11–A14, laminar added)
        /// Pressure loss in the passage piston i → i+1.
        let dp_ring[i in 1..=N_p - 1]: "psi" = R_lam * V[i]
            + regime(nonlinear = K_or * V[i] * abs(V[i]) + K_t * sgnpow(V[i], 1.75),
                     linearized = R_eq * V[i]);
        /// Pressure loss in the inlet passage.
        let dp_01: "psi" = R_lam0 * V_01
            + regime(nonlinear = K_in * V_01 * abs(V_01) + K_t0 * sgnpow(V_01, 1.75),
                     linearized = R_eq0 * V_01);
        /// Pressure loss in the return passage.
        let dp_N0: "psi" = R_lam0 * V_N0
            + regime(nonlinear = K_in * V_N0 * abs(V_N0) + K_t0 * sgnpow(V_N0, 1.75),
                     linearized = R_eq0 * V_N0);

        // A1–A3: C_cav ṗ_i = Q_in,i − Q_out,i − A_pist Ṡ'_i   (i = 1 … N_p; the ring closes
        // through the inlet, V_67 ≡ V_60; the housing term of A8 is inside C_cav)
        eq p[i in 1..=N_p] {
            rate (A_L0 * V_01 - A_L * V[i] - A_pist * Sdot_rel[i]) / C_cav if i == 1;
            rate (A_L * V[i - 1] - A_L * V[i] - A_pist * Sdot_rel[i]) / C_cav if i > 1 && i < N_p;
            rate (A_L * V[i - 1] - A_L0 * V_N0 - A_pist * Sdot_rel[i]) / C_cav if i == N_p;
        }
        // A4: p_i − p_{i+1} = K_or V|V| + ρ L V̇ (+ A11–A14), solved for V̇
        eq V[i in 1..=N_p - 1] {
            rate (p[i] - p[i + 1] - dp_ring[i]) / (rho_f * L_L);
        }
        // A6: p_0 − p_1 = K_in V_01|V_01| + ρ L_01 V̇_01 (+ A11–A14), p_0 = P_net
        eq V_01 {
            rate (P_net - p[1] - dp_01) / (rho_f * L_L0);
        }
        // A7: p_6 − p_0 = K_in V_60|V_60| + ρ L_60 V̇_60 (+ A11–A14), p_0 = P_net
        eq V_N0 {
            rate (p[N_p] - P_net - dp_N0) / (rho_f * L_L0);
        }
    }
}
