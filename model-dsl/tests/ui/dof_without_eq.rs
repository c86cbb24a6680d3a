//! A declared DOF without an equation.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { q: translation, y_lug: translation }
        eq q { mass m; spring k; }
    }
}

fn main() {}
