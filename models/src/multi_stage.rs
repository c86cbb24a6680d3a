//! The enhanced structural model of Liu, Gordon & Özbek (1998), Appendix B (Eqs. B1–B16 with
//! Eqs. 3–28): a multi-stage heat stack (pressure plate, N_rot rotors, N_rot − 1 stators, backing
//! plate) on a flexible torque tube (5 beam nodes) and a flexible axle (3 beam nodes).
//! Derivation, every modelling choice and the paper misprints it corrects: docs/multi_stage.md.
//!
//! State order: x[1..N_el], phi[1..N_el], theta_s, y_tt[1..5], s_tt[1..5], y_ax[1..3], s_ax[1..3],
//! y_lug, x_h (4 N_rot + 21 second-order DOFs: 41 for N_rot = 5), then omega_w.
//! Element numbering (Appendix B): i = 1 pressure plate, even i rotors, odd i = 3 … N_el − 2
//! stators, i = N_el backing plate; friction face j lies between elements j and j + 1.

squeal_model_dsl::model! {
    /// Multi-stage brake on a flexible torque tube and axle (Liu, Gordon & Özbek 1998, App. B).
    pub model MultiStage {
        name = "multi_stage";
        defaults = "params/multi_stage.toml";
        export multi_stage_component;

        /// Number of rotors; the only stack-size constant (the same text compiles for any N_rot ≥ 1).
        const N_rot = 5 (>= 1);
        /// Heat-stack elements: pressure plate, rotors, stators, backing plate (Appendix B: 11).
        const N_el = 2 * N_rot + 1;
        /// Rotor–stator friction faces (Appendix B: 10).
        const N_f = 2 * N_rot;

        params {
            // [geometry]
            /// Friction-surface outer radius.
            R_o: "in" = 9.5 (positive),
            /// Friction-surface inner radius.
            R_i: "in" = 5.5 (positive),
            /// Axle centreline to brake-rod axis (torque-arm length).
            R_e: "in" = 12.0 (positive),
            /// Piston-housing bushing radius.
            R_b: "in" = 4.0 (nonneg),
            /// Tire rolling radius.
            R_r: "in" = 23.0 (positive),
            /// Rotor drive-key radius (rotor key load = rotor torque / R_w).
            R_w: "in" = 10.5 (positive),
            /// Stator spline pitch radius (spline load = element torque / R_sp).
            R_sp: "in" = 5.3 (positive),
            // [contact]  per face: Fn_hat = K0 + K1 x + K2 x^2 + K3 x^3  (Eq. 3, m = 3)
            /// Contact stress at zero compression of face j.
            K0[j in 1..=N_f]: "psi" = 1.0,
            /// Linear contact-stress coefficient of face j.
            K1[j in 1..=N_f]: "psi/in" = 9000.0,
            /// Quadratic contact-stress coefficient of face j.
            K2[j in 1..=N_f]: "psi/in^2" = 1.2e5,
            /// Cubic contact-stress coefficient of face j.
            K3[j in 1..=N_f]: "psi/in^3" = 9.0e8,
            /// Brake-material friction coefficient (constant during squeal).
            mu_brk: "-" = 0.4 (nonneg),
            /// Per-face multiplier of mu_brk.
            mu_scale[j in 1..=N_f]: "-" = 1.0 (nonneg),
            /// Net brake hydraulic pressure.
            P_net: "psi" = 300.0 (nonneg),
            /// Net piston area.
            A_p: "in^2" = 20.0 (positive),
            // [stack]
            /// Pressure-plate mass.
            m_pp: "lb*s^2/in" = 0.02958 (positive),
            /// Pressure-plate yaw (diametral) inertia.
            I_pp: "lb*in*s^2" = 0.877 (positive),
            /// Mass of each stator.
            m_sta: "lb*s^2/in" = 0.03944 (positive),
            /// Yaw inertia of each stator.
            I_sta: "lb*in*s^2" = 1.172 (positive),
            /// Mass of each rotor.
            m_rot: "lb*s^2/in" = 0.05924 (positive),
            /// Yaw inertia of each rotor.
            I_rot: "lb*in*s^2" = 2.090 (positive),
            /// Backing-plate mass.
            m_bp: "lb*s^2/in" = 0.03288 (positive),
            /// Backing-plate yaw inertia.
            I_bp: "lb*in*s^2" = 0.9755 (positive),
            /// Axial damping of the pressure plate and of each stator.
            C_xs: "lb*s/in" = 1.6 (nonneg),
            /// Axial damping of each rotor.
            C_xr: "lb*s/in" = 14.0 (nonneg),
            /// Backing-plate axial damping.
            C_xb: "lb*s/in" = 28.0 (nonneg),
            /// Axial stiffness of the torque tube and flange between the backing plate and the piston housing.
            K_bx: "lb/in" = 1.0e7 (positive),
            /// Axial mass of the piston housing (with the torque tube's share), DOF x_h.
            m_hx: "lb*s^2/in" = 0.18 (positive),
            /// Axial support stiffness of the piston housing on the axle.
            K_hx: "lb/in" = 2.0e7 (positive),
            /// Axial damping of the piston housing on the axle.
            C_hx: "lb*s/in" = 0.0 (nonneg),
            /// Pressure-plate thickness (element positions, docs/multi_stage.md §3 "Mass properties").
            t_pp: "in" = 0.9 (positive),
            /// Stator thickness.
            t_sta: "in" = 1.2 (positive),
            /// Rotor thickness.
            t_rot: "in" = 1.4 (positive),
            /// Backing-plate thickness.
            t_bp: "in" = 1.0 (positive),
            /// Spline yaw stiffness of the pressure plate and of each stator (B16).
            K_sp: "lb*in/rad" = 4.0e5 (nonneg),
            /// Spline yaw damping per element.
            C_sp: "lb*in*s/rad" = 64.0 (nonneg),
            /// Wheel-key yaw stiffness of each rotor (B15).
            K_bk: "lb*in/rad" = 2.0e5 (nonneg),
            /// Wheel-key yaw damping per rotor.
            C_bk: "lb*in*s/rad" = 76.0 (nonneg),
            /// Backing-plate yaw stiffness on the torque tube (B14).
            K_bp: "lb*in/rad" = 1.0e7 (nonneg),
            /// Backing-plate yaw damping to the tube.
            C_bt: "lb*in*s/rad" = 50.0 (nonneg),
            /// Stator/spline Coulomb friction coefficient.
            mu_s: "-" = 0.10 (nonneg),
            /// Rotor/wheel-key Coulomb friction coefficient.
            mu_r: "-" = 0.10 (nonneg),
            // [torsion]
            /// Polar inertia of the non-rotating brake about the axle.
            I_theta: "lb*in*s^2" = 21.2 (positive),
            /// Piston-housing torsional damping.
            C_theta: "lb*in*s/rad" = 850.0 (nonneg),
            /// Piston-housing bushing Coulomb friction coefficient.
            mu_ph: "-" = 0.05 (nonneg),
            // [rod]
            /// Brake-rod axial stiffness.
            K_rod: "lb/in" = 2.0e5 (positive),
            /// Rod-end pin yaw stiffness on tube node 1 (0: pinned ends, Eq. B8).
            K_pin: "lb*in/rad" = 0.0 (nonneg),
            /// Rod-end pin yaw damping.
            C_pin: "lb*in*s/rad" = 0.0 (nonneg),
            // [tube]
            /// Torque-tube bending stiffness.
            EI_tt: "lb*in^2" = 2.7e9 (positive),
            /// Torque-tube element length between nodes k and k + 1.
            L_tt[k in 1..=4]: "in" = [3.0, 2.5, 2.5, 7.4] (positive),
            /// Torque-tube mass per length.
            rhoA_tt: "lb*s^2/in^2" = 5.0e-3 (nonneg),
            /// Stiffness-proportional damping of the torque-tube elements.
            beta_tt: "s" = 5.0e-6 (nonneg),
            /// Fore-aft mass carried by tube node k besides the stack's (housing at node 1, sleeves, collar, flange).
            m_tt[k in 1..=5]: "lb*s^2/in" = [0.10, 0.01, 0.01, 0.01, 0.01] (positive),
            /// Yaw inertia carried by tube node k besides the stack's (node 1: the piston housing).
            I_tt[k in 1..=5]: "lb*in*s^2" = [3.0, 0.05, 0.05, 0.05, 0.05] (positive),
            // [axle]
            /// Axle bending stiffness.
            EI_ax: "lb*in^2" = 2.0e9 (positive),
            /// Axle element length (root–1, 1–2, 2–3).
            L_ax[k in 1..=3]: "in" = [11.0, 2.5, 4.5] (positive),
            /// Axle mass per length.
            rhoA_ax: "lb*s^2/in^2" = 1.08e-2 (nonneg),
            /// Stiffness-proportional damping of the axle elements.
            beta_ax: "s" = 5.0e-6 (nonneg),
            /// Fore-aft mass carried by axle node k (node 3: wheel, tire, rotors).
            m_ax[k in 1..=3]: "lb*s^2/in" = [0.01, 0.01, 1.5] (positive),
            /// Yaw inertia carried by axle node k (node 3: wheel + tire).
            I_ax[k in 1..=3]: "lb*in*s^2" = [0.05, 0.05, 170.0] (positive),
            /// Fore-aft damping at the wheel centre.
            C_y_axle: "lb*s/in" = 115.0 (nonneg),
            /// Bending-rotation damping at the wheel centre.
            C_phi_ax: "lb*in*s/rad" = 11000.0 (nonneg),
            // [bushings]
            /// Piston-housing bushing fore-aft stiffness (B10).
            K_FPH: "lb/in" = 3.0e6 (nonneg),
            /// Piston-housing bushing yaw stiffness (B11).
            K_MPH: "lb*in/rad" = 5.0e5 (nonneg),
            /// Torque-tube pedestal bushing fore-aft stiffness (B12).
            K_FTP: "lb/in" = 3.0e6 (nonneg),
            /// Pedestal bushing yaw stiffness (B13).
            K_MTP: "lb*in/rad" = 5.0e5 (nonneg),
            /// Stiffness-proportional bushing damping (C = beta_b K).
            beta_b: "s" = 5.0e-6 (nonneg),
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
            /// Width of tanh(v/v_eps) replacing sgn of axial rates (time integration).
            v_eps: "in/s" = 0.01 (positive),
            /// Width of tanh(w/w_eps) replacing sgn of rotational rates (time integration).
            w_eps: "rad/s" = 0.001 (positive),
            // [linearization]
            /// Equivalent viscous damper, per spline element, of its spline Coulomb term.
            C_eq_xs: "lb*s/in" = 0.0 (nonneg),
            /// Equivalent viscous damper, per rotor, of its key Coulomb term.
            C_eq_xr: "lb*s/in" = 0.0 (nonneg),
            /// Equivalent viscous damper of mu_ph |F_rod| R_b sgn(theta_s').
            C_eq_theta: "lb*in*s/rad" = 0.0 (nonneg),
        }

        check R_i < R_o, "the friction annulus needs R_i < R_o";
        check R_sp <= R_i, "the stator splines (R_sp) lie inside the friction annulus (R_i)";
        check abs(z_bp_4 - L_tt[4]) <= t_bp / 2,
            "torque-tube node 5 lies in the backing plate: |z_bp_4 - L_tt[4]| <= t_bp / 2 (z_bp_4: the backing plate's centre from node 4, set by the element thicknesses)";

        dofs {
            /// Heat-stack element axial displacement (outboard +; 1 pressure plate, even rotors, odd stators, N_el backing plate).
            x[i in 1..=N_el]: translation,
            /// Heat-stack element yaw (Eq. 5: a point at r sin(theta) moves axially by -r sin(theta) phi).
            phi[i in 1..=N_el]: rotation,
            /// Piston-housing torsional rotation of the whole non-rotating brake about the axle.
            theta_s: rotation,
            /// Torque-tube fore-aft deflection at node k (1 rod, 2 PH bushing, 3 pedestal bushing, 4 stack c.g., 5 backing plate).
            y_tt[k in 1..=5]: translation,
            /// Torque-tube yaw rotation dy/dz at node k.
            s_tt[k in 1..=5]: rotation,
            /// Axle fore-aft deflection at node k (1 PH bushing, 2 pedestal bushing, 3 wheel centreline).
            y_ax[k in 1..=3]: translation,
            /// Axle bending rotation dy/dz at node k.
            s_ax[k in 1..=3]: rotation,
            /// Centre-lug fore-aft deflection.
            y_lug: translation,
            /// Piston-housing axial displacement (outboard +): the body the pistons and, through the torque tube, the backing plate react against.
            x_h: translation,
        }

        states {
            /// Wheel rotation speed (free rolling, S = 0, as the starting guess).
            omega_w: "rad/s", init = v / R_r,
        }

        /// Net hydraulic force on the pressure plate (its reaction acts on the piston housing, x_h).
        let F_hyd: "lb" = P_net * A_p;                                            // Eq. 15

        // ---- mass properties of the non-rotating stack (docs/multi_stage.md §3, "Mass
        // properties"): the pressure plate and the N_rot − 1 stators move fore-aft with the
        // splines of tube node 4, which sits at their centre of mass; the backing plate with
        // node 5. Positions from the inboard face of the pressure plate; stator k (element
        // 2k + 1) is centred at t_pp − t_sta/2 + k (t_rot + t_sta).
        /// Fore-aft mass of the pressure plate and the stators (carried by tube node 4).
        let m_spl: "lb*s^2/in" = m_pp + (N_rot - 1) * m_sta;
        /// Centre of mass of the pressure plate and the stators, from the plate's inboard face.
        let c_spl: "in" = (m_pp * t_pp / 2 + m_sta * ((N_rot - 1) * (t_pp - t_sta / 2)
            + (t_rot + t_sta) * (N_rot - 1) * N_rot / 2)) / m_spl;
        /// Their yaw inertia about their centre of mass from the fore-aft motion of their masses (parallel axis, Σ m (z − z_4)²).
        let J_spl: "lb*in*s^2" = m_pp * (t_pp / 2)^2 + m_sta * ((N_rot - 1) * (t_pp - t_sta / 2)^2
            + 2 * (t_pp - t_sta / 2) * (t_rot + t_sta) * (N_rot - 1) * N_rot / 2
            + (t_rot + t_sta)^2 * (N_rot - 1) * N_rot * (2 * N_rot - 1) / 6) - m_spl * c_spl^2;
        /// Centre of the backing plate from tube node 4.
        let z_bp_4: "in" = t_pp + N_rot * t_rot + (N_rot - 1) * t_sta + t_bp / 2 - c_spl;
        /// The backing plate's yaw inertia about tube node 5 from the fore-aft motion of its mass.
        let J_bp: "lb*in*s^2" = m_bp * (z_bp_4 - L_tt[4])^2;
        /// Polar inertia about the axle of the non-rotating discs (pressure plate, stators, backing plate; annuli R_sp..R_o).
        let I_theta_stack: "lb*in*s^2" = (m_spl + m_bp) * (R_o^2 + R_sp^2) / 2;
        /// Brake-rod axial load (brake end at tube node 1; docs/multi_stage.md, "B7").
        let F_rod: "lb" = K_rod * (R_e * theta_s + y_tt[1] - y_lug);             // Eq. B7 (as used)
        /// Tire slip ratio (axle velocity of the wheel-centre node).
        let S: "-" = ((v - der(y_ax[3])) - omega_w * R_r) / (v - der(y_ax[3]));  // Eq. 17, y_axle = y_3axle
        /// Tire-ground friction coefficient (magic formula, odd in S).
        let mu_grd: "-" = tire_D * sin(tire_C * atan(tire_B * S - tire_E * (tire_B * S - atan(tire_B * S)))); // Eq. 19
        /// Tire-ground drag load.
        let F_drag: "lb" = W * mu_grd;                                             // Eq. 18

        /// Friction face j between elements j (inboard) and j + 1 (outboard).
        contact face[j in 1..=N_f] {                                              // Eqs. 3–14 per face
            faces = (x[j], phi[j]), (x[j + 1], phi[j + 1]);                       // a = x_j − x_{j+1}, b = φ_j − φ_{j+1} (Eqs. 5–6)
            annulus = R_i..R_o;
            stress = K0[j] + K1[j] * x + K2[j] * x^2 + K3[j] * x^3;              // Eq. 3, m = 3
            friction = mu_brk * mu_scale[j];                                      // Eq. 4
            sliding = omega_w - der(theta_s), eps = w_eps;                        // sgn(Ω_w − θ̇_s), Eq. 9
            normal = F_n;                                                         // Eq. 7  -> Eq. 11
            moment = M_b;                                                         // Eq. 10 -> Eq. 12
            torque = T;                                                           // Eq. 9  -> Eq. 13
        }

        /// Brake torque: the sum of the face torques.
        let T: "lb*in" = sum(j in 1..=N_f, face[j].T);                            // Eq. 9 over the stack
        /// Torque carried by element i through its two faces (spline or key load x radius).
        let T_el[i in 2..=N_el - 1]: "lb*in" = face[i - 1].T + face[i].T;

        // Axial equations, per element: Eq. 20 (pressure plate, stators between two faces),
        // Eq. 23 (rotors between two faces; the single-wheel K_rr support moves to the backing
        // plate), backing plate on the torque-tube flange (K_bx). Face j pushes element j by
        // −F_n and element j + 1 by +F_n.
        eq x[i in 1..=N_el] {
            mass m_pp if i == 1;
            mass m_sta if i % 2 == 1 && i > 1 && i < N_el;
            mass m_rot if i % 2 == 0;
            mass m_bp if i == N_el;
            damper C_xs if i % 2 == 1 && i < N_el;
            damper C_xr if i % 2 == 0;
            damper C_xb if i == N_el;
            spring K_bx to x_h if i == N_el;                                       // the tube's axial path to the housing
            coulomb mu_s * abs(face[1].T) / R_sp, eps = v_eps, equiv = C_eq_xs if i == 1;          // Eq. 20, spline load
            coulomb mu_s * abs(T_el[i]) / R_sp, eps = v_eps, equiv = C_eq_xs if i % 2 == 1 && i > 1 && i < N_el;
            coulomb mu_r * abs(T_el[i]) / R_w, eps = v_eps, equiv = C_eq_xr if i % 2 == 0;          // Eq. 23, key load
            force F_hyd if i == 1;                                                  // Eq. 20
            force face[i - 1].F_n if i > 1;
            force -face[i].F_n if i < N_el;
        }
        // Yaw equations, per element: Eq. 21 with B16 (pressure plate and stators on the splines
        // of tube node 4), Eq. 24 with B15 (rotors on the wheel keys, axle node 3), B14 (backing
        // plate on tube node 5). Face j turns element j by +M_b and element j + 1 by −M_b.
        // The single-wheel rod moment F_rod d_e (Eq. 21) acts on the tube here (node 1).
        eq phi[i in 1..=N_el] {
            mass I_pp if i == 1;
            mass I_sta if i % 2 == 1 && i > 1 && i < N_el;
            mass I_rot if i % 2 == 0;
            mass I_bp if i == N_el;
            spring K_sp to s_tt[4] if i % 2 == 1 && i < N_el;                       // Eq. B16 (M_sp)
            damper C_sp to s_tt[4] if i % 2 == 1 && i < N_el;
            spring K_bk to s_ax[3] if i % 2 == 0;                                   // Eq. B15 (M_bk)
            damper C_bk to s_ax[3] if i % 2 == 0;
            spring K_bp to s_tt[5] if i == N_el;                                    // Eq. B14 (M_bt)
            damper C_bt to s_tt[5] if i == N_el;
            force -face[i - 1].M_b if i > 1;                                        // Eq. 12
            force face[i].M_b if i < N_el;
        }
        // Eq. 22: I_theta theta_s'' + C_theta theta_s' + F_rod R_e + mu_ph |F_rod| R_b sgn(theta_s') = T
        eq theta_s {
            mass I_theta;
            damper C_theta;
            coulomb mu_ph * abs(F_rod) * R_b, eps = w_eps, equiv = C_eq_theta;
            force T - F_rod * R_e;
        }

        // Torque tube, Eqs. B1–B3: four Euler–Bernoulli elements 1–2–3–4–5 with their consistent
        // mass and stiffness-proportional damping ([M_TT], [C_TT], [K_TT]), plus what the nodes carry.
        for k in 1..=4 {
            beam (y_tt[k], s_tt[k]) -- (y_tt[k + 1], s_tt[k + 1]) EI = EI_tt, L = L_tt[k], mass = rhoA_tt, damping = beta_tt; // Eq. B1
        }
        eq y_tt[k in 1..=5] {
            mass m_tt[k] if k < 4;
            mass m_tt[k] + m_spl if k == 4;                                         // pressure plate + stators on the splines
            mass m_tt[k] + m_bp if k == 5;                                          // backing plate on the flange
            force -F_rod if k == 1;                                                 // Eq. B3 (−F_rod)
            spring K_FPH to y_ax[1] if k == 2;                                      // Eq. B10 (F_PH)
            damper beta_b * K_FPH to y_ax[1] if k == 2;
            spring K_FTP to y_ax[2] if k == 3;                                      // Eq. B12 (F_TP)
            damper beta_b * K_FTP to y_ax[2] if k == 3;
        }
        eq s_tt[k in 1..=5] {
            mass I_tt[k] if k < 4;
            mass I_tt[k] + J_spl if k == 4;                                         // their parallel-axis yaw inertia
            mass I_tt[k] + J_bp if k == 5;
            spring K_pin if k == 1;                                                 // Eq. B9 (M_rod; K_pin = 0: B8)
            damper C_pin if k == 1;
            spring K_MPH to s_ax[1] if k == 2;                                      // Eq. B11 (M_PH)
            damper beta_b * K_MPH to s_ax[1] if k == 2;
            spring K_MTP to s_ax[2] if k == 3;                                      // Eq. B13 (M_TP)
            damper beta_b * K_MTP to s_ax[2] if k == 3;
            // M_sp (node 4) and M_bt (node 5): the `to s_tt[4]` / `to s_tt[5]` lines of eq phi.
        }

        // Axle, Eqs. B4–B6: cantilever from the truck beam (ground) through nodes 1–2–3.
        beam ground -- (y_ax[1], s_ax[1]) EI = EI_ax, L = L_ax[1], mass = rhoA_ax, damping = beta_ax; // Eq. B4
        for k in 1..=2 {
            beam (y_ax[k], s_ax[k]) -- (y_ax[k + 1], s_ax[k + 1]) EI = EI_ax, L = L_ax[k + 1], mass = rhoA_ax, damping = beta_ax;
        }
        eq y_ax[k in 1..=3] {
            mass m_ax[k];
            damper C_y_axle if k == 3;                                              // Eq. 25 damper at the wheel centre
            force F_drag if k == 3;                                                 // Eq. B6 (F_drag at node 3)
            // F_PH, F_TP (nodes 1, 2): the `to y_ax[..]` lines of eq y_tt.
        }
        eq s_ax[k in 1..=3] {
            mass I_ax[k];
            damper C_phi_ax if k == 3;                                              // Eq. 26 damper at the wheel centre
            // M_PH, M_TP (nodes 1, 2) from eq s_tt; M_bk (node 3, Eq. B15) from eq phi.
        }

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
        // The piston housing axially: the pistons push it inboard with the reaction of F_hyd, the
        // torque tube pulls it outboard with the backing plate's load (K_bx, from eq x), so the
        // clamp load is reacted inside the brake; K_hx holds the brake on the axle.
        eq x_h {
            mass m_hx;
            damper C_hx;
            spring K_hx;
            force -F_hyd;
        }

        analysis {
            map = (P_net, 50, 1000, 39), (mu_brk, 0.1, 0.7, 25);
            sweep = (P_net, 50, 1000, 39);
            signal = F_rod;
            columns = F_rod, T, F_drag, S;
            hint T > F_drag * R_r, "the brake torque exceeds the tire's drag torque at every slip: the wheel skids";
        }
    }
}

