//! Renaming a flattened component's text for the composite: instance prefixes (`fore.x_s`),
//! connected ports, and every identifier re-spanned to resolve at the macro call site (its
//! line/column are kept for error messages): component text arrives through a `macro_rules!`
//! component macro whose hygiene would otherwise separate the generated local variables of the
//! component text from those of the composite's own text.

use crate::ast::{
    AnalysisDecl, AxisDecl, BeamDecl, BinOp, BlockDecl, CheckDecl, ContactDecl, CoulombLine,
    DofDecl, EqDecl, EqLine, Expr, ExprKind, HintDecl, LetDecl, ModelDecl, Name, StateDecl,
};
use proc_macro2::{Ident, Span};
use std::collections::HashMap;

/// Old name → new name; names not in the map keep their spelling.
pub(super) struct Renamer {
    pub(super) map: HashMap<String, String>,
    /// Ports connected to `ground`: their displacement and velocity are 0.
    pub(super) ground: Vec<String>,
}

impl Renamer {
    pub(super) fn identity() -> Self {
        Renamer {
            map: HashMap::new(),
            ground: Vec::new(),
        }
    }

    pub(super) fn id(&self, id: &Ident) -> Ident {
        let s = id.to_string();
        let n = self.map.get(&s).cloned().unwrap_or(s);
        Ident::new(&n, id.span().resolved_at(Span::call_site()))
    }

    /// A reference of the flat tree, renamed.
    pub(super) fn name(&self, n: &Name) -> Name {
        Name {
            head: self.id(n),
            subs: Vec::new(),
            sp: n.sp,
        }
    }

    pub(super) fn expr(&self, e: &Expr, stress: bool) -> Expr {
        self.ex(e, stress).0
    }

    /// `e` renamed, and whether it is identically zero because it reads ports on `ground`.
    /// Such a zero is folded away (`a - der(x_h)` → `a`, `r * der(phi_h)` → `0`): a port
    /// reads 0 *of its own dimension*, and a literal `0` left as a factor would be a bare
    /// number (model-dsl/README.md, "Numbers") and change the dimension of what it multiplies.
    /// Only these zeros are folded; the rest of the text is kept as written.
    fn ex(&self, e: &Expr, stress: bool) -> (Expr, bool) {
        let zero = || {
            (
                Expr {
                    kind: ExprKind::Num(0.0),
                    sp: e.sp,
                },
                true,
            )
        };
        let kind = match &e.kind {
            ExprKind::Num(v) => ExprKind::Num(*v),
            ExprKind::Name(i) if stress && (i.head == "x" || i.head == "xdot") => {
                ExprKind::Name(Name {
                    head: Ident::new(&i.to_string(), i.span().resolved_at(Span::call_site())),
                    subs: Vec::new(),
                    sp: i.sp,
                })
            }
            ExprKind::Name(i) | ExprKind::Der(i) if self.ground.contains(&i.to_string()) => {
                return zero()
            }
            ExprKind::Name(i) => ExprKind::Name(self.name(i)),
            ExprKind::Der(i) => ExprKind::Der(self.name(i)),
            ExprKind::Regime(a, b) => {
                let ((a, za), (b, zb)) = (self.ex(a, stress), self.ex(b, stress));
                if za && zb {
                    return zero();
                }
                ExprKind::Regime(Box::new(a), Box::new(b))
            }
            ExprKind::Sum(_) => unreachable!("sums are unrolled before composition"),
            ExprKind::Call(f, a) => {
                let args: Vec<(Expr, bool)> = a.iter().map(|x| self.ex(x, stress)).collect();
                // |0| and sgnpow(0, p) (p > 1) keep the argument's dimension: zero
                if (f == "abs" || f == "sgnpow") && args.first().is_some_and(|(_, z)| *z) {
                    return zero();
                }
                ExprKind::Call(
                    Ident::new(&f.to_string(), f.span().resolved_at(Span::call_site())),
                    args.into_iter().map(|(x, _)| x).collect(),
                )
            }
            ExprKind::Neg(a) => {
                let (a, z) = self.ex(a, stress);
                if z {
                    return zero();
                }
                ExprKind::Neg(Box::new(a))
            }
            ExprKind::Bin(op, a, b) => {
                let ((a, za), (b, zb)) = (self.ex(a, stress), self.ex(b, stress));
                match op {
                    BinOp::Add | BinOp::Sub if za && zb => return zero(),
                    BinOp::Add | BinOp::Sub if zb => return (a, false),
                    BinOp::Add if za => return (b, false),
                    BinOp::Sub if za => {
                        return (
                            Expr {
                                kind: ExprKind::Neg(Box::new(b)),
                                sp: e.sp,
                            },
                            false,
                        )
                    }
                    BinOp::Mul if za || zb => return zero(),
                    BinOp::Div if za => return zero(),
                    _ => ExprKind::Bin(*op, Box::new(a), Box::new(b)),
                }
            }
            ExprKind::Pow(a, n) => {
                let (a, z) = self.ex(a, stress);
                if z && *n > 0 {
                    return zero();
                }
                ExprKind::Pow(Box::new(a), *n)
            }
        };
        (Expr { kind, sp: e.sp }, false)
    }

