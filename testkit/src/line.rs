//! Closed forms of laminar oscillating flow in a round rigid pipe (Womersley) and of a uniform
//! hydraulic transmission line, the references the hydraulic models' unsteady friction and
//! supply line are checked against (docs/hydraulics.md §2–§3).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A complex number (the test kit needs nothing but std).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cx {
    pub re: f64,
    pub im: f64,
}

impl Cx {
    pub const fn new(re: f64, im: f64) -> Self {
        Cx { re, im }
    }
    pub fn real(re: f64) -> Self {
        Cx { re, im: 0.0 }
    }
    pub fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }
    /// The principal square root.
    pub fn sqrt(self) -> Self {
        let r = self.norm();
        if r == 0.0 {
            return Cx::real(0.0);
        }
        let re = ((r + self.re) / 2.0).sqrt();
        let im = ((r - self.re) / 2.0).sqrt();
        Cx::new(re, if self.im < 0.0 { -im } else { im })
    }
    pub fn exp(self) -> Self {
        let m = self.re.exp();
        Cx::new(m * self.im.cos(), m * self.im.sin())
    }
    pub fn tanh(self) -> Self {
        // (1 − e^{−2z}) / (1 + e^{−2z}) for Re z ≥ 0 (no overflow), odd otherwise
        if self.re < 0.0 {
            return -(-self).tanh();
        }
        let e = (Cx::real(-2.0) * self).exp();
        (Cx::real(1.0) - e) / (Cx::real(1.0) + e)
    }
}