/// The reduction of docs/multi_stage.md §8: the multi-stage text compiled with one stage
/// (`MultiStage(N_rot = 1)`: pressure plate, one rotor, backing plate; two faces), with the
/// second face, the splines, the tube, the PH bushing and the axle made stiff and the other
/// bushings removed, has every `single_wheel` eigenvalue of the squeal band in its spectrum —
/// `single_wheel` with the rigid axle of the same EI (K11 = 12 EI/L³, K12 = −6 EI/L²,
/// K22 = 4 EI/L; its two axle modes then lie above 200 kHz). The reduced model's own extra
/// modes (its stiff elements) lie far above 1 kHz.
///
/// Here, not in tests/multi_stage.rs, because the component macro `multi_stage_component!` is
/// crate-private; the runtime is all the test needs.
#[cfg(test)]
mod reduction {
    use crate::SingleWheel;
    use squeal_runtime::eigen::{eigenvalues, C64};
    use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
    use squeal_runtime::jacobian::Workspace;
    use squeal_runtime::linearize::state_matrix;
    use squeal_runtime::{Model, ParamSet};

    super::multi_stage_component! {
        /// The multi-stage brake with one stage (test model of the §8 reduction).
        pub model OneStage {
            name = "multi_stage_one_stage";
            /// The one stage.
            instance s = MultiStage(N_rot = 1);
        }
    }

