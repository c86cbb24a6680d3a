//! Composition: an unknown instance, a shared DOF that does not exist, an override of an
//! unknown parameter, a member the instance does not have, and a shared parameter written with
//! an instance prefix — all reported at once.
squeal_model_dsl::model! {
    component
    /// A two-DOF wheel whose rod loads a lug.
    pub model Wheel {
        name = "wheel";
        params {
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Rod stiffness.
            k: "lb/in" = 10.0 (positive),
        }
        dofs { y: translation, lug: translation }
        /// Rod load.
        let F: "lb" = k * (y - lug);
        eq y { mass m; force -F; }
        eq lug { mass m; force F; }
    }
    /// Compile-fail case.
    pub model Case {
        name = "case";
        instance fore = Wheel;
        instance aft = Wheel;
        shared lugg;
        own kk;
        eq lug { mass m; force fore.F + rear.F + aft.G + fore.m; }
    }
}

fn main() {}
