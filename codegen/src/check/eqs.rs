//! Equations: exactly one `eq` per DOF with exactly one parameter-only `mass`, springs and
//! dampers (to ground or between DOFs), Coulomb terms and forces; exactly one `eq` per
//! first-order state with exactly one `rate`. The linear elements are assembled into K and C.

use super::pn;
use super::{Lower, Scope, Sym};
use crate::assemble;
use crate::ast::{EqDecl, EqLine, Name, Sp};
use crate::ir::{self, Matrix, Ref, TExpr, Ty};
use proc_macro2::Ident;

/// What the equations contribute to the IR.
pub(super) struct Equations {
    pub mass: Vec<Option<TExpr>>,
    pub stiffness: Matrix,
    pub damping: Matrix,
    pub coulombs: Vec<Vec<ir::Coulomb>>,
    pub forces: Vec<Vec<TExpr>>,
    pub rates: Vec<Option<TExpr>>,
}

impl Lower<'_> {
    /// Lower every `eq` block; a DOF or state without one is an error.
    pub(super) fn equations(&self) -> Equations {
        let d = self.decl;
        let cx = self.cx;
        let (n2, n1) = (d.dofs.len(), d.states.len());
        let mut out = Equations {
            mass: vec![None; n2],
            stiffness: Matrix::default(),
            damping: Matrix::default(),
            coulombs: vec![Vec::new(); n2],
            forces: vec![Vec::new(); n2],
            rates: vec![None; n1],
        };
        let mut seen_dof: Vec<Option<&Ident>> = vec![None; n2];
        let mut seen_state: Vec<Option<&Ident>> = vec![None; n1];
        for eq in &d.eqs {
            match self.syms.get(&eq.name.to_string()) {
                Some(Sym::Dof(i)) => {
                    let i = *i;
                    if seen_dof[i].is_some() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!(
                                "second `eq {}`: each DOF has exactly one equation",
                                pn(&eq.name)
                            ),
                        );
                        continue;
                    }
                    seen_dof[i] = Some(&eq.name);
                    self.dof_equation(i, eq, &mut out);
                }
                Some(Sym::State(k)) => {
                    let k = *k;
                    if seen_state[k].is_some() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!(
                                "second `eq {}`: each state has exactly one equation",
                                pn(&eq.name)
                            ),
                        );
                        continue;
                    }
                    seen_state[k] = Some(&eq.name);
                    self.state_equation(k, eq, &mut out);
                }
                _ if self.dups.contains(&eq.name.to_string()) => {}
                _ => {
                    cx.error_spanned_by(
                        &eq.name,
                        format!(
                            "unknown DOF `{}`; expected one of {}",
                            pn(&eq.name),
                            self.all_dof_state_list()
                        ),
                    );
                }
            }
        }
        for (i, x) in d.dofs.iter().enumerate() {
            if seen_dof[i].is_none() && !self.dups.contains(&x.name.to_string()) {
                cx.error_spanned_by(
                    &x.name,
                    format!(
                        "DOF `{}` has no equation; add `eq {} {{ mass EXPR; ... }}`",
                        pn(&x.name),
                        pn(&x.name)
                    ),
                );
            }
        }
        for (i, x) in d.states.iter().enumerate() {
            if seen_state[i].is_none() && !self.dups.contains(&x.name.to_string()) {
                cx.error_spanned_by(
                    &x.name,
                    format!(
                        "state `{}` has no equation; add `eq {} {{ rate EXPR; }}`",
                        pn(&x.name),
                        pn(&x.name)
                    ),
                );
            }
        }
        out
    }

    /// The equation of second-order DOF `i`.
    fn dof_equation(&self, i: usize, eq: &EqDecl, out: &mut Equations) {
        let cx = self.cx;
        for line in &eq.lines {
            match line {
                EqLine::Mass(kw, e) => {
                    if out.mass[i].is_some() {
                        cx.error_spanned_by(
                            kw,
                            format!(
                                "second `mass` in `eq {}`: a DOF has exactly one mass",
                                pn(&eq.name)
                            ),
                        );
                        continue;
                    }
                    out.mass[i] = self.const_expr(e, "a mass");
                    if out.mass[i].is_none() {
                        out.mass[i] = Some(TExpr::num(1.0, e.sp)); // error already recorded
                    }
                }
                EqLine::Damper(_, e, to) | EqLine::Spring(_, e, to) => {
                    let is_spring = matches!(line, EqLine::Spring(..));
                    self.element(i, eq, is_spring, e, to.as_ref(), out);
                }
                EqLine::Coulomb(c) => {
                    let crate::ast::CoulombLine {
                        kw,
                        force,
                        rate,
                        eps,
                        equiv,
                    } = &**c;
                    let f = self.expr(force, Scope::General);
                    let r = match rate {
                        Some(r) => self.expr(r, Scope::General),
                        None => Some(TExpr::reference(Ref::V(i), Ty::Dyn, Sp::one(kw.span()))),
                    };
                    let e = match eps {
                        Some(e) => self.const_expr(e, "a Coulomb `eps`"),
                        None => {
                            cx.error_spanned_by(kw, "a `coulomb` term needs `eps = EXPR` (width of tanh(v/eps) in time integration)");
                            None
                        }
                    };
                    let q = match equiv {
                        Some(e) => self.const_expr(e, "a Coulomb `equiv` damper"),
                        None => {
                            cx.error_spanned_by(kw, "a `coulomb` term needs `equiv = EXPR` (its equivalent viscous damper for linearization, paper Sec. IV.B)");
                            None
                        }
                    };
                    if let (Some(force), Some(rate), Some(eps), Some(equiv)) = (f, r, e, q) {
                        out.coulombs[i].push(ir::Coulomb {
                            force,
                            rate,
                            eps,
                            equiv,
                        });
                    }
                }
                EqLine::Force(_, e) => {
                    if let Some(t) = self.expr(e, Scope::General) {
                        out.forces[i].push(t);
                    }
                }
                EqLine::Rate(kw, _) => {
                    cx.error_spanned_by(kw, format!("`{}` is a second-order DOF: its equation uses mass, damper, spring, coulomb and force lines, not `rate` (declare it under `states` for a first-order state)", pn(&eq.name)));
                }
            }
        }
        if out.mass[i].is_none() {
            cx.error_spanned_by(
                &eq.name,
                format!(
                    "`eq {}` has no mass; add `mass EXPR;` (lb*s^2/in or lb*in*s^2)",
                    pn(&eq.name)
                ),
            );
        }
    }

    /// A spring or damper of DOF `i`, to ground or `to` another DOF.
    fn element(
        &self,
        i: usize,
        eq: &EqDecl,
        is_spring: bool,
        e: &crate::ast::Expr,
        to: Option<&Name>,
        out: &mut Equations,
    ) {
        let what = if is_spring {
            "a spring coefficient"
        } else {
            "a damper coefficient"
        };
        let Some(k) = self.const_expr(e, what) else {
            return;
        };
        let m = if is_spring {
            &mut out.stiffness
        } else {
            &mut out.damping
        };
        match to {
            None => assemble::ground(m, i, k),
            Some(o) => {
                let Some(j) = self.second_order_dof(o, "the other end of an element") else {
                    return;
                };
                if j == i {
                    self.cx.error_spanned_by(o, format!("an element from `{}` to itself; leave out `to {}` for an element to ground", pn(&eq.name), pn(o)));
                    return;
                }
                assemble::between(m, i, j, k);
            }
        }
    }

    /// The equation of first-order state `k`.
    fn state_equation(&self, k: usize, eq: &EqDecl, out: &mut Equations) {
        let cx = self.cx;
        for line in &eq.lines {
            match line {
                EqLine::Rate(kw, e) => {
                    if out.rates[k].is_some() {
                        cx.error_spanned_by(kw, format!("second `rate` in `eq {}`", pn(&eq.name)));
                        continue;
                    }
                    out.rates[k] = self.expr(e, Scope::General);
                    if out.rates[k].is_none() {
                        out.rates[k] = Some(TExpr::num(0.0, e.sp));
                    }
                }
                EqLine::Mass(kw, _) => cx.error_spanned_by(kw, format!("first-order state `{}` cannot have a mass; its equation is `rate EXPR;` (d{}/dt = EXPR)", pn(&eq.name), pn(&eq.name))),
                EqLine::Damper(kw, ..) | EqLine::Spring(kw, ..) | EqLine::Force(kw, _) => cx.error_spanned_by(kw, format!("`{kw}` applies to second-order DOFs; first-order state `{}` takes only `rate EXPR;`", pn(&eq.name))),
                EqLine::Coulomb(c) => cx.error_spanned_by(&c.kw, format!("`{}` applies to second-order DOFs; first-order state `{}` takes only `rate EXPR;`", c.kw, pn(&eq.name))),
            }
        }
        if out.rates[k].is_none() {
            cx.error_spanned_by(
                &eq.name,
                format!("`eq {}` has no rate; add `rate EXPR;`", pn(&eq.name)),
            );
        }
    }
}