    type OneParams = <OneStage as Model>::Params;
    type SingleParams = <SingleWheel as Model>::Params;

    /// Every stiff element's own mode sits near this circular frequency (docs/multi_stage.md §8:
    /// stiffer values lose digits in the state matrix, softer ones leave the modes in reach of the
    /// squeal band).
    const OMEGA_S: f64 = 2.0 * std::f64::consts::PI * 3.0e5;

    /// The §8 parameter map: the one-stage set equivalent to the single-wheel set `sw` (whose axle
    /// block is then replaced by [`rigid_axle`] of the returned set's `EI_ax`).
    fn one_stage_of(sw: &SingleParams) -> OneParams {
        let mut p = OneParams::default();
        let set = |p: &mut OneParams, name: &str, v: f64| {
            *p.get_mut(name)
                .unwrap_or_else(|| panic!("one-stage model has no parameter {name}")) = v;
        };
        // everything that keeps its name and value
        for name in [
            "R_o",
            "R_i",
            "R_e",
            "R_b",
            "R_r",
            "R_w",
            "mu_brk",
            "P_net",
            "A_p",
            "C_xs",
            "C_xr",
            "I_theta",
            "C_theta",
            "mu_s",
            "mu_r",
            "mu_ph",
            "K_rod",
            "C_y_axle",
            "m_lug",
            "C_lug",
            "K_lug",
            "I_w",
            "W",
            "v",
            "tire_B",
            "tire_C",
            "tire_D",
            "tire_E",
            "v_eps",
            "w_eps",
            "C_eq_xs",
            "C_eq_xr",
            "C_eq_theta",
        ] {
            set(&mut p, name, sw.get(name).unwrap());
        }
        set(&mut p, "C_phi_ax", sw.C_phi_ax);
        let w2 = OMEGA_S * OMEGA_S;
        let a2 = std::f64::consts::PI * (sw.R_o.powi(2) - sw.R_i.powi(2));
        // face 1: the single-wheel interface; face 2: stiff, linear, frictionless
        for (k, v) in [("K0", sw.K0), ("K1", sw.K1), ("K2", sw.K2), ("K3", sw.K3)] {
            set(&mut p, &format!("{k}[1]"), v);
            set(&mut p, &format!("{k}[2]"), 0.0);
        }
        set(&mut p, "mu_scale[1]", 1.0);
        set(&mut p, "mu_scale[2]", 0.0);
        set(&mut p, "K1[2]", w2 * (sw.m_r / 4.0) / a2);
        // the pressure plate is the stator; rotor + backing plate, joined by face 2, the rotor
        set(&mut p, "m_pp", sw.m_s);
        set(&mut p, "m_rot", sw.m_r / 2.0);
        set(&mut p, "m_bp", sw.m_r / 2.0);
        set(&mut p, "I_rot", sw.I_phi_r / 2.0);
        set(&mut p, "I_bp", sw.I_phi_r / 2.0);
        set(&mut p, "C_xb", 0.0);
        set(&mut p, "K_bx", sw.K_rr);
        // the housing held axially by a stiff support: the backing plate's K_bx then rests on
        // ground, as single_wheel's K_rr does
        set(&mut p, "m_hx", 1.0);
        set(&mut p, "K_hx", w2 * 1.0);
        set(&mut p, "C_hx", 0.0);
        set(&mut p, "K_bk", sw.K_wk + sw.K_phi_r);
        set(&mut p, "C_bk", sw.C_wk + sw.C_phi_r);
        set(&mut p, "K_bp", 0.0);
        set(&mut p, "C_bt", 0.0);
        // the rod-end pin is the stator's yaw spring; the tube, pinned at node 2, its yaw lever
        set(&mut p, "K_pin", sw.K_phi_s);
        set(&mut p, "C_pin", sw.C_phi_s);
        // the short outer elements keep the yaw inertia J of the stack's fore-aft masses at nodes
        // 4 and 5 (pressure plate m_s, backing plate m_r/2) below I_phi_s
        let a = 1.0;
        let l_tt = [sw.d_e, a, a, a];
        // element thicknesses that centre the backing plate on node 5 (z_bp_4 = L_tt[4])
        for name in ["t_pp", "t_rot", "t_bp"] {
            set(&mut p, name, a / 2.0);
        }
        for (k, l) in l_tt.iter().enumerate() {
            set(&mut p, &format!("L_tt[{}]", k + 1), *l);
        }
        let (m_node, i_node, rho_a) = (0.01, 0.5, 1e-3);
        for k in 1..=5 {
            set(&mut p, &format!("m_tt[{k}]"), m_node);
            set(&mut p, &format!("I_tt[{k}]"), i_node);
        }
        set(&mut p, "rhoA_tt", rho_a);
        // J: the tube's rigid yaw inertia about node 2 (exact for the consistent mass)
        let z: Vec<f64> = (0..5).map(|k| l_tt[..k].iter().sum()).collect();
        let (z_lo, z_hi) = (z[0] - z[1], z[4] - z[1]);
        let j = z.iter().map(|zk| m_node * (zk - z[1]).powi(2)).sum::<f64>()
            + 5.0 * i_node
            + rho_a * (z_hi.powi(3) - z_lo.powi(3)) / 3.0
            + sw.m_s * (z[3] - z[1]).powi(2)
            + sw.m_r / 2.0 * (z[4] - z[1]).powi(2);
        let i_pp = sw.I_phi_s - j;
        assert!(i_pp > 0.0, "the tube's yaw inertia J = {j} exceeds I_phi_s");
        set(&mut p, "I_pp", i_pp);
        set(&mut p, "K_sp", w2 * i_pp);
        set(&mut p, "C_sp", 0.0);
        let tube_mass = 5.0 * m_node + rho_a * z[4] + sw.m_s + sw.m_r / 2.0;
        set(&mut p, "K_FPH", w2 * tube_mass);
        for name in ["K_MPH", "K_FTP", "K_MTP"] {
            set(&mut p, name, 0.0);
        }
        set(
            &mut p,
            "EI_tt",
            w2 * (m_node + rho_a * l_tt[0] / 2.0) * l_tt[0].powi(3) / 3.0,
        );
        let l_ax: f64 = (1..=3).map(|k| p.get(&format!("L_ax[{k}]")).unwrap()).sum();
        set(
            &mut p,
            "EI_ax",
            w2 * (sw.I_axle * l_ax / 4.0).max(sw.m_axle * l_ax.powi(3) / 3.0),
        );
        for (k, (m, i)) in [(1.0, 10.0), (1.0, 10.0), (sw.m_axle, sw.I_axle)]
            .into_iter()
            .enumerate()
        {
            set(&mut p, &format!("m_ax[{}]", k + 1), m);
            set(&mut p, &format!("I_ax[{}]", k + 1), i);
        }
        for name in ["beta_tt", "beta_ax", "beta_b"] {
            set(&mut p, name, 0.0);
        }
        p.validate().unwrap_or_else(|e| panic!("{e:?}"));
        p
    }

