//! The normal form of the generalized Hopf (Bautin) bifurcation in Cartesian coordinates: the
//! Hopf normal form with a cubic and a quintic radial term and a cubic frequency shift. In polar
//! coordinates `x = r cos θ`, `y = r sin θ`
//!
//! ```text
//! ṙ = μ r + l r³ + c5 r⁵,     θ̇ = ω + b r²
//! ```
//!
//! so every periodic orbit is a circle of radius `r` with `μ + l r² + c5 r⁴ = 0`, period
//! `2π / (ω + b r²)` and nontrivial Floquet multiplier `exp(T · (μ + 3 l r² + 5 c5 r⁴))`
//! ([`Bautin::cycles`]). The equilibrium `x = y = 0` has the eigenvalues `μ ± iω`: a Hopf
//! point at `μ = 0` with eigenvector `(1, −i)`; in Kuznetsov's normalization the first
//! Lyapunov coefficient is `l₁ = l/ω`. With `c5 = 0`, `l < 0` is supercritical (stable cycles
//! of radius `√(−μ/l)` for `μ > 0`), `l > 0` subcritical (unstable ones for `μ < 0`); `l > 0`
//! with `c5 < 0` turns the unstable branch around at a fold of cycles at `μ = l²/(4 c5) < 0`,
//! `r² = −l/(2 c5)`, beyond which (larger r) the cycle is stable.

squeal_model_dsl::model! {
    /// Bautin normal form (Hopf with cubic and quintic radial terms, cubic frequency shift)
    pub model Bautin {
        name = "bautin";
        params {
            /// real part of the equilibrium's eigenvalues (the distance from the Hopf point)
            mu: "1/s" = 0.04 (finite),
            /// imaginary part of the equilibrium's eigenvalues
            omega: "rad/s" = 2.0 (positive),
            /// cubic radial coefficient (< 0 supercritical, > 0 subcritical)
            l: "1/(in^2*s)" = -1.0 (finite),
            /// cubic frequency shift
            b: "rad/(in^2*s)" = 0.5 (finite),
            /// quintic radial coefficient
            c5: "1/(in^4*s)" = 0.0 (finite),
        }
        states {
            /// first coordinate
            x: "in",
            /// second coordinate
            y: "in",
        }
        /// squared radius
        let r2: "in^2" = x^2 + y^2;
        eq x { rate mu * x - omega * y + (l * x - b * y) * r2 + c5 * x * r2^2; }
        eq y { rate omega * x + mu * y + (l * y + b * x) * r2 + c5 * y * r2^2; }
        analysis {
            signal = x;
        }
    }
}

/// A periodic orbit of [`Bautin`] in closed form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalFormCycle {
    /// Radius `r` (in); the amplitude of `x` and of `y`.
    pub radius: f64,
    /// Period `2π / (ω + b r²)` (s).
    pub period: f64,
    /// The nontrivial Floquet multiplier `exp(T (μ + 3 l r² + 5 c5 r⁴))`.
    pub multiplier: f64,
}

impl Bautin {
    /// The periodic orbits at `p`: every positive root `r²` of `μ + l r² + c5 r⁴ = 0`, smallest
    /// first.
    pub fn cycles(p: &BautinParams) -> Vec<NormalFormCycle> {
        let roots: Vec<f64> = if p.c5 == 0.0 {
            if p.l == 0.0 {
                Vec::new()
            } else {
                vec![-p.mu / p.l]
            }
        } else {
            let disc = p.l * p.l - 4.0 * p.c5 * p.mu;
            if disc < 0.0 {
                Vec::new()
            } else {
                let s = disc.sqrt();
                vec![(-p.l - s) / (2.0 * p.c5), (-p.l + s) / (2.0 * p.c5)]
            }
        };
        let mut r2: Vec<f64> = roots.into_iter().filter(|&r2| r2 > 0.0).collect();
        r2.sort_by(f64::total_cmp);
        r2.into_iter()
            .map(|r2| {
                let period = 2.0 * std::f64::consts::PI / (p.omega + p.b * r2);
                NormalFormCycle {
                    radius: r2.sqrt(),
                    period,
                    multiplier: (period * (p.mu + 3.0 * p.l * r2 + 5.0 * p.c5 * r2 * r2)).exp(),
                }
            })
            .collect()
    }
}
