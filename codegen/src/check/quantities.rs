//! Named quantities: `let`s and contact patches evaluated in dependency order (a cycle is an
//! error naming both ends), and the model's outputs in declaration order.

use super::pn;
use super::{Lower, Scope, Sym};
use crate::ast::{Name, Qty};
use crate::ir::{self, Quantity, Ref};

impl<'a> Lower<'a> {
    /// Dependencies of a quantity on other quantities (lets / contacts).
    fn quantity_deps(&self, q: Quantity) -> Vec<(Quantity, &'a Name)> {
        let d = self.decl;
        let mut names = Vec::new();
        match q {
            Quantity::Let(i) => d.lets[i].expr.names(&mut names),
            Quantity::Contact(i) => {
                let c = &d.contacts[i];
                for (lo, hi) in c.annulus.iter().chain(c.line.iter()) {
                    lo.names(&mut names);
                    hi.names(&mut names);
                }
                if let Some((a, b, t1, t2)) = &c.sector {
                    for e in [a, b, t1, t2] {
                        e.names(&mut names);
                    }
                }
                for e in [&c.stress, &c.law, &c.friction].into_iter().flatten() {
                    e.names(&mut names);
                }
                if let Some((s, eps)) = &c.sliding {
                    s.names(&mut names);
                    if let Some(eps) = eps {
                        eps.names(&mut names);
                    }
                }
            }
        }
        names
            .into_iter()
            .filter_map(|n| match self.syms.get(&n.to_string()) {
                Some(Sym::Let(i)) => Some((Quantity::Let(*i), n)),
                Some(Sym::Out(c, _)) => Some((Quantity::Contact(*c), n)),
                _ => None,
            })
            .collect()
    }

    fn quantity_name(&self, q: Quantity) -> String {
        match q {
            Quantity::Let(i) => format!("let `{}`", pn(&self.decl.lets[i].name)),
            Quantity::Contact(i) => format!("contact `{}`", pn(&self.decl.contacts[i].name)),
        }
    }

    /// Dependency order of lets and contacts; cycles are errors.
    pub(super) fn order(&self) -> Vec<Quantity> {
        let qs: Vec<Quantity> = self
            .decl
            .quantity_order
            .iter()
            .map(|q| match *q {
                Qty::Contact(i) => Quantity::Contact(i),
                Qty::Let(i) => Quantity::Let(i),
            })
            .collect();
        let idx = |q: Quantity| qs.iter().position(|x| *x == q).expect("declared quantity");
        let mut mark = vec![0u8; qs.len()];
        let mut order = Vec::new();
        fn visit(
            l: &Lower,
            q: Quantity,
            idx: &dyn Fn(Quantity) -> usize,
            mark: &mut Vec<u8>,
            order: &mut Vec<Quantity>,
        ) -> bool {
            let i = idx(q);
            match mark[i] {
                2 => return true,
                1 => return false,
                _ => {}
            }
            mark[i] = 1;
            for (dq, name) in l.quantity_deps(q) {
                if !visit(l, dq, idx, mark, order) {
                    if mark[i] != 3 {
                        l.cx.error_spanned_by(
                            name,
                            format!(
                                "circular definition: {} depends on {} which depends back on it",
                                l.quantity_name(q),
                                l.quantity_name(dq)
                            ),
                        );
                    }
                    mark[i] = 2;
                    order.push(q);
                    return true;
                }
            }
            mark[i] = 2;
            order.push(q);
            true
        }
        for &q in &qs {
            visit(self, q, &idx, &mut mark, &mut order);
        }
        order
    }