    /// `sw` with the rigid axle of the one-stage set `p`: the cantilever block of EI_ax over
    /// L = Σ L_ax (the single-wheel K11, K12, K22 are exactly this block for a flexible axle).
    fn rigid_axle(sw: &SingleParams, p: &OneParams) -> SingleParams {
        let ei = p.get("EI_ax").unwrap();
        let l: f64 = (1..=3).map(|k| p.get(&format!("L_ax[{k}]")).unwrap()).sum();
        SingleParams {
            K11: 12.0 * ei / l.powi(3),
            K12: -6.0 * ei / l.powi(2),
            K22: 4.0 * ei / l,
            ..sw.clone()
        }
    }

    /// Eigenvalues (im ≥ 0) of the state matrix at the nominal-start operating point. The Newton
    /// tolerance is 5·10⁻⁸: with the stiff elements (10¹¹–10¹³ in K) the relative residual of the
    /// one-stage model stalls at 10⁻⁹–2·10⁻⁸ in rounding (the largest at P_net = 3000 psi, where
    /// the stiff housing support carries the clamp load's rounding), above the default 10⁻¹⁰.
    fn spectrum<M: Model>(p: &M::Params) -> Vec<C64> {
        let mut solver = EquilibriumSolver::<M>::from_params(p.clone()).unwrap();
        let opts = NewtonOptions {
            tol: 5e-8,
            ..NewtonOptions::default()
        };
        let op = solver
            .solve_nominal(&opts)
            .unwrap_or_else(|e| panic!("{}: {e}", M::NAME));
        let mut ws = Workspace::<M>::new(p.clone()).unwrap();
        let a = state_matrix(&mut ws, &op.state).unwrap();
        let mut e = eigenvalues(&a, M::N_STATE).unwrap();
        e.retain(|l| l.im >= 0.0);
        e
    }

