//! A contact patch naming a rotor DOF that is not declared.
squeal_model_dsl::model! {
    /// Compile-fail case.
    pub model Case {
        name = "case";
        params {
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { q: translation, phi: rotation }
        contact pad {
            stator = (q, phi);
            rotor = (x_r, phi);
            annulus = 1.0..2.0;
            stress = k * x;
            friction = 0.4;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        eq q { mass m; spring k; force -F_n; }
        eq phi { mass m; spring k; force M_b + T; }
    }
}

fn main() {}
