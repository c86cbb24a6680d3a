//! A non-integer constant and an override of a constant the component does not have.
squeal_model_dsl::model! {
    component
    /// A stack of N masses.
    pub model Stack {
        name = "stack";
        const N = 2.5;
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=3]: translation }
        eq x[i in 1..=3] { mass m; }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        instance s = Stack(N_rot = 1);
    }
}

fn main() {}
