//! The fore-aft pair of multi-stage brakes: two instances of `multi_stage`
//! (docs/multi_stage.md) on one truck sharing the centre-lug deflection `y_lug`, which both brake
//! rods load (Eq. 28 with the sum of the rod loads) — the composition `wheel_pair` makes of
//! `single_wheel`, with the Appendix B brake.
//!
//! State order: `fore.x[1] … fore.s_ax[3], aft.x[1] … aft.s_ax[3], y_lug` (2 · 39 + 1 = 79
//! second-order DOFs for N_rot = 5), then `fore.omega_w, aft.omega_w` — 160 states.

crate::multi_stage::multi_stage_component! {
    /// Fore-aft pair of multi-stage brakes sharing the centre lug (Eq. 28, App. B brakes).
    pub model MultiStagePair {
        name = "multi_stage_pair";
        defaults = "params/multi_stage_pair.toml";

        /// Fore wheel and multi-stage brake.
        instance fore = MultiStage;
        /// Aft wheel and multi-stage brake.
        instance aft = MultiStage;

        // One centre lug for both brake rods: the instances' `y_lug` is this DOF, and their own
        // lug equations are replaced by the one below.
        shared y_lug;

        // The brake-rod arm and stiffness, and the tube's node spacing (which sets the rod's
        // lever to the stack, d_e = L_tt[1] + L_tt[2] + L_tt[3]), may differ between the fore
        // and aft brakes ([fore] / [aft] tables, `--set aft.K_rod=2.5e5`); every other parameter
        // is shared.
        own R_e, K_rod, L_tt;

        // What the analyses use by default: multi_stage's map and sweep, the fore rod load as
        // the time-history signal, and the two brakes' mode families (in-phase / out-of-phase
        // θ_s; their rod loads add on the centre lug, Eq. 28).
        analysis {
            map = (P_net, 50, 1000, 39), (mu_brk, 0.1, 0.7, 25);
            sweep = (P_net, 50, 1000, 39);
            signal = fore.F_rod;
            columns = fore.F_rod, aft.F_rod, fore.T, aft.T;
            pair = (fore, aft), phase = theta_s, load = F_rod;
            hint fore.T > fore.F_drag * R_r, "the fore brake's torque exceeds the tire's drag torque at every slip: the fore wheel skids";
            hint aft.T > aft.F_drag * R_r, "the aft brake's torque exceeds the tire's drag torque at every slip: the aft wheel skids";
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
