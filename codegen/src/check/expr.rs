//! Expressions: name resolution and typing (parameter-only `f64` vs state-dependent `D`),
//! built-in functions, and the parameter-only requirement of coefficients.

use super::{Lower, Scope, Sym};
use crate::ast::{Expr, ExprKind};
use crate::ir::{Ref, TExpr, TKind, Ty, FUNCS};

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
                        format!("`der({id})`: `{id}` is a first-order state; der() takes a second-order DOF (the rate of `{id}` is given by `eq {id} {{ rate ...; }}`)"),
                    );
                    return None;
                }
                _ => {
                    self.cx.error_spanned_by(
                        id,
                        format!(
                            "unknown DOF `{id}` in der(); expected one of {}",
                            self.dof_list()
                        ),
                    );
                    return None;
                }
            },
            ExprKind::Call(f, args) => {
                let fname = f.to_string();
                let Some((_, func)) = FUNCS.iter().find(|(n, _)| *n == fname) else {
                    let list = FUNCS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ");
                    self.cx.error_spanned_by(
                        f,
                        format!("unknown function `{fname}`; expected one of {list}, der"),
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
        })
    }

    /// Lower an expression that must depend on parameters only.
    pub(super) fn const_expr(&self, e: &Expr, what: &str) -> Option<TExpr> {
        let t = self.expr(e, Scope::General)?;
        if let Some((r, rsp)) = t.first_dyn_ref() {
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
            Ref::Q(i) => format!("DOF `{}`", d.dofs[i].name),
            Ref::V(i) => format!("`der({})`", d.dofs[i].name),
            Ref::Z(i) => format!("state `{}`", d.states[i].name),
            Ref::Let(i) => format!("`let {}`", d.lets[i].name),
            Ref::Out(c, k) => {
                let c = &d.contacts[c];
                let o = [&c.normal, &c.moment, &c.torque][k]
                    .as_ref()
                    .map(|o| o.to_string())
                    .unwrap_or_default();
                format!("contact output `{o}`")
            }
            Ref::X => "`x`".into(),
            Ref::Xdot => "`xdot`".into(),
            Ref::Param(i) => format!("parameter `{}`", d.params[i].name),
        }
    }
}
