//! Port forces and reactions: a component that pushes a plate through a port without the equal
//! and opposite force on the body it pushes against, and a port equation with a spring.
squeal_model_dsl::model! {
    component
    /// A cavity between a plate and a housing.
    pub model Push {
        export push_component;
        ports {
            /** Plate, axial. */ x_p: translation,
            /** Plate, yaw. */ th_p: rotation,
            /** Housing, axial. */ x_h: translation,
            /** Housing, yaw. */ th_h: rotation,
        }
        params {
            /// Supply pressure.
            P: "psi" = 100.0 (nonneg),
            /// Area.
            A: "in^2" = 2.0 (positive),
            /// Lever.
            r: "in" = 3.0 (positive),
            /// Stiffness.
            k: "lb/in" = 10.0 (positive),
        }
        states { /** Cavity pressure. */ q: "psi", init = P }
        /// Piston force on the plate.
        let F_q: "lb" = q * A;
        /// Piston moment on the plate.
        let M_q: "lb*in" = q * A * r;
        eq q { rate P - q - der(x_p) + der(x_h); }
        eq x_p { force F_q; }
        eq th_p { force M_q; }
        eq th_h { force -M_q; spring k; }
    }
}

fn main() {}
