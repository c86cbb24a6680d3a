//! A host with no rotation DOF includes a component with yaw ports and leaves them out: the
//! error names the ports, the moments the component applies there, and the two ways to
//! connect them (a DOF, or `ground`). There is no way to leave a port unconnected
//! (model-dsl/README.md, "Ports that a host does not have").
squeal_model_dsl::model! {
    component
    /// A cavity between a plate and its housing that yaw.
    pub model Cavity {
        ports {
            /// Plate, axial.
            x_p: translation,
            /// Plate, yaw.
            th_p: rotation,
            /// Housing, axial.
            x_h: translation,
            /// Housing, yaw.
            th_h: rotation,
        }
        params {
            /// Supply pressure.
            P: "psi" = 300.0 (nonneg),
            /// Piston area.
            A: "in^2" = 2.0 (positive),
            /// Lever arm.
            r: "in" = 4.0 (positive),
        }
        /// Piston force.
        let F_q: "lb" = P * A;
        /// Piston moment.
        let M_q: "lb*in" = -P * A * r;
        eq x_p { force F_q; }
        eq th_p { force M_q; }
        eq x_h { force -F_q; }
        eq th_h { force -M_q; }
    }
    /// Compile-fail case: the plate only translates.
    pub model Case {
        name = "case";
        include Cavity;
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { /** Plate. */ x: translation }
        eq x { mass m; }
        connect x_p = x, x_h = ground;
    }
}

fn main() {}
