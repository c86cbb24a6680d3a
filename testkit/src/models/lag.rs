//! Oscillator with a first-order lag state, block triangular with exactly known eigenvalues:
//! `m q̈ = −k q − c q̇`, `τ ż = q − z`, so `λ = (−c ± √(c² − 4mk)) / 2m` and `λ = −1/τ`. `c` may be
//! negative (an unstable linear model for growth-rate tests).

squeal_model_dsl::model! {
    /// oscillator with a first-order lag
    pub model Lag {
        name = "lag";
        params {
            /// mass
            m: "lb*s^2/in" = 0.2 (positive),
            /// spring
            k: "lb/in" = 8.0e4 (positive),
            /// damper (may be negative)
            c: "lb*s/in" = 1.0 (finite),
            /// lag time constant
            tau: "s" = 0.01 (positive),
        }
        dofs { q: translation }
        states { z: "in" }
        eq q { mass m; spring k; damper c; }
        eq z { rate (q - z) / tau; }
    }
}

impl Lag {
    /// The exact eigenvalues: the oscillator's complex pair, then `−1/τ` (panics if `p` is
    /// overdamped).
    pub fn exact_eigenvalues(p: &LagParams) -> [(f64, f64); 3] {
        let disc = p.c * p.c - 4.0 * p.m * p.k;
        assert!(disc < 0.0);
        let (re, im) = (-p.c / (2.0 * p.m), (-disc).sqrt() / (2.0 * p.m));
        [(re, im), (re, -im), (-1.0 / p.tau, 0.0)]
    }
}
