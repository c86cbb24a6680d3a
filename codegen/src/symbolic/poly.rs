//! Multivariate polynomials with exact rational coefficients over symbolic atoms.
//!
//! A [`Coef`] is a polynomial in *atoms* (parameter-only expressions of the model text, and the
//! annulus constants A_k = π(R_o^k − R_i^k)) with [`Rational`] coefficients. A [`Poly`] is a
//! polynomial in `N` variables (x, ẋ for a stress; a, b, ȧ, ḃ after integration) whose
//! coefficients are [`Coef`]s.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Add, Mul};

/// An exact rational number `num / den` (den > 0, reduced).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// `num / den`; panics on a zero denominator (an internal error: denominators come from
    /// integration constants that are never zero).
    pub fn new(num: i128, den: i128) -> Rational {
        assert!(den != 0, "Rational with zero denominator");
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Rational {
            num: s * num / g,
            den: s * den / g,
        }
    }
    pub fn int(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }
    pub fn zero() -> Rational {
        Rational::int(0)
    }
    pub fn one() -> Rational {
        Rational::int(1)
    }
    pub fn is_zero(self) -> bool {
        self.num == 0
    }
    pub fn num(self) -> i128 {
        self.num
    }
    pub fn den(self) -> i128 {
        self.den
    }
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
    /// `1 / self`; panics on zero (internal error).
    pub fn recip(self) -> Rational {
        Rational::new(self.den, self.num)
    }
}

impl std::ops::Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        Rational::new(self.num * o.den + o.num * self.den, self.den * o.den)
    }
}

impl std::ops::Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        Rational::new(
            (self.num / g1) * (o.num / g2),
            (self.den / g2) * (o.den / g1),
        )
    }
}

impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A symbolic factor of a coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Atom {
    /// Parameter-only expression number `i` of an atom table.
    Expr(usize),
    /// The annulus constant A_k = π(R_o^k − R_i^k) of the patch being integrated.
    Area(u32),
    /// Geometric moment number `i` of a sector or line contact ([`super::shapes::Geo`]).
    Geo(u32),
}

/// A polynomial in atoms: Σ rational · Π atoms (the atom list of a term is sorted).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Coef {
    pub terms: BTreeMap<Vec<Atom>, Rational>,
}

impl Coef {
    pub fn zero() -> Coef {
        Coef::default()
    }
    pub fn rational(r: Rational) -> Coef {
        let mut c = Coef::zero();
        if !r.is_zero() {
            c.terms.insert(Vec::new(), r);
        }
        c
    }
    pub fn atom(a: Atom) -> Coef {
        let mut c = Coef::zero();
        c.terms.insert(vec![a], Rational::one());
        c
    }
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    fn add_term(&mut self, atoms: Vec<Atom>, r: Rational) {
        if r.is_zero() {
            return;
        }
        let v = self
            .terms
            .get(&atoms)
            .copied()
            .unwrap_or(Rational::zero())
            .add(r);
        if v.is_zero() {
            self.terms.remove(&atoms);
        } else {
            self.terms.insert(atoms, v);
        }
    }
    pub fn add(&self, o: &Coef) -> Coef {
        let mut c = self.clone();
        for (k, v) in &o.terms {
            c.add_term(k.clone(), *v);
        }
        c
    }
    pub fn scale(&self, r: Rational) -> Coef {
        let mut c = Coef::zero();
        for (k, v) in &self.terms {
            c.add_term(k.clone(), v.mul(r));
        }
        c
    }
    pub fn mul(&self, o: &Coef) -> Coef {
        let mut c = Coef::zero();
        for (k1, v1) in &self.terms {
            for (k2, v2) in &o.terms {
                let mut k: Vec<Atom> = k1.iter().chain(k2.iter()).copied().collect();
                k.sort();
                c.add_term(k, v1.mul(*v2));
            }
        }
        c
    }
    /// Numerical value given the value of each atom.
    pub fn eval(&self, atom: &dyn Fn(Atom) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(k, v)| v.to_f64() * k.iter().map(|a| atom(*a)).product::<f64>())
            .sum()
    }
}

/// A polynomial in `N` variables with [`Coef`] coefficients: exponent vector → coefficient.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Poly<const N: usize> {
    pub terms: BTreeMap<[u32; N], Coef>,
}

impl<const N: usize> Default for Poly<N> {
    fn default() -> Self {
        Poly {
            terms: BTreeMap::new(),
        }
    }
}

