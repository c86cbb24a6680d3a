//! A contact whose stress polynomial is empty.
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
        dofs { q: translation, phi: rotation, r: translation, psi: rotation }
        contact pad {
            stator = (q, phi);
            rotor = (r, psi);
            annulus = 1.0..2.0;
            stress = ;
            friction = 0.4;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        eq q { mass m; spring k; }
        eq phi { mass m; spring k; }
        eq r { mass m; spring k; }
        eq psi { mass m; spring k; }
    }
}

fn main() {}
