//! Face DOFs of the wrong kind: a tilt that is a translation, a normal approach that is a
//! rotation, and a face with the wrong number of DOFs for its shape.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lb/in^3" = 1.0 (positive),
            /// Point stiffness.
            k_p: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { z: translation, w: translation, a: rotation }
        contact pad {
            faces = (z, a, w), (ground, ground, ground);
            sector = 1.0..2.0, 0.0..1.0;
            stress = k * x;
            friction = 0.4;
            normal = F_n;
            moments = (M_1, M_2);
            torque = T;
        }
        contact tip {
            point;
            faces = (a), (ground);
            law = k_p * x;
            friction = 0.4;
            normal = N;
        }
        contact tip2 {
            point;
            faces = (z, a), (w);
            law = k_p * x;
            friction = 0.4;
            normal = N_2;
        }
        eq z { mass m; force -F_n - N_2; }
        eq w { mass m; force M_2 + N_2; }
        eq a { mass m; force M_1 - N; }
    }
}

fn main() {}
