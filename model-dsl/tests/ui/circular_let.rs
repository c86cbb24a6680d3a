//! Two lets defined in terms of each other.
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
        let a: "lb" = k * q + b;
        let b: "lb" = 2.0 * a;
        eq q { mass m; spring k; force a; }
    }
}

fn main() {}
