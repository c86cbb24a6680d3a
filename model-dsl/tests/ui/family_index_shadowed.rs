//! A sum whose index variable shadows the equation family's.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k[i in 1..=3]: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=3]: translation }
        eq x[i in 1..=3] { mass m; force sum(i in 1..=3, k[i]); }
    }
}

fn main() {}
