//! Closed-form integrals of a contact stress or force law over a pad sector, along a line and
//! at a point (model-dsl/README.md, "Pads, lines and points").
//!
//! The local compression and its rate are linear in the position on the patch,
//!
//! ```text
//! sector:  x = a − b·y − c·X,   ẋ = ȧ − ḃ·y − ċ·X,    y = r sinθ, X = r cosθ,
//! line:    x = a − b·s,         ẋ = ȧ − ḃ·s,
//! point:   x = a,               ẋ = ȧ,
//! ```
//!
//! with a the difference of the faces' normal translations and b, c the differences of their
//! tilts. The polynomial F̂(x, ẋ) is therefore a polynomial in (y, X) (or s) whose coefficients
//! P_{jk} are polynomials in (a, b, c, ȧ, ḃ, ċ), and every integral is a finite sum of P_{jk}
//! times a *geometric moment* [`Geo`] that depends on the parameters only:
//!
//! ```text
//! sector:  F_n = Σ P_jk G(k, j, 0),   M_1 = Σ P_jk G(k, j+1, 0),   M_2 = Σ P_jk G(k+1, j, 0),
//!          T/(sgn μ) = Σ P_jk G(k, j, 1),    G(p, q, w) = ∬ r^w X^p y^q dA
//! line:    F_n = Σ P_k S_k,   M = Σ P_k S_{k+1},   S_k = ∫ s^k ds
//! point:   F_n = P_0
//! ```
//!
//! (squeal_runtime::contact_shapes evaluates G and S in closed form). The signs follow the
//! annulus (Eq. 10 with the sign of Eq. 12, docs/errata.md): M_1 = +∬ F̂ y dA is the load on
//! the first face's first tilt, as a yaw moment M_b is on the stator's yaw.

use super::annulus::{VAR_A, VAR_ADOT, VAR_B, VAR_BDOT};
use super::poly::{Atom, Coef, Poly};
use crate::ir;
use std::collections::BTreeMap;

/// Index of c and ċ (the second tilt) in the exponent vector; a, b, ȧ, ḃ are those of the
/// annulus (`VAR_A` ..).
pub const VAR_C: usize = 4;
pub const VAR_CDOT: usize = 5;

/// A parameter-only geometric moment of a sector or line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Geo {
    /// `∬ r^w X^p y^q dA` over the sector (`cos` = p, `sin` = q).
    Sector { cos: u32, sin: u32, w: u32 },
    /// `∫ s^k ds` along the line.
    Segment { k: u32 },
}

/// The integrals of one contact: the full-contact closed forms per output number
/// (`ir::OUT_*`; the torque without sgn·μ), the geometric moments their [`Atom::Geo`] atoms
/// name, and for a line the law in powers of s (the compression-only law).
#[derive(Clone, Debug)]
pub struct ShapeIntegrals {
    pub outs: Vec<(usize, Poly<6>)>,
    pub geo: Vec<Geo>,
    /// P_k, k = 0 ..= degree: F̂ = Σ P_k s^k (lines; empty otherwise).
    pub s_powers: Vec<Poly<6>>,
}

impl ShapeIntegrals {
    /// The closed form of output `k`, if the shape has it.
    pub fn out(&self, k: usize) -> Option<&Poly<6>> {
        self.outs.iter().find(|(j, _)| *j == k).map(|(_, p)| p)
    }
}

/// F̂(x, ẋ) with x, ẋ the linear forms of the shape: `(power of y or s, power of X)` →
/// coefficient polynomial in (a, b, ȧ, ḃ, c, ċ).
fn expand(stress: &Poly<2>, shape: &ir::Shape) -> BTreeMap<(u32, u32), Poly<6>> {
    // variables 0..6 as in the integrated polynomials, 6 = y (or s), 7 = X
    let v = |i: usize| Poly::<8>::var(i);
    let (x, xd) = match shape {
        ir::Shape::Point => (v(VAR_A), v(VAR_ADOT)),
        ir::Shape::Line { .. } => (
            v(VAR_A).add(&v(VAR_B).mul(&v(6)).neg()),
            v(VAR_ADOT).add(&v(VAR_BDOT).mul(&v(6)).neg()),
        ),
        _ => (
            v(VAR_A)
                .add(&v(VAR_B).mul(&v(6)).neg())
                .add(&v(VAR_C).mul(&v(7)).neg()),
            v(VAR_ADOT)
                .add(&v(VAR_BDOT).mul(&v(6)).neg())
                .add(&v(VAR_CDOT).mul(&v(7)).neg()),
        ),
    };
    let mut full = Poly::<8>::zero();
    for (e, c) in &stress.terms {
        full = full.add(&x.pow(e[0]).mul(&xd.pow(e[1])).mul_coef(c));
    }
    let mut out: BTreeMap<(u32, u32), Poly<6>> = BTreeMap::new();
    for (e, c) in &full.terms {
        let mut e6 = [0u32; 6];
        e6.copy_from_slice(&e[..6]);
        out.entry((e[6], e[7]))
            .or_insert_with(Poly::zero)
            .add_term(e6, c.clone());
    }
    out
}

