//! Semantic checks and lowering of the syntax tree to the typed IR.
//!
//! Every problem is pushed to the [`Ctxt`] with a span on the offending token, and checking goes
//! on so that all errors of a model text are reported together.

use crate::assemble::Matrix;
use crate::ast::{self, EqLine, Expr, ExprKind, ModelDecl, Sp};
use crate::ctxt::Ctxt;
use crate::ir::{self, Quantity, Ref, TExpr, TKind, Ty, FUNCS};
use proc_macro2::Ident;
use std::collections::HashMap;

/// What a declared name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sym {
    Param(usize),
    Dof(usize),
    State(usize),
    Let(usize),
    Out(usize, usize),
}

impl Sym {
    fn describe(self) -> &'static str {
        match self {
            Sym::Param(_) => "a parameter",
            Sym::Dof(_) => "a second-order DOF",
            Sym::State(_) => "a first-order state",
            Sym::Let(_) => "a `let` quantity",
            Sym::Out(..) => "a contact output",
        }
    }
}

/// Where an expression occurs, which decides what it may refer to.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Scope {
    /// Anywhere in the equations.
    General,
    /// Inside a contact stress polynomial: `x` and `xdot` are the local variables.
    Stress,
}

struct Lower<'a> {
    cx: &'a Ctxt,
    decl: &'a ModelDecl,
    syms: HashMap<String, Sym>,
    /// Names declared more than once (reported once; follow-up errors suppressed).
    dups: Vec<String>,
    let_ty: Vec<Option<Ty>>,
}

/// Edit distance for "did you mean" hints.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Whether `a` is within the "did you mean" edit distance of `b`.
pub fn near(a: &str, b: &str) -> bool {
    distance(a, b) <= 1.max(b.len() / 3)
}

fn closest<'b>(name: &str, candidates: impl Iterator<Item = &'b String>) -> Option<&'b String> {
    candidates
        .map(|c| (distance(name, c), c))
        .filter(|(d, c)| *d <= 1.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn join_names<'b>(names: impl Iterator<Item = &'b Ident>) -> String {
    names.map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
}

/// Lower the parsed model to the typed IR, recording every error in `cx`.
/// Returns `None` if any error was found.
pub fn lower(decl: &ModelDecl, cx: &Ctxt) -> Option<ir::Model> {
    let mut l = Lower {
        cx,
        decl,
        syms: HashMap::new(),
        dups: Vec::new(),
        let_ty: vec![None; decl.lets.len()],
    };
    l.declare_names();
    l.run()
}

impl<'a> Lower<'a> {
    fn declare(&mut self, id: &Ident, sym: Sym) {
        let name = id.to_string();
        if name == "der" || FUNCS.iter().any(|(f, _)| *f == name) {
            self.cx.error_spanned_by(
                id,
                format!("`{name}` is a built-in function and cannot be used as a name"),
            );
            return;
        }
        if !self.decl.composed && name.contains(crate::ast::QUAL_SEP) {
            self.cx.error_spanned_by(
                id,
                format!(
                    "`{}` is reserved for instance prefixes and may not appear in names",
                    crate::ast::QUAL_SEP
                ),
            );
            return;
        }
        if let Some(prev) = self.syms.get(&name) {
            self.cx.error_spanned_by(
                id,
                format!(
                    "duplicate name `{name}`: already declared as {}; every parameter, DOF, state, let and contact output needs its own name",
                    prev.describe()
                ),
            );
            self.dups.push(name);
            return;
        }
        self.syms.insert(name, sym);
    }

    fn declare_names(&mut self) {
        let d = self.decl;
        for (i, p) in d.params.iter().enumerate() {
            self.declare(&p.name, Sym::Param(i));
        }
        for (i, p) in d.dofs.iter().enumerate() {
            self.declare(&p.name, Sym::Dof(i));
        }
        for (i, p) in d.states.iter().enumerate() {
            self.declare(&p.name, Sym::State(i));
        }
        for (i, p) in d.lets.iter().enumerate() {
            self.declare(&p.name, Sym::Let(i));
        }
        for (ci, c) in d.contacts.iter().enumerate() {
            for (k, o) in [&c.normal, &c.moment, &c.torque].into_iter().enumerate() {
                if let Some(o) = o {
                    self.declare(o, Sym::Out(ci, k));
                }
            }
        }
    }

