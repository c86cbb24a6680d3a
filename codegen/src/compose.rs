//! Sub-model composition: a model made of `instance NAME = Component;` items is flattened into
//! a plain [`ModelDecl`] before checking, so the rest of the pipeline (check, IR, emit) is the
//! one of hand-written models.
//!
//! Naming (see [`crate::ast::QUAL_SEP`]): every DOF, state, `let`, contact and contact output of
//! instance `fore` becomes `fore.NAME` (internally `fore__NAME`); component parameters are shared
//! by all instances under their own name unless listed in `own P, ...;`, in which case each
//! instance has `fore.P`, `aft.P`; a DOF listed in `shared D, ...;` is one DOF `D` of the
//! composite, used by every instance whose component has it — the instances' own `eq D` are
//! dropped and the composite writes the equation (e.g. Eq. 28 with both rod loads).
//!
//! Every identifier of the flattened model is re-spanned to resolve at the macro call site (its
//! line/column are kept for error messages): component text arrives through a `macro_rules!`
//! component macro whose hygiene would otherwise separate the generated local variables of the
//! component text from those of the composite's own text.

use crate::ast::{
    public_name, split_qualified, BeamDecl, BlockDecl, CheckDecl, ContactDecl, DofDecl, EqDecl,
    EqLine, Expr, ExprKind, Input, InstanceDecl, LetDecl, ModelDecl, ParamDecl, Qty, StateDecl,
    QUAL_SEP,
};
use crate::ctxt::Ctxt;
use proc_macro2::{Ident, Span};
use std::collections::HashMap;

/// Old name → new name; names not in the map keep their spelling.
struct Renamer {
    map: HashMap<String, String>,
}

impl Renamer {
    fn identity() -> Self {
        Renamer {
            map: HashMap::new(),
        }
    }

    fn id(&self, id: &Ident) -> Ident {
        let s = id.to_string();
        let n = self.map.get(&s).cloned().unwrap_or(s);
        Ident::new(&n, id.span().resolved_at(Span::call_site()))
    }

    fn expr(&self, e: &Expr, stress: bool) -> Expr {
        let kind = match &e.kind {
            ExprKind::Num(v) => ExprKind::Num(*v),
            ExprKind::Name(i) if stress && (*i == "x" || *i == "xdot") => ExprKind::Name(
                Ident::new(&i.to_string(), i.span().resolved_at(Span::call_site())),
            ),
            ExprKind::Name(i) => ExprKind::Name(self.id(i)),
            ExprKind::Der(i) => ExprKind::Der(self.id(i)),
            ExprKind::Call(f, a) => ExprKind::Call(
                Ident::new(&f.to_string(), f.span().resolved_at(Span::call_site())),
                a.iter().map(|x| self.expr(x, stress)).collect(),
            ),
            ExprKind::Neg(a) => ExprKind::Neg(Box::new(self.expr(a, stress))),
            ExprKind::Bin(op, a, b) => ExprKind::Bin(
                *op,
                Box::new(self.expr(a, stress)),
                Box::new(self.expr(b, stress)),
            ),
            ExprKind::Pow(a, n) => ExprKind::Pow(Box::new(self.expr(a, stress)), *n),
        };
        Expr { kind, sp: e.sp }
    }

    fn g(&self, e: &Expr) -> Expr {
        self.expr(e, false)
    }

