//! Composition: two included components share a parameter name with units of different
//! dimensions (a pressure and a force; `"psi"` and `"lb/in^2"` would be one unit).
squeal_model_dsl::model! {
    component
    /// A plate pushed by a constant pressure.
    pub model Plate {
        name = "plate";
        params {
            /// Pressure.
            P: "psi" = 100.0 (nonneg),
            /// Area.
            A: "in^2" = 2.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { /** Axial. */ x: translation, /** Yaw. */ th: rotation }
        /// Pressure force.
        let F: "lb" = P * A;
        eq x { mass m; force F; }
        eq th { mass m; }
    }
    component
    /// A cavity that reads the plate.
    pub model Push {
        ports { /** Axial. */ x_p: translation, /** Yaw. */ th_p: rotation }
        params {
            /// Pressure, written as a force.
            P: "lb" = 100.0 (nonneg),
            /// Area.
            A: "in^2" = 2.0 (positive),
        }
        states { /** Cavity pressure. */ q: "psi", init = P }
        /// Piston force.
        let F_q: "lb" = q * A;
        eq q { rate P - q - der(x_p); }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        include Plate;
        include Push;
        connect x_p = x, th_p = th;
    }
}

fn main() {}
