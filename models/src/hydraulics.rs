//! The brake hydraulics of Liu, Gordon & Özbek (1998), Appendix A (Eqs. A1–A14), as a component.
//! It has one cavity per piston, passages between neighbours, and a ring closed through the inlet
//! node, whose pressure `p_0` is the supply's (P_net unless a supply line is composed with it,
//! models/src/supply_line.rs). The derivation, the sign conventions, the friction laws, the
//! equivalent linear resistances and the default values are in docs/hydraulics.md.
//!
//! Two bodies: the pressure plate the pistons push (ports `x_p`, `phi_p`) and the piston housing
//! that holds them (ports `x_h`, `phi_h`). The strokes are relative to the housing (A8), and the
//! component applies the piston force F_pist (A9) and moment M_hyd (A10) to the plate and their
//! reactions to the housing through its port equations (model-dsl/README.md, "Port forces and
//! reactions"); a composite connects the four ports (a port of a fixed body to `ground`).
//!
//! States: `p[1..=N_p]` (psi), then `V_01`, `V[1..=N_p-1]`, `V_N0` (in/s), then the unsteady
//! friction states of the passages, `zf_01[1..=N_w]`, `zf[1..=(N_p-1) N_w]`, `zf_N0[1..=N_w]`
//! (in/s; docs/hydraulics.md §2, "Unsteady friction").