    fn dof(&self, d: &DofDecl) -> DofDecl {
        DofDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            kind: d.kind,
            init: d.init.as_ref().map(|e| self.g(e)),
        }
    }

    fn state(&self, d: &StateDecl) -> StateDecl {
        StateDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            unit: d.unit.clone(),
            init: d.init.as_ref().map(|e| self.g(e)),
        }
    }

    fn let_(&self, d: &LetDecl) -> LetDecl {
        LetDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            unit: d.unit.clone(),
            expr: self.g(&d.expr),
        }
    }

    fn check(&self, c: &CheckDecl) -> CheckDecl {
        CheckDecl {
            lhs: self.g(&c.lhs),
            op: c.op,
            rhs: self.g(&c.rhs),
            msg: c.msg.clone(),
            kw: self.id(&c.kw),
        }
    }

    fn pair(&self, p: &Option<(Ident, Ident)>) -> Option<(Ident, Ident)> {
        p.as_ref().map(|(a, b)| (self.id(a), self.id(b)))
    }

    fn contact(&self, c: &ContactDecl) -> ContactDecl {
        ContactDecl {
            docs: c.docs.clone(),
            name: self.id(&c.name),
            stator: self.pair(&c.stator),
            rotor: self.pair(&c.rotor),
            annulus: c.annulus.as_ref().map(|(a, b)| (self.g(a), self.g(b))),
            stress: c.stress.as_ref().map(|e| self.expr(e, true)),
            friction: c.friction.as_ref().map(|e| self.g(e)),
            sliding: c
                .sliding
                .as_ref()
                .map(|(s, eps)| (self.g(s), eps.as_ref().map(|e| self.g(e)))),
            normal: c.normal.as_ref().map(|i| self.id(i)),
            moment: c.moment.as_ref().map(|i| self.id(i)),
            torque: c.torque.as_ref().map(|i| self.id(i)),
        }
    }

    fn eq(&self, e: &EqDecl) -> EqDecl {
        let lines = e
            .lines
            .iter()
            .map(|l| match l {
                EqLine::Mass(k, x) => EqLine::Mass(self.id(k), self.g(x)),
                EqLine::Damper(k, x, to) => {
                    EqLine::Damper(self.id(k), self.g(x), to.as_ref().map(|t| self.id(t)))
                }
                EqLine::Spring(k, x, to) => {
                    EqLine::Spring(self.id(k), self.g(x), to.as_ref().map(|t| self.id(t)))
                }
                EqLine::Coulomb {
                    kw,
                    force,
                    rate,
                    eps,
                    equiv,
                } => EqLine::Coulomb {
                    kw: self.id(kw),
                    force: self.g(force),
                    rate: rate.as_ref().map(|x| self.g(x)),
                    eps: eps.as_ref().map(|x| self.g(x)),
                    equiv: equiv.as_ref().map(|x| self.g(x)),
                },
                EqLine::Force(k, x) => EqLine::Force(self.id(k), self.g(x)),
                EqLine::Rate(k, x) => EqLine::Rate(self.id(k), self.g(x)),
            })
            .collect();
        EqDecl {
            name: self.id(&e.name),
            lines,
        }
    }

    fn block(&self, b: &BlockDecl) -> BlockDecl {
        BlockDecl {
            kw: self.id(&b.kw),
            is_stiffness: b.is_stiffness,
            dofs: b.dofs.iter().map(|d| self.id(d)).collect(),
            rows: b
                .rows
                .iter()
                .map(|r| r.iter().map(|e| self.g(e)).collect())
                .collect(),
            bracket: b.bracket,
        }
    }

    fn beam(&self, b: &BeamDecl) -> BeamDecl {
        BeamDecl {
            kw: self.id(&b.kw),
            ends: [self.pair(&b.ends[0]), self.pair(&b.ends[1])],
            ei: self.g(&b.ei),
            len: self.g(&b.len),
        }
    }
}

/// Every name a model text *refers to* (not declarations): expression names, `der` arguments,
/// equation names, element ends, contact DOFs, block and beam DOFs.
fn referenced_names(m: &ModelDecl) -> Vec<&Ident> {
    let mut out: Vec<&Ident> = Vec::new();
    fn ex<'a>(e: &'a Expr, out: &mut Vec<&'a Ident>) {
        e.names(out);
    }
    for d in &m.dofs {
        if let Some(e) = &d.init {
            ex(e, &mut out);
        }
    }
    for d in &m.states {
        if let Some(e) = &d.init {
            ex(e, &mut out);
        }
    }
    for l in &m.lets {
        ex(&l.expr, &mut out);
    }
    for c in &m.checks {
        ex(&c.lhs, &mut out);
        ex(&c.rhs, &mut out);
    }
    for c in &m.contacts {
        for (a, b) in c.stator.iter().chain(c.rotor.iter()) {
            out.push(a);
            out.push(b);
        }
        if let Some((a, b)) = &c.annulus {
            ex(a, &mut out);
            ex(b, &mut out);
        }
        for e in [&c.stress, &c.friction].into_iter().flatten() {
            ex(e, &mut out);
        }
        if let Some((s, eps)) = &c.sliding {
            ex(s, &mut out);
            if let Some(e) = eps {
                ex(e, &mut out);
            }
        }
    }
    for e in &m.eqs {
        out.push(&e.name);
        for l in &e.lines {
            match l {
                EqLine::Mass(_, x) | EqLine::Force(_, x) | EqLine::Rate(_, x) => ex(x, &mut out),
                EqLine::Damper(_, x, to) | EqLine::Spring(_, x, to) => {
                    ex(x, &mut out);
                    if let Some(t) = to {
                        out.push(t);
                    }
                }
                EqLine::Coulomb {
                    force,
                    rate,
                    eps,
                    equiv,
                    ..
                } => {
                    ex(force, &mut out);
                    for x in [rate, eps, equiv].into_iter().flatten() {
                        ex(x, &mut out);
                    }
                }
            }
        }
    }
    for b in &m.blocks {
        out.extend(b.dofs.iter());
        for r in &b.rows {
            for e in r {
                ex(e, &mut out);
            }
        }
    }
    for b in &m.beams {
        for (a, c) in b.ends.iter().flatten() {
            out.push(a);
            out.push(c);
        }
        ex(&b.ei, &mut out);
        ex(&b.len, &mut out);
    }
    if let Some(a) = &m.analysis {
        for ax in a.map.iter().flatten().chain(a.sweep.iter()) {
            out.push(&ax.name);
        }
        out.extend(a.signal.iter());
        out.extend(a.columns.iter());
        for h in &a.hints {
            ex(&h.lhs, &mut out);
            ex(&h.rhs, &mut out);
        }
    }
    out
}

