//! The single-wheel model (Eqs. 20–28) with the brake hydraulics of Appendix A (Eqs. A1–A14).
//! The stator, which is the pressure plate the pistons push, gets F_pist = Σ p_i A_pist (A9)
//! instead of P_net A_p (Eq. 15); the housing that holds the pistons yaws with it (φ_s), so the
//! yaw moment of A10 and its reaction cancel. Neither component's text is copied. Derivation,
//! defaults and findings: docs/hydraulics.md.
//!
//! State order: x_s, φ_s, θ_s, x_r, φ_r, y_axle, φ_axle, y_lug (second order), then omega_w,
//! p[1..=6], V_01, V[1..=5], V_N0, the 35 unsteady-friction states (first order):
//! 2·8 + 1 + 13 + 35 = 65 states.
//!
//! The hydraulics component is models/src/hydraulics.rs; neither text is copied here.

crate::single_wheel::single_wheel_component! {
    use crate::hydraulics::hydraulics_component;

    /// Single-wheel model with per-piston brake hydraulics (Eqs. 20–28 with Appendix A).
    pub model SingleWheelHydraulic {
        name = "single_wheel_hydraulic";
        defaults = "params/single_wheel_hydraulic.toml";

        // Both components flattened without a prefix: x_s, F_rod, T, … and p[i], V[i], Q_0, …
        // keep their names. P_net and A_p are one parameter each: the supply pressure at the
        // inlet is the net brake pressure of Eq. 15, and the pistons' total area is its A_p.
        include SingleWheel;
        include Hydraulics;

        // A8: the pistons push the pressure plate, which is single_wheel's stator (x_s, φ_s),
        // from the piston housing. In Eqs. 16 and 21 φ_s is also the housing's yaw (the rod
        // end on the housing moves by −d_e φ_s, the rod moment F_rod d_e acts on φ_s; Sec. II:
        // "the piston-housing torsional and yaw rotations"), and the housing does not move
        // axially: the housing's yaw port is φ_s and its axial port the fixed frame
        // (docs/hydraulics.md §2, "Which body holds the pistons"). The strokes then see x_s
        // only, and the moments of the pistons on the plate and on the housing cancel on φ_s.
        connect x_p = x_s, phi_p = phi_s, x_h = ground, phi_h = phi_s;

        // A9 replaces Eq. 15 in Eq. 20: the component applies F_pist to x_s through its port
        // (its reaction to the fixed housing), so the external load of Eq. 15 is none.
        replace let F_hyd = 0;

        // The pistons' faces lie inside the friction annulus.
        check r_p - sqrt(A_pist / pi) >= R_i, "the pistons must lie inside the friction annulus (inner edge)";
        check r_p + sqrt(A_pist / pi) <= R_o, "the pistons must lie inside the friction annulus (outer edge)";

        analysis {
            map = (P_net, 100, 3000, 59), (mu_brk, 0.1, 0.7, 49);
            sweep = (P_net, 100, 3000, 59);
            signal = F_rod;
            // the pressures first: a time history plots the signal and the six pressures
            columns = F_rod, p[1], p[2], p[3], p[4], p[5], p[6], F_n, T, M_b, F_drag, S, contact_fraction, F_pist, M_hyd, Q_0;
            // single_wheel's diagnostics (a composite's block replaces its components')
            hint T > F_drag * R_r, "the brake torque exceeds the largest drag torque the tire can react: the wheel skids";
            hint F_pist <= 0, "no brake pressure (F_pist = sum of p_i A_p / N_p <= 0): nothing presses the discs together, so the brake has no operating point";
        }
    }
}
