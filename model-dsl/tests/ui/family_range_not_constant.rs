//! A range bound that is a parameter, not a compile-time constant.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Number of stages.
            n: "-" = 3.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=n]: translation }
        eq x[i in 1..=n] { mass m; }
    }
}

fn main() {}