impl Add for Cx {
    type Output = Cx;
    fn add(self, o: Cx) -> Cx {
        Cx::new(self.re + o.re, self.im + o.im)
    }
}
impl Sub for Cx {
    type Output = Cx;
    fn sub(self, o: Cx) -> Cx {
        Cx::new(self.re - o.re, self.im - o.im)
    }
}
impl Mul for Cx {
    type Output = Cx;
    fn mul(self, o: Cx) -> Cx {
        Cx::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl Div for Cx {
    type Output = Cx;
    fn div(self, o: Cx) -> Cx {
        let d = o.re * o.re + o.im * o.im;
        Cx::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
}
impl Neg for Cx {
    type Output = Cx;
    fn neg(self) -> Cx {
        Cx::new(-self.re, -self.im)
    }
}

/// J₁(z)/J₀(z) for complex z, by the backward recurrence of the ratios r_n = J_n/J_{n−1} =
/// 1/(2n/z − r_{n+1}) (the continued fraction of the minimal solution, stable for every z),
/// started at r_N = 0 far beyond |z|.
pub fn bessel_j1_over_j0(z: Cx) -> Cx {
    let n_max = (z.norm() as usize) + 80;
    let mut r = Cx::real(0.0);
    for n in (1..=n_max).rev() {
        r = Cx::real(1.0) / (Cx::real(2.0 * n as f64) / z - r);
    }
    r
}

/// Laminar pressure drop per unit length over ρ times the mean velocity, for a mean velocity
/// varying as e^{st} in a rigid round pipe of radius `radius` (Womersley's solution of the
/// unsteady Navier–Stokes equations for fully developed flow):
/// (Δp/L) / (ρ V̄) = s / (1 − 2 J₁(κ)/(κ J₀(κ))), κ² = −s R²/ν. Its limits are
/// 8ν/R² + (4/3) s (Poiseuille and the parabolic profile's inertia) as s → 0 and
/// s + 2√(sν)/R + 3ν/R² (a thin Stokes layer) as |s| → ∞.
pub fn womersley_impedance(s: Cx, radius: f64, nu: f64) -> Cx {
    let kappa = (Cx::real(-radius * radius / nu) * s).sqrt();
    if kappa.norm() < 1e-6 {
        return Cx::real(8.0 * nu / (radius * radius)) + Cx::real(4.0 / 3.0) * s;
    }
    let ratio = Cx::real(2.0) * bessel_j1_over_j0(kappa) / kappa;
    s / (Cx::real(1.0) - ratio)
}

/// Input admittance Q/p at the open end of a uniform line of length `len` whose far end is
/// blocked, from its series impedance `z` and shunt admittance `y` per unit length (pressure per
/// flow per length, flow per pressure per length): Y = tanh(Γ L)/Z_c, Γ = √(z y), Z_c = √(z/y).
pub fn blocked_line_admittance(z: Cx, y: Cx, len: f64) -> Cx {
    let gamma = (z * y).sqrt();
    let zc = (z / y).sqrt();
    (gamma * Cx::real(len)).tanh() / zc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J₁/J₀ against the power series at small and moderate |z| (where the series is accurate),
    /// and the Womersley impedance against its two limits.
    #[test]
    fn bessel_ratio_and_womersley_limits() {
        let series = |z: Cx, order: u32| -> Cx {
            // J_n(z) = Σ_k (−1)^k (z/2)^{2k+n} / (k! (k+n)!)
            let h = Cx::real(0.5) * z;
            let h2 = h * h;
            let mut term = if order == 0 { Cx::real(1.0) } else { h };
            let mut sum = term;
            for k in 1..80u32 {
                term = term * h2 / Cx::real(-(f64::from(k) * f64::from(k + order)));
                sum = sum + term;
            }
            sum
        };
        for z in [
            Cx::new(0.3, 0.1),
            Cx::new(2.0, -1.5),
            Cx::new(-3.5, 4.0),
            Cx::new(7.0, 7.0),
        ] {
            let want = series(z, 1) / series(z, 0);
            let got = bessel_j1_over_j0(z);
            assert!(
                (got - want).norm() <= 1e-12 * want.norm(),
                "{z:?}: {got:?} vs {want:?}"
            );
        }
        let (r, nu) = (0.125, 0.0171);
        // low frequency: Poiseuille + 4/3 of the plug-flow inertia
        let s = Cx::new(0.0, 1e-3 * nu / (r * r));
        let z = womersley_impedance(s, r, nu);
        let want = Cx::real(8.0 * nu / (r * r)) + Cx::real(4.0 / 3.0) * s;
        assert!((z - want).norm() <= 1e-6 * want.norm(), "{z:?} vs {want:?}");
        // high frequency (Wo = 200): s + (2/R)√(sν) + 3ν/R² (+ O(Wo⁻¹ ν/R²)), from the
        // asymptotic series of I₁/I₀ (κ = i R √(s/ν))
        let w = 4.0e4 * nu / (r * r);
        let s = Cx::new(0.0, w);
        let z = womersley_impedance(s, r, nu);
        let want = s + Cx::real(2.0 / r) * (s * Cx::real(nu)).sqrt() + Cx::real(3.0 * nu / (r * r));
        assert!(
            (z - want).norm() <= 1e-3 * (z - s).norm(),
            "{z:?} vs {want:?}"
        );
    }

    /// A lossless line (real z = ρ s/A, y = A s/B) blocked at the far end has the admittance
    /// (A/(ρ c)) · i tan(ωL/c), infinite at the quarter-wave frequency c/(4L).
    #[test]
    fn lossless_blocked_line_is_the_quarter_wave_resonator() {
        let (rho, a, b, len): (f64, f64, f64, f64) = (9.357e-5, 0.0767, 5.0e4, 60.0);
        let c = (b / rho).sqrt();
        for f in [10.0, 50.0, 90.0] {
            let s = Cx::new(0.0, 2.0 * std::f64::consts::PI * f);
            let z = Cx::real(rho / a) * s;
            let y = Cx::real(a / b) * s;
            let got = blocked_line_admittance(z, y, len);
            let want = Cx::new(0.0, a / (rho * c) * (s.im * len / c).tan());
            assert!(
                (got - want).norm() <= 1e-10 * want.norm(),
                "{f} Hz: {got:?} vs {want:?}"
            );
        }
    }
}
