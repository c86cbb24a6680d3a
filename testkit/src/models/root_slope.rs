//! An oscillator whose damping grows as the square root of an amplitude parameter,
//! `m q̈ = −k q − (c + c_u √U) q̇ + f` (the form of a describing-function resistance, which the
//! hydraulic models' passage losses have in `U_ring`, docs/hydraulics.md): at the default
//! `U = 0` the slope in `U` is infinite, so `U` has no derivative there while every other
//! parameter has its ordinary one (`∂q̈/∂c = −q̇/m`, `∂q̈/∂c_u = −√U q̇/m = 0`, `∂q̈/∂k = −q/m`,
//! `∂q̈/∂f = 1/m`, `∂q̈/∂m = −q̈/m`).

squeal_model_dsl::model! {
    /// oscillator with a square-root damping law in an amplitude parameter
    pub model RootSlope {
        name = "root_slope";
        params {
            /// mass
            m: "lb*s^2/in" = 0.5 (positive),
            /// spring
            k: "lb/in" = 2.0e4 (positive),
            /// linear damper
            c: "lb*s/in" = 2.0 (nonneg),
            /// damping per square root of the amplitude
            c_u: "lb*s^1.5/in^1.5" = 3.0 (nonneg),
            /// velocity amplitude of the damping law
            U: "in/s" = 0.0 (nonneg),
            /// constant load
            f: "lb" = 10.0 (finite),
        }
        dofs { q: translation }
        /// Damping at the amplitude U.
        let c_eq: "lb*s/in" = c + c_u * sqrt(U);
        eq q { mass m; spring k; force f - c_eq * der(q); }
    }
}
