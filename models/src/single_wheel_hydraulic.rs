//! The single-wheel model (Eqs. 20–28) with the brake hydraulics of Appendix A (Eqs. A1–A14).
//! The stator, which is the pressure plate the pistons push, gets F_hyd = Σ p_i A_pist (A9)
//! instead of P_net A_p (Eq. 15), and the yaw moment M_hyd (A10) in Eq. 21. Neither component's
//! text is copied. Derivation, defaults and findings: docs/hydraulics.md.
//!
//! State order: x_s, φ_s, θ_s, x_r, φ_r, y_axle, φ_axle, y_lug (second order), then omega_w,
//! p[1..=6], V_01, V[1..=5], V_N0 (first order): 2·8 + 14 = 30 states.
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

        // A8: the pistons push the pressure plate, which is single_wheel's stator (x_s, φ_s).
        connect x_p = x_s, phi_p = phi_s;

        // A9 replaces Eq. 15 in Eq. 20: m_s ẍ_s + C_xs ẋ_s + μ_s|F_rod| sgn(ẋ_s) = F_hyd − F_n.
        replace let F_hyd = F_pist;

        // A10 in Eq. 21: I_φs φ̈_s + C_φs φ̇_s + K_φs φ_s − F_rod d_e = M_b + M_hyd.
        // M_hyd is the virtual work of the piston forces on φ_s, with the same sign convention
        // as M_b (docs/hydraulics.md §2).
        extend eq phi_s {
            force M_hyd;
        }

        // The pistons' faces lie inside the friction annulus.
        check r_p - sqrt(A_pist / pi) >= R_i, "the pistons must lie inside the friction annulus (inner edge)";
        check r_p + sqrt(A_pist / pi) <= R_o, "the pistons must lie inside the friction annulus (outer edge)";

        analysis {
            map = (P_net, 100, 3000, 59), (mu_brk, 0.1, 0.7, 49);
            sweep = (P_net, 100, 3000, 59);
            signal = F_rod;
            // the pressures first: a time history plots the signal and the six pressures
            columns = F_rod, p[1], p[2], p[3], p[4], p[5], p[6], F_n, T, M_b, F_drag, S, contact_fraction, F_hyd, M_hyd, Q_0;
            // single_wheel's diagnostics (a composite's block replaces its components')
            hint T > F_drag * R_r, "the brake torque exceeds the largest drag torque the tire can react: the wheel skids";
            hint F_hyd <= 0, "no brake pressure (F_hyd = sum of p_i A_p / N_p <= 0): nothing presses the discs together, so the brake has no operating point";
        }
    }
}
