//! Closed-form integrals of a contact-stress polynomial over the friction annulus.
//!
//! The stress F̂n(x, ẋ) (paper Eq. 3, here any polynomial in x and ẋ) is evaluated at the local
//! relative displacement and velocity of Eqs. 5–6,
//!
//! ```text
//! x(r, θ) = a − r sinθ · b,      ẋ(r, θ) = ȧ − r sinθ · ḃ,
//! a = x_stator − x_rotor,        b = φ_stator − φ_rotor,
//! ```
//!
//! and integrated over R_i ≤ r ≤ R_o, 0 ≤ θ < 2π:
//!
//! ```text
//! F_n = ∬ F̂n r dr dθ                     (Eq. 7)
//! T   = sgn · μ ∬ F̂n r² dr dθ            (Eq. 9; this module returns the integral without sgn·μ)
//! M_b = + ∬ F̂n r² sinθ dr dθ              (Eq. 10 with the sign of Eq. 12, docs/errata.md)
//! ```
//!
//! with ∫₀^{2π} sin^k θ dθ = 2π (k−1)!!/k!! for even k (0 for odd k) and
//! ∫ r^n dr = (R_o^{n+1} − R_i^{n+1})/(n+1) = A_{n+1} / (π (n+1)), A_k = π(R_o^k − R_i^k).
//! For the cubic in x this reproduces the corrected Eqs. 11–13.

use super::poly::{Atom, Coef, Poly, Rational};
use std::ops::Mul;

/// Index of a, b, ȧ, ḃ in the exponent vector of the integrated polynomials.
pub const VAR_A: usize = 0;
pub const VAR_B: usize = 1;
pub const VAR_ADOT: usize = 2;
pub const VAR_BDOT: usize = 3;

/// The three annulus integrals as polynomials in (a, b, ȧ, ḃ) whose coefficients contain the
/// stress coefficients and the annulus constants [`Atom::Area`].
#[derive(Clone, Debug, PartialEq)]
pub struct Integrals {
    /// F_n = ∬ F̂n r dr dθ (Eq. 7).
    pub normal: Poly<4>,
    /// M_b = ∬ F̂n r² sinθ dr dθ (Eq. 10/12).
    pub moment: Poly<4>,
    /// ∬ F̂n r² dr dθ; the torque of Eq. 9 is `sgn · μ ·` this.
    pub torque: Poly<4>,
}

impl Integrals {
    /// Every annulus constant A_k that occurs.
    pub fn areas(&self) -> Vec<u32> {
        let mut v: Vec<u32> = [&self.normal, &self.moment, &self.torque]
            .iter()
            .flat_map(|p| p.terms.values())
            .flat_map(|c| c.terms.keys())
            .flat_map(|k| k.iter())
            .filter_map(|a| match a {
                Atom::Area(k) => Some(*k),
                Atom::Expr(_) | Atom::Geo(_) => None,
            })
            .collect();
        v.sort();
        v.dedup();
        v
    }
}

pub(crate) fn binomial(n: u32, k: u32) -> Rational {
    let mut r = Rational::one();
    for i in 0..k {
        r = r.mul(Rational::new((n - i) as i128, (i + 1) as i128));
    }
    r
}

/// `(1/π) ∫₀^{2π} sin^k θ dθ` = 2 (k−1)!!/k!! for even k, 0 for odd k.
pub fn sin_power_integral_over_pi(k: u32) -> Rational {
    if k % 2 == 1 {
        return Rational::zero();
    }
    let mut r = Rational::int(2);
    let mut j = k;
    while j >= 2 {
        r = r.mul(Rational::new((j - 1) as i128, j as i128));
        j -= 2;
    }
    r
}