    const BAND_HZ: f64 = 5.0e3;

    fn hz(l: &C64) -> f64 {
        l.norm() / (2.0 * std::f64::consts::PI)
    }

    /// Worst relative distance from each single-wheel eigenvalue below `BAND_HZ` to the reduced
    /// spectrum, the lowest frequency (Hz) among the reduced model's unmatched eigenvalues, and
    /// the number matched.
    fn compare(sw: &SingleParams) -> (f64, f64, usize) {
        let p = one_stage_of(sw);
        let swr = rigid_axle(sw, &p);
        let s = spectrum::<SingleWheel>(&swr);
        let mut r = spectrum::<OneStage>(&p);
        let in_band: Vec<C64> = s.iter().copied().filter(|l| hz(l) < BAND_HZ).collect();
        // the rigid axle's two modes are the only single-wheel ones outside the band
        assert_eq!(s.len() - in_band.len(), 2, "single_wheel spectrum {s:?}");
        let mut worst = 0.0f64;
        for l in &in_band {
            let (i, d) = r
                .iter()
                .enumerate()
                .map(|(i, m)| (i, (m - l).norm() / l.norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            worst = worst.max(d);
            assert_eq!(
                r[i].re > 0.0,
                l.re > 0.0,
                "stability of {l} vs its match {}",
                r[i]
            );
            r.swap_remove(i);
        }
        let lowest_extra = r.iter().map(hz).fold(f64::INFINITY, f64::min);
        (worst, lowest_extra, in_band.len())
    }

    #[test]
    fn one_stage_with_stiff_structure_reduces_to_single_wheel() {
        assert_eq!((OneStage::N2, OneStage::N1), (25, 1));
        let base = SingleParams::default();
        // stable and unstable points, across the map's pressure and friction range
        for (p_net, mu) in [
            (100.0, 0.2),
            (300.0, 0.4),
            (800.0, 0.5),
            (1500.0, 0.3),
            (3000.0, 0.6),
            (200.0, 0.7),
        ] {
            let sw = SingleParams {
                P_net: p_net,
                mu_brk: mu,
                ..base.clone()
            };
            let (worst, lowest_extra, matched) = compare(&sw);
            eprintln!(
                "P_net = {p_net}, mu_brk = {mu}: {matched} single-wheel eigenvalues matched to \
             {worst:.2e} relative; the reduced model's other modes from {:.1} kHz",
                lowest_extra / 1e3
            );
            assert!(worst <= 1e-4, "P_net = {p_net}, mu = {mu}: {worst:e}");
            assert!(
                lowest_extra > 1e5,
                "P_net = {p_net}, mu = {mu}: an extra mode at {lowest_extra} Hz"
            );
        }
    }
}
