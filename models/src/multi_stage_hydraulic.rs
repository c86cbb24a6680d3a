//! The multi-stage brake of Appendix B with the brake hydraulics of Appendix A: the pressure
//! plate (element 1 of the heat stack, `x[1]`, `phi[1]`) is pushed by the six pistons with
//! F_pist = Σ p_i A_p / N_p (A9) instead of P_net A_p (Eq. 15) and the yaw moment M_hyd (A10),
//! the piston housing (x_h, tube node 1's yaw `s_tt[1]`) takes their reactions, and the strokes
//! are relative to it. Neither text is copied: models/src/multi_stage.rs and
//! models/src/hydraulics.rs.
//! The hydraulic defaults are the component's (those of models/params/single_wheel_hydraulic.toml);
//! docs/hydraulics.md.
//!
//! State order: multi_stage's 41 second-order DOFs, then omega_w, p[1..=6], V_01, V[1..=5],
//! V_N0 and the 35 unsteady-friction states: 2·41 + 1 + 13 + 35 = 131 states.

crate::multi_stage::multi_stage_component! {
    use crate::hydraulics::hydraulics_component;

    /// Multi-stage brake with per-piston brake hydraulics (Appendix B with Appendix A).
    pub model MultiStageHydraulic {
        name = "multi_stage_hydraulic";
        defaults = "params/multi_stage_hydraulic.toml";

        include MultiStage;
        include Hydraulics;

        // A8: the pistons push the pressure plate, element 1 of the stack (Eq. 5 frame, as the
        // faces of the stack: a point at θ moves axially by x[1] − r sin θ · phi[1]), from the
        // piston housing: axially the DOF x_h, in yaw tube node 1, which carries the housing's
        // mass and yaw inertia (m_tt[1], I_tt[1]; docs/hydraulics.md §2, "Which body holds the
        // pistons"). The component applies A9 and A10 to the plate and their reactions to the
        // housing; the external load of Eq. 15 (and its reaction on x_h) is therefore none.
        connect x_p = x[1], phi_p = phi[1], x_h = x_h, phi_h = s_tt[1];
        replace let F_hyd = 0;

        check r_p - sqrt(A_pist / pi) >= R_i, "the pistons must lie inside the friction annulus (inner edge)";
        check r_p + sqrt(A_pist / pi) <= R_o, "the pistons must lie inside the friction annulus (outer edge)";

        analysis {
            map = (P_net, 50, 1000, 39), (mu_brk, 0.1, 0.7, 25);
            sweep = (P_net, 50, 1000, 39);
            signal = F_rod;
            // the pressures first: a time history plots the signal and the six pressures
            columns = F_rod, p[1], p[2], p[3], p[4], p[5], p[6], T, F_drag, S, F_pist, M_hyd, Q_0;
            hint T > F_drag * R_r, "the brake torque exceeds the tire's drag torque at every slip: the wheel skids";
        }
    }
}