    /// Every `let` and contact lowered in dependency order: `(order, lets, contacts)`, `None`
    /// entries where an error was recorded.
    #[allow(clippy::type_complexity)]
    pub(super) fn quantities(
        &mut self,
    ) -> (
        Vec<Quantity>,
        Vec<Option<ir::Let>>,
        Vec<Option<ir::Contact>>,
    ) {
        let d = self.decl;
        let order = self.order();
        let mut lets: Vec<Option<ir::Let>> = vec![None; d.lets.len()];
        let mut contacts: Vec<Option<ir::Contact>> = vec![None; d.contacts.len()];
        for &q in &order {
            match q {
                Quantity::Let(i) => {
                    let ld = &d.lets[i];
                    if let Some(e) = self.expr(&ld.expr, Scope::General) {
                        self.let_ty[i] = Some(e.ty);
                        lets[i] = Some(ir::Let {
                            name: ld.name.clone(),
                            unit: ld.unit.value(),
                            docs: ld.docs.clone(),
                            expr: e,
                        });
                    }
                }
                Quantity::Contact(i) => contacts[i] = self.contact(&d.contacts[i]),
            }
        }
        (order, lets, contacts)
    }

    /// The outputs: every `let` and the three outputs of every contact, in declaration order.
    pub(super) fn outputs(&self, lets: &[ir::Let], contacts: &[ir::Contact]) -> Vec<ir::Output> {
        let mut outputs = Vec::new();
        for q in &self.decl.quantity_order {
            match *q {
                Qty::Contact(i) => {
                    let c = &contacts[i];
                    let doc0 = c.docs.first().cloned().unwrap_or_default();
                    let what: [(&str, &str); 6] = match &c.shape {
                        ir::Shape::Annulus { .. } => [
                            ("lb", "normal force F_n = ∬ F̂n r dr dθ (Eq. 7)"),
                            ("lb*in", "yaw moment M_b = ∬ F̂n r² sinθ dr dθ (Eqs. 10, 12)"),
                            ("lb*in", "friction torque T = sgn·μ ∬ F̂n r² dr dθ (Eq. 9)"),
                            ("-", "fraction of the annulus in compression, x = a − b r sinθ > 0 (docs/contact.md)"),
                            ("", ""),
                            ("", ""),
                        ],
                        ir::Shape::Sector { .. } => [
                            ("lb", "normal force F_n = ∬ F̂n dA over the sector"),
                            ("lb*in", "tilt moment ∬ F̂n r sinθ dA (conjugate to the first tilt)"),
                            ("lb*in", "friction torque T = sgn·μ ∬ F̂n r dA about the disc axis"),
                            ("", ""),
                            ("lb*in", "tilt moment ∬ F̂n r cosθ dA (conjugate to the second tilt)"),
                            ("", ""),
                        ],
                        ir::Shape::Line { .. } => [
                            ("lb", "normal force F_n = ∫ f ds along the line"),
                            ("lb*in", "tilt moment ∫ f s ds"),
                            ("", ""),
                            ("-", "fraction of the line in compression, x = a − b s > 0"),
                            ("", ""),
                            ("lb", "friction force sgn·μ·F_n along the sliding direction"),
                        ],
                        ir::Shape::Point => [
                            ("lb", "normal force F_n = f(x, xdot)"),
                            ("", ""),
                            ("", ""),
                            ("-", "1 while the point is in compression (x > 0), else 0"),
                            ("", ""),
                            ("lb", "friction force sgn·μ·F_n along the sliding direction"),
                        ],
                    };
                    // outputs in the order normal, moment(s), torque, friction force, fraction
                    for k in [
                        ir::OUT_NORMAL,
                        ir::OUT_MOMENT,
                        ir::OUT_MOMENT2,
                        ir::OUT_TORQUE,
                        ir::OUT_FRICTION,
                        ir::OUT_FRACTION,
                    ] {
                        if let Some(o) = &c.outs[k] {
                            outputs.push(ir::Output {
                                name: crate::ast::public_name(&o.to_string()),
                                unit: what[k].0.into(),
                                doc: format!("{} {}", doc0, what[k].1).trim().to_string(),
                                src: Ref::Out(i, k),
                            });
                        }
                    }
                }
                Qty::Let(i) => {
                    let l = &lets[i];
                    outputs.push(ir::Output {
                        name: crate::ast::public_name(&l.name.to_string()),
                        unit: l.unit.clone(),
                        doc: l.docs.join(" "),
                        src: Ref::Let(i),
                    });
                }
            }
        }
        outputs
    }
}
