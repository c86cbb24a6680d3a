//! Nested composition: a component that includes itself through another (a cycle), and a
//! component that passes an inner port on to a port of its own of the other kind. Each is
//! reported once, where it is written.
squeal_model_dsl::model! {
    component
    /// Includes `B`, which includes it back.
    pub model A {
        include B;
        ports { /** Plate. */ x_a: translation }
        connect x_b = x_a;
    }
    component
    /// Includes `A`.
    pub model B {
        include A;
        ports { /** Plate. */ x_b: translation }
        connect x_a = x_b;
    }
    component
    /// A dashpot on the DOF it reads.
    pub model Inner {
        ports { /** The DOF damped. */ x_i: translation }
        params {
            /// Dashpot rate.
            c: "lb*s/in" = 7.0 (nonneg),
        }
        /// Dashpot force.
        let F_d: "lb" = -c * der(x_i);
    }
    component
    /// Passes the dashpot's translation port on as a rotation.
    pub model Mid {
        include Inner;
        ports { /** Yaw. */ th_m: rotation }
        connect x_i = th_m;
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        include A;
        include Mid;
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Inertia.
            I: "lb*in*s^2" = 1.0 (positive),
        }
        dofs { /** Plate. */ x: translation, /** Yaw. */ th: rotation }
        eq x { mass m; }
        eq th { mass I; }
        connect x_a = x, th_m = th;
    }
}

fn main() {}
