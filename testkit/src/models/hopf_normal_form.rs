//! The Hopf normal form in the plane, with optional quadratic terms and an attracting third
//! direction, whose first Lyapunov coefficient is known in closed form:
//!
//! ```text
//! ẋ = μ x − ω y + a (x² + y²) x − b (x² + y²) y + f20 x² + f11 x y + f02 y² + d_w x w
//! ẏ = ω x + μ y + b (x² + y²) x + a (x² + y²) y + g20 x² + g11 x y + g02 y²
//! ẇ = −κ w + c_w (x² + y²)
//! ```
//!
//! The origin is an equilibrium for every parameter value; its eigenvalues are μ ± iω and −κ, so
//! a Hopf bifurcation occurs at μ = 0 with frequency ω. Without the quadratic and `w` terms
//! (their default, 0) this is the normal form ż = (μ + iω) z + (a + i b)|z|² z of z = x + iy.
//! The coefficient of the cubic term of the amplitude equation ṙ = μ r + a_GH r³ is
//! (Guckenheimer & Holmes, *Nonlinear Oscillations*, Eq. 3.4.11, with the slave direction `w`
//! eliminated on its centre manifold w = (c_w/κ)(x² + y²))
//!
//! ```text
//! a_GH = a + d_w c_w / (2κ) + [f11 (f20 + f02) − g11 (g20 + g02) − 2 f20 g20 + 2 f02 g02] / (8ω)
//! ```
//!
//! and Kuznetsov's first Lyapunov coefficient l₁ = Re c₁/ω with the critical eigenvector
//! normalised to ⟨q, q⟩ = 1 (q = (1, −i, 0)/√2, so that z = √2 w and c₁ = 2 a_GH) is
//! [`HopfNormalForm::l1`] = 2 a_GH / ω: negative (supercritical, a stable cycle of radius
//! √(−μ/a_GH) for μ > 0) or positive (subcritical).

squeal_model_dsl::model! {
    /// planar Hopf normal form with quadratic terms and a slave direction
    pub model HopfNormalForm {
        name = "hopf_normal_form";
        params {
            /// growth rate of the linear part (the bifurcation parameter)
            mu: "1/s" = -0.5 (finite),
            /// frequency of the linear part
            omega: "rad/s" = 2.0 (positive),
            /// real part of the cubic coefficient
            a: "1/s" = -1.0 (finite),
            /// imaginary part of the cubic coefficient
            b: "1/s" = 0.5 (finite),
            /// x² in ẋ
            f20: "1/s" = 0.0 (finite),
            /// x y in ẋ
            f11: "1/s" = 0.0 (finite),
            /// y² in ẋ
            f02: "1/s" = 0.0 (finite),
            /// x² in ẏ
            g20: "1/s" = 0.0 (finite),
            /// x y in ẏ
            g11: "1/s" = 0.0 (finite),
            /// y² in ẏ
            g02: "1/s" = 0.0 (finite),
            /// decay rate of the slave direction w
            kappa: "1/s" = 3.0 (positive),
            /// forcing of w by x² + y²
            c_w: "1/s" = 0.0 (finite),
            /// feedback of x w into ẋ
            d_w: "1/s" = 0.0 (finite),
        }
        states {
            /// first coordinate of the plane
            x: "-",
            /// second coordinate of the plane
            y: "-",
            /// attracting slave direction
            w: "-",
        }
        let r2: "-" = x^2 + y^2;
        eq x { rate mu * x - omega * y + a * r2 * x - b * r2 * y + f20 * x^2 + f11 * x * y + f02 * y^2 + d_w * x * w; }
        eq y { rate omega * x + mu * y + b * r2 * x + a * r2 * y + g20 * x^2 + g11 * x * y + g02 * y^2; }
        eq w { rate -kappa * w + c_w * r2; }
        analysis {
            sweep = (mu, -1, 1, 21);
            signal = x;
        }
    }
}

impl HopfNormalForm {
    /// The closed-form amplitude coefficient a_GH of ṙ = μ r + a_GH r³ (module docs).
    pub fn a_gh(p: &HopfNormalFormParams) -> f64 {
        p.a + p.d_w * p.c_w / (2.0 * p.kappa)
            + (p.f11 * (p.f20 + p.f02) - p.g11 * (p.g20 + p.g02) - 2.0 * p.f20 * p.g20
                + 2.0 * p.f02 * p.g02)
                / (8.0 * p.omega)
    }

    /// Kuznetsov's first Lyapunov coefficient at μ = 0 with ⟨q, q⟩ = 1: 2 a_GH / ω.
    pub fn l1(p: &HopfNormalFormParams) -> f64 {
        2.0 * Self::a_gh(p) / p.omega
    }
}