    pub(super) fn g(&self, e: &Expr) -> Expr {
        self.expr(e, false)
    }

    pub(super) fn dof(&self, d: &DofDecl) -> DofDecl {
        DofDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            fam: None,
            kind: d.kind,
            init: d.init.as_ref().map(|e| self.g(e)),
        }
    }

    pub(super) fn state(&self, d: &StateDecl) -> StateDecl {
        StateDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            fam: None,
            unit: d.unit.clone(),
            init: d.init.as_ref().map(|e| self.g(e)),
        }
    }

    pub(super) fn let_(&self, d: &LetDecl) -> LetDecl {
        LetDecl {
            docs: d.docs.clone(),
            name: self.id(&d.name),
            fam: None,
            unit: d.unit.clone(),
            expr: self.g(&d.expr),
        }
    }

    pub(super) fn check(&self, c: &CheckDecl) -> CheckDecl {
        CheckDecl {
            lhs: self.g(&c.lhs),
            op: c.op,
            rhs: self.g(&c.rhs),
            msg: c.msg.clone(),
            kw: self.id(&c.kw),
        }
    }

    /// The other end of a spring or damper: a port on `ground` is the fixed frame (`spring k;`).
    fn to(&self, to: &Option<Name>) -> Option<Name> {
        to.as_ref()
            .filter(|t| !self.ground.contains(&t.to_string()))
            .map(|t| self.name(t))
    }

    pub(super) fn pair(&self, p: &Option<(Name, Name)>) -> Option<(Name, Name)> {
        p.as_ref().map(|(a, b)| (self.name(a), self.name(b)))
    }

    /// A contact face renamed; a port on `ground` is the fixed frame there.
    pub(super) fn face(&self, p: &Option<Vec<Option<Name>>>) -> Option<Vec<Option<Name>>> {
        p.as_ref().map(|v| {
            v.iter()
                .map(|n| {
                    n.as_ref()
                        .filter(|n| !self.ground.contains(&n.to_string()))
                        .map(|n| self.name(n))
                })
                .collect()
        })
    }

    pub(super) fn contact(&self, c: &ContactDecl) -> ContactDecl {
        ContactDecl {
            docs: c.docs.clone(),
            name: self.id(&c.name),
            fam: None,
            stator: self.face(&c.stator),
            rotor: self.face(&c.rotor),
            annulus: c.annulus.as_ref().map(|(a, b)| (self.g(a), self.g(b))),
            sector: c
                .sector
                .as_ref()
                .map(|(a, b, t1, t2)| (self.g(a), self.g(b), self.g(t1), self.g(t2))),
            line: c.line.as_ref().map(|(a, b)| (self.g(a), self.g(b))),
            point: c.point.clone(),
            stress: c.stress.as_ref().map(|e| self.expr(e, true)),
            law: c.law.as_ref().map(|e| self.expr(e, true)),
            friction: c.friction.as_ref().map(|e| self.g(e)),
            sliding: c
                .sliding
                .as_ref()
                .map(|(s, eps)| (self.g(s), eps.as_ref().map(|e| self.g(e)))),
            normal: c.normal.as_ref().map(|i| self.id(i)),
            moment: c.moment.as_ref().map(|i| self.id(i)),
            torque: c.torque.as_ref().map(|i| self.id(i)),
            mode: c.mode.as_ref().map(|i| self.id(i)),
            fraction: c.fraction.as_ref().map(|i| self.id(i)),
            moment2: c.moment2.as_ref().map(|i| self.id(i)),
            friction_force: c.friction_force.as_ref().map(|i| self.id(i)),
        }
    }

    pub(super) fn eq(&self, e: &EqDecl) -> EqDecl {
        let lines: Vec<EqLine> = e
            .lines
            .iter()
            .map(|l| match l {
                EqLine::Mass(k, x) => EqLine::Mass(self.id(k), self.g(x)),
                EqLine::Damper(k, x, to) => EqLine::Damper(self.id(k), self.g(x), self.to(to)),
                EqLine::Spring(k, x, to) => EqLine::Spring(self.id(k), self.g(x), self.to(to)),
                EqLine::Coulomb(c) => EqLine::Coulomb(Box::new(CoulombLine {
                    kw: self.id(&c.kw),
                    force: self.g(&c.force),
                    rate: c.rate.as_ref().map(|x| self.g(x)),
                    eps: c.eps.as_ref().map(|x| self.g(x)),
                    equiv: c.equiv.as_ref().map(|x| self.g(x)),
                })),
                EqLine::Force(k, x) => EqLine::Force(self.id(k), self.g(x)),
                EqLine::Rate(k, x) => EqLine::Rate(self.id(k), self.g(x)),
            })
            .collect();
        let n = lines.len();
        EqDecl {
            name: self.name(&e.name),
            fam: None,
            lines,
            conds: vec![None; n],
        }
    }

    pub(super) fn block(&self, b: &BlockDecl) -> BlockDecl {
        BlockDecl {
            kw: self.id(&b.kw),
            is_stiffness: b.is_stiffness,
            dofs: b.dofs.iter().map(|d| self.name(d)).collect(),
            rows: b
                .rows
                .iter()
                .map(|r| r.iter().map(|e| self.g(e)).collect())
                .collect(),
            bracket: b.bracket,
            cond: None,
        }
    }

    pub(super) fn analysis(&self, a: &AnalysisDecl) -> AnalysisDecl {
        let axis = |x: &AxisDecl| AxisDecl {
            name: self.name(&x.name),
            ..x.clone()
        };
        AnalysisDecl {
            kw: self.id(&a.kw),
            map: a.map.as_ref().map(|[x, y]| [axis(x), axis(y)]),
            sweep: a.sweep.as_ref().map(axis),
            signal: a.signal.as_ref().map(|s| self.name(s)),
            columns: a.columns.iter().map(|c| self.name(c)).collect(),
            pair: a.pair.clone(),
            hints: a
                .hints
                .iter()
                .map(|h| HintDecl {
                    kw: self.id(&h.kw),
                    lhs: self.g(&h.lhs),
                    op: h.op,
                    rhs: self.g(&h.rhs),
                    msg: h.msg.clone(),
                })
                .collect(),
        }
    }

    pub(super) fn beam(&self, b: &BeamDecl) -> BeamDecl {
        BeamDecl {
            kw: self.id(&b.kw),
            ends: [self.pair(&b.ends[0]), self.pair(&b.ends[1])],
            ei: self.g(&b.ei),
            len: self.g(&b.len),
            mass: b.mass.as_ref().map(|e| self.g(e)),
            damping: b.damping.as_ref().map(|e| self.g(e)),
            cond: None,
        }
    }
}

