//! Out-of-range subscripts name the index variables' values and the condition that leaves the
//! element out, wherever the variable is bound: a `for` block, a `sum`, a declaration family
//! (which has no condition: its range is to narrow) and a subscript below the range.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        const N = 4;
        params {
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] { mass m; }
        for j in 1..=N {
            eq x[j] { spring k to x[j - 1]; }
        }
        /// Sum of the next displacements.
        let s: "in" = sum(j in 1..=N, x[j + 2]);
        /// The gaps to the next element.
        let gap[i in 1..=N]: "in" = x[i + 1] - x[i];
    }
}

fn main() {}
