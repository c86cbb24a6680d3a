//! Units: a sum of unlike dimensions (a force plus a length), and a number other than 0 added
//! to a length.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Pressure.
            P_net: "psi" = 300.0 (nonneg),
            /// Piston area.
            A_p: "in^2" = 2.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x: translation }
        /// Force.
        let F: "lb" = P_net * A_p + x;
        /// Gap.
        let g: "in" = x + 1.0;
        eq x { mass m; force F; }
    }
}

fn main() {}
