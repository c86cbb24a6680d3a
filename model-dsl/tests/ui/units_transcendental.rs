//! Units: a transcendental function of a dimensioned argument.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Force.
            F: "lb" = 1.0,
            /// Velocity scale.
            v_eps: "in/s" = 0.1 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x: translation }
        /// Friction force: tanh of a velocity, not of a ratio.
        let F_c: "lb" = F * tanh(der(x));
        /// Decay.
        let a: "-" = exp(x);
        eq x { mass m; force F_c * a; }
    }
}

fn main() {}
