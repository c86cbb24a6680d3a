//! Units: equation terms that are not a force (translation DOF) or a moment (rotation DOF), a
//! mass of the wrong kind, a spring whose entry needs another dimension, and a rate that is not
//! the state's unit per second.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Force.
            F: "lb" = 1.0,
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Time constant.
            tau: "s" = 0.1 (positive),
        }
        dofs { x: translation, phi: rotation }
        states { /** Pressure. */ p: "psi" }
        eq x { mass m; force F + 0; force F * x; }
        eq phi { mass m; spring k; force F; }
        eq p { rate p * tau; }
    }
}

fn main() {}
