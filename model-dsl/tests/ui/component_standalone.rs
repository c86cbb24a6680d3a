//! A model with ports compiled as a model of its own: it is a component, to be included.
squeal_model_dsl::model! {
    /// A cavity that reads a plate.
    pub model Push {
        name = "push";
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
