//! Port equations: the generalised forces a component applies through its ports, always with
//! their reactions (model-dsl/README.md, "Port forces and reactions").
//!
//! A component may write `eq PORT { force EXPR; }` for a port: the composite adds the line to
//! the equation of the DOF the port is connected to, or drops it when the port is connected to
//! `ground` (the body is the fixed frame). Three rules make a force without its reaction a
//! compile error instead of an accident:
//!
//! 1. a port equation has only `force` lines (mass, springs and dampers belong to the model
//!    that owns the DOF);
//! 2. *balance*: over the ports of one kind (translation, rotation) the force terms cancel term
//!    by term — `force F_pist;` on `x_p` needs `force -F_pist;` on another translation port
//!    (the body the first pushes against). This is momentum balance for forces along parallel
//!    lines and moments about parallel axes, which is what ports of the same kind carry in the
//!    brake models (axial forces, yaw moments); it is necessary, not sufficient, and the
//!    models' tests check the physics;
//! 3. the composite may not apply a force the component applies through its ports a second
//!    time: a `let` named in a port force line cannot appear in the composite's `extend eq`
//!    lines or `replace let` expressions.

use crate::ast::{public_name, BinOp, EqLine, Expr, ExprKind, ModelDecl, Name};
use crate::ctxt::Ctxt;

/// The name a port is connected to when its body is the fixed frame (`connect x_h = ground;`).
pub(super) const GROUND: &str = "ground";

/// Whether `eq` of `decl` is the equation of one of its ports.
pub(super) fn is_port_eq(decl: &ModelDecl, eq: &Name) -> bool {
    let n = eq.to_string();
    decl.ports.iter().any(|p| p.name == n)
}

/// Rules 1 and 2 on one component's (unrolled) text.
pub(super) fn check_component_ports(decl: &ModelDecl, cx: &Ctxt) {
    // (kind of the port, port name, sign, term)
    let mut terms: Vec<(bool, String, f64, &Expr)> = Vec::new();
    for eq in decl.eqs.iter().filter(|e| is_port_eq(decl, &e.name)) {
        let port = eq.name.to_string();
        let Some(p) = decl.ports.iter().find(|p| p.name == port) else {
            continue;
        };
        let rotation = matches!(p.kind, crate::ast::DofKindKw::Rotation);
        for line in &eq.lines {
            match line {
                EqLine::Force(_, e) => {
                    let mut v = Vec::new();
                    signed_terms(e, 1.0, &mut v);
                    terms.extend(v.into_iter().map(|(s, t)| (rotation, port.clone(), s, t)));
                }
                EqLine::Mass(kw, _)
                | EqLine::Damper(kw, ..)
                | EqLine::Spring(kw, ..)
                | EqLine::Rate(kw, _) => cx.error_spanned_by(
                    kw,
                    format!(
                        "the equation of port `{}` takes only `force` lines: the DOF it connects to is owned by another model, which has its mass, springs and dampers",
                        public_name(&port)
                    ),
                ),
                EqLine::Coulomb(c) => cx.error_spanned_by(
                    &c.kw,
                    format!(
                        "the equation of port `{}` takes only `force` lines",
                        public_name(&port)
                    ),
                ),
            }
        }
    }
    // rule 2: per kind, every term cancels against an opposite one
    let mut used = vec![false; terms.len()];
    for a in 0..terms.len() {
        if used[a] {
            continue;
        }
        let (kind, _, sign, t) = &terms[a];
        let key = t.text();
        let partner = (0..terms.len()).find(|&b| {
            !used[b]
                && b != a
                && terms[b].0 == *kind
                && terms[b].2 == -sign
                && terms[b].3.text() == key
        });
        if let Some(b) = partner {
            used[a] = true;
            used[b] = true;
        }
    }
    for (k, (rotation, port, sign, t)) in terms.iter().enumerate() {
        if used[k] {
            continue;
        }
        let kind = if *rotation { "rotation" } else { "translation" };
        let term = t.text();
        let opposite = if *sign > 0.0 {
            format!("-{}", paren(&term))
        } else {
            term.clone()
        };
        cx.push(t.sp.error(format!(
            "`{}{term}` acts on the {kind} port `{}` without its reaction: a component applies a force to a body only together with the equal and opposite one on the body it pushes against — add `force {opposite};` to the equation of that body's {kind} port (connect the port to `ground` if the body is the fixed frame)",
            if *sign > 0.0 { "" } else { "-" },
            public_name(port)
        )));
    }
}

fn paren(s: &str) -> String {
    if s.contains(' ') {
        format!("({s})")
    } else {
        s.to_string()
    }
}

/// The additive terms of `e` with their signs (`a - (b + c)` → +a, −b, −c).
fn signed_terms<'a>(e: &'a Expr, sign: f64, out: &mut Vec<(f64, &'a Expr)>) {
    match &e.kind {
        ExprKind::Bin(BinOp::Add, a, b) => {
            signed_terms(a, sign, out);
            signed_terms(b, sign, out);
        }
        ExprKind::Bin(BinOp::Sub, a, b) => {
            signed_terms(a, sign, out);
            signed_terms(b, -sign, out);
        }
        ExprKind::Neg(a) => signed_terms(a, -sign, out),
        _ => out.push((sign, e)),
    }
}

/// The `let`s of `decl` that its port equations apply (rule 3), by their names in `decl`.
pub(super) fn port_force_lets(decl: &ModelDecl) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for eq in decl.eqs.iter().filter(|e| is_port_eq(decl, &e.name)) {
        for line in &eq.lines {
            if let EqLine::Force(_, e) = line {
                let mut names = Vec::new();
                e.names(&mut names);
                for n in names {
                    let s = n.to_string();
                    if decl.lets.iter().any(|l| l.name == s) && !out.contains(&s) {
                        out.push(s);
                    }
                }
            }
        }
    }
    out
}

/// Rule 3 on the composite's own text: `applied` are the port-force `let`s of the parts (names
/// as the composite sees them) with the component that applies each.
pub(super) fn check_reapplied(m: &ModelDecl, applied: &[(String, String)], cx: &Ctxt) {
    let report = |e: &Expr, what: &str| {
        let mut names = Vec::new();
        e.names(&mut names);
        for n in names {
            let s = n.to_string();
            if let Some((_, comp)) = applied.iter().find(|(x, _)| *x == s) {
                cx.error_spanned_by(
                    n,
                    format!(
                        "`{}` is a force `{comp}` applies through its ports, with its reaction; using it in {what} would apply it a second time, without a reaction (the component's port equations already add it to the DOFs its ports connect to)",
                        public_name(&s)
                    ),
                );
            }
        }
    };
    for e in &m.extends {
        for line in &e.lines {
            match line {
                EqLine::Mass(_, x) | EqLine::Force(_, x) | EqLine::Rate(_, x) => report(
                    x,
                    &format!("`extend eq {}`", public_name(&e.name.to_string())),
                ),
                EqLine::Damper(_, x, _) | EqLine::Spring(_, x, _) => report(
                    x,
                    &format!("`extend eq {}`", public_name(&e.name.to_string())),
                ),
                EqLine::Coulomb(c) => report(
                    &c.force,
                    &format!("`extend eq {}`", public_name(&e.name.to_string())),
                ),
            }
        }
    }
    for r in &m.replaces {
        report(
            &r.expr,
            &format!("`replace let {}`", public_name(&r.name.to_string())),
        );
    }
}