/// Integrate the stress polynomial in (x, ẋ) (exponent vector `[i, j]` for x^i ẋ^j).
pub fn integrate(stress: &Poly<2>) -> Integrals {
    let mut out = Integrals {
        normal: Poly::zero(),
        moment: Poly::zero(),
        torque: Poly::zero(),
    };
    for (e, c) in &stress.terms {
        let (i, j) = (e[0], e[1]);
        // x^i ẋ^j = Σ_k Σ_l C(i,k) C(j,l) a^{i−k} ȧ^{j−l} (−r s b)^k (−r s ḃ)^l, s = sinθ
        for k in 0..=i {
            for l in 0..=j {
                let m = k + l; // power of r·sinθ
                let sign = if m % 2 == 0 { 1 } else { -1 };
                let rat = binomial(i, k).mul(binomial(j, l)).mul(Rational::int(sign));
                let mut ev = [0u32; 4];
                ev[VAR_A] = i - k;
                ev[VAR_B] = k;
                ev[VAR_ADOT] = j - l;
                ev[VAR_BDOT] = l;
                // F_n: ∫ r^{m+1} dr ∫ s^m dθ = A_{m+2}/(π(m+2)) · π I_m
                let fs = sin_power_integral_over_pi(m);
                if !fs.is_zero() {
                    let f = rat.mul(fs).mul(Rational::new(1, (m + 2) as i128));
                    out.normal
                        .add_term(ev, c.mul(&Coef::atom(Atom::Area(m + 2))).scale(f));
                    let t = rat.mul(fs).mul(Rational::new(1, (m + 3) as i128));
                    out.torque
                        .add_term(ev, c.mul(&Coef::atom(Atom::Area(m + 3))).scale(t));
                }
                // M_b: ∫ r^{m+2} dr ∫ s^{m+1} dθ
                let ms = sin_power_integral_over_pi(m + 1);
                if !ms.is_zero() {
                    let f = rat.mul(ms).mul(Rational::new(1, (m + 3) as i128));
                    out.moment
                        .add_term(ev, c.mul(&Coef::atom(Atom::Area(m + 3))).scale(f));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_testkit::quadrature::gauss_legendre;
    use squeal_testkit::Rng;

    fn quad2(ri: f64, ro: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
        let gl = gauss_legendre(24);
        let mut s = 0.0;
        for &(xr, wr) in &gl {
            let r = 0.5 * (ro - ri) * xr + 0.5 * (ro + ri);
            for &(xt, wt) in &gl {
                let th = std::f64::consts::PI * (xt + 1.0);
                s += wr * wt * f(r, th);
            }
        }
        s * 0.5 * (ro - ri) * std::f64::consts::PI
    }

    /// A random dense polynomial of total degree `deg` in (x, ẋ), coefficient atoms Expr(0..).
    fn random_stress(deg: u32, with_velocity: bool, rng: &mut Rng) -> (Poly<2>, Vec<f64>) {
        let mut p = Poly::zero();
        let mut vals = Vec::new();
        for i in 0..=deg {
            for j in 0..=(deg - i) {
                if j > 0 && !with_velocity {
                    continue;
                }
                let id = vals.len();
                vals.push(rng.range(-2.0, 2.0));
                p.add_term([i, j], Coef::atom(Atom::Expr(id)));
            }
        }
        (p, vals)
    }

    #[test]
    fn sin_power_integrals() {
        assert_eq!(sin_power_integral_over_pi(0), Rational::int(2));
        assert_eq!(sin_power_integral_over_pi(1), Rational::zero());
        assert_eq!(sin_power_integral_over_pi(2), Rational::one());
        assert_eq!(sin_power_integral_over_pi(4), Rational::new(3, 4));
        assert_eq!(sin_power_integral_over_pi(6), Rational::new(5, 8));
    }

    #[test]
    fn annulus_integrals_equal_quadrature() {
        let mut rng = Rng(0x5eed_1998);
        for deg in 0..=5u32 {
            for with_velocity in [false, true] {
                for _trial in 0..4 {
                    let (stress, vals) = random_stress(deg, with_velocity, &mut rng);
                    let ri = rng.range(2.0, 5.0);
                    let ro = ri + rng.range(0.5, 4.0);
                    // keep r·b comparable to a so that all terms matter
                    let a = rng.range(-1.0, 1.0);
                    let b = rng.range(-0.2, 0.2);
                    let ad = rng.range(-1.0, 1.0);
                    let bd = rng.range(-0.2, 0.2);
                    let atom = |at: Atom| match at {
                        Atom::Expr(i) => vals[i],
                        Atom::Area(k) => {
                            std::f64::consts::PI * (ro.powi(k as i32) - ri.powi(k as i32))
                        }
                        Atom::Geo(_) => f64::NAN,
                    };
                    let integ = integrate(&stress);
                    let f_hat = |r: f64, th: f64| {
                        let x = a - r * th.sin() * b;
                        let xd = ad - r * th.sin() * bd;
                        stress.eval(&[x, xd], &atom)
                    };
                    let vars = [a, b, ad, bd];
                    let cases: [(&str, f64, f64); 3] = [
                        (
                            "normal",
                            integ.normal.eval(&vars, &atom),
                            quad2(ri, ro, |r, th| f_hat(r, th) * r),
                        ),
                        (
                            "moment",
                            integ.moment.eval(&vars, &atom),
                            quad2(ri, ro, |r, th| f_hat(r, th) * r * r * th.sin()),
                        ),
                        (
                            "torque",
                            integ.torque.eval(&vars, &atom),
                            quad2(ri, ro, |r, th| f_hat(r, th) * r * r),
                        ),
                    ];
                    // scale: the integral of |F̂n| r^2 bounds all three
                    let scale = quad2(ri, ro, |r, th| f_hat(r, th).abs() * r * r.max(1.0));
                    for (what, sym, num) in cases {
                        assert!(
                            (sym - num).abs() <= 1e-10 * scale.max(1e-300),
                            "{what}, degree {deg}, velocity {with_velocity}: symbolic {sym} vs quadrature {num}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn cubic_reproduces_corrected_eqs_11_to_13() {
        // stress K0 + K1 x + K2 x² + K3 x³ with atoms K0..K3 = Expr(0..3)
        let mut s = Poly::<2>::zero();
        for i in 0..4 {
            s.add_term([i, 0], Coef::atom(Atom::Expr(i as usize)));
        }
        let integ = integrate(&s);
        let a = |k| Atom::Area(k);
        let e = |i| Atom::Expr(i);
        let term = |atoms: &[Atom], r: Rational| {
            let mut v = atoms.to_vec();
            v.sort();
            let mut c = Coef::zero();
            c.terms.insert(v, r);
            c
        };
        // Eq. 11: F_n = K0 A2 + K1 A2 a + K2 A2 a² + K3 A2 a³ + ¼ K2 A4 b² + ¾ K3 A4 a b²
        let n = &integ.normal.terms;
        assert_eq!(n.len(), 6);
        assert_eq!(n[&[0, 0, 0, 0]], term(&[e(0), a(2)], Rational::one()));
        assert_eq!(n[&[1, 0, 0, 0]], term(&[e(1), a(2)], Rational::one()));
        assert_eq!(n[&[0, 2, 0, 0]], term(&[e(2), a(4)], Rational::new(1, 4)));
        assert_eq!(n[&[1, 2, 0, 0]], term(&[e(3), a(4)], Rational::new(3, 4)));
        // Eq. 12: M_b = −¼K1 A4 b − ½K2 A4 a b − ¾K3 A4 a² b − ⅛K3 A6 b³
        let m = &integ.moment.terms;
        assert_eq!(m.len(), 4);
        assert_eq!(m[&[0, 1, 0, 0]], term(&[e(1), a(4)], Rational::new(-1, 4)));
        assert_eq!(m[&[1, 1, 0, 0]], term(&[e(2), a(4)], Rational::new(-1, 2)));
        assert_eq!(m[&[2, 1, 0, 0]], term(&[e(3), a(4)], Rational::new(-3, 4)));
        assert_eq!(m[&[0, 3, 0, 0]], term(&[e(3), a(6)], Rational::new(-1, 8)));
        // Eq. 13 (corrected ⅕): ⅔A3(K0 + K1 a + K2 a² + K3 a³) + ⅕A5 b²(K2 + 3K3 a)
        let t = &integ.torque.terms;
        assert_eq!(t.len(), 6);
        assert_eq!(t[&[0, 0, 0, 0]], term(&[e(0), a(3)], Rational::new(2, 3)));
        assert_eq!(t[&[3, 0, 0, 0]], term(&[e(3), a(3)], Rational::new(2, 3)));
        assert_eq!(t[&[0, 2, 0, 0]], term(&[e(2), a(5)], Rational::new(1, 5)));
        assert_eq!(t[&[1, 2, 0, 0]], term(&[e(3), a(5)], Rational::new(3, 5)));
        assert_eq!(integ.areas(), vec![2, 3, 4, 5, 6]);
    }
}
