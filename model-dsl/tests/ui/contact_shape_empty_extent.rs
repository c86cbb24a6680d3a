//! A pad sector whose angles are written the wrong way round, and a line of zero length.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lb/in^3" = 1.0 (positive),
            /// Line stiffness.
            k_l: "lb/in^2" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { z: translation, a: rotation, b: rotation }
        contact pad {
            faces = (z, a, b), (ground, ground, ground);
            sector = 1.0..2.0, 1.2..0.4;
            stress = k * x;
            friction = 0.4;
            normal = F_n;
            moments = (M_1, M_2);
            torque = T;
        }
        contact rail {
            faces = (z, a), (ground, ground);
            line = 0.5..0.5;
            law = k_l * x;
            friction = 0.4;
            normal = N;
            moment = M;
        }
        eq z { mass m; force -F_n - N; }
        eq a { mass m; force M_1 + M; }
        eq b { mass m; force M_2; }
    }
}

fn main() {}