    fn dof_list(&self) -> String {
        join_names(self.decl.dofs.iter().map(|d| &d.name))
    }

    fn all_dof_state_list(&self) -> String {
        join_names(
            self.decl
                .dofs
                .iter()
                .map(|d| &d.name)
                .chain(self.decl.states.iter().map(|s| &s.name)),
        )
    }

    /// Resolve a name to a second-order DOF index, with an error naming what was expected.
    fn second_order_dof(&self, id: &Ident, what: &str) -> Option<usize> {
        match self.syms.get(&id.to_string()) {
            Some(Sym::Dof(i)) => Some(*i),
            Some(Sym::State(_)) => {
                self.cx.error_spanned_by(
                    id,
                    format!("`{id}` is a first-order state, but {what} needs a second-order DOF; expected one of {}", self.dof_list()),
                );
                None
            }
            _ => {
                self.cx.error_spanned_by(
                    id,
                    format!(
                        "unknown DOF `{id}` for {what}; expected one of {}",
                        self.dof_list()
                    ),
                );
                None
            }
        }
    }

    fn unknown_name(&self, id: &Ident) {
        let raw = id.to_string();
        let name = crate::ast::public_name(&raw);
        let hint = closest(&raw, self.syms.keys())
            .map(|c| format!(" (did you mean `{}`?)", crate::ast::public_name(c)))
            .unwrap_or_default();
        self.cx.error_spanned_by(
            id,
            format!("unknown name `{name}`{hint}; expected a parameter, DOF, state, `let` or contact output of this model"),
        );
    }

