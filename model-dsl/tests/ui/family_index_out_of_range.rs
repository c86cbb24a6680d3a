//! A subscript outside the family's range (the spring to `x[i + 1]` of the last element).
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        const N = 3;
        params {
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] { mass m; spring k to x[i + 1]; }
    }
}

fn main() {}
