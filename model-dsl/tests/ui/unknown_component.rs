//! Composition: an instance of a component that is not available.
squeal_model_dsl::model! {
    component
    /// A one-DOF wheel.
    pub model Wheel {
        name = "wheel";
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { y: translation }
        eq y { mass m; }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        instance fore = Wheel;
        instance aft = Wheell;
    }
}

fn main() {}
