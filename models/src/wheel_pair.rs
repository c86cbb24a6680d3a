//! The fore-aft wheel pair of a two-axle truck (Liu, Gordon & Özbek 1998, Sec. I.B and the
//! end of Sec. II): two instances of the single-wheel model sharing the centre-lug deflection
//! `y_lug`, which both brake rods load (Eq. 28 with the sum of the rod loads).
//!
//! State order: `fore.x_s … fore.phi_axle, aft.x_s … aft.phi_axle, y_lug` (15 second-order
//! DOFs), then `fore.omega_w, aft.omega_w` — 32 states.

crate::single_wheel::single_wheel_component! {
    /// Fore-aft wheel pair: two single-wheel brakes on one truck sharing the centre lug (Eq. 28).
    pub model WheelPair {
        name = "wheel_pair";
        defaults = "params/wheel_pair.toml";

        /// Fore wheel and brake.
        instance fore = SingleWheel;
        /// Aft wheel and brake.
        instance aft = SingleWheel;

        // One centre lug for both brake rods: the instances' `y_lug` is this DOF, and their own
        // lug equations are replaced by the one below.
        shared y_lug;

        // Brake-rod geometry and stiffness may differ between the fore and aft brakes
        // ([fore] / [aft] tables, `--set aft.d_e=7.5`); every other parameter is shared.
        own R_e, d_e, K_rod;

        // What the analyses use of this model by default: the single wheel's map and sweep,
        // the fore brake's rod load as the time-history signal, and the two brakes' mode
        // families (in-phase / out-of-phase θ_s; their rod loads add on the centre lug, Eq. 28).
        analysis {
            map = (P_net, 100, 3000, 59), (mu_brk, 0.1, 0.7, 49);
            sweep = (P_net, 100, 3000, 59);
            signal = fore.F_rod;
            pair = (fore, aft), phase = theta_s, load = F_rod;
            hint fore.T > fore.F_drag * R_r, "the fore brake's torque exceeds the largest drag torque its tire can react: the fore wheel skids";
            hint aft.T > aft.F_drag * R_r, "the aft brake's torque exceeds the largest drag torque its tire can react: the aft wheel skids";
        }

        // Eq. 28 for the pair: m_lug y_lug'' + C_lug y_lug' + K_lug y_lug - (F_rod,fore + F_rod,aft) = 0
        eq y_lug {
            mass m_lug;
            damper C_lug;
            spring K_lug;
            force fore.F_rod + aft.F_rod;
        }
    }
}
