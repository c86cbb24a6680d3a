//! Expressions: name resolution and typing (parameter-only `f64` vs state-dependent `D`),
//! built-in functions, and the parameter-only requirement of coefficients.

use super::pn;
use super::{Lower, Scope, Sym};
use crate::ast::{CmpOp, Expr, ExprKind, Sp};
use crate::ir::{self, Ref, TExpr, TKind, Ty, FUNCS};

impl Lower<'_> {
    /// Lower an expression; `None` after recording an error.
    pub(super) fn expr(&self, e: &Expr, scope: Scope) -> Option<TExpr> {
        let sp = e.sp;
        Some(match &e.kind {
            ExprKind::Num(v) => TExpr::num(*v, sp),
            ExprKind::Name(id) => {
                let name = id.to_string();
                if scope == Scope::Stress && (name == "x" || name == "xdot") {
                    let r = if name == "x" { Ref::X } else { Ref::Xdot };
                    return Some(TExpr::reference(r, Ty::Dyn, sp));
                }
                match self.syms.get(&name) {
                    None => {
                        let extra = if name == "x" || name == "xdot" {
                            " (`x` and `xdot` exist only inside a contact `stress`)"
                        } else {
                            ""
                        };
                        if extra.is_empty() {
                            self.unknown_name(id);
                        } else {
                            self.cx
                                .error_spanned_by(id, format!("unknown name `{name}`{extra}"));
                        }
                        return None;
                    }
                    Some(Sym::Param(i)) => TExpr::reference(Ref::Param(*i), Ty::Const, sp),
                    Some(Sym::Dof(i)) => TExpr::reference(Ref::Q(*i), Ty::Dyn, sp),
                    Some(Sym::State(i)) => TExpr::reference(Ref::Z(*i), Ty::Dyn, sp),
                    Some(Sym::Let(i)) => {
                        TExpr::reference(Ref::Let(*i), self.let_ty[*i].unwrap_or(Ty::Dyn), sp)
                    }
                    Some(Sym::Out(c, k)) => TExpr::reference(Ref::Out(*c, *k), Ty::Dyn, sp),
                }
            }
            ExprKind::Der(id) => match self.syms.get(&id.to_string()) {
                Some(Sym::Dof(i)) => TExpr::reference(Ref::V(*i), Ty::Dyn, sp),
                Some(Sym::State(_)) => {
                    self.cx.error_spanned_by(
                        id,
                        format!("`der({id_p})`: `{id_p}` is a first-order state; der() takes a second-order DOF (the rate of `{id_p}` is given by `eq {id_p} {{ rate ...; }}`)", id_p = pn(&id)),
                    );
                    return None;
                }
                _ => {
                    self.cx.error_spanned_by(
                        id,
                        format!(
                            "unknown DOF `{id_p}` in der(); expected one of {}",
                            self.dof_list(),
                            id_p = pn(&id)
                        ),
                    );
                    return None;
                }
            },
            ExprKind::Call(f, args) if *f == "sgnpow" => return self.sgnpow(args, sp, scope),
            ExprKind::Call(f, args) => {
                let fname = f.to_string();
                let Some((_, func)) = FUNCS.iter().find(|(n, _)| *n == fname) else {
                    let list = FUNCS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ");
                    self.cx.error_spanned_by(
                        f,
                        format!("unknown function `{fname}`; expected one of {list}, sgnpow, sum, regime, der"),
                    );
                    return None;
                };
                if args.len() != 1 {
                    self.cx.push(sp.error(format!(
                        "`{fname}` takes exactly one argument, got {}",
                        args.len()
                    )));
                    return None;
                }
                let a = self.expr(&args[0], scope)?;
                let ty = a.ty;
                TExpr {
                    kind: TKind::Call(*func, Box::new(a)),
                    ty,
                    sp,
                }
            }
            ExprKind::Neg(a) => {
                let a = self.expr(a, scope)?;
                let ty = a.ty;
                TExpr {
                    kind: TKind::Neg(Box::new(a)),
                    ty,
                    sp,
                }
            }
            ExprKind::Bin(op, a, b) => {
                let a = self.expr(a, scope);
                let b = self.expr(b, scope);
                let (a, b) = (a?, b?);
                let ty = a.ty.join(b.ty);
                TExpr {
                    kind: TKind::Bin(*op, Box::new(a), Box::new(b)),
                    ty,
                    sp,
                }
            }
            ExprKind::Pow(a, n) => {
                let a = self.expr(a, scope)?;
                let ty = a.ty;
                TExpr {
                    kind: TKind::Pow(Box::new(a), *n),
                    ty,
                    sp,
                }
            }
            ExprKind::Regime(a, b) => {
                let (a, b) = (self.expr(a, scope), self.expr(b, scope));
                TExpr {
                    kind: TKind::Regime(Box::new(a?), Box::new(b?)),
                    ty: Ty::Dyn,
                    sp,
                }
            }
            ExprKind::Sum(_) => unreachable!("sums are unrolled before checking"),
        })
    }

    /// `sgnpow(u, p)` = sgn(u)·|u|^p with a parameter-only exponent `p > 1` (checked here for
    /// a literal, by `validate()` otherwise), so that the derivative `p|u|^(p−1)` is finite and
    /// 0 at `u = 0`.
    fn sgnpow(&self, args: &[Expr], sp: Sp, scope: Scope) -> Option<TExpr> {
        if args.len() != 2 {
            self.cx.push(sp.error(format!(
                "`sgnpow` takes two arguments, `sgnpow(EXPR, EXPONENT)`, got {}",
                args.len()
            )));
            return None;
        }
        let u = self.expr(&args[0], scope);
        let p = self.const_expr(&args[1], "the exponent of `sgnpow`");
        let (u, p) = (u?, p?);
        match p.kind {
            TKind::Num(v) if v <= 1.0 => {
                self.cx.push(p.sp.error(format!(
                    "the exponent of `sgnpow` must be greater than 1 (got {v}), so that the derivative is finite and 0 at 0"
                )));
                return None;
            }
            TKind::Num(_) => {}
            _ => {
                let mut params = Vec::new();
                p.params(&mut params);
                self.implicit_checks.borrow_mut().push(ir::Check {
                    lhs: p.clone(),
                    op: CmpOp::Gt,
                    rhs: TExpr::num(1.0, p.sp),
                    msg: "the exponent of `sgnpow` must be greater than 1".into(),
                    text: format!("{} > 1", args[1].text()),
                    params,
                });
            }
        }
        let ty = u.ty;
        Some(TExpr {
            kind: TKind::SgnPow(Box::new(u), Box::new(p)),
            ty,
            sp,
        })
    }

    /// Lower an expression that must depend on parameters only.
    pub(super) fn const_expr(&self, e: &Expr, what: &str) -> Option<TExpr> {
        let t = self.expr(e, Scope::General)?;
        if let Some((r, rsp)) = t.first_dyn_ref() {
            let Some(r) = r else {
                self.cx.push(e.sp.error(format!(
                    "{what} must depend on parameters only, but `regime(...)` depends on the analysis regime"
                )));
                return None;
            };
            let dep = self.describe_ref(r);
            let mut err = e.sp.error(format!(
                "{what} must depend on parameters only, but it depends on the state through {dep}"
            ));
            err.combine(rsp.error(format!("{dep} depends on the state")));
            self.cx.push(err);
            return None;
        }
        Some(t)
    }

    pub(super) fn describe_ref(&self, r: Ref) -> String {
        let d = self.decl;
        match r {
            Ref::Q(i) => format!("DOF `{}`", pn(&d.dofs[i].name)),
            Ref::V(i) => format!("`der({})`", pn(&d.dofs[i].name)),
            Ref::Z(i) => format!("state `{}`", pn(&d.states[i].name)),
            Ref::Let(i) => format!("`let {}`", pn(&d.lets[i].name)),
            Ref::Out(c, k) => {
                let c = &d.contacts[c];
                let o = c.outputs()[k]
                    .as_ref()
                    .map(|o| o.to_string())
                    .unwrap_or_default();
                format!("contact output `{o_p}`", o_p = pn(&o))
            }
            Ref::X => "`x`".into(),
            Ref::Xdot => "`xdot`".into(),
            Ref::Param(i) => format!("parameter `{}`", pn(&d.params[i].name)),
        }
    }
}