/// Every name a model text declares.
fn declared_names(m: &ModelDecl) -> Vec<&Ident> {
    let mut out: Vec<&Ident> = Vec::new();
    out.extend(m.params.iter().map(|p| &p.name));
    out.extend(m.dofs.iter().map(|p| &p.name));
    out.extend(m.states.iter().map(|p| &p.name));
    out.extend(m.lets.iter().map(|p| &p.name));
    for c in &m.contacts {
        out.push(&c.name);
        out.extend([&c.normal, &c.moment, &c.torque].into_iter().flatten());
    }
    out
}

fn list(names: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = names.collect();
    if v.is_empty() {
        "(none)".into()
    } else {
        v.join(", ")
    }
}

fn with_prefix_doc(docs: &[String], inst: &Ident) -> Vec<String> {
    let mut d = docs.to_vec();
    match d.first_mut() {
        Some(first) => *first = format!("{inst}: {first}"),
        None => d.push(format!("{inst}:")),
    }
    d
}

/// Whether the model uses composition (instances, or components supplied to it).
pub fn is_composite(input: &Input) -> bool {
    !input.model.instances.is_empty()
}

/// Flatten a composite model into a plain one, recording every composition error in `cx`
/// (unknown component or instance, a shared DOF or an `own` parameter no component has, a
/// qualified name that names nothing). `None` after an error.
pub fn flatten(input: &Input, cx: &Ctxt) -> Option<ModelDecl> {
    let m = &input.model;
    if let Some(e) = &m.export {
        cx.error_spanned_by(
            e,
            "a composite model cannot be exported as a component (nested composition is not supported)",
        );
    }
    // --- instances and their components
    let comp_names = || list(input.components.iter().map(|c| c.ident.to_string()));
    let mut insts: Vec<(&InstanceDecl, &ModelDecl)> = Vec::new();
    for inst in &m.instances {
        if m.instances
            .iter()
            .take_while(|o| !std::ptr::eq(*o, inst))
            .any(|o| o.name == inst.name)
        {
            cx.error_spanned_by(
                &inst.name,
                format!("instance `{}` is declared twice", inst.name),
            );
            continue;
        }
        if inst.name.to_string().contains(QUAL_SEP) {
            cx.error_spanned_by(
                &inst.name,
                format!(
                    "`{QUAL_SEP}` is reserved for instance prefixes and may not appear in names"
                ),
            );
        }
        match input.components.iter().find(|c| c.ident == inst.component) {
            Some(c) if !c.instances.is_empty() => cx.error_spanned_by(
                &inst.component,
                format!(
                    "component `{}` is itself a composite; nested composition is not supported",
                    c.ident
                ),
            ),
            Some(c) => insts.push((inst, c)),
            None => cx.error_spanned_by(
                &inst.component,
                format!(
                    "unknown component `{}` for instance `{}`; components available here: {} (a component is supplied by its component macro, e.g. `crate::single_wheel::single_wheel_component! {{ pub model ... }}`, or inline as `component model Name {{ ... }}` before the model)",
                    inst.component,
                    inst.name,
                    comp_names()
                ),
            ),
        }
    }
    for c in input.components.iter().chain(std::iter::once(m)) {
        for n in declared_names(c) {
            if n.to_string().contains(QUAL_SEP) {
                cx.error_spanned_by(
                    n,
                    format!("`{QUAL_SEP}` is reserved for instance prefixes and may not appear in names"),
                );
            }
        }
    }
    // --- shared DOFs and own parameters must exist
    for s in &m.shared {
        if m.shared
            .iter()
            .take_while(|o| !std::ptr::eq(*o, s))
            .any(|o| o == s)
        {
            cx.error_spanned_by(s, format!("`{s}` is listed twice in `shared`"));
            continue;
        }
        if insts
            .iter()
            .any(|(_, c)| c.dofs.iter().any(|d| d.name == *s))
        {
            continue;
        }
        let is_state = insts
            .iter()
            .any(|(_, c)| c.states.iter().any(|d| d.name == *s));
        let mut names: Vec<String> = Vec::new();
        for (_, c) in &insts {
            for d in &c.dofs {
                let n = d.name.to_string();
                if !names.contains(&n) {
                    names.push(n);
                }
            }
        }
        let dofs = list(names.into_iter());
        let msg = if is_state {
            format!("`{s}` is a first-order state; only second-order DOFs can be shared")
        } else {
            format!("shared DOF `{s}` does not exist: no instance's component has a DOF `{s}`; their DOFs: {dofs}")
        };
        cx.error_spanned_by(s, msg);
    }
    for o in &m.own {
        if !insts
            .iter()
            .any(|(_, c)| c.params.iter().any(|p| p.name == *o))
        {
            let mut names: Vec<String> = Vec::new();
            for (_, c) in &insts {
                for p in &c.params {
                    let n = p.name.to_string();
                    if !names.contains(&n) {
                        names.push(n);
                    }
                }
            }
            let hint = names
                .iter()
                .find(|n| {
                    n.eq_ignore_ascii_case(&o.to_string())
                        || crate::suggest::near(n, &o.to_string())
                })
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            cx.error_spanned_by(
                o,
                format!(
                    "`own {o}`: no instance's component has a parameter `{o}` to override per instance{hint}; parameters: {}",
                    names.join(", ")
                ),
            );
        }
    }
    // --- qualified references in the composite's own text
    for r in referenced_names(m) {
        let s = r.to_string();
        let Some((inst, member)) = split_qualified(&s) else {
            continue;
        };
        let Some((_, c)) = insts.iter().find(|(i, _)| i.name == inst) else {
            if m.instances.iter().any(|i| i.name == inst) {
                continue; // its component is unknown: reported above
            }
            cx.error_spanned_by(
                r,
                format!(
                    "unknown instance `{inst}` in `{}`; the instances of this model are: {}",
                    public_name(&s),
                    list(m.instances.iter().map(|i| i.name.to_string()))
                ),
            );
            continue;
        };
        let is = |v: &mut dyn Iterator<Item = &Ident>| {
            let mut v = v;
            Iterator::any(&mut v, |x| *x == member)
        };
        let shared = m.shared.iter().any(|x| x == member);
        let own = m.own.iter().any(|x| x == member);
        let ok_member = (is(&mut c.dofs.iter().map(|d| &d.name)) && !shared)
            || is(&mut c.states.iter().map(|d| &d.name))
            || is(&mut c.lets.iter().map(|d| &d.name))
            || c.contacts.iter().any(|k| {
                [&k.normal, &k.moment, &k.torque]
                    .into_iter()
                    .flatten()
                    .any(|x| x == member)
            })
            || (own && is(&mut c.params.iter().map(|p| &p.name)));
        if ok_member {
            continue;
        }
        let msg = if shared {
            format!(
                "`{member}` is shared by the instances: write `{member}`, not `{inst}.{member}`"
            )
        } else if c.params.iter().any(|p| p.name == member) {
            format!("parameter `{member}` is shared by all instances: write `{member}` (declare `own {member};` to give each instance its own copy)")
        } else {
            format!(
                "instance `{inst}` (component `{}`) has no DOF, state, `let` or contact output `{member}`",
                c.ident
            )
        };
        cx.error_spanned_by(r, msg);
    }
    if cx.has_errors() {
        return None;
    }

    // --- build the flat model
    let ident_re = |i: &Ident| Ident::new(&i.to_string(), i.span().resolved_at(Span::call_site()));
    let mut out = ModelDecl {
        docs: m.docs.clone(),
        vis: m.vis.clone(),
        ident: ident_re(&m.ident),
        name: m.name.clone(),
        defaults: m.defaults.clone(),
        params: Vec::new(),
        checks: Vec::new(),
        dofs: Vec::new(),
        states: Vec::new(),
        lets: Vec::new(),
        contacts: Vec::new(),
        quantity_order: Vec::new(),
        eqs: Vec::new(),
        blocks: Vec::new(),
        beams: Vec::new(),
        export: None,
        instances: Vec::new(),
        shared: Vec::new(),
        own: Vec::new(),
        // the composite's own; a component's `analysis` block is dropped with its `name`
        analysis: m.analysis.clone(),
        composed: true,
    };
    let is_own = |n: &Ident| m.own.iter().any(|o| o == n);
    let is_shared = |n: &Ident| m.shared.iter().any(|o| o == n);
    let renamers: Vec<Renamer> = insts
        .iter()
        .map(|(inst, c)| {
            let mut map = HashMap::new();
            let q = |n: &Ident| format!("{}{QUAL_SEP}{n}", inst.name);
            for p in &c.params {
                if is_own(&p.name) {
                    map.insert(p.name.to_string(), q(&p.name));
                }
            }
            for d in &c.dofs {
                if !is_shared(&d.name) {
                    map.insert(d.name.to_string(), q(&d.name));
                }
            }
            for n in c
                .states
                .iter()
                .map(|s| &s.name)
                .chain(c.lets.iter().map(|l| &l.name))
            {
                map.insert(n.to_string(), q(n));
            }
            for k in &c.contacts {
                map.insert(k.name.to_string(), q(&k.name));
                for o in [&k.normal, &k.moment, &k.torque].into_iter().flatten() {
                    map.insert(o.to_string(), q(o));
                }
            }
            Renamer { map }
        })
        .collect();
    let me = Renamer::identity();

    out.params = flat_params(&insts, m, Some(cx));

    // checks: each instance's, identical ones once
    let mut check_texts: Vec<String> = Vec::new();
    for ((_, c), rn) in insts.iter().zip(&renamers) {
        for k in &c.checks {
            let k = rn.check(k);
            let t = format!("{} {} {}", k.lhs.text(), k.op.as_str(), k.rhs.text());
            if !check_texts.contains(&t) {
                check_texts.push(t);
                out.checks.push(k);
            }
        }
    }
    out.checks.extend(m.checks.iter().map(|k| me.check(k)));

    // DOFs: each instance's (shared ones left out), the composite's, then shared DOFs the
    // composite does not declare itself (kind and doc from the first component that has one)
    for ((inst, c), rn) in insts.iter().zip(&renamers) {
        for d in c.dofs.iter().filter(|d| !is_shared(&d.name)) {
            let mut x = rn.dof(d);
            x.docs = with_prefix_doc(&d.docs, &inst.name);
            out.dofs.push(x);
        }
    }
    out.dofs.extend(m.dofs.iter().map(|d| me.dof(d)));
    for s in &m.shared {
        if m.dofs.iter().any(|d| d.name == *s) {
            continue;
        }
        let users: Vec<String> = insts
            .iter()
            .filter(|(_, c)| c.dofs.iter().any(|d| d.name == *s))
            .map(|(i, _)| i.name.to_string())
            .collect();
        let (_, c) = insts
            .iter()
            .find(|(_, c)| c.dofs.iter().any(|d| d.name == *s))
            .expect("checked above");
        let d = c.dofs.iter().find(|d| d.name == *s).expect("checked above");
        let mut x = me.dof(d);
        x.name = ident_re(s);
        let mut docs = d.docs.clone();
        docs.push(format!("(shared by {})", users.join(", ")));
        x.docs = docs;
        out.dofs.push(x);
    }

    // states
    for ((inst, c), rn) in insts.iter().zip(&renamers) {
        for s in &c.states {
            let mut x = rn.state(s);
            x.docs = with_prefix_doc(&s.docs, &inst.name);
            out.states.push(x);
        }
    }
    out.states.extend(m.states.iter().map(|s| me.state(s)));

    // lets and contacts, in declaration order per instance, then the composite's
    let push_quantities =
        |out: &mut ModelDecl, c: &ModelDecl, rn: &Renamer, inst: Option<&Ident>| {
            for q in &c.quantity_order {
                match *q {
                    Qty::Contact(i) => {
                        let mut k = rn.contact(&c.contacts[i]);
                        if let Some(inst) = inst {
                            k.docs = with_prefix_doc(&c.contacts[i].docs, inst);
                        }
                        out.quantity_order.push(Qty::Contact(out.contacts.len()));
                        out.contacts.push(k);
                    }
                    Qty::Let(i) => {
                        let mut l = rn.let_(&c.lets[i]);
                        if let Some(inst) = inst {
                            l.docs = with_prefix_doc(&c.lets[i].docs, inst);
                        }
                        out.quantity_order.push(Qty::Let(out.lets.len()));
                        out.lets.push(l);
                    }
                }
            }
        };
    for ((inst, c), rn) in insts.iter().zip(&renamers) {
        push_quantities(&mut out, c, rn, Some(&inst.name));
    }
    push_quantities(&mut out, m, &me, None);

    // equations (an instance's equation of a shared DOF is replaced by the composite's),
    // blocks and beams
    for ((_, c), rn) in insts.iter().zip(&renamers) {
        out.eqs.extend(
            c.eqs
                .iter()
                .filter(|e| !is_shared(&e.name))
                .map(|e| rn.eq(e)),
        );
        out.blocks.extend(c.blocks.iter().map(|b| rn.block(b)));
        out.beams.extend(c.beams.iter().map(|b| rn.beam(b)));
    }
    out.eqs.extend(m.eqs.iter().map(|e| me.eq(e)));
    out.blocks.extend(m.blocks.iter().map(|b| me.block(b)));
    out.beams.extend(m.beams.iter().map(|b| me.beam(b)));
    if cx.has_errors() {
        return None;
    }
    Some(out)
}

