//! A family used where one value is expected, and a scalar with a subscript.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness per element.
            k[i in 1..=3]: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=3]: translation }
        eq x[i in 1..=3] { mass m[i]; spring k; }
    }
}

fn main() {}
