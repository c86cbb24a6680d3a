//! An empty range (the constant override makes `1..=N - 1` empty for one stage).
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        const N = 1;
        params {
            /// Link stiffness.
            k[i in 1..=N - 1]: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] { mass m; }
    }
}

fn main() {}
