//! The same name declared as a parameter and as a DOF.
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
        dofs { k: translation }
        eq k { mass m; spring 2.0; }
    }
}

fn main() {}
