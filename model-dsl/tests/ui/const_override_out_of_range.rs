//! A constant override outside the component's declared range is reported at the override,
//! with the range; the component is unrolled with its own value, so its text (whose ranges
//! `1..=N - 1` would be empty for N = 1) gives no follow-up errors. A constant whose own value
//! is outside its range is reported at the value.
squeal_model_dsl::model! {
    component
    /// A chain of N masses linked by N - 1 springs.
    pub model Chain {
        /// Number of masses.
        const N = 3 (>= 2);
        /// Terms of a fixed table.
        const N_w = 2 (== 2);
        params {
            /// Link stiffness.
            k[i in 1..=N - 1]: "lb/in" = 1.0 (positive),
            /// Table.
            w[j in 1..=N_w]: "-" = [0.5, 0.5] (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] {
            mass m;
            spring k[i] to x[i + 1] if i < N;
        }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        const M = 4 (>= 1, <= 3);
        include Chain(N = 1, N_w = 3);
        instance b = Chain(N = M - 3);
    }
}

fn main() {}