/// The parameters of the flattened model, in order: shared component parameters once (from the
/// first component declaring them), then each instance's own copies (`own P;` → `fore.P`), then
/// the composite's own. A shared parameter whose unit differs between components is an error
/// (recorded in `cx` when one is given).
fn flat_params(
    insts: &[(&InstanceDecl, &ModelDecl)],
    m: &ModelDecl,
    cx: Option<&Ctxt>,
) -> Vec<ParamDecl> {
    let is_own = |n: &Ident| m.own.iter().any(|o| o == n);
    let re = |name: String, span: Span| Ident::new(&name, span.resolved_at(Span::call_site()));
    let mut out: Vec<ParamDecl> = Vec::new();
    for (inst, c) in insts {
        for p in &c.params {
            if is_own(&p.name) {
                continue;
            }
            match out.iter().find(|x| x.name == p.name) {
                Some(prev) if prev.unit.value() != p.unit.value() => {
                    if let Some(cx) = cx {
                        cx.error_spanned_by(
                            &inst.component,
                            format!(
                                "shared parameter `{}` has unit \"{}\" in one component and \"{}\" in `{}`",
                                p.name,
                                prev.unit.value(),
                                p.unit.value(),
                                c.ident
                            ),
                        )
                    }
                }
                Some(_) => {}
                None => out.push(ParamDecl {
                    name: re(p.name.to_string(), p.name.span()),
                    ..p.clone()
                }),
            }
        }
    }
    for (inst, c) in insts {
        for p in c.params.iter().filter(|p| is_own(&p.name)) {
            out.push(ParamDecl {
                docs: with_prefix_doc(&p.docs, &inst.name),
                name: re(format!("{}{QUAL_SEP}{}", inst.name, p.name), p.name.span()),
                ..p.clone()
            });
        }
    }
    out.extend(m.params.iter().map(|p| ParamDecl {
        name: re(p.name.to_string(), p.name.span()),
        ..p.clone()
    }));
    out
}

/// The parameter names (internal identifiers) the model of `input` has, as far as they can be
/// told without checking it: a plain model's own, or a composite's flattened parameters over
/// the components that exist (for the stub items of a text with errors).
pub fn param_names(input: &Input) -> Vec<Ident> {
    let m = &input.model;
    if !is_composite(input) {
        return m.params.iter().map(|p| p.name.clone()).collect();
    }
    let insts: Vec<(&InstanceDecl, &ModelDecl)> = m
        .instances
        .iter()
        .filter_map(|i| {
            input
                .components
                .iter()
                .find(|c| c.ident == i.component)
                .map(|c| (i, c))
        })
        .collect();
    flat_params(&insts, m, None)
        .into_iter()
        .map(|p| p.name)
        .collect()
}
