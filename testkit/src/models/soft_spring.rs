//! A mass on a softening spring under a static load, whose equilibria fold (a saddle-node) at
//! a load known in closed form:
//!
//! ```text
//! m q̈ + c q̇ + k q − k3 q³ = F
//! ```
//!
//! Equilibria solve k q − k3 q³ = F. The load is largest, F* = (2k/3)·√(k/(3 k3)), at
//! q* = √(k/(3 k3)), where dF/dq = k − 3 k3 q² = 0: the stable branch (q < q*, eigenvalues
//! −c/2m ± i√(…)) and the unstable one (q* < q < √(k/k3), one positive real eigenvalue) merge
//! there and no equilibrium exists for F > F* ([`SoftSpring::fold`]).

squeal_model_dsl::model! {
    /// mass on a softening spring under a load (fold of equilibria)
    pub model SoftSpring {
        name = "soft_spring";
        params {
            /// mass
            m: "lb*s^2/in" = 1.0 (positive),
            /// damper
            c: "lb*s/in" = 0.5 (nonneg),
            /// linear spring
            k: "lb/in" = 3.0 (positive),
            /// softening cubic spring
            k3: "lb/in^3" = 1.0 (positive),
            /// static load
            F: "lb" = 0.5 (finite),
        }
        dofs {
            /// displacement
            q: translation,
        }
        /// spring force
        let F_s: "lb" = k * q - k3 * q^3;
        eq q { mass m; damper c; spring k; force k3 * q^3 + F; }
        analysis {
            sweep = (F, 0, 3, 31);
            signal = q;
        }
    }
}

impl SoftSpring {
    /// The fold `(F*, q*)` of the equilibria: `F* = (2k/3)·√(k/(3k3))`, `q* = √(k/(3k3))`.
    pub fn fold(p: &SoftSpringParams) -> (f64, f64) {
        let q = (p.k / (3.0 * p.k3)).sqrt();
        (p.k * q - p.k3 * q.powi(3), q)
    }
}
