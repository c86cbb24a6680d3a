//! The contact stress as a polynomial: a stress expression of the model text (paper Eq. 3, any
//! polynomial in the local relative displacement `x` and velocity `xdot`) expanded into a
//! [`Poly`] whose coefficients are exact rationals times parameter-only "atoms". The checker uses
//! it to reject non-polynomial or zero stresses; the emitter integrates it over the annulus.

use super::poly::{Atom, Coef, Poly, Rational};
use crate::ast::{BinOp, Sp};
use crate::ir::{Ref, TExpr, TKind, Ty};

/// Table of the parameter-only sub-expressions ("atoms") of a stress polynomial's coefficients.
#[derive(Default, Debug)]
pub struct AtomTable {
    pub exprs: Vec<TExpr>,
    keys: Vec<String>,
}

impl AtomTable {
    /// The atom for a parameter-only expression (structurally equal expressions share one).
    pub fn intern(&mut self, e: &TExpr) -> Atom {
        let k = e.key();
        if let Some(i) = self.keys.iter().position(|x| *x == k) {
            return Atom::Expr(i);
        }
        self.keys.push(k);
        self.exprs.push(e.clone());
        Atom::Expr(self.exprs.len() - 1)
    }
}

/// Expand a stress expression into a polynomial in (x, ẋ) with parameter-only coefficients.
/// Errors name the offending sub-expression.
pub fn stress_poly(e: &TExpr, atoms: &mut AtomTable) -> Result<Poly<2>, (Sp, String)> {
    if e.ty == Ty::Const {
        if let TKind::Num(v) = e.kind {
            if v.fract() == 0.0 && v.abs() < 1e15 {
                return Ok(Poly::constant(Coef::rational(Rational::int(v as i128))));
            }
        }
        return Ok(Poly::constant(Coef::atom(atoms.intern(e))));
    }
    Ok(match &e.kind {
        TKind::Num(_) => unreachable!("numbers are parameter-only"),
        TKind::Ref(Ref::X) => Poly::var(0),
        TKind::Ref(Ref::Xdot) => Poly::var(1),
        TKind::Ref(_) => {
            return Err((
                e.sp,
                "the stress coefficients must depend on parameters only; in a stress polynomial use the local relative displacement `x` and velocity `xdot` instead of DOFs, states or state-dependent quantities".into(),
            ))
        }
        TKind::Neg(a) => stress_poly(a, atoms)?.neg(),
        TKind::Bin(op, a, b) => {
            let pa = stress_poly(a, atoms)?;
            match op {
                BinOp::Add => pa.add(&stress_poly(b, atoms)?),
                BinOp::Sub => pa.add(&stress_poly(b, atoms)?.neg()),
                BinOp::Mul => pa.mul(&stress_poly(b, atoms)?),
                BinOp::Rem => unreachable!("`%` is evaluated when unrolling"),
                BinOp::Div => {
                    if b.ty != Ty::Const {
                        return Err((
                            b.sp,
                            "the stress must be a polynomial in `x` and `xdot`: cannot divide by an expression in `x` or `xdot`".into(),
                        ));
                    }
                    let inv = TExpr {
                        kind: TKind::Bin(
                            BinOp::Div,
                            Box::new(TExpr::num(1.0, b.sp)),
                            Box::new((**b).clone()),
                        ),
                        ty: Ty::Const,
                        sp: b.sp,
                    };
                    pa.mul_coef(&Coef::atom(atoms.intern(&inv)))
                }
            }
        }
        TKind::Pow(a, n) => {
            if *n < 0 {
                return Err((
                    e.sp,
                    "the stress must be a polynomial in `x` and `xdot`: negative powers of `x`/`xdot` are not allowed".into(),
                ));
            }
            if *n > 24 {
                return Err((e.sp, "stress polynomial degree above 24 is not supported".into()));
            }
            stress_poly(a, atoms)?.pow(*n as u32)
        }
        TKind::SgnPow(..) => {
            return Err((
                e.sp,
                "the stress must be a polynomial in `x` and `xdot`: `sgnpow` of an expression in `x`/`xdot` is not a polynomial".into(),
            ))
        }
        TKind::Regime(..) => {
            return Err((
                e.sp,
                "the stress must be a polynomial in `x` and `xdot`: `regime(...)` is not allowed in a stress".into(),
            ))
        }
        TKind::Call(f, _) => {
            return Err((
                e.sp,
                format!(
                    "the stress must be a polynomial in `x` and `xdot`: `{}` of an expression in `x`/`xdot` is not a polynomial",
                    f.method()
                ),
            ))
        }
    })
}
