//! `use` of another component macro written in `model!` itself (only a component macro
//! forwards `use` lines).
squeal_model_dsl::model! {
    use crate::hydraulics::hydraulics_component;
    /// Compile-fail case.
    pub model Case {
        name = "case";
        include Hydraulics;
    }
}

fn main() {}
