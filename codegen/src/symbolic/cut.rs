//! The stress polynomial in powers of `y = r sinθ`, for the compression-only contact
//! (docs/contact.md).
//!
//! With `x = a − b·y` and `ẋ = ȧ − ḃ·y` (paper Eqs. 5–6) a stress polynomial F̂n(x, ẋ) is a
//! polynomial in `y` alone,
//!
//! ```text
//! F̂n(a − b y, ȧ − ḃ y) = Σ_k p_k y^k,
//! x^i ẋ^j = Σ_{k ≤ i, l ≤ j} C(i,k) C(j,l) a^{i−k} ȧ^{j−l} (−b)^k (−ḃ)^l y^{k+l},
//! ```
//!
//! whose coefficients `p_k` are polynomials in (a, b, ȧ, ḃ). Over the compressed part of the
//! annulus, `F_n = Σ p_k Y_k`, `M_b = Σ p_k Y_{k+1}`, `T/(sgn·μ) = Σ p_k Z_k` with the cut-annulus
//! moments `Y_k = ∬_{x>0} y^k dA`, `Z_k = ∬_{x>0} y^k r dA` that `squeal_runtime::cut_annulus`
//! computes at run time.

use super::annulus::{binomial, VAR_A, VAR_ADOT, VAR_B, VAR_BDOT};
use super::poly::{Poly, Rational};
use std::ops::Mul;

/// `p_k`, k = 0 ..= total degree of the stress (index k of the result).
pub fn y_expansion(stress: &Poly<2>) -> Vec<Poly<4>> {
    let mut out = vec![Poly::zero(); stress.degree() as usize + 1];
    for (e, c) in &stress.terms {
        let (i, j) = (e[0], e[1]);
        for k in 0..=i {
            for l in 0..=j {
                let m = k + l;
                let sign = if m % 2 == 0 { 1 } else { -1 };
                let rat = binomial(i, k).mul(binomial(j, l)).mul(Rational::int(sign));
                let mut ev = [0u32; 4];
                ev[VAR_A] = i - k;
                ev[VAR_B] = k;
                ev[VAR_ADOT] = j - l;
                ev[VAR_BDOT] = l;
                out[m as usize].add_term(ev, c.scale(rat));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::poly::{Atom, Coef};

    #[test]
    fn expansion_reproduces_the_stress_at_every_y() {
        // F̂n = 2 + 3x − x²ẋ + 5ẋ³ at (a, b, ȧ, ḃ) and several y
        let mut st = Poly::<2>::zero();
        st.add_term([0, 0], Coef::atom(Atom::Expr(0)));
        st.add_term([1, 0], Coef::rational(Rational::int(3)));
        st.add_term([2, 1], Coef::rational(Rational::int(-1)));
        st.add_term([0, 3], Coef::atom(Atom::Expr(1)));
        let vals = |at: Atom| match at {
            Atom::Expr(0) => 2.0,
            Atom::Expr(1) => 5.0,
            _ => f64::NAN,
        };
        let p = y_expansion(&st);
        assert_eq!(p.len(), 4);
        let v = [0.3, -0.7, 1.1, 0.4];
        for y in [-2.0, -0.5, 0.0, 0.25, 1.5] {
            let (x, xd) = (v[0] - v[1] * y, v[2] - v[3] * y);
            let want = st.eval(&[x, xd], &vals);
            let got: f64 = p
                .iter()
                .enumerate()
                .map(|(k, pk)| pk.eval(&v, &vals) * f64::powi(y, k as i32))
                .sum();
            assert!((got - want).abs() < 1e-13 * want.abs().max(1.0), "y = {y}");
        }
    }
}
