//! Declarations: parameters (units, defaults inside their own constraints), `check` clauses,
//! DOFs and first-order states (units, parameter-only `init`).

use super::pn;
use super::Lower;
use crate::ast::ConstraintKw;
use crate::ir;

impl Lower<'_> {
    pub(super) fn params(&self) -> Vec<ir::Param> {
        let cx = self.cx;
        self.decl
            .params
            .iter()
            .map(|p| {
                if p.unit.value().trim().is_empty() {
                    cx.error_spanned_by(
                        &p.unit,
                        format!("empty unit for parameter `{}`; write e.g. `\"lb/in\"` or `\"-\"` for a dimensionless one", pn(&p.name)),
                    );
                }
                let ok = match p.constraint {
                    ConstraintKw::Positive => p.default > 0.0,
                    ConstraintKw::NonNeg => p.default >= 0.0,
                    ConstraintKw::Finite => true,
                };
                if !ok || !p.default.is_finite() {
                    cx.push(syn::Error::new(
                        p.default_span,
                        format!("default value of `{}` violates its own constraint", pn(&p.name)),
                    ));
                }
                ir::Param {
                    name: p.name.clone(),
                    unit: p.unit.value(),
                    docs: p.docs.clone(),
                    default: p.default,
                    constraint: p.constraint,
                }
            })
            .collect()
    }

    pub(super) fn checks(&self) -> Vec<ir::Check> {
        self.decl
            .checks
            .iter()
            .filter_map(|c| {
                let lhs = self.const_expr(&c.lhs, "a `check` condition");
                let rhs = self.const_expr(&c.rhs, "a `check` condition");
                let (lhs, rhs) = (lhs?, rhs?);
                let mut ps = Vec::new();
                lhs.params(&mut ps);
                rhs.params(&mut ps);
                let text = format!("{} {} {}", c.lhs.text(), c.op.as_str(), c.rhs.text());
                Some(ir::Check {
                    lhs,
                    op: c.op,
                    rhs,
                    msg: c.msg.value(),
                    text,
                    params: ps,
                })
            })
            .collect()
    }

    pub(super) fn dofs(&self) -> Vec<ir::Dof> {
        self.decl
            .dofs
            .iter()
            .map(|x| ir::Dof {
                name: x.name.clone(),
                kind: x.kind,
                docs: x.docs.clone(),
                init: x
                    .init
                    .as_ref()
                    .and_then(|e| self.const_expr(e, "an `init` value")),
            })
            .collect()
    }

    pub(super) fn states(&self) -> Vec<ir::State> {
        let cx = self.cx;
        self.decl
            .states
            .iter()
            .map(|x| {
                if x.unit.value().trim().is_empty() {
                    cx.error_spanned_by(&x.unit, format!("empty unit for state `{}`", pn(&x.name)));
                }
                ir::State {
                    name: x.name.clone(),
                    unit: x.unit.value(),
                    docs: x.docs.clone(),
                    init: x
                        .init
                        .as_ref()
                        .and_then(|e| self.const_expr(e, "an `init` value")),
                }
            })
            .collect()
    }
}
