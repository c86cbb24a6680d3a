//! A first-order state given a mass.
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
        states { w: "rad/s" }
        eq q { mass m; spring k; }
        eq w { mass m; rate -w; }
    }
}

fn main() {}
