//! The complete brake: the multi-stage brake of Appendix B, the brake hydraulics of Appendix A
//! (models/src/multi_stage_hydraulic.rs) and the supply line between the metering valve and the
//! brake's inlet fitting (models/src/supply_line.rs). The valve holds P_net; the brake's inlet
//! node is the line's outlet node, and the line delivers the brake's inlet flow. No text is
//! copied. docs/hydraulics.md §3.
//!
//! State order: multi_stage's 41 second-order DOFs, then omega_w, the hydraulics' 48 states,
//! the line's p_s[1..=4], V_s[1..=4] and 20 unsteady-friction states: 2·41 + 1 + 48 + 28 = 159.

crate::multi_stage::multi_stage_component! {
    use crate::hydraulics::hydraulics_component;
    use crate::supply_line::supply_line_component;

    /// Multi-stage brake with per-piston hydraulics and the supply line from the valve (App. B, App. A).
    pub model MultiStageHydraulicLine {
        name = "multi_stage_hydraulic_line";
        defaults = "params/multi_stage_hydraulic_line.toml";

        include MultiStage;
        include Hydraulics;
        include SupplyLine;

        // the pistons and their reactions as in multi_stage_hydraulic
        connect x_p = x[1], phi_p = phi[1], x_h = x_h, phi_h = s_tt[1];
        replace let F_hyd = 0;
        // the brake's inlet node is the line's outlet node, which delivers the inlet flow (A5)
        replace let p_0 = p_s[N_s];
        replace let Q_out = Q_0;

        check r_p - sqrt(A_pist / pi) >= R_i, "the pistons must lie inside the friction annulus (inner edge)";
        check r_p + sqrt(A_pist / pi) <= R_o, "the pistons must lie inside the friction annulus (outer edge)";

        analysis {
            map = (P_net, 50, 1000, 39), (mu_brk, 0.1, 0.7, 25);
            sweep = (P_net, 50, 1000, 39);
            signal = F_rod;
            columns = F_rod, p[1], p[2], p[3], p[4], p[5], p[6], p_s[4], T, F_drag, S, F_pist, M_hyd, Q_0, Q_valve;
            hint T > F_drag * R_r, "the brake torque exceeds the tire's drag torque at every slip: the wheel skids";
        }
    }
}
