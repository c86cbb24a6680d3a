//! The single-wheel primary-squeal model of Liu, Gordon & Özbek (1998), Eqs. 20–28 with 11–19,
//! in the squeal DSL. Corrections from docs/errata.md are applied where noted.
//!
//! DOF order of Eq. 30: x_s, φ_s, θ_s, x_r, φ_r, y_axle, φ_axle, Ω_w, y_lug.

squeal_model_dsl::model! {
    /// Single-wheel primary-squeal model (Liu, Gordon & Özbek 1998, Eqs. 20–28).
    pub model SingleWheel {
        name = "single_wheel";
        defaults = "params/single_wheel.toml";
        // the text is also the wheel-and-brake component of `wheel_pair`
        export single_wheel_component;

        params {
            // [geometry]
            /// Friction-surface outer radius.
            R_o: "in" = 9.5 (positive),
            /// Friction-surface inner radius.
            R_i: "in" = 5.5 (positive),
            /// Axle centreline to brake-rod axis (torque-arm length).
            R_e: "in" = 12.0 (positive),
            /// Brake-rod lateral offset (> 0 when the rod attachment is inboard of the stack centre).
            d_e: "in" = 8.0,
            /// Piston-housing bushing radius.
            R_b: "in" = 4.0 (nonneg),
            /// Tire rolling radius.
            R_r: "in" = 23.0 (positive),
            /// Wheel radius at the rotor drive keys.
            R_w: "in" = 10.5 (positive),
            // [contact]  Fn_hat = K0 + K1 x + K2 x^2 + K3 x^3  (Eq. 3, m = 3)
            /// Contact stress at zero relative displacement.
            K0: "psi" = 1.0,
            /// Linear contact-stress coefficient.
            K1: "psi/in" = 900.0,
            /// Quadratic contact-stress coefficient.
            K2: "psi/in^2" = 1200.0,
            /// Cubic contact-stress coefficient.
            K3: "psi/in^3" = 9.0e5,
            /// Contact law of the heat stack: 0 = full (the paper's: the stress polynomial over
            /// the whole annulus, Eqs. 11–13, tension where the rim would separate), 1 = partial
            /// (compression only: the stress acts where the faces are pressed together, over the
            /// part of the annulus still in contact; docs/contact.md). `--set contact_mode=full`
            /// or `contact_mode=partial` also work.
            contact_mode: "-" = 0.0,
            /// Brake-material friction coefficient (constant during squeal).
            mu_brk: "-" = 0.4 (nonneg),
            /// Net brake hydraulic pressure.
            P_net: "psi" = 300.0 (nonneg),
            /// Net piston area.
            A_p: "in^2" = 20.0 (positive),
            // [stator]
            /// Stator + pressure-plate mass.
            m_s: "lb*s^2/in" = 0.20 (positive),
            /// Stator lateral damping.
            C_xs: "lb*s/in" = 8.0 (nonneg),
            /// Stator yaw (diametral) inertia.
            I_phi_s: "lb*in*s^2" = 8.5 (positive),
            /// Stator yaw damping.
            C_phi_s: "lb*in*s/rad" = 320.0 (nonneg),
            /// Stator yaw stiffness (torque-tube splines).
            K_phi_s: "lb*in/rad" = 2.0e6 (nonneg),
            /// Polar inertia of the non-rotating brake parts about the axle.
            I_theta: "lb*in*s^2" = 15.5 (positive),
            /// Piston-housing torsional damping.
            C_theta: "lb*in*s/rad" = 850.0 (nonneg),
            /// Stator/spline Coulomb friction coefficient.
            mu_s: "-" = 0.10 (nonneg),
            /// Piston-housing bushing Coulomb friction coefficient.
            mu_ph: "-" = 0.05 (nonneg),
            // [rotor]
            /// Rotor mass.
            m_r: "lb*s^2/in" = 0.30 (positive),
            /// Rotor lateral damping.
            C_xr: "lb*s/in" = 70.0 (nonneg),
            /// Rotor lateral stiffness (backing plate).
            K_rr: "lb/in" = 1.0e7 (nonneg),
            /// Rotor yaw (diametral) inertia.
            I_phi_r: "lb*in*s^2" = 10.0 (positive),
            /// Rotor yaw damping.
            C_phi_r: "lb*in*s/rad" = 330.0 (nonneg),
            /// Rotor yaw stiffness to ground (backing plate).
            K_phi_r: "lb*in/rad" = 1.0e6 (nonneg),
            /// Wheel-key yaw stiffness, rotor yaw to axle bending rotation.
            K_wk: "lb*in/rad" = 1.0e6 (nonneg),
            /// Wheel-key yaw damping.
            C_wk: "lb*in*s/rad" = 50.0 (nonneg),
            /// Rotor/wheel-key Coulomb friction coefficient.
            mu_r: "-" = 0.10 (nonneg),
            // [rod]
            /// Brake-rod axial stiffness.
            K_rod: "lb/in" = 2.0e5 (positive),
            // [axle]
            /// Axle-end fore-aft mass.
            m_axle: "lb*s^2/in" = 2.0 (positive),
            /// Axle fore-aft damping.
            C_y_axle: "lb*s/in" = 115.0 (nonneg),
            /// Axle bending y–y stiffness.
            K11: "lb/in" = 4.115e6 (positive),
            /// Axle bending y–φ stiffness (K21 = K12).
            K12: "lb/rad" = -3.704e7,
            /// Axle bending φ–φ stiffness.
            K22: "lb*in/rad" = 4.444e8 (positive),
            /// Yaw inertia of wheel + tire about the wheel centre.
            I_axle: "lb*in*s^2" = 170.0 (positive),
            /// Axle bending-rotation damping.
            C_phi_ax: "lb*in*s/rad" = 11000.0 (nonneg),
            // [lug]
            /// Centre-lug effective mass.
            m_lug: "lb*s^2/in" = 0.45 (positive),
            /// Centre-lug fore-aft damping.
            C_lug: "lb*s/in" = 60.0 (nonneg),
            /// Centre-lug fore-aft stiffness.
            K_lug: "lb/in" = 5.0e6 (positive),
            // [wheel]
            /// Spin inertia of wheel + tire + rotors.
            I_w: "lb*in*s^2" = 300.0 (positive),
            /// Aircraft weight per wheel.
            W: "lb" = 45000.0 (positive),
            /// Ground speed (constant).
            v: "in/s" = 1000.0 (positive),
            // [tire]  mu_grd(S) = D sin(C atan(B S - E (B S - atan(B S))))
            /// Tire friction stiffness factor B.
            tire_B: "-" = 10.0 (positive),
            /// Tire friction shape factor C.
            tire_C: "-" = 1.65 (positive),
            /// Peak tire-runway friction coefficient D.
            tire_D: "-" = 0.75 (positive),
            /// Tire friction curvature factor E.
            tire_E: "-" = 0.0,
            // [regularization]
            /// Width of tanh(v/v_eps) replacing sgn of translational rates (time integration).
            v_eps: "in/s" = 0.01 (positive),
            /// Width of tanh(w/w_eps) replacing sgn of rotational rates (time integration).
            w_eps: "rad/s" = 0.001 (positive),
            // [linearization]
            /// Equivalent viscous damper of mu_s |F_rod| sgn(x_s') (linearization only).
            C_eq_xs: "lb*s/in" = 0.0 (nonneg),
            /// Equivalent viscous damper of mu_ph |F_rod| R_b sgn(theta_s') (linearization only).
            C_eq_theta: "lb*in*s/rad" = 0.0 (nonneg),
            /// Equivalent viscous damper of mu_r |T|/R_w sgn(x_r') (linearization only).
            C_eq_xr: "lb*s/in" = 0.0 (nonneg),
        }

        check R_i < R_o, "the friction annulus needs R_i < R_o";

        // What the analyses use of this model by default.
        analysis {
            map = (P_net, 100, 3000, 59), (mu_brk, 0.1, 0.7, 49);  // Fig. 4: P_net x mu_brk
            sweep = (P_net, 100, 3000, 59);
            signal = F_rod;                                         // the rod load of Fig. 2
            columns = F_rod, F_n, T, M_b, F_drag, S, contact_fraction;
            // Eq. 27 at rest: no operating point when the brake torque exceeds what the tire
            // can react (T = F_drag R_r has no root on the rising branch of mu_grd)
            hint T > F_drag * R_r, "the brake torque exceeds the largest drag torque the tire can react: the wheel skids";
            // Eq. 15 with P_net <= 0: nothing presses the discs together, and the contact law
            // (Eq. 3) has no compressed equilibrium to balance
            hint F_hyd <= 0, "no brake pressure (F_hyd = P_net A_p <= 0): nothing presses the discs together, so the brake has no operating point";
        }

        dofs {
            /// Stator lateral displacement (outboard +).
            x_s: translation,
            /// Stator yaw rotation.
            phi_s: rotation,
            /// Piston-housing torsional rotation.
            theta_s: rotation,
            /// Rotor lateral displacement.
            x_r: translation,
            /// Rotor yaw rotation.
            phi_r: rotation,
            /// Axle fore-aft bending deflection (aft +).
            y_axle: translation,
            /// Axle bending rotation dy/dz.
            phi_axle: rotation,
            /// Centre-lug fore-aft deflection.
            y_lug: translation,
        }

        states {
            /// Wheel rotation speed (free rolling, S = 0, as the starting guess).
            omega_w: "rad/s", init = v / R_r,
        }

        /// Net hydraulic force on the stator.
        let F_hyd: "lb" = P_net * A_p;                                         // Eq. 15
        /// Brake-rod axial load.
        let F_rod: "lb" = K_rod * (R_e * theta_s - d_e * phi_s + y_axle - y_lug); // Eq. 16 (ERRATA, = Eq. B7)
        /// Tire slip ratio.
        let S: "-" = ((v - der(y_axle)) - omega_w * R_r) / (v - der(y_axle));  // Eq. 17
        /// Tire-ground friction coefficient (magic formula, odd in S).
        let mu_grd: "-" = tire_D * sin(tire_C * atan(tire_B * S - tire_E * (tire_B * S - atan(tire_B * S)))); // Eq. 19
        /// Tire-ground drag load.
        let F_drag: "lb" = W * mu_grd;                                          // Eq. 18

        /// Rotor–stator contact of the heat stack.
        contact heat_stack {                                                    // Eqs. 3–14
            stator = (x_s, phi_s);
            rotor = (x_r, phi_r);
            annulus = R_i..R_o;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3;                         // Eq. 3, m = 3
            friction = mu_brk;                                                  // Eq. 4
            sliding = omega_w - der(theta_s), eps = w_eps;                      // sgn(Ω_w − θ̇_s), Eq. 9
            normal = F_n;                                                       // Eq. 7  -> Eq. 11
            moment = M_b;                                                       // Eq. 10 -> Eq. 12
            torque = T;                                                         // Eq. 9  -> Eq. 13
            mode = contact_mode;                                                // full / compression-only
            fraction = contact_fraction;                                        // share of the annulus with x > 0
        }

        // Eq. 20: m_s x_s'' + C_xs x_s' + mu_s |F_rod| sgn(x_s') = F_hyd - F_n
        eq x_s {
            mass m_s;
            damper C_xs;
            coulomb mu_s * abs(F_rod), eps = v_eps, equiv = C_eq_xs;
            force F_hyd - F_n;
        }
        // Eq. 21: I_phis phi_s'' + C_phis phi_s' + K_phis phi_s - F_rod d_e = M_b
        eq phi_s {
            mass I_phi_s;
            damper C_phi_s;
            spring K_phi_s;
            force F_rod * d_e + M_b;
        }
        // Eq. 22: I_theta theta_s'' + C_theta theta_s' + F_rod R_e + mu_ph |F_rod| R_b sgn(theta_s') = T
        eq theta_s {
            mass I_theta;
            damper C_theta;
            coulomb mu_ph * abs(F_rod) * R_b, eps = w_eps, equiv = C_eq_theta;
            force T - F_rod * R_e;
        }
        // Eq. 23: m_r x_r'' + C_xr x_r' + mu_r (|T|/R_w) sgn(x_r') + K_rr x_r = F_n
        eq x_r {
            mass m_r;
            damper C_xr;
            spring K_rr;
            coulomb mu_r * abs(T) / R_w, eps = v_eps, equiv = C_eq_xr;
            force F_n;
        }
        // Eq. 24: I_phir phi_r'' + (C_phir + C_wk) phi_r' - C_wk phi_axle' + K_phir phi_r
        //         + K_wk (phi_r - phi_axle) = -M_b
        eq phi_r {
            mass I_phi_r;
            damper C_phi_r;
            spring K_phi_r;
            damper C_wk to phi_axle;
            spring K_wk to phi_axle;
            force -M_b;
        }
        // Eq. 25: m_axle y_axle'' + C_yaxle y_axle' + K11 y_axle + K12 phi_axle = F_drag - F_rod
        eq y_axle {
            mass m_axle;
            damper C_y_axle;
            force F_drag - F_rod;
        }
        // Eq. 26: I_axle phi_axle'' + (C_phiax + C_wk) phi_axle' - C_wk phi_r' + K21 y_axle
        //         + K22 phi_axle - K_wk (phi_r - phi_axle) = 0     (the C_wk, K_wk terms come from eq phi_r)
        eq phi_axle {
            mass I_axle;
            damper C_phi_ax;
        }
        // Eqs. 25–26: the axle's coupled bending stiffness block [K11 K12; K21 K22], K21 = K12
        stiffness (y_axle, phi_axle) = [K11, K12; K12, K22];
        // Eq. 27: I_w Omega_w' = -T + F_drag R_r
        eq omega_w {
            rate (-T + F_drag * R_r) / I_w;
        }
        // Eq. 28: m_lug y_lug'' + C_lug y_lug' + K_lug y_lug - F_rod = 0
        eq y_lug {
            mass m_lug;
            damper C_lug;
            spring K_lug;
            force F_rod;
        }
    }
}
