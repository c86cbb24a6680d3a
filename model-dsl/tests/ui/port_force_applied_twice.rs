//! Port forces and reactions: a composite that applies a force the component already applies
//! through its ports (with its reaction) a second time, by `extend eq` and by `replace let`.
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
        dofs { /** Axial. */ x: translation, /** Housing. */ h: translation }
        /// Pressure force.
        let F: "lb" = P * A;
        eq x { mass m; force F; }
        eq h { mass m; spring 1.0; force -F; }
    }
    component
    /// A cavity between the plate and its housing.
    pub model Push {
        ports { /** Plate. */ x_p: translation, /** Housing. */ x_h: translation }
        params {
            /// Pressure.
            P: "psi" = 100.0 (nonneg),
            /// Area.
            A: "in^2" = 2.0 (positive),
        }
        states { /** Cavity pressure. */ q: "psi", init = P }
        /// Piston force.
        let F_q: "lb" = q * A;
        eq q { rate P - q - der(x_p) + der(x_h); }
        eq x_p { force F_q; }
        eq x_h { force -F_q; }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        include Plate;
        include Push;
        connect x_p = x, x_h = h;
        replace let F = F_q;
        extend eq x { force F_q; }
    }
}

fn main() {}
