//! Units: `sgnpow` of a dimensioned argument with a parameter exponent (the result would have
//! no dimension), and the two branches of `regime` of unlike dimensions.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Loss coefficient.
            K_t: "lb*s^1.75/in^1.75" = 1.0 (nonneg),
            /// Exponent.
            n: "-" = 1.75 (positive),
            /// Damper.
            c: "lb*s/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x: translation }
        /// Loss, right.
        let F_ok: "lb" = K_t * sgnpow(der(x), 1.75);
        /// Loss, exponent not a number.
        let F_bad: "lb" = K_t * sgnpow(der(x), n);
        /// Regime branches.
        let F_r: "lb" = regime(nonlinear = F_ok, linearized = c);
        eq x { mass m; force F_ok + F_bad + F_r; }
    }
}

fn main() {}
