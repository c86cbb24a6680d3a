//! A component-only model is checked where it is written: its ports stand for DOFs, any
//! other unknown name is an error there.
squeal_model_dsl::model! {
    component
    /// A cavity that reads a plate.
    pub model Push {
        export push_component;
        ports { /** Axial. */ x_p: translation }
        params {
            /// Pressure.
            P: "psi" = 100.0 (nonneg),
        }
        states { /** Cavity pressure. */ q: "psi", init = P }
        eq q { rate P - q - der(x_p) - der(y_p); }
    }
}

fn main() {}
