//! Keys that do not belong to the shape: a point with a `stress`, a sector with a `mode`, a
//! `fraction` and one `moment`, a line with a `torque`, an annulus with a friction force, and a
//! contact with two shapes.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lb/in^3" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Contact law.
            contact_mode: "-" = 0.0,
        }
        dofs { z: translation, a: rotation, b: rotation }
        contact tip {
            point;
            faces = (z), (ground);
            stress = k * x;
            friction = 0.4;
            normal = N;
        }
        contact pad {
            faces = (z, a, b), (ground, ground, ground);
            sector = 1.0..2.0, 0.0..1.0;
            stress = k * x;
            friction = 0.4;
            normal = F_n;
            moment = M_1;
            torque = T;
            mode = contact_mode;
            fraction = f_pad;
        }
        contact rail {
            faces = (z, a), (ground, ground);
            line = 0.0..1.0;
            law = k * x;
            friction = 0.4;
            normal = N_r;
            torque = T_r;
        }
        contact ring {
            faces = (z, a), (ground, ground);
            annulus = 1.0..2.0;
            stress = k * x;
            friction = 0.4;
            normal = N_a;
            moment = M_a;
            torque = T_a;
            friction_force = F_a;
        }
        contact both {
            faces = (z, a), (ground, ground);
            annulus = 1.0..2.0;
            line = 0.0..1.0;
            stress = k * x;
            friction = 0.4;
            normal = N_b;
            moment = M_b;
            torque = T_b;
        }
        eq z { mass m; force -N; }
        eq a { mass m; }
        eq b { mass m; }
    }
}

fn main() {}
