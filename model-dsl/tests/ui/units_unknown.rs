//! Units: an unknown unit (with a suggestion), a unit the grammar rejects, and units with a
//! scale factor in lb-in-s (`ft`, `kN`, `deg`).
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lbs/in" = 1.0 (positive),
            /// Length.
            L: "ft" = 1.0 (positive),
            /// Force.
            F: "kN" = 1.0,
            /// Angle.
            a: "deg" = 1.0,
            /// Damper.
            c: "lb*s/" = 1.0,
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { x: translation }
        eq x { mass m; spring k; }
    }
}

fn main() {}