    /// Lower an expression; `None` after recording an error.
    fn expr(&self, e: &Expr, scope: Scope) -> Option<TExpr> {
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
    fn const_expr(&self, e: &Expr, what: &str) -> Option<TExpr> {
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

    fn describe_ref(&self, r: Ref) -> String {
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

    /// Dependencies of a quantity on other quantities (lets / contacts).
    fn quantity_deps(&self, q: Quantity) -> Vec<(Quantity, &'a Ident)> {
        let d = self.decl;
        let mut names = Vec::new();
        match q {
            Quantity::Let(i) => d.lets[i].expr.names(&mut names),
            Quantity::Contact(i) => {
                let c = &d.contacts[i];
                if let Some((lo, hi)) = &c.annulus {
                    lo.names(&mut names);
                    hi.names(&mut names);
                }
                for e in [&c.stress, &c.friction].into_iter().flatten() {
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
            Quantity::Let(i) => format!("let `{}`", self.decl.lets[i].name),
            Quantity::Contact(i) => format!("contact `{}`", self.decl.contacts[i].name),
        }
    }

    /// Dependency order of lets and contacts; cycles are errors.
    fn order(&self) -> Vec<Quantity> {
        let qs: Vec<Quantity> = self
            .decl
            .quantity_order
            .iter()
            .map(|&(c, i)| {
                if c {
                    Quantity::Contact(i)
                } else {
                    Quantity::Let(i)
                }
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

    fn run(&mut self) -> Option<ir::Model> {
        let d = self.decl;
        let cx = self.cx;
        if d.name.is_none() {
            cx.error_spanned_by(
                &d.ident,
                format!(
                    "model `{}` has no command-line name; add `name = \"snake_case_name\";`",
                    d.ident
                ),
            );
        }
        if d.dofs.is_empty() && d.states.is_empty() {
            cx.error_spanned_by(
                &d.ident,
                "the model declares no DOFs (`dofs { ... }`) and no states (`states { ... }`)",
            );
        }
        let params: Vec<ir::Param> = d
            .params
            .iter()
            .map(|p| {
                if p.unit.value().trim().is_empty() {
                    cx.error_spanned_by(
                        &p.unit,
                        format!("empty unit for parameter `{}`; write e.g. `\"lb/in\"` or `\"-\"` for a dimensionless one", p.name),
                    );
                }
                let ok = match p.constraint {
                    ast::ConstraintKw::Positive => p.default > 0.0,
                    ast::ConstraintKw::NonNeg => p.default >= 0.0,
                    ast::ConstraintKw::Finite => true,
                };
                if !ok || !p.default.is_finite() {
                    cx.push(syn::Error::new(
                        p.default_span,
                        format!("default value of `{}` violates its own constraint", p.name),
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
            .collect();

        // lets and contacts in dependency order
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

        let checks = d
            .checks
            .iter()
            .filter_map(|c| {
                let lhs = self.const_expr(&c.lhs, "a `check` condition");
                let rhs = self.const_expr(&c.rhs, "a `check` condition");
                let (lhs, rhs) = (lhs?, rhs?);
                let mut ps = Vec::new();
                lhs.params(&mut ps);
                rhs.params(&mut ps);
                let text = format!(
                    "{} {} {}",
                    expr_text(&c.lhs, d),
                    c.op.as_str(),
                    expr_text(&c.rhs, d)
                );
                Some(ir::Check {
                    lhs,
                    op: c.op,
                    rhs,
                    msg: c.msg.value(),
                    text,
                    params: ps,
                })
            })
            .collect();

        let dofs: Vec<ir::Dof> = d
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
            .collect();
        let states: Vec<ir::State> = d
            .states
            .iter()
            .map(|x| {
                if x.unit.value().trim().is_empty() {
                    cx.error_spanned_by(&x.unit, format!("empty unit for state `{}`", x.name));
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
            .collect();

        // equations
        let n2 = d.dofs.len();
        let n1 = d.states.len();
        let mut mass: Vec<Option<TExpr>> = vec![None; n2];
        let mut stiffness = Matrix::default();
        let mut damping = Matrix::default();
        let mut coulombs: Vec<Vec<ir::Coulomb>> = vec![Vec::new(); n2];
        let mut forces: Vec<Vec<TExpr>> = vec![Vec::new(); n2];
        let mut rates: Vec<Option<TExpr>> = vec![None; n1];
        let mut seen_dof: Vec<Option<&Ident>> = vec![None; n2];
        let mut seen_state: Vec<Option<&Ident>> = vec![None; n1];
        for eq in &d.eqs {
            match self.syms.get(&eq.name.to_string()) {
                Some(Sym::Dof(i)) => {
                    let i = *i;
                    if seen_dof[i].is_some() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!("second `eq {}`: each DOF has exactly one equation", eq.name),
                        );
                        continue;
                    }
                    seen_dof[i] = Some(&eq.name);
                    for line in &eq.lines {
                        match line {
                            EqLine::Mass(kw, e) => {
                                if mass[i].is_some() {
                                    cx.error_spanned_by(
                                        kw,
                                        format!(
                                            "second `mass` in `eq {}`: a DOF has exactly one mass",
                                            eq.name
                                        ),
                                    );
                                    continue;
                                }
                                mass[i] = self.const_expr(e, "a mass");
                                if mass[i].is_none() {
                                    mass[i] = Some(TExpr::num(1.0, e.sp)); // error already recorded
                                }
                            }
                            EqLine::Damper(_, e, to) | EqLine::Spring(_, e, to) => {
                                let is_spring = matches!(line, EqLine::Spring(..));
                                let what = if is_spring {
                                    "a spring coefficient"
                                } else {
                                    "a damper coefficient"
                                };
                                let Some(k) = self.const_expr(e, what) else {
                                    continue;
                                };
                                let m = if is_spring {
                                    &mut stiffness
                                } else {
                                    &mut damping
                                };
                                match to {
                                    None => m.add_ground(i, k),
                                    Some(o) => {
                                        let Some(j) =
                                            self.second_order_dof(o, "the other end of an element")
                                        else {
                                            continue;
                                        };
                                        if j == i {
                                            cx.error_spanned_by(o, format!("an element from `{}` to itself; leave out `to {}` for an element to ground", eq.name, o));
                                            continue;
                                        }
                                        m.add_between(i, j, k);
                                    }
                                }
                            }
                            EqLine::Coulomb {
                                kw,
                                force,
                                rate,
                                eps,
                                equiv,
                            } => {
                                let f = self.expr(force, Scope::General);
                                let r = match rate {
                                    Some(r) => self.expr(r, Scope::General),
                                    None => Some(TExpr::reference(
                                        Ref::V(i),
                                        Ty::Dyn,
                                        Sp::one(kw.span()),
                                    )),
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
                                if let (Some(force), Some(rate), Some(eps), Some(equiv)) =
                                    (f, r, e, q)
                                {
                                    coulombs[i].push(ir::Coulomb {
                                        force,
                                        rate,
                                        eps,
                                        equiv,
                                    });
                                }
                            }
                            EqLine::Force(_, e) => {
                                if let Some(t) = self.expr(e, Scope::General) {
                                    forces[i].push(t);
                                }
                            }
                            EqLine::Rate(kw, _) => {
                                cx.error_spanned_by(kw, format!("`{}` is a second-order DOF: its equation uses mass, damper, spring, coulomb and force lines, not `rate` (declare it under `states` for a first-order state)", eq.name));
                            }
                        }
                    }
                    if mass[i].is_none() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!(
                                "`eq {}` has no mass; add `mass EXPR;` (lb*s^2/in or lb*in*s^2)",
                                eq.name
                            ),
                        );
                    }
                }
                Some(Sym::State(k)) => {
                    let k = *k;
                    if seen_state[k].is_some() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!(
                                "second `eq {}`: each state has exactly one equation",
                                eq.name
                            ),
                        );
                        continue;
                    }
                    seen_state[k] = Some(&eq.name);
                    for line in &eq.lines {
                        match line {
                            EqLine::Rate(kw, e) => {
                                if rates[k].is_some() {
                                    cx.error_spanned_by(kw, format!("second `rate` in `eq {}`", eq.name));
                                    continue;
                                }
                                rates[k] = self.expr(e, Scope::General);
                                if rates[k].is_none() {
                                    rates[k] = Some(TExpr::num(0.0, e.sp));
                                }
                            }
                            EqLine::Mass(kw, _) => cx.error_spanned_by(kw, format!("first-order state `{}` cannot have a mass; its equation is `rate EXPR;` (d{}/dt = EXPR)", eq.name, eq.name)),
                            EqLine::Damper(kw, ..) | EqLine::Spring(kw, ..) | EqLine::Force(kw, _) | EqLine::Coulomb { kw, .. } => cx.error_spanned_by(kw, format!("`{kw}` applies to second-order DOFs; first-order state `{}` takes only `rate EXPR;`", eq.name)),
                        }
                    }
                    if rates[k].is_none() {
                        cx.error_spanned_by(
                            &eq.name,
                            format!("`eq {}` has no rate; add `rate EXPR;`", eq.name),
                        );
                    }
                }
                _ if self.dups.contains(&eq.name.to_string()) => {}
                _ => {
                    cx.error_spanned_by(
                        &eq.name,
                        format!(
                            "unknown DOF `{}`; expected one of {}",
                            eq.name,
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
                        x.name, x.name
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
                        x.name, x.name
                    ),
                );
            }
        }

        // explicit coupled blocks
        for b in &d.blocks {
            let idx: Vec<Option<usize>> = b
                .dofs
                .iter()
                .map(|x| self.second_order_dof(x, &format!("a `{}` block", b.kw)))
                .collect();
            let n = b.dofs.len();
            for (a, x) in b.dofs.iter().enumerate() {
                if b.dofs[..a].iter().any(|y| y == x) {
                    cx.error_spanned_by(x, format!("DOF `{x}` appears twice in the block"));
                }
            }
            if n == 0 {
                cx.push(b.bracket.error("a block needs at least one DOF"));
                continue;
            }
            if b.rows.len() != n || b.rows.iter().any(|r| r.len() != n) {
                let shape = b
                    .rows
                    .iter()
                    .map(|r| r.len().to_string())
                    .collect::<Vec<_>>()
                    .join(", ");
                cx.push(b.bracket.error(format!(
                    "the block over {n} DOFs needs a {n}×{n} matrix (rows separated by `;`), got {} row(s) of length {shape}",
                    b.rows.len()
                )));
                continue;
            }
            let m = if b.is_stiffness {
                &mut stiffness
            } else {
                &mut damping
            };
            for (r, row) in b.rows.iter().enumerate() {
                for (c, e) in row.iter().enumerate() {
                    let what = if b.is_stiffness {
                        "a stiffness-block entry"
                    } else {
                        "a damping-block entry"
                    };
                    if let (Some(t), Some(i), Some(j)) = (self.const_expr(e, what), idx[r], idx[c])
                    {
                        if !matches!(t.kind, TKind::Num(v) if v == 0.0) {
                            m.add(i, j, false, t);
                        }
                    }
                }
            }
        }

        // Euler–Bernoulli beam elements (Appendix B torque tube and axle)
        for b in &d.beams {
            let ei = self.const_expr(&b.ei, "a beam `EI`");
            let len = self.const_expr(&b.len, "a beam `L`");
            let mut idx: Vec<Option<usize>> = Vec::new();
            let mut ok = true;
            for end in &b.ends {
                match end {
                    None => idx.extend([None, None]),
                    Some((y, s)) => {
                        let a = self.second_order_dof(y, "a beam end deflection");
                        let c = self.second_order_dof(s, "a beam end slope");
                        ok &= a.is_some() && c.is_some();
                        idx.extend([a, c]);
                    }
                }
            }
            let (Some(ei), Some(len)) = (ei, len) else {
                continue;
            };
            if !ok {
                continue;
            }
            crate::assemble::add_beam(&mut stiffness, &idx, &ei, &len);
        }

        let analysis = self.analysis();

        if cx.has_errors() {
            return None;
        }
        let lets: Vec<ir::Let> = lets.into_iter().collect::<Option<_>>()?;
        let contacts: Vec<ir::Contact> = contacts.into_iter().collect::<Option<_>>()?;
        let mut outputs = Vec::new();
        for &(is_c, i) in &d.quantity_order {
            if is_c {
                let c = &contacts[i];
                let doc0 = c.docs.first().cloned().unwrap_or_default();
                let what = [
                    ("lb", "normal force F_n = ∬ F̂n r dr dθ (Eq. 7)"),
                    ("lb*in", "yaw moment M_b = ∬ F̂n r² sinθ dr dθ (Eqs. 10, 12)"),
                    ("lb*in", "friction torque T = sgn·μ ∬ F̂n r² dr dθ (Eq. 9)"),
                ];
                for (k, o) in c.outs.iter().enumerate() {
                    outputs.push(ir::Output {
                        name: crate::ast::public_name(&o.to_string()),
                        unit: what[k].0.into(),
                        doc: format!("{} {}", doc0, what[k].1).trim().to_string(),
                        src: Ref::Out(i, k),
                    });
                }
            } else {
                let l = &lets[i];
                outputs.push(ir::Output {
                    name: crate::ast::public_name(&l.name.to_string()),
                    unit: l.unit.clone(),
                    doc: l.docs.join(" "),
                    src: Ref::Let(i),
                });
            }
        }
        Some(ir::Model {
            vis: d.vis.clone(),
            ident: d.ident.clone(),
            docs: d.docs.clone(),
            name: d.name.as_ref().map(|n| n.value()).unwrap_or_default(),
            defaults: d.defaults.as_ref().map(|n| n.value()),
            resolved_defaults: None,
            params,
            checks,
            dofs,
            states,
            lets,
            contacts,
            order,
            mass: mass.into_iter().collect::<Option<_>>()?,
            stiffness,
            damping,
            coulombs,
            forces,
            rates: rates.into_iter().collect::<Option<_>>()?,
            outputs,
            analysis,
            instances: Vec::new(),
        })
    }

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
    fn analysis(&self) -> ir::Analysis {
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
                    format!("the map's x and y axes are both `{}`", x.name),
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
                    lhs_text: expr_text(&h.lhs, self.decl),
                    rhs_text: expr_text(&h.rhs, self.decl),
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

    fn contact(&self, c: &ast::ContactDecl) -> Option<ir::Contact> {
        let cx = self.cx;
        let missing = |key: &str, example: &str| {
            cx.error_spanned_by(
                &c.name,
                format!(
                    "contact `{}` has no `{key}`; add `{key} = {example};`",
                    c.name
                ),
            );
        };
        let pair = |p: &Option<(Ident, Ident)>, side: &str| -> Option<(usize, usize)> {
            let Some((x, y)) = p else {
                missing(side, "(translation_dof, yaw_dof)");
                return None;
            };
            let a = self.second_order_dof(
                x,
                &format!("the {side} translation of contact `{}`", c.name),
            );
            let b = self.second_order_dof(y, &format!("the {side} yaw of contact `{}`", c.name));
            Some((a?, b?))
        };
        let stator = pair(&c.stator, "stator");
        let rotor = pair(&c.rotor, "rotor");
        let annulus = match &c.annulus {
            None => {
                missing("annulus", "R_i..R_o");
                None
            }
            Some((lo, hi)) => {
                let a = self.const_expr(lo, "the annulus inner radius");
                let b = self.const_expr(hi, "the annulus outer radius");
                a.zip(b)
            }
        };
        let stress = match &c.stress {
            None => {
                missing("stress", "K0 + K1 * x + K3 * x^3");
                None
            }
            Some(s) => self.expr(s, Scope::Stress),
        };
        let friction = match &c.friction {
            None => {
                missing("friction", "mu");
                None
            }
            Some(f) => self.expr(f, Scope::General),
        };
        let sliding = match &c.sliding {
            None => Some(None),
            Some((s, eps)) => {
                let s = self.expr(s, Scope::General);
                let e = match eps {
                    Some(e) => self.const_expr(e, "the sliding `eps`"),
                    None => {
                        cx.push(s.as_ref().map(|s| s.sp).unwrap_or(Sp::one(c.name.span())).error(
                            "`sliding = EXPR` needs `, eps = EXPR` (width of tanh(s/eps) replacing sgn(s) in time integration)",
                        ));
                        None
                    }
                };
                s.zip(e).map(Some)
            }
        };
        let mut outs = Vec::new();
        for (key, o, ex) in [
            ("normal", &c.normal, "F_n"),
            ("moment", &c.moment, "M_b"),
            ("torque", &c.torque, "T"),
        ] {
            match o {
                Some(o) => outs.push(o.clone()),
                None => missing(key, ex),
            }
        }
        let stress = stress?;
        // the stress must expand to a non-zero polynomial with parameter-only coefficients
        let mut atoms = crate::emit::AtomTable::default();
        match crate::emit::stress_poly(&stress, &mut atoms) {
            Err((sp, msg)) => {
                cx.push(sp.error(msg));
                return None;
            }
            Ok(p) if p.is_zero() => {
                cx.push(stress.sp.error(
                    "the stress polynomial is identically zero; expected a polynomial in `x` (and `xdot`) with at least one non-zero coefficient",
                ));
                return None;
            }
            Ok(_) => {}
        }
        let (r_in, r_out) = annulus?;
        Some(ir::Contact {
            name: c.name.clone(),
            docs: c.docs.clone(),
            stator: stator?,
            rotor: rotor?,
            r_in,
            r_out,
            stress,
            friction: friction?,
            sliding: sliding?,
            outs: outs.try_into().ok()?,
        })
    }
}

/// Plain-text rendering of an expression for messages.
pub fn expr_text(e: &Expr, d: &ModelDecl) -> String {
    let _ = d;
    match &e.kind {
        ExprKind::Num(v) => format!("{v}"),
        ExprKind::Name(i) => crate::ast::public_name(&i.to_string()),
        ExprKind::Der(i) => format!("der({})", crate::ast::public_name(&i.to_string())),
        ExprKind::Call(f, a) => format!(
            "{f}({})",
            a.iter()
                .map(|x| expr_text(x, d))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        ExprKind::Neg(a) => format!("-{}", paren(a, d)),
        ExprKind::Bin(op, a, b) => {
            let o = match op {
                ast::BinOp::Add => "+",
                ast::BinOp::Sub => "-",
                ast::BinOp::Mul => "*",
                ast::BinOp::Div => "/",
            };
            format!("{} {o} {}", paren(a, d), paren(b, d))
        }
        ExprKind::Pow(a, n) => format!("{}^{n}", paren(a, d)),
    }
}

fn paren(e: &Expr, d: &ModelDecl) -> String {
    match e.kind {
        ExprKind::Bin(..) | ExprKind::Neg(_) => format!("({})", expr_text(e, d)),
        _ => expr_text(e, d),
    }
}
