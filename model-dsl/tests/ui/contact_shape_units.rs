//! Units of the new contact shapes: a line's law is a force per length (not a pressure), a
//! point's law a force, a sector's angles are dimensionless, and its friction force an lb.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Pressure stiffness.
            k: "lb/in^3" = 1.0 (positive),
            /// Pad angle written as a length.
            th_2: "in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Inertia.
            J: "lb*in*s^2" = 1.0 (positive),
        }
        dofs { z: translation, a: rotation, b: rotation }
        contact pad {
            faces = (z, a, b), (ground, ground, ground);
            sector = 1.0..2.0, 0.0..th_2;
            stress = k * x;
            friction = 0.4;
            normal = F_n;
            moments = (M_1, M_2);
            torque = T;
        }
        contact rail {
            faces = (z, a), (ground, ground);
            line = 0.0..1.0;
            law = k * x;
            friction = 0.4;
            normal = N_r;
            moment = M_r;
        }
        contact tip {
            point;
            faces = (z), (ground);
            law = k * x;
            friction = 0.4;
            normal = N_p;
            friction_force = F_p;
        }
        eq z { mass m; force -F_n - N_r - N_p; }
        eq a { mass J; force M_1 + M_r + F_p; }
        eq b { mass J; force M_2; }
    }
}

fn main() {}
