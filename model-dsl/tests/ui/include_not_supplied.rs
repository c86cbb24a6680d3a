//! Composition: an include of a component no component macro supplied (its `use` line is
//! missing); the message lists the components available and says how to bring more.
squeal_model_dsl::model! {
    component
    /// A plate.
    pub model Plate {
        name = "plate";
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { /** Axial. */ x: translation }
        eq x { mass m; }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        include Plate;
        include Hydraulics;
    }
}

fn main() {}
