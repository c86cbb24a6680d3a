//! The multi-stage brake of Appendix B with the brake hydraulics of Appendix A: the pressure
//! plate (element 1 of the heat stack, x[1], phi[1]) is pushed by the six pistons with
//! F_hyd = Σ p_i A_p / N_p (A9) instead of P_net A_p (Eq. 15), and the yaw moment M_hyd (A10)
//! acts on phi[1]. Neither text is copied: models/src/multi_stage.rs and models/src/hydraulics.rs.
//! The hydraulic defaults are the component's (those of models/params/single_wheel_hydraulic.toml);
//! docs/hydraulics.md.
//!
//! State order: multi_stage's 40 second-order DOFs, then omega_w, p[1..=6], V_01, V[1..=5],
//! V_N0: 2·40 + 14 = 94 states.

crate::multi_stage::multi_stage_component! {
    use crate::hydraulics::hydraulics_component;

    /// Multi-stage brake with per-piston brake hydraulics (Appendix B with Appendix A).
    pub model MultiStageHydraulic {
        name = "multi_stage_hydraulic";
        defaults = "params/multi_stage_hydraulic.toml";

        include MultiStage;
        include Hydraulics;

        // A8: the pistons push the pressure plate, element 1 of the stack (Eq. 5 frame, as the
        // faces of the stack: a point at θ moves axially by x[1] − r sin θ · phi[1]).
        connect x_p = x[1], phi_p = phi[1];
        // A9 replaces Eq. 15 on the pressure plate (`force F_hyd if i == 1` of eq x).
        replace let F_hyd = F_pist;
        // A10: the pistons' yaw moment on the pressure plate.
        extend eq phi[1] {
            force M_hyd;
        }

        check r_p - sqrt(A_pist / pi) >= R_i, "the pistons must lie inside the friction annulus (inner edge)";
        check r_p + sqrt(A_pist / pi) <= R_o, "the pistons must lie inside the friction annulus (outer edge)";

        analysis {
            map = (P_net, 50, 1000, 39), (mu_brk, 0.1, 0.7, 25);
            sweep = (P_net, 50, 1000, 39);
            signal = F_rod;
            // the pressures first: a time history plots the signal and the six pressures
            columns = F_rod, p[1], p[2], p[3], p[4], p[5], p[6], T, F_drag, S, F_hyd, M_hyd, Q_0;
            hint T > F_drag * R_r, "the brake torque exceeds the tire's drag torque at every slip: the wheel skids";
        }
    }
}