squeal_model_dsl::model! {
    /// Brake hydraulics, Appendix A: per-piston pressures, orifice and line losses, fluid inertia.
    component pub model Hydraulics {
        export hydraulics_component;

        /// Number of pistons on the ring (A9 and A10 sum over 6); at least two, so that the ring
        /// has a passage between neighbours (`V[1..=N_p - 1]`).
        const N_p = 6 (>= 2);
        /// Terms of the exponential sum that approximates Zielke's weighting function: fixed by
        /// the five weights and rates `zk_m`, `zk_n` below.
        const N_w = 5 (== 5);

        ports {
            /// Axial displacement of the pressure plate the pistons push (outboard +).
            x_p: translation,
            /// Yaw of that plate; a point at angle θ moves axially by −r sin θ · phi_p (Eq. 5).
            phi_p: rotation,
            /// Axial displacement of the piston housing, the body that holds the pistons.
            x_h: translation,
            /// Yaw of the piston housing.
            phi_h: rotation,
        }

        params {
            // [supply and pistons]: the same names as single_wheel's, so an include shares them
            /// Supply pressure (net of the piston return springs), held at the valve.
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
            /// Fluid volume of the cavity of piston i (`vol_cav` sets all six).
            vol_cav[i in 1..=N_p]: "in^3" = 2.0 (positive),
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
            /// Orifice diameter in the passage piston i → i+1 (`d_or` sets all; = D_L: no insert).
            d_or[i in 1..=N_p - 1]: "in" = 0.25 (positive),
            /// Orifice diameter in inlet passage k (1: inlet → piston 1, 2: piston N_p → inlet).
            d_in[k in 1..=2]: "in" = 0.25 (positive),
            /// Orifice discharge coefficient.
            C_D: "-" = 0.61 (positive),
            // [friction]
            /// Turbulent (Blasius) friction constant, f = C_f / N_R^0.25 (Eq. A12).
            C_f: "-" = 0.3164 (nonneg),
            /// Laminar friction constant, f = C_lam / N_R (Hagen–Poiseuille; docs/hydraulics.md §2).
            C_lam: "-" = 64.0 (nonneg),
            /// Reynolds number below which the flow is laminar (the turbulent law is off).
            Re_lam: "-" = 2300.0 (positive),
            /// Reynolds number above which the Blasius law holds (the laminar law is off).
            Re_turb: "-" = 4000.0 (positive),
            /// Scale of the unsteady (frequency-dependent) laminar friction: 1 = Zielke's, 0 = quasi-steady.
            C_zk: "-" = 1.0 (nonneg),
            /// Weights m_k of the exponential sum W(τ) ≈ Σ m_k exp(−n_k τ) for Zielke's weighting function.
            zk_m[k in 1..=N_w]: "-" = [1.051, 2.358, 9.021, 29.47, 79.55] (positive),
            /// Rates n_k of the exponential sum (τ = ν t / R², R the passage radius).
            zk_n[k in 1..=N_w]: "-" = [26.65, 100.0, 669.1, 6497.0, 57990.0] (positive),
            // [range]  time histories only (Regime::Nonlinear); the linearization has the pistons
            // in contact and the pressures far above the floor
            /// Net pressure at which the fluid cavitates (vapour pressure, absolute 0 ≈ −14.7 psig, minus the return-spring preload).
            p_vap: "psi" = -20.0,
            /// Width of the smooth cavitation floor.
            dp_vap: "psi" = 2.0 (positive),
            /// Width of the smooth piston–plate contact (no contact below net pressure 0: the pistons cannot pull).
            dp_c: "psi" = 2.0 (positive),
            // [linearization]
            /// Passage velocity amplitude at which the ring losses are linearised (Regime::Linearized).
            U_ring: "in/s" = 0.0 (nonneg),
            /// Passage velocity amplitude at which the inlet losses are linearised.
            U_inlet: "in/s" = 0.0 (nonneg),
        }

        for i in 1..=N_p - 1 {
            check d_or[i] <= D_L, "an orifice cannot be wider than its passage (d_or <= D_L)";
        }
        for k in 1..=2 {
            check d_in[k] <= D_L0, "an orifice cannot be wider than its passage (d_in <= D_L0)";
        }
        check Re_lam < Re_turb, "the laminar limit Re_lam lies below the turbulent one Re_turb";
        // Without a linear resistance the flow circulating round the ring has a zero eigenvalue,
        // and the operating point's Jacobian is singular (docs/hydraulics.md §4).
        check C_lam * nu_f / D_L + U_ring + U_inlet > 0,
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
            /// Unsteady-friction state k of the inlet passage (−m_k × the flow of its inertance branch).
            zf_01[k in 1..=N_w]: "in/s", init = 0.0,
            /// Unsteady-friction state of the ring passages: passage (m − 1) / N_w + 1, term (m − 1) % N_w + 1.
            zf[m in 1..=(N_p - 1) * N_w]: "in/s", init = 0.0,
            /// Unsteady-friction state k of the return passage.
            zf_N0[k in 1..=N_w]: "in/s", init = 0.0,
        }

        // ---- geometry (parameter-only)
        /// Angle of piston i (Eq. 5 frame).
        let theta_p[i in 1..=N_p]: "rad" = theta_0 + 2 * pi * (i - 1) / N_p + dtheta_p[i];
        /// Area of one piston (equal pistons: Σ A_pist = A_p, so the steady F_pist = P_net A_p).
        let A_pist: "in^2" = A_p / N_p;
        /// Compliance of cavity i: fluid V/B (A1) plus the massless housing in series (A8's x_ph).
        let C_cav[i in 1..=N_p]: "in^5/lb" = vol_cav[i] / B_e + c_ph * A_pist^2;
        /// Cross-section of a passage between pistons.
        let A_L: "in^2" = pi * D_L^2 / 4;
        /// Cross-section of an inlet passage.
        let A_L0: "in^2" = pi * D_L0^2 / 4;

        // ---- loss coefficients (parameter-only)
        /// Orifice coefficient of passage i → i+1, ρ A_L² / (2 (C_D A_0)²).
        let K_or[i in 1..=N_p - 1]: "psi*s^2/in^2" = rho_f * A_L^2 / (2 * (C_D * pi * d_or[i]^2 / 4)^2);   // A4
        /// Orifice coefficient of inlet passage k.
        let K_in[k in 1..=2]: "psi*s^2/in^2" = rho_f * A_L0^2 / (2 * (C_D * pi * d_in[k]^2 / 4)^2);       // A6, A7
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
        /// Unsteady-friction coefficient between pistons, C_zk · 4 μ L / R² = C_zk · 16 ρ ν L / D² (Zielke).
        let R_u: "psi*s/in" = C_zk * 16 * rho_f * nu_f * L_L / D_L^2;
        /// Unsteady-friction coefficient of an inlet passage.
        let R_u0: "psi*s/in" = C_zk * 16 * rho_f * nu_f * L_L0 / D_L0^2;
        /// Decay rate of unsteady-friction term k between pistons, n_k ν / R².
        let beta_zk[k in 1..=N_w]: "1/s" = 4 * zk_n[k] * nu_f / D_L^2;
        /// Decay rate of unsteady-friction term k in an inlet passage.
        let beta_zk0[k in 1..=N_w]: "1/s" = 4 * zk_n[k] * nu_f / D_L0^2;
        /// Share of the turbulent law at the ring amplitude U_ring (the describing functions below).
        let w_U: "-" = 0.5 + 0.5 * tanh(6 * (U_ring * D_L / nu_f - (Re_lam + Re_turb) / 2) / (Re_turb - Re_lam));
        /// Share of the turbulent law at the inlet amplitude U_inlet.
        let w_U0: "-" = 0.5 + 0.5 * tanh(6 * (U_inlet * D_L0 / nu_f - (Re_lam + Re_turb) / 2) / (Re_turb - Re_lam));
        /// Equivalent linear resistance of the losses of passage i at amplitude U_ring (describing function).
        let R_eq[i in 1..=N_p - 1]: "psi*s/in" = 8 / (3 * pi) * K_or[i] * U_ring
            + w_U * (0.8802151540618396 * K_t * sqrt(U_ring) * sqrt(sqrt(U_ring)) - R_lam);
        /// Equivalent linear resistance of the losses of inlet passage k at amplitude U_inlet.
        let R_eq0[k in 1..=2]: "psi*s/in" = 8 / (3 * pi) * K_in[k] * U_inlet
            + w_U0 * (0.8802151540618396 * K_t0 * sqrt(U_inlet) * sqrt(sqrt(U_inlet)) - R_lam0);
        // 0.8802… = 2 Γ(15/8) / (√π Γ(19/8)): equal dissipation per cycle for sgn(V)|V|^1.75

        // ---- kinematics, range and outputs
        /// Inlet-node pressure p_0 of A6 and A7: the supply pressure (a supply line replaces it by its outlet node's).
        let p_0: "psi" = P_net;
        /// Stroke rate of piston i relative to the housing, (ẋ_p − ẋ_h) − r_p sin θ_i (φ̇_p − φ̇_h).
        let Sdot_rel[i in 1..=N_p]: "in/s" = der(x_p) - der(x_h)
            - r_p * sin(theta_p[i]) * (der(phi_p) - der(phi_h));                               // A8 (Eq. 5 frame)
        /// Axial deflection of the housing at piston i (outboard +; pushed inboard by p_i).
        let x_ph[i in 1..=N_p]: "in" = -c_ph * A_pist * p[i];                              // A8's x_ph, massless
        /// Contact of piston i with the plate: 1 while its net pressure pushes, 0 when it would pull (time histories).
        let c_pist[i in 1..=N_p]: "-" = regime(nonlinear = 0.5 + 0.5 * tanh(p[i] / dp_c), linearized = 1);
        /// Share of cavity i's net inflow that raises its pressure: 0 at the cavitation floor p_vap (time histories).
        let s_cav[i in 1..=N_p]: "-" = regime(nonlinear = 0.5 + 0.5 * tanh((p[i] - p_vap) / dp_vap), linearized = 1);
        /// Flow delivered by the supply.
        let Q_0: "in^3/s" = A_L0 * (V_01 - V_N0);                                           // A5
        /// Hydraulic force of the pistons on the pressure plate (−F_pist on the housing).
        let F_pist: "lb" = sum(i in 1..=N_p, c_pist[i] * p[i] * A_pist);                    // A9
        /// Generalised yaw moment of the pistons on phi_p (virtual work through A8; −M_hyd on phi_h).
        let M_hyd: "lb*in" = -sum(i in 1..=N_p, c_pist[i] * p[i] * A_pist * r_p * sin(theta_p[i])); // A10 (Eq. 5 frame)

        // ---- passage losses: orifice (A4/A6/A7) + line friction (A11–A14): laminar below
        // Re_lam, Blasius above Re_turb, a smooth switch between; Zielke's unsteady laminar term
        /// Reynolds number of the passage piston i → i+1 (A13).
        let Re[i in 1..=N_p - 1]: "-" = abs(V[i]) * D_L / nu_f;
        /// Share of the turbulent law in passage i.
        let w_t[i in 1..=N_p - 1]: "-" = 0.5 + 0.5 * tanh(6 * (Re[i] - (Re_lam + Re_turb) / 2) / (Re_turb - Re_lam));
        /// Share of the turbulent law in the inlet passage.
        let w_t01: "-" = 0.5 + 0.5 * tanh(6 * (abs(V_01) * D_L0 / nu_f - (Re_lam + Re_turb) / 2) / (Re_turb - Re_lam));
        /// Share of the turbulent law in the return passage.
        let w_tN0: "-" = 0.5 + 0.5 * tanh(6 * (abs(V_N0) * D_L0 / nu_f - (Re_lam + Re_turb) / 2) / (Re_turb - Re_lam));
        /// Unsteady laminar friction of passage i (Zielke): R_u Σ_k y_k, y_k = zf + m_k V.
        let dp_u[i in 1..=N_p - 1]: "psi" = R_u * sum(k in 1..=N_w, zf[(i - 1) * N_w + k] + zk_m[k] * V[i]);
        /// Unsteady laminar friction of the inlet passage.
        let dp_u01: "psi" = R_u0 * sum(k in 1..=N_w, zf_01[k] + zk_m[k] * V_01);
        /// Unsteady laminar friction of the return passage.
        let dp_uN0: "psi" = R_u0 * sum(k in 1..=N_w, zf_N0[k] + zk_m[k] * V_N0);
        /// Pressure loss in the passage piston i → i+1.
        let dp_ring[i in 1..=N_p - 1]: "psi" = (1 - w_t[i]) * R_lam * V[i] + dp_u[i]
            + regime(nonlinear = K_or[i] * V[i] * abs(V[i]) + w_t[i] * K_t * sgnpow(V[i], 1.75),
                     linearized = R_eq[i] * V[i]);
        /// Pressure loss in the inlet passage.
        let dp_01: "psi" = (1 - w_t01) * R_lam0 * V_01 + dp_u01
            + regime(nonlinear = K_in[1] * V_01 * abs(V_01) + w_t01 * K_t0 * sgnpow(V_01, 1.75),
                     linearized = R_eq0[1] * V_01);
        /// Pressure loss in the return passage.
        let dp_N0: "psi" = (1 - w_tN0) * R_lam0 * V_N0 + dp_uN0
            + regime(nonlinear = K_in[2] * V_N0 * abs(V_N0) + w_tN0 * K_t0 * sgnpow(V_N0, 1.75),
                     linearized = R_eq0[2] * V_N0);

        // A1–A3: C_cav ṗ_i = Q_in,i − Q_out,i − A_pist Ṡ'_i   (i = 1 … N_p; the ring closes
        // through the inlet, V_67 ≡ V_60; the housing term of A8 is inside C_cav)
        eq p[i in 1..=N_p] {
            rate s_cav[i] * (A_L0 * V_01 - A_L * V[i] - c_pist[i] * A_pist * Sdot_rel[i]) / C_cav[i] if i == 1;
            rate s_cav[i] * (A_L * V[i - 1] - A_L * V[i] - c_pist[i] * A_pist * Sdot_rel[i]) / C_cav[i] if i > 1 && i < N_p;
            rate s_cav[i] * (A_L * V[i - 1] - A_L0 * V_N0 - c_pist[i] * A_pist * Sdot_rel[i]) / C_cav[i] if i == N_p;
        }
        // A4: p_i − p_{i+1} = K_or V|V| + ρ L V̇ (+ A11–A14), solved for V̇
        eq V[i in 1..=N_p - 1] {
            rate (p[i] - p[i + 1] - dp_ring[i]) / (rho_f * L_L);
        }
        // A6: p_0 − p_1 = K_in V_01|V_01| + ρ L_01 V̇_01 (+ A11–A14)
        eq V_01 {
            rate (p_0 - p[1] - dp_01) / (rho_f * L_L0);
        }
        // A7: p_6 − p_0 = K_in V_60|V_60| + ρ L_60 V̇_60 (+ A11–A14)
        eq V_N0 {
            rate (p[N_p] - p_0 - dp_N0) / (rho_f * L_L0);
        }
        // Zielke's convolution as N_w first-order states per passage: ż_k = −β_k (z_k + m_k V)
        eq zf[m in 1..=(N_p - 1) * N_w] {
            rate -beta_zk[(m - 1) % N_w + 1] * (zf[m] + zk_m[(m - 1) % N_w + 1] * V[(m - 1) / N_w + 1]);
        }
        eq zf_01[k in 1..=N_w] {
            rate -beta_zk0[k] * (zf_01[k] + zk_m[k] * V_01);
        }
        eq zf_N0[k in 1..=N_w] {
            rate -beta_zk0[k] * (zf_N0[k] + zk_m[k] * V_N0);
        }

        // A9, A10 on the plate and their reactions on the housing (equal and opposite: the
        // pistons push the plate outboard and the housing inboard, at the same points)
        eq x_p { force F_pist; }
        eq phi_p { force M_hyd; }
        eq x_h { force -F_pist; }
        eq phi_h { force -M_hyd; }
    }
}
