//! Damped chain of 3 equal masses between two walls with stiffness-proportional damping:
//! `M = m I`, `K = k L`, `C = c L`, `L = tridiag(−1, 2, −1)`. The modal frequencies are
//! `ω_j² = (k/m) μ_j` with `μ_j = 4 sin²(jπ/8)`, `j = 1..3`, from `λ² + (c/m) μ_j λ + (k/m) μ_j = 0`;
//! a constant force `f0` on mass 0 gives the operating point `q = K⁻¹ f0 e0`.

squeal_model_dsl::model! {
    /// 3-mass damped chain
    pub model Chain {
        name = "chain";
        params {
            /// mass
            m: "lb*s^2/in" = 0.5 (positive),
            /// spring
            k: "lb/in" = 2.0e5 (positive),
            /// damper
            c: "lb*s/in" = 20.0 (nonneg),
            /// force on mass 0
            f0: "lb" = 100.0 (finite),
        }
        dofs {
            /// mass 0
            q0: translation,
            /// mass 1
            q1: translation,
            /// mass 2
            q2: translation,
        }
        eq q0 { mass m; force f0; }
        eq q1 { mass m; }
        eq q2 { mass m; }
        stiffness (q0, q1, q2) = [2.0 * k, -k, 0.0; -k, 2.0 * k, -k; 0.0, -k, 2.0 * k];
        damping (q0, q1, q2) = [2.0 * c, -c, 0.0; -c, 2.0 * c, -c; 0.0, -c, 2.0 * c];
    }
}

impl Chain {
    /// `L = tridiag(−1, 2, −1)`: `K = k L`, `C = c L`.
    pub fn laplacian() -> [[f64; 3]; 3] {
        [[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]]
    }

    /// The exact eigenvalues (3 complex pairs, or real pairs where overdamped) for `p`.
    pub fn exact_eigenvalues(p: &ChainParams) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for j in 1..=3 {
            let mu = 4.0 * (j as f64 * std::f64::consts::PI / 8.0).sin().powi(2);
            let b = p.c / p.m * mu;
            let w2 = p.k / p.m * mu;
            let disc = b * b / 4.0 - w2;
            if disc < 0.0 {
                out.push((-b / 2.0, (-disc).sqrt()));
                out.push((-b / 2.0, -(-disc).sqrt()));
            } else {
                out.push((-b / 2.0 + disc.sqrt(), 0.0));
                out.push((-b / 2.0 - disc.sqrt(), 0.0));
            }
        }
        out
    }
}