/// Every name a model text *refers to* (not declarations): expression names, `der` arguments,
/// equation names, element ends, contact DOFs, block and beam DOFs.
pub(super) fn referenced_names(m: &ModelDecl) -> Vec<&Name> {
    let mut out: Vec<&Name> = Vec::new();
    fn ex<'a>(e: &'a Expr, out: &mut Vec<&'a Name>) {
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
        for n in c.stator.iter().chain(c.rotor.iter()).flatten().flatten() {
            out.push(n);
        }
        for (a, b) in c.annulus.iter().chain(c.line.iter()) {
            ex(a, &mut out);
            ex(b, &mut out);
        }
        if let Some((a, b, t1, t2)) = &c.sector {
            for e in [a, b, t1, t2] {
                ex(e, &mut out);
            }
        }
        for e in [&c.stress, &c.law, &c.friction].into_iter().flatten() {
            ex(e, &mut out);
        }
        if let Some((s, eps)) = &c.sliding {
            ex(s, &mut out);
            if let Some(e) = eps {
                ex(e, &mut out);
            }
        }
    }
    for e in m.eqs.iter().chain(&m.extends) {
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
                EqLine::Coulomb(c) => {
                    ex(&c.force, &mut out);
                    for x in [&c.rate, &c.eps, &c.equiv].into_iter().flatten() {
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
        for e in b.mass.iter().chain(&b.damping) {
            ex(e, &mut out);
        }
    }
    for rp in &m.replaces {
        out.push(&rp.name);
        ex(&rp.expr, &mut out);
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
