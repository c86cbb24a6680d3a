//! A non-integer exponent.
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
        dofs { q: translation }
        eq q { mass m; spring k; force q^2.5; }
    }
}

fn main() {}
