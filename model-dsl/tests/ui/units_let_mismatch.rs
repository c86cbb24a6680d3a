//! Units: a `let` declared a force whose expression is a pressure.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Pressure.
            P_net: "psi" = 300.0 (nonneg),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x: translation }
        /// Applied force.
        let F_app: "lb" = P_net;
        eq x { mass m; force F_app; }
    }
}

fn main() {}