/// Σ P · G over the terms of an expansion, interning each moment in `geo`.
fn sum_with(
    terms: &BTreeMap<(u32, u32), Poly<6>>,
    geo: &mut Vec<Geo>,
    moment: impl Fn(u32, u32) -> Geo,
) -> Poly<6> {
    let mut out = Poly::zero();
    for (&(j, k), p) in terms {
        let g = moment(j, k);
        let i = match geo.iter().position(|x| *x == g) {
            Some(i) => i,
            None => {
                geo.push(g);
                geo.len() - 1
            }
        };
        out = out.add(&p.mul_coef(&Coef::atom(Atom::Geo(i as u32))));
    }
    out
}

/// The integrals of a stress (sector) or force law (line, point) polynomial in (x, ẋ).
/// The annulus has its own module ([`super::annulus`]).
pub fn integrate(stress: &Poly<2>, shape: &ir::Shape) -> ShapeIntegrals {
    let terms = expand(stress, shape);
    let mut geo = Vec::new();
    match shape {
        ir::Shape::Point => ShapeIntegrals {
            outs: vec![(
                ir::OUT_NORMAL,
                terms.get(&(0, 0)).cloned().unwrap_or_else(Poly::zero),
            )],
            geo,
            s_powers: Vec::new(),
        },
        ir::Shape::Line { .. } => {
            let normal = sum_with(&terms, &mut geo, |k, _| Geo::Segment { k });
            let moment = sum_with(&terms, &mut geo, |k, _| Geo::Segment { k: k + 1 });
            let deg = terms.keys().map(|(k, _)| *k).max().unwrap_or(0);
            let s_powers = (0..=deg)
                .map(|k| terms.get(&(k, 0)).cloned().unwrap_or_else(Poly::zero))
                .collect();
            ShapeIntegrals {
                outs: vec![(ir::OUT_NORMAL, normal), (ir::OUT_MOMENT, moment)],
                geo,
                s_powers,
            }
        }
        _ => {
            let g = |cos, sin, w| Geo::Sector { cos, sin, w };
            let normal = sum_with(&terms, &mut geo, |j, k| g(k, j, 0));
            let m1 = sum_with(&terms, &mut geo, |j, k| g(k, j + 1, 0));
            let m2 = sum_with(&terms, &mut geo, |j, k| g(k + 1, j, 0));
            let torque = sum_with(&terms, &mut geo, |j, k| g(k, j, 1));
            ShapeIntegrals {
                outs: vec![
                    (ir::OUT_NORMAL, normal),
                    (ir::OUT_MOMENT, m1),
                    (ir::OUT_MOMENT2, m2),
                    (ir::OUT_TORQUE, torque),
                ],
                geo,
                s_powers: Vec::new(),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::Sp;
    use crate::ir::TExpr;
    use crate::symbolic::poly::Rational;
    use squeal_testkit::quadrature::gauss_legendre;
    use squeal_testkit::Rng;

    fn num(v: f64) -> TExpr {
        TExpr::num(v, Sp::one(proc_macro2::Span::call_site()))
    }

    /// The value of a geometric moment by Gauss–Legendre quadrature (independent of the
    /// closed forms of squeal_runtime::contact_shapes).
    fn geo_quadrature(g: Geo, ext: [f64; 4]) -> f64 {
        let gl = gauss_legendre(30);
        match g {
            Geo::Segment { k } => {
                let (s1, s2) = (ext[0], ext[1]);
                gl.iter()
                    .map(|&(x, w)| {
                        let s = 0.5 * (s2 - s1) * x + 0.5 * (s1 + s2);
                        w * s.powi(k as i32)
                    })
                    .sum::<f64>()
                    * 0.5
                    * (s2 - s1)
            }
            Geo::Sector { cos, sin, w } => {
                let [ri, ro, t1, t2] = ext;
                let mut s = 0.0;
                for &(xr, wr) in &gl {
                    let r = 0.5 * (ro - ri) * xr + 0.5 * (ro + ri);
                    for &(xt, wt) in &gl {
                        let th = 0.5 * (t2 - t1) * xt + 0.5 * (t1 + t2);
                        s += wr
                            * wt
                            * r.powi(w as i32 + 1)
                            * (r * th.cos()).powi(cos as i32)
                            * (r * th.sin()).powi(sin as i32);
                    }
                }
                s * 0.25 * (ro - ri) * (t2 - t1)
            }
        }
    }

    /// The sector's and line's closed forms, with the geometric moments by quadrature, equal
    /// the quadrature of the stress itself at random states, for random polynomials.
    #[test]
    fn sector_and_line_forms_equal_quadrature_of_the_stress() {
        let mut rng = Rng(0x5ec7_0a11);
        let gl = gauss_legendre(30);
        for trial in 0..24 {
            let deg = (trial % 4) as u32 + 1;
            let mut st = Poly::<2>::zero();
            let mut vals = Vec::new();
            for i in 0..=deg {
                for j in 0..=(deg - i) {
                    st.add_term([i, j], Coef::atom(Atom::Expr(vals.len())));
                    vals.push(rng.range(-2.0, 2.0));
                }
            }
            st.add_term([1, 0], Coef::rational(Rational::new(1, 3)));
            let v6 = [
                rng.range(-1.0, 1.0),
                rng.range(-0.3, 0.3),
                rng.range(-1.0, 1.0),
                rng.range(-0.3, 0.3),
                rng.range(-0.3, 0.3),
                rng.range(-0.3, 0.3),
            ];
            let (a, b, ad, bd, c, cd) = (v6[0], v6[1], v6[2], v6[3], v6[4], v6[5]);
            let f = |x: f64, xd: f64| {
                st.eval(&[x, xd], &|at| match at {
                    Atom::Expr(i) => vals[i],
                    _ => f64::NAN,
                })
            };
            // the sector
            let (ri, ro) = (rng.range(0.5, 2.0), rng.range(2.5, 4.0));
            let t1 = rng.range(-3.0, 3.0);
            let t2 = t1 + rng.range(0.2, 2.5);
            let shape = ir::Shape::Sector {
                r_in: num(ri),
                r_out: num(ro),
                th1: num(t1),
                th2: num(t2),
            };
            let si = integrate(&st, &shape);
            let atom = |at: Atom| match at {
                Atom::Expr(i) => vals[i],
                Atom::Geo(g) => geo_quadrature(si.geo[g as usize], [ri, ro, t1, t2]),
                Atom::Area(_) => f64::NAN,
            };
            let mut q = [0.0; 4];
            let mut scale = 0.0;
            for &(xr, wr) in &gl {
                let r = 0.5 * (ro - ri) * xr + 0.5 * (ro + ri);
                for &(xt, wt) in &gl {
                    let th = 0.5 * (t2 - t1) * xt + 0.5 * (t1 + t2);
                    let (y, xx) = (r * th.sin(), r * th.cos());
                    let fv = f(a - b * y - c * xx, ad - bd * y - cd * xx);
                    let w = wr * wt * r * 0.25 * (ro - ri) * (t2 - t1);
                    q[0] += w * fv;
                    q[1] += w * fv * y;
                    q[2] += w * fv * xx;
                    q[3] += w * fv * r;
                    scale += w * fv.abs() * r.max(1.0);
                }
            }
            for (i, k) in [
                ir::OUT_NORMAL,
                ir::OUT_MOMENT,
                ir::OUT_MOMENT2,
                ir::OUT_TORQUE,
            ]
            .into_iter()
            .enumerate()
            {
                let got = si.out(k).expect("a sector output").eval(&v6, &atom);
                assert!(
                    (got - q[i]).abs() <= 1e-11 * scale,
                    "sector output {k}, trial {trial}: {got} vs quadrature {}",
                    q[i]
                );
            }
            // the line
            let (s1, s2) = (rng.range(-3.0, 0.0), rng.range(0.5, 3.0));
            let shape = ir::Shape::Line {
                s1: num(s1),
                s2: num(s2),
            };
            let li = integrate(&st, &shape);
            let atom = |at: Atom| match at {
                Atom::Expr(i) => vals[i],
                Atom::Geo(g) => geo_quadrature(li.geo[g as usize], [s1, s2, 0.0, 0.0]),
                Atom::Area(_) => f64::NAN,
            };
            let (mut qn, mut qm, mut scale) = (0.0, 0.0, 0.0);
            for &(x, w) in &gl {
                let s = 0.5 * (s2 - s1) * x + 0.5 * (s1 + s2);
                let fv = f(a - b * s, ad - bd * s);
                let w = w * 0.5 * (s2 - s1);
                qn += w * fv;
                qm += w * fv * s;
                scale += w * fv.abs() * s.abs().max(1.0);
            }
            let gn = li.out(ir::OUT_NORMAL).expect("normal").eval(&v6, &atom);
            let gm = li.out(ir::OUT_MOMENT).expect("moment").eval(&v6, &atom);
            assert!((gn - qn).abs() <= 1e-12 * scale, "line normal {gn} vs {qn}");
            assert!((gm - qm).abs() <= 1e-12 * scale, "line moment {gm} vs {qm}");
            // Σ P_k s^k is the law at every s
            for s in [s1, 0.5 * (s1 + s2), s2] {
                let sum: f64 = li
                    .s_powers
                    .iter()
                    .enumerate()
                    .map(|(k, p)| p.eval(&v6, &atom) * s.powi(k as i32))
                    .sum();
                let want = f(a - b * s, ad - bd * s);
                assert!((sum - want).abs() <= 1e-12 * want.abs().max(1.0));
            }
            // the point
            let pi = integrate(&st, &ir::Shape::Point);
            let gp = pi.out(ir::OUT_NORMAL).expect("normal").eval(&v6, &atom);
            assert!((gp - f(a, ad)).abs() <= 1e-13 * f(a, ad).abs().max(1.0));
        }
    }
}
