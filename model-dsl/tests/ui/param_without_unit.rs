//! A parameter declared without its unit.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Contact-stress coefficient.
            K1 = 900.0,
        }
        dofs { q: translation }
        eq q { mass K1; }
    }
}

fn main() {}
