//! A component-only model (`component model`, nothing after it) without a component macro.
squeal_model_dsl::model! {
    component
    /// A cavity that reads a plate.
    pub model Push {
        ports { /** Axial. */ x_p: translation }
        params {
            /// Pressure.
            P: "psi" = 100.0 (nonneg),
        }
        states { /** Cavity pressure. */ q: "psi", init = P }
        eq q { rate P - q - der(x_p); }
    }
}

fn main() {}
