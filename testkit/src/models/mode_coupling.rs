//! The classical two-DOF mode-coupling (flutter) model of a pad on a disc (Hoffmann, Fischer,
//! Begout & Gaul, "A minimal model for studying properties of the mode-coupling type
//! instability in friction induced oscillations", Mech. Res. Commun. 29, 2002): a mass m with
//! a tangential DOF x and a normal DOF y, coupled by the structural stiffness block
//! [k11 kc; kc k22]; the contact spring k3 carries the normal load N = k3·y and friction adds
//! μ·N on the tangential DOF; an equal viscous damper c acts on both DOFs:
//!
//! ```text
//! m ẍ + c ẋ + k11 x + kc y        = μ k3 y
//! m ÿ + c ẏ + kc x + (k22 + k3) y = 0
//! ```
//!
//! The effective stiffness K_eff = [k11, kc − μk3; kc, k22 + k3] is non-symmetric. Without
//! damping the two modes merge and flutter beyond μ_c = kc/k3 + (k11 − k22 − k3)²/(4 kc k3)
//! ([`ModeCoupling::critical_mu`]). With the damper (proportional to M, so the modes of
//! m λ² + c λ + κ = 0 follow the eigenvalues κ of K_eff) a pair λ = iω crosses the imaginary
//! axis where κ = mω² − icω, i.e. at ([`ModeCoupling::hopf`])
//!
//! ```text
//! μ_H = μ_c + c² (k11 + k22 + k3) / (2 m kc k3),     ω_H = √((k11 + k22 + k3) / (2m)).
//! ```
//!
//! The model is linear: its first Lyapunov coefficient is 0.

squeal_model_dsl::model! {
    /// Two-DOF mode-coupling brake (pad on disc, friction-induced flutter).
    pub model ModeCoupling {
        name = "mode_coupling";

        params {
            /// Pad/disc modal mass.
            m: "lb*s^2/in" = 1.0 (positive),
            /// Tangential structural stiffness.
            k11: "lb/in" = 1.0e4 (positive),
            /// Normal structural stiffness.
            k22: "lb/in" = 8.0e3 (positive),
            /// Tangential–normal coupling stiffness (inclined support springs).
            kc: "lb/in" = 2.0e3,
            /// Contact (normal) stiffness.
            k3: "lb/in" = 5.0e3 (positive),
            /// Friction coefficient.
            mu: "-" = 0.3 (nonneg),
            /// Viscous damper on each DOF.
            c: "lb*s/in" = 0.0 (nonneg),
        }

        dofs {
            /// Tangential (sliding-direction) displacement.
            x: translation,
            /// Normal displacement (compression of the contact).
            y: translation,
        }

        /// Contact normal force.
        let N: "lb" = k3 * y;
        /// Friction force on the tangential DOF.
        let F_f: "lb" = mu * N;

        eq x {
            mass m;
            damper c;
            force F_f;
        }
        eq y {
            mass m;
            damper c;
            spring k3;
        }
        stiffness (x, y) = [k11, kc; kc, k22];
        analysis {
            sweep = (mu, 0, 1.5, 31);
            signal = y;
        }
    }
}

impl ModeCoupling {
    /// The flutter threshold of the undamped model: `μ_c = kc/k3 + (k11 − k22 − k3)²/(4 kc k3)`.
    pub fn critical_mu(p: &ModeCouplingParams) -> f64 {
        p.kc / p.k3 + (p.k11 - p.k22 - p.k3).powi(2) / (4.0 * p.kc * p.k3)
    }

    /// The Hopf point `(μ_H, ω_H)` of the damped model (module docs).
    pub fn hopf(p: &ModeCouplingParams) -> (f64, f64) {
        let s = p.k11 + p.k22 + p.k3;
        (
            Self::critical_mu(p) + p.c * p.c * s / (2.0 * p.m * p.kc * p.k3),
            (s / (2.0 * p.m)).sqrt(),
        )
    }
}
