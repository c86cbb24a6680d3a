//! A `for` block whose index variable is not used: every iteration would be the same beam.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { y[i in 1..=3]: translation, s[i in 1..=3]: rotation }
        eq y[i in 1..=3] { mass m; }
        eq s[i in 1..=3] { mass m; }
        for k in 1..=2 {
            beam (y[1], s[1]) -- (y[2], s[2]) EI = 1.0e6, L = 10.0;
        }
    }
}

fn main() {}
