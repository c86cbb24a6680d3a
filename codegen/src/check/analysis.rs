//! The `analysis { ... }` block: default axes over parameters inside their constraints,
//! recorded names (signal, columns), two-instance pair roles and hints.

use super::pn;
use super::{Lower, Scope, Sym};
use crate::ast;
use crate::ir;
use proc_macro2::Ident;

impl Lower<'_> {
    /// A default axis: a declared parameter, values inside its sign constraint.
    fn axis(&self, a: &ast::AxisDecl) -> Option<ir::Axis> {
        let name = a.name.to_string();
        match self.syms.get(&name) {
            Some(Sym::Param(i)) => {
                let p = &self.decl.params[*i];
                let ok = |v: f64| match p.constraint {
                    ast::ConstraintKw::Positive => v > 0.0,
                    ast::ConstraintKw::NonNeg => v >= 0.0,
                    ast::ConstraintKw::Finite => v.is_finite(),
                };
                if !(ok(a.start) && ok(a.stop)) {
                    self.cx.push(a.span.error(format!(
                        "the axis of `{}` runs from {} to {}, outside the parameter's own constraint",
                        crate::ast::public_name(&name),
                        a.start,
                        a.stop
                    )));
                    return None;
                }
                Some(ir::Axis {
                    name: crate::ast::public_name(&name),
                    start: a.start,
                    stop: a.stop,
                    count: a.count,
                })
            }
            Some(other) => {
                self.cx.error_spanned_by(
                    &a.name,
                    format!(
                        "`{}` is {}; a grid axis runs over a parameter",
                        crate::ast::public_name(&name),
                        other.describe()
                    ),
                );
                None
            }
            None => {
                self.unknown_name(&a.name);
                None
            }
        }
    }

    /// A name the time-history analyses record: a DOF, state or output.
    fn recorded(&self, id: &Ident, what: &str) -> Option<String> {
        let name = id.to_string();
        match self.syms.get(&name) {
            Some(Sym::Dof(_) | Sym::State(_) | Sym::Let(_) | Sym::Out(..)) => {
                Some(crate::ast::public_name(&name))
            }
            Some(Sym::Param(_)) => {
                self.cx.error_spanned_by(
                    id,
                    format!("{what} `{}` is a parameter; expected a DOF, state, `let` or contact output", crate::ast::public_name(&name)),
                );
                None
            }
            None => {
                self.unknown_name(id);
                None
            }
        }
    }

    /// Lower the `analysis { ... }` block.
    pub(super) fn analysis(&self) -> ir::Analysis {
        let Some(a) = &self.decl.analysis else {
            return ir::Analysis::default();
        };
        let cx = self.cx;
        let map = a.map.as_ref().and_then(|[x, y]| {
            let (x, y) = (self.axis(x), self.axis(y));
            let (x, y) = (x?, y?);
            if x.name == y.name {
                cx.error_spanned_by(
                    &a.map.as_ref()?[1].name,
                    format!("the map's x and y axes are both `{}`", pn(&x.name)),
                );
                return None;
            }
            Some([x, y])
        });
        let sweep = a.sweep.as_ref().and_then(|s| self.axis(s));
        let signal = a
            .signal
            .as_ref()
            .and_then(|s| self.recorded(s, "the signal"));
        let mut columns: Vec<String> = Vec::new();
        for c in &a.columns {
            if let Some(n) = self.recorded(c, "the column") {
                if columns.contains(&n) {
                    cx.error_spanned_by(c, format!("column `{n}` is listed twice"));
                } else {
                    columns.push(n);
                }
            }
        }
        let pair = a.pair.as_ref().and_then(|p| {
            let mut ok = true;
            for inst in &p.instances {
                let q = |m: &Ident| format!("{inst}{}{m}", crate::ast::QUAL_SEP);
                if !matches!(self.syms.get(&q(&p.phase)), Some(Sym::Dof(_) | Sym::State(_))) {
                    cx.error_spanned_by(
                        &p.phase,
                        format!("`pair`: `{}` is not a DOF of this model (expected `phase` to name a DOF every instance of the pair has)", crate::ast::public_name(&q(&p.phase))),
                    );
                    ok = false;
                }
                if let Some(l) = &p.load {
                    if !matches!(self.syms.get(&q(l)), Some(Sym::Let(_) | Sym::Out(..))) {
                        cx.error_spanned_by(
                            l,
                            format!("`pair`: `{}` is not an output of this model (expected `load` to name an output every instance of the pair has)", crate::ast::public_name(&q(l))),
                        );
                        ok = false;
                    }
                }
            }
            if p.instances[0] == p.instances[1] {
                cx.error_spanned_by(&p.instances[1], "`pair` needs two different instances");
                ok = false;
            }
            ok.then(|| ir::Pair {
                instances: [p.instances[0].to_string(), p.instances[1].to_string()],
                phase: p.phase.to_string(),
                load: p.load.as_ref().map(|l| l.to_string()),
            })
        });
        let mut hints = Vec::new();
        for h in &a.hints {
            let (l, r) = (
                self.expr(&h.lhs, Scope::General),
                self.expr(&h.rhs, Scope::General),
            );
            if let (Some(lhs), Some(rhs)) = (l, r) {
                hints.push(ir::Hint {
                    lhs,
                    op: h.op,
                    rhs,
                    msg: h.msg.value(),
                    lhs_text: h.lhs.text(),
                    rhs_text: h.rhs.text(),
                });
            }
        }
        ir::Analysis {
            map,
            sweep,
            signal,
            columns,
            pair,
            hints,
        }
    }
}