impl<const N: usize> Poly<N> {
    pub fn zero() -> Self {
        Self::default()
    }
    /// The constant polynomial `c`.
    pub fn constant(c: Coef) -> Self {
        let mut p = Self::zero();
        p.add_term([0; N], c);
        p
    }
    /// The variable number `i`.
    pub fn var(i: usize) -> Self {
        let mut e = [0; N];
        e[i] = 1;
        let mut p = Self::zero();
        p.add_term(e, Coef::rational(Rational::one()));
        p
    }
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Add `c · vars^e`.
    pub fn add_term(&mut self, e: [u32; N], c: Coef) {
        if c.is_zero() {
            return;
        }
        let s = self.terms.entry(e).or_default();
        *s = s.add(&c);
        if s.is_zero() {
            self.terms.remove(&e);
        }
    }
    pub fn add(&self, o: &Self) -> Self {
        let mut p = self.clone();
        for (e, c) in &o.terms {
            p.add_term(*e, c.clone());
        }
        p
    }
    pub fn neg(&self) -> Self {
        self.scale(Rational::int(-1))
    }
    pub fn scale(&self, r: Rational) -> Self {
        let mut p = Self::zero();
        for (e, c) in &self.terms {
            p.add_term(*e, c.scale(r));
        }
        p
    }
    pub fn mul_coef(&self, k: &Coef) -> Self {
        let mut p = Self::zero();
        for (e, c) in &self.terms {
            p.add_term(*e, c.mul(k));
        }
        p
    }
    pub fn mul(&self, o: &Self) -> Self {
        let mut p = Self::zero();
        for (e1, c1) in &self.terms {
            for (e2, c2) in &o.terms {
                let mut e = [0; N];
                for i in 0..N {
                    e[i] = e1[i] + e2[i];
                }
                p.add_term(e, c1.mul(c2));
            }
        }
        p
    }
    pub fn pow(&self, n: u32) -> Self {
        let mut p = Self::constant(Coef::rational(Rational::one()));
        for _ in 0..n {
            p = p.mul(self);
        }
        p
    }
    /// Highest total degree (0 for the zero polynomial).
    pub fn degree(&self) -> u32 {
        self.terms
            .keys()
            .map(|e| e.iter().sum::<u32>())
            .max()
            .unwrap_or(0)
    }
    /// Numerical value at `vars`, given the value of each atom.
    pub fn eval(&self, vars: &[f64; N], atom: &dyn Fn(Atom) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(e, c)| {
                let m: f64 = e.iter().zip(vars).map(|(k, v)| v.powi(*k as i32)).product();
                c.eval(atom) * m
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rational_arithmetic_is_exact_and_reduced() {
        let a = Rational::new(6, -8);
        assert_eq!((a.num(), a.den()), (-3, 4));
        let b = a.add(Rational::new(1, 4));
        assert_eq!(b, Rational::new(-1, 2));
        assert_eq!(b.mul(Rational::int(-2)), Rational::one());
        assert_eq!(Rational::new(2, 3).recip(), Rational::new(3, 2));
        assert!(Rational::new(1, 3).add(Rational::new(-1, 3)).is_zero());
    }

    #[test]
    fn binomial_expansion_and_cancellation() {
        // (x + y)^3 − (x − y)^3 = 6x²y + 2y³
        let x = Poly::<2>::var(0);
        let y = Poly::<2>::var(1);
        let p = x.add(&y).pow(3).add(&x.add(&y.neg()).pow(3).neg());
        assert_eq!(p.terms.len(), 2);
        assert_eq!(p.terms[&[2, 1]], Coef::rational(Rational::int(6)));
        assert_eq!(p.terms[&[0, 3]], Coef::rational(Rational::int(2)));
        assert_eq!(p.degree(), 3);
        // symbolic coefficients: (K0 + K1 x)(K0 − K1 x) = K0² − K1² x²
        let k0 = Poly::<2>::constant(Coef::atom(Atom::Expr(0)));
        let k1x = x.mul_coef(&Coef::atom(Atom::Expr(1)));
        let q = k0.add(&k1x).mul(&k0.add(&k1x.neg()));
        assert_eq!(q.terms.len(), 2);
        let val = |a: Atom| match a {
            Atom::Expr(0) => 3.0,
            Atom::Expr(1) => 0.5,
            _ => f64::NAN,
        };
        assert!((q.eval(&[2.0, 7.0], &val) - (9.0 - 0.25 * 4.0)).abs() < 1e-12);
        assert!(p.add(&p.neg()).is_zero());
    }
}
