//! Compile-time unrolling: constants, indexed families, `for` blocks, conditions, subscripts and
//! sums are evaluated here, turning the parsed tree into the flat one every later pass works on
//! (see [`crate::ast`]).
//!
//! * `const N = 5;` — integer constants (`+ - * / %`, `/` rounding down), overridable where a
//!   component is reused (`instance s = MultiStage(N_rot = 1);`), with an optional range
//!   (`const N_p = 6 (>= 2);`) that the value and every override must satisfy;
//! * a family `x[i in 1..=N]` (parameter, DOF, state, `let`, contact) becomes one declaration per
//!   index value, in index order, named `x__i` (public name `x[i]`; a contact family's outputs
//!   are `face__j__F_n`, public `face[j].F_n`);
//! * an equation family `eq x[i in R] { ... }` becomes one equation per element, each line kept
//!   where its `if COND` holds;
//! * `for k in R { ... }` repeats its equations, blocks, beams and checks per index value;
//! * subscripts `x[i + 1]` are evaluated and checked against the family's indices, index
//!   variables and constants used as numbers become literals, `pi` is π, and `sum(j in R, E)` is
//!   the sum of its terms.
//!
//! Errors name the token: an index out of range (with the index variables' values and the
//! condition that leaves the element out), a constant override outside the constant's range,
//! a non-constant range bound, an empty range, an
//! index variable that is unused (in `for` and `sum`) or shadows another name, a family used as
//! a scalar and a scalar used as a family.

use crate::ast::{
    AnalysisDecl, AxisDecl, BeamDecl, BinOp, Binder, BlockDecl, CheckDecl, Cond, CondOp,
    ContactDecl, CoulombLine, DofDecl, EqDecl, EqLine, Expr, ExprKind, HintDecl, LetDecl,
    ModelDecl, Name, ParamDecl, Qty, Range, StateDecl, Sub, SumExpr, QUAL_SEP,
};
use crate::ctxt::Ctxt;
use proc_macro2::{Ident, Span};
use std::cell::Cell;
use std::collections::HashMap;

/// Largest number of elements of one range. The generated code is unrolled (one copy of the
/// code per element: ≈ 20 KB of expansion per stack element with its contact interface), so
/// this bounds the code size; see `model-dsl/benches/families.rs` for the measurements.
pub const MAX_RANGE: usize = 1_000;

/// Largest number of declarations, equations, elements and sum terms unrolling may produce.
pub const MAX_UNROLLED: usize = 20_000;

/// What kind of declaration a family is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FamKind {
    Param,
    Dof,
    State,
    Let,
    Contact,
}

impl FamKind {
    fn describe(self) -> &'static str {
        match self {
            FamKind::Param => "parameter",
            FamKind::Dof => "DOF",
            FamKind::State => "state",
            FamKind::Let => "`let`",
            FamKind::Contact => "contact",
        }
    }
}

/// A declared family: its kind, index values (in order) and, for a contact family, the output
/// names of each element.
#[derive(Clone, Debug)]
pub struct Family {
    pub kind: FamKind,
    pub indices: Vec<i64>,
    pub members: Vec<String>,
    /// The range as written (`1..=N`), for the guard an out-of-range subscript suggests.
    pub range: Option<Range>,
}

impl Family {
    /// `1..=11`, `2..=10 step 2`, or the list of indices.
    fn describe_range(&self) -> String {
        let v = &self.indices;
        match v.len() {
            0 => "(none)".into(),
            1 => format!("{}", v[0]),
            n => {
                let step = v[1] - v[0];
                if v.windows(2).all(|w| w[1] - w[0] == step) {
                    if step == 1 {
                        format!("{}..={}", v[0], v[n - 1])
                    } else {
                        format!("{}..={} step {step}", v[0], v[n - 1])
                    }
                } else {
                    v.iter().map(i64::to_string).collect::<Vec<_>>().join(", ")
                }
            }
        }
    }
}

/// The families of a model by internal base name (`x`, or `fore__x` seen from a composite).
#[derive(Clone, Debug, Default)]
pub struct Families {
    pub map: HashMap<String, Family>,
}

impl Families {
    /// The same families as seen through instance `inst` (`fore__x`).
    pub fn prefixed(&self, inst: &str) -> Families {
        Families {
            map: self
                .map
                .iter()
                .map(|(k, f)| (format!("{inst}{QUAL_SEP}{k}"), f.clone()))
                .collect(),
        }
    }
}

/// The element name `base__index`.
pub fn element(base: &str, index: i64) -> String {
    format!("{base}{QUAL_SEP}{index}")
}

/// Where an index variable is bound, which says where a condition can exclude an element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum VarKind {
    /// A family declaration (`let y[i in R]`): no condition, only its range.
    Decl,
    /// An equation family (`eq x[i in R]`): a condition at the end of the line.
    Eq,
    /// A `for` block: a condition on the line, or on the block.
    For,
    /// A `sum`: the sum's condition.
    Sum,
}

/// An index variable in scope.
struct Var {
    name: String,
    value: i64,
    used: Cell<bool>,
    kind: VarKind,
    /// Its range as written.
    range: Range,
}

/// A constant override `N_p = 6` of a reused component, evaluated: its name, value and the
/// span of the value's expression (where an error about it points).
#[derive(Clone, Debug)]
pub struct Override {
    pub name: Ident,
    pub value: i64,
    pub sp: crate::ast::Sp,
}

/// The compile-time constants of a model: each `const`, in order, or its override. A value
/// outside the constant's declared range is an error — at the override, naming the range; an
/// override out of range is replaced by the constant's own value, so that the component's
/// text is not unrolled with it (no follow-up errors inside the component).
pub fn constants(decl: &ModelDecl, overrides: &[Override], cx: &Ctxt) -> Vec<(String, i64)> {
    let mut out: Vec<(String, i64)> = Vec::new();
    for o in overrides {
        if !decl.consts.iter().any(|c| c.name == o.name) {
            let list: Vec<String> = decl.consts.iter().map(|c| c.name.to_string()).collect();
            cx.error_spanned_by(
                &o.name,
                format!(
                    "component `{}` has no constant `{}` to override; its constants: {}",
                    decl.ident,
                    o.name,
                    if list.is_empty() {
                        "(none)".to_string()
                    } else {
                        list.join(", ")
                    }
                ),
            );
        }
    }
    for c in &decl.consts {
        let name = c.name.to_string();
        if out.iter().any(|(n, _)| *n == name) {
            cx.error_spanned_by(&c.name, format!("constant `{name}` is declared twice"));
            continue;
        }
        if name == "pi" {
            cx.error_spanned_by(&c.name, "`pi` is a built-in constant");
            continue;
        }
        let u = Unroller::new(cx, out.clone(), Families::default());
        let own = || u.int(&c.expr, "a constant");
        // the bounds, evaluated with the constants before this one; `None` after an error
        let bounds: Option<Vec<(crate::ast::CondOp, i64)>> = c
            .bounds
            .iter()
            .map(|(op, e)| u.int(e, "a bound of a constant's range").map(|b| (*op, b)))
            .collect::<Vec<_>>()
            .into_iter()
            .collect();
        let outside = |v: i64| {
            bounds.as_ref().and_then(|b| {
                b.iter()
                    .find(|(op, b)| !op.holds(v, *b))
                    .map(|(op, b)| format!("{name} {} {b}", op.as_str()))
            })
        };
        let value = match overrides.iter().find(|o| o.name == c.name) {
            Some(o) => match outside(o.value) {
                None => Some(o.value),
                Some(needs) => {
                    cx.push(o.sp.error(format!(
                        "`{name} = {}` is outside the range of constant `{name}` of component `{}`: it needs {needs} (its declaration: `const {name} = {} ({})`)",
                        o.value,
                        decl.ident,
                        c.expr.text(),
                        c.range_text()
                    )));
                    own()
                }
            },
            None => {
                let v = own();
                if let Some(needs) = v.and_then(outside) {
                    cx.push(c.expr.sp.error(format!(
                        "constant `{name}` = {} is outside its own range: it needs {needs}",
                        v.unwrap_or_default()
                    )));
                }
                v
            }
        };
        if let Some(v) = value {
            out.push((name, v));
        }
    }
    out
}

/// The values of constant overrides `(N = EXPR, ...)` of a reused component, evaluated with
/// the constants of the model that reuses it.
pub fn overrides(
    overrides: &[(Ident, Expr)],
    consts: &[(String, i64)],
    cx: &Ctxt,
) -> Vec<Override> {
    let u = Unroller::new(cx, consts.to_vec(), Families::default());
    let mut out: Vec<Override> = Vec::new();
    for (name, e) in overrides {
        if out.iter().any(|o| o.name == *name) {
            cx.error_spanned_by(name, format!("constant `{name}` is overridden twice"));
            continue;
        }
        if let Some(v) = u.int(e, "a constant override") {
            out.push(Override {
                name: name.clone(),
                value: v,
                sp: e.sp,
            });
        }
    }
    out
}

/// Unroll `decl` with the given constants, seeing `outer` families (an instance's, prefixed, in
/// a composite) beside its own. Returns the flat model and its own families.
pub fn unroll(
    decl: &ModelDecl,
    consts: Vec<(String, i64)>,
    outer: &Families,
    cx: &Ctxt,
) -> (ModelDecl, Families) {
    let mut u = Unroller::new(cx, consts, outer.clone());
    let own = u.declare(decl);
    let flat = u.model(decl);
    (flat, own)
}

struct Unroller<'a> {
    cx: &'a Ctxt,
    consts: Vec<(String, i64)>,
    vars: Vec<Var>,
    fams: Families,
    /// Declared scalar names (parameters, DOFs, states, lets, contacts, contact outputs).
    scalars: HashMap<String, &'static str>,
    /// Items produced so far (bounded by [`MAX_UNROLLED`]).
    produced: Cell<usize>,
    over_budget: Cell<bool>,
    /// Subscripts already reported out of range: one mistake is one error, at the first
    /// element where it shows, not one per element.
    out_of_range: std::cell::RefCell<Vec<String>>,
}

impl<'a> Unroller<'a> {
    fn new(cx: &'a Ctxt, consts: Vec<(String, i64)>, fams: Families) -> Self {
        Unroller {
            cx,
            consts,
            vars: Vec::new(),
            fams,
            scalars: HashMap::new(),
            produced: Cell::new(0),
            over_budget: Cell::new(false),
            out_of_range: Default::default(),
        }
    }

    /// Count `n` produced items; false (after one error) once over the budget.
    fn produce(&self, n: usize, at: Span) -> bool {
        let total = self.produced.get().saturating_add(n);
        self.produced.set(total);
        if total > MAX_UNROLLED {
            if !self.over_budget.replace(true) {
                self.cx.push(syn::Error::new(
                    at,
                    format!("unrolling the model's families, `for` blocks and sums produces more than {MAX_UNROLLED} items"),
                ));
            }
            return false;
        }
        true
    }

    // ----- compile-time integers

    fn constant(&self, name: &str) -> Option<i64> {
        if let Some(v) = self.vars.iter().rev().find(|v| v.name == name) {
            v.used.set(true);
            return Some(v.value);
        }
        self.consts.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// Evaluate a compile-time integer expression (constants, index variables, integers,
    /// `+ - * / % ^`, parentheses); `what` names it in messages.
    fn int(&self, e: &Expr, what: &str) -> Option<i64> {
        let cx = self.cx;
        let overflow = || {
            cx.push(e.sp.error(format!("integer overflow in {what}")));
            None
        };
        match &e.kind {
            ExprKind::Num(v) => {
                if v.fract() == 0.0 && v.abs() < 9.0e15 {
                    Some(*v as i64)
                } else {
                    cx.push(e.sp.error(format!("{what} must be an integer, found `{v}`")));
                    None
                }
            }
            ExprKind::Name(n) if n.subs.is_empty() => {
                let s = n.head.to_string();
                if let Some(v) = self.constant(&s) {
                    return Some(v);
                }
                let why = if s == "pi" {
                    "`pi` is not an integer".to_string()
                } else if let Some(k) = self.scalars.get(&s) {
                    format!(
                        "`{}` is {k}, not a compile-time constant (declare `const {s} = ...;`)",
                        crate::ast::public_name(&s)
                    )
                } else if self.fams.map.contains_key(&s) {
                    format!(
                        "`{}` is a family, not a compile-time constant",
                        crate::ast::public_name(&s)
                    )
                } else {
                    format!("unknown constant `{s}` (declare `const {s} = ...;`)")
                };
                cx.push(n.sp.error(format!("{what} must be a compile-time integer: {why}")));
                None
            }
            ExprKind::Name(n) => {
                cx.push(n.sp.error(format!(
                    "{what} must be a compile-time integer, not an element of a family"
                )));
                None
            }
            ExprKind::Neg(a) => self.int(a, what)?.checked_neg().or_else(overflow),
            ExprKind::Bin(op, a, b) => {
                let (x, y) = (self.int(a, what), self.int(b, what));
                let (x, y) = (x?, y?);
                let r = match op {
                    BinOp::Add => x.checked_add(y),
                    BinOp::Sub => x.checked_sub(y),
                    BinOp::Mul => x.checked_mul(y),
                    BinOp::Div | BinOp::Rem if y == 0 => {
                        cx.push(b.sp.error(format!("division by zero in {what}")));
                        return None;
                    }
                    BinOp::Div => x.checked_div_euclid(y),
                    BinOp::Rem => x.checked_rem_euclid(y),
                };
                r.or_else(overflow)
            }
            ExprKind::Pow(a, n) => {
                let x = self.int(a, what)?;
                if *n < 0 {
                    cx.push(e.sp.error(format!("a negative power is not an integer ({what})")));
                    return None;
                }
                x.checked_pow(*n as u32).or_else(overflow)
            }
            _ => {
                cx.push(e.sp.error(format!(
                    "{what} must be a compile-time integer expression (constants, index variables, integers, `+ - * / %`)"
                )));
                None
            }
        }
    }

    /// The values of a range (non-empty, at most [`MAX_RANGE`]).
    fn range(&self, r: &Range) -> Option<Vec<i64>> {
        let lo = self.int(&r.lo, "a range bound");
        let hi = self.int(&r.hi, "a range bound");
        let step = match &r.step {
            Some(s) => match self.int(s, "a range step")? {
                st if st >= 1 => Some(st),
                st => {
                    self.cx
                        .push(s.sp.error(format!("the step of a range must be ≥ 1, got {st}")));
                    None
                }
            },
            None => Some(1),
        };
        let (lo, hi, step) = (lo?, hi?, step?);
        let end = if r.inclusive {
            Some(hi)
        } else {
            hi.checked_sub(1)
        };
        let dots = if r.inclusive { "..=" } else { ".." };
        let Some(end) = end.filter(|e| *e >= lo) else {
            self.cx.push(r.sp.error(format!(
                "empty range `{lo}{dots}{hi}`: a range needs at least one value"
            )));
            return None;
        };
        let n = ((end - lo) / step) as u64 + 1;
        if n > MAX_RANGE as u64 {
            self.cx.push(r.sp.error(format!(
                "the range `{lo}{dots}{hi}` has {n} values, more than {MAX_RANGE}"
            )));
            return None;
        }
        Some((0..n as i64).map(|k| lo + k * step).collect())
    }

    fn cond(&self, c: &Cond) -> Option<bool> {
        Some(match c {
            Cond::Cmp(a, op, b) => {
                let (x, y) = (self.int(a, "a condition"), self.int(b, "a condition"));
                let (x, y) = (x?, y?);
                match op {
                    CondOp::Eq => x == y,
                    CondOp::Ne => x != y,
                    CondOp::Lt => x < y,
                    CondOp::Le => x <= y,
                    CondOp::Gt => x > y,
                    CondOp::Ge => x >= y,
                }
            }
            Cond::And(a, b) => {
                let (x, y) = (self.cond(a), self.cond(b));
                x? && y?
            }
            Cond::Or(a, b) => {
                let (x, y) = (self.cond(a), self.cond(b));
                x? || y?
            }
            Cond::Not(a) => !self.cond(a)?,
        })
    }

    /// Whether an optional condition holds (`None` after an error).
    fn holds(&self, c: &Option<Cond>) -> Option<bool> {
        match c {
            None => Some(true),
            Some(c) => self.cond(c),
        }
    }

    // ----- index variables

    /// Bring `b.var` into scope (after checking it shadows nothing); returns its values.
    fn binder_values(&self, b: &Binder) -> Option<Vec<i64>> {
        let v = b.var.to_string();
        let shadowed = if self.vars.iter().any(|x| x.name == v) {
            Some("an enclosing index variable".to_string())
        } else if self.consts.iter().any(|(n, _)| *n == v) {
            Some("a constant".to_string())
        } else if let Some(k) = self.scalars.get(&v) {
            Some((*k).to_string())
        } else if self.fams.map.contains_key(&v) {
            Some("a family".to_string())
        } else if v == "pi" {
            Some("the built-in constant".to_string())
        } else {
            None
        };
        let values = self.range(&b.range);
        if let Some(what) = shadowed {
            self.cx.error_spanned_by(
                &b.var,
                format!("index variable `{v}` shadows {what} `{v}`; choose another name"),
            );
            return None;
        }
        values
    }

    fn push_var(&mut self, b: &Binder, value: i64, kind: VarKind) {
        self.vars.push(Var {
            name: b.var.to_string(),
            value,
            used: Cell::new(false),
            kind,
            range: b.range.clone(),
        });
    }

    /// Pop the innermost variable; whether it was used.
    fn pop_var(&mut self) -> bool {
        self.vars.pop().is_some_and(|v| v.used.get())
    }

    /// What an out-of-range subscript `ix` (value `v`) of family `f` adds to its error: the
    /// values of the index variables it uses (`at i = 3`) and the condition that leaves out
    /// the elements where it does not exist (`if i < N`), where the variable allows one.
    fn out_of_range_hint(&self, ix: &Expr, v: i64, f: &Family) -> String {
        let mut names = Vec::new();
        ix.names(&mut names);
        let mut used: Vec<&Var> = Vec::new();
        for n in &names {
            let s = n.head.to_string();
            if let Some(var) = self.vars.iter().rev().find(|x| x.name == s) {
                if !used.iter().any(|u| u.name == var.name) {
                    used.push(var);
                }
            }
        }
        // the innermost variable of the subscript is the one a condition is written for
        let Some(var) = used
            .iter()
            .copied()
            .max_by_key(|u| self.vars.iter().position(|x| std::ptr::eq(x, *u)))
        else {
            return String::new();
        };
        let at: Vec<String> = used
            .iter()
            .map(|u| format!("{} = {}", u.name, u.value))
            .collect();
        let at = format!(" at {}", at.join(", "));
        let above = f.indices.last().is_some_and(|hi| v > *hi);
        let cond = guard(ix, &var.name, above, f);
        let r = &var.range;
        let dots = if r.inclusive { "..=" } else { ".." };
        let step = r
            .step
            .as_ref()
            .map(|s| format!(" step {}", s.text()))
            .unwrap_or_default();
        let (lo, hi) = (r.lo.text(), r.hi.text());
        match var.kind {
            VarKind::Decl => {
                // the range that keeps `var ± c` inside: the bound moved by c
                let narrowed = match (offset(ix, &var.name), above) {
                    (Some(c), true) if c > 0 => Some(format!("{lo}{dots}{hi} - {c}{step}")),
                    (Some(c), false) if c < 0 => Some(format!("{lo} + {}{dots}{hi}{step}", -c)),
                    _ => None,
                };
                match narrowed {
                    Some(n) => format!(
                        "{at}; a declaration has no condition: narrow the family's range, `{} in {n}`",
                        var.name
                    ),
                    None => format!(
                        "{at}; a declaration has no condition: narrow the family's range (`{} in {lo}{dots}{hi}{step}`)",
                        var.name
                    ),
                }
            }
            VarKind::Eq => format!(
                "{at}; a condition at the end of the line leaves out the elements where it does not exist: `if {cond}`"
            ),
            VarKind::For => format!(
                "{at}; a condition at the end of the line (or on the `for` block) leaves out the iterations where it does not exist: `if {cond}`"
            ),
            VarKind::Sum => format!(
                "{at}; a condition in the sum leaves out the terms where it does not exist: `sum({} in {lo}{dots}{hi}{step} if {cond}, ..)`",
                var.name
            ),
        }
    }

    // ----- names

    /// A reference resolved to its flat name: subscripts evaluated and checked, a bare family
    /// name or a subscripted scalar reported.
    fn name(&self, n: &Name) -> Option<Name> {
        let head = n.head.to_string();
        if n.subs.is_empty() {
            if let Some(f) = self.fams.map.get(&head) {
                self.cx.push(n.sp.error(format!(
                    "`{p}` is a {} family ({p}[{}]), not a single value: write an element, e.g. `{p}[{}]`",
                    f.kind.describe(),
                    f.describe_range(),
                    f.indices[0],
                    p = crate::ast::public_name(&head),
                )));
                return None;
            }
            return Some(Name::plain(n.head.clone()));
        }
        let Some(f) = self.fams.map.get(&head) else {
            let p = crate::ast::public_name(&head);
            let msg = match self.scalars.get(&head) {
                Some(k) => {
                    format!("`{p}` is {k}, not a family: it has no elements (remove the subscript)")
                }
                None if self.constant(&head).is_some() => {
                    format!("`{p}` is a constant, not a family")
                }
                None => format!("unknown family `{p}`"),
            };
            self.cx.push(n.sp.error(msg));
            return None;
        };
        let mut out = head.clone();
        let mut it = n.subs.iter();
        let Some(Sub::Index(ix)) = it.next() else {
            self.cx.push(n.sp.error("expected a subscript `[INDEX]`"));
            return None;
        };
        let v = self.int(ix, "a subscript")?;
        if !f.indices.contains(&v) {
            let at = format!("{:?} {head}[{}]", ix.sp, ix.text());
            if self.out_of_range.borrow().contains(&at) {
                return None;
            }
            self.out_of_range.borrow_mut().push(at);
            self.cx.push(ix.sp.error(format!(
                "index {v} is out of range for `{p}[{}]`{}",
                f.describe_range(),
                self.out_of_range_hint(ix, v, f),
                p = crate::ast::public_name(&head)
            )));
            return None;
        }
        out = element(&out, v);
        match it.next() {
            None if f.kind == FamKind::Contact => {
                self.cx.push(n.sp.error(format!(
                    "`{}` is a contact patch; name one of its outputs: {}",
                    crate::ast::public_name(&out),
                    f.members
                        .iter()
                        .map(|m| format!("`{}.{m}`", crate::ast::public_name(&out)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
                return None;
            }
            None => {}
            Some(Sub::Member(m)) if f.kind == FamKind::Contact => {
                if !f.members.iter().any(|x| m == x) {
                    self.cx.error_spanned_by(
                        m,
                        format!(
                            "contact `{}` has no output `{m}`; its outputs: {}",
                            crate::ast::public_name(&out),
                            f.members.join(", ")
                        ),
                    );
                    return None;
                }
                out = format!("{out}{QUAL_SEP}{m}");
            }
            Some(_) => {
                self.cx.push(n.sp.error(format!(
                    "`{}` is a {} family with one index",
                    crate::ast::public_name(&head),
                    f.kind.describe()
                )));
                return None;
            }
        }
        if it.next().is_some() {
            self.cx.push(n.sp.error("too many subscripts"));
            return None;
        }
        Some(Name {
            head: Ident::new(&out, n.head.span()),
            subs: Vec::new(),
            sp: n.sp,
        })
    }

    fn pair(&self, p: &Option<(Name, Name)>) -> Option<Option<(Name, Name)>> {
        match p {
            None => Some(None),
            Some((a, b)) => {
                let (a, b) = (self.name(a), self.name(b));
                Some(Some((a?, b?)))
            }
        }
    }

    fn face(&self, p: &Option<Vec<Option<Name>>>) -> Option<Option<Vec<Option<Name>>>> {
        match p {
            None => Some(None),
            Some(v) => {
                let v: Vec<Option<Option<Name>>> = v
                    .iter()
                    .map(|n| match n {
                        None => Some(None),
                        Some(n) => self.name(n).map(Some),
                    })
                    .collect();
                v.into_iter().collect::<Option<Vec<_>>>().map(Some)
            }
        }
    }

    // ----- expressions

    /// An expression with constants and index variables as numbers, subscripts resolved,
    /// `%` evaluated and sums expanded. In a contact stress (`stress`), `x` and `xdot` are the
    /// local variables.
    fn expr(&mut self, e: &Expr, stress: bool) -> Option<Expr> {
        let sp = e.sp;
        let kind = match &e.kind {
            ExprKind::Num(v) => ExprKind::Num(*v),
            ExprKind::Name(n) => {
                let s = n.head.to_string();
                if n.subs.is_empty() {
                    if stress && (s == "x" || s == "xdot") {
                        return Some(e.clone());
                    }
                    if let Some(v) = self.constant(&s) {
                        return Some(Expr {
                            kind: ExprKind::Num(v as f64),
                            sp,
                        });
                    }
                    if s == "pi" && !self.scalars.contains_key(&s) {
                        return Some(Expr {
                            kind: ExprKind::Num(std::f64::consts::PI),
                            sp,
                        });
                    }
                }
                ExprKind::Name(self.name(n)?)
            }
            ExprKind::Der(n) => ExprKind::Der(self.name(n)?),
            ExprKind::Call(f, args) => {
                let args: Vec<Option<Expr>> = args.iter().map(|a| self.expr(a, stress)).collect();
                ExprKind::Call(f.clone(), args.into_iter().collect::<Option<_>>()?)
            }
            ExprKind::Neg(a) => ExprKind::Neg(Box::new(self.expr(a, stress)?)),
            ExprKind::Bin(BinOp::Rem, ..) => {
                ExprKind::Num(self.int(e, "an operand of `%` (an index expression)")? as f64)
            }
            ExprKind::Bin(op, a, b) => {
                let (a, b) = (self.expr(a, stress), self.expr(b, stress));
                ExprKind::Bin(*op, Box::new(a?), Box::new(b?))
            }
            ExprKind::Pow(a, n) => ExprKind::Pow(Box::new(self.expr(a, stress)?), *n),
            ExprKind::Regime(a, b) => {
                let (a, b) = (self.expr(a, stress), self.expr(b, stress));
                ExprKind::Regime(Box::new(a?), Box::new(b?))
            }
            ExprKind::Sum(s) => return self.sum(s, sp, stress),
        };
        Some(Expr { kind, sp })
    }

    /// `sum(j in R [if C], E)` as `E(j1) + E(j2) + …`.
    fn sum(&mut self, s: &SumExpr, sp: crate::ast::Sp, stress: bool) -> Option<Expr> {
        let values = self.binder_values(&s.binder)?;
        let mut acc: Option<Expr> = None;
        let mut used = false;
        let mut ok = true;
        for v in values {
            self.push_var(&s.binder, v, VarKind::Sum);
            let keep = self.holds(&s.cond);
            let term = match keep {
                Some(true) if self.produce(1, sp.lo) => self.expr(&s.body, stress),
                Some(false) => {
                    used |= self.pop_var();
                    continue;
                }
                _ => None,
            };
            used |= self.pop_var();
            match term {
                Some(t) => {
                    acc = Some(match acc {
                        None => t,
                        Some(a) => Expr {
                            kind: ExprKind::Bin(BinOp::Add, Box::new(a), Box::new(t)),
                            sp,
                        },
                    })
                }
                None => ok = false,
            }
        }
        if !used {
            self.cx.error_spanned_by(
                &s.binder.var,
                format!(
                    "index variable `{}` is not used in the summand",
                    s.binder.var
                ),
            );
            return None;
        }
        if !ok {
            return None;
        }
        let Some(mut acc) = acc else {
            self.cx
                .push(sp.error("the sum has no terms: its condition excludes every index"));
            return None;
        };
        acc.sp = sp;
        Some(acc)
    }

    fn opt_expr(&mut self, e: &Option<Expr>) -> Option<Option<Expr>> {
        match e {
            None => Some(None),
            Some(e) => Some(Some(self.expr(e, false)?)),
        }
    }

    // ----- declarations

    /// Record every family and scalar name of `decl`; returns its families.
    fn declare(&mut self, decl: &ModelDecl) -> Families {
        let mut own = Families::default();
        let mut seen: HashMap<String, bool> = HashMap::new(); // name → is a family
        let mut decl_one = |u: &mut Self,
                            name: &Ident,
                            fam: &Option<Binder>,
                            kind: FamKind,
                            members: Vec<String>| {
            let s = name.to_string();
            if s.contains(QUAL_SEP) {
                u.cx.error_spanned_by(
                        name,
                        format!("`{QUAL_SEP}` is reserved for instance prefixes and family elements and may not appear in names"),
                    );
            }
            if u.consts.iter().any(|(n, _)| *n == s) {
                u.cx.error_spanned_by(
                    name,
                    format!(
                        "`{s}` is declared as a constant and as a {}",
                        kind.describe()
                    ),
                );
            }
            if s == "pi" {
                u.cx.error_spanned_by(name, "`pi` is a built-in constant and cannot be declared");
            }
            let is_fam = fam.is_some();
            if let Some(prev_fam) = seen.insert(s.clone(), is_fam) {
                if prev_fam || is_fam {
                    u.cx.error_spanned_by(
                        name,
                        format!("duplicate name `{s}`: every family and name needs its own name"),
                    );
                }
            }
            match fam {
                None => {
                    let what = match kind {
                        FamKind::Param => "a parameter",
                        FamKind::Dof => "a DOF",
                        FamKind::State => "a state",
                        FamKind::Let => "a `let`",
                        FamKind::Contact => "a contact",
                    };
                    u.scalars.insert(s, what);
                }
                Some(b) => {
                    let Some(indices) = u.range(&b.range) else {
                        return;
                    };
                    if let Some(neg) = indices.iter().find(|i| **i < 0) {
                        u.cx.push(b.range.sp.error(format!(
                            "family indices must be ≥ 0, the range starts at {neg}"
                        )));
                        return;
                    }
                    if !u.produce(indices.len(), name.span()) {
                        return;
                    }
                    let f = Family {
                        kind,
                        indices,
                        members,
                        range: Some(b.range.clone()),
                    };
                    own.map.insert(s.clone(), f.clone());
                    u.fams.map.insert(s, f);
                }
            }
        };
        for p in &decl.params {
            decl_one(self, &p.name, &p.fam, FamKind::Param, Vec::new());
        }
        for p in decl.dofs.iter().chain(&decl.ports) {
            decl_one(self, &p.name, &p.fam, FamKind::Dof, Vec::new());
        }
        for p in &decl.states {
            decl_one(self, &p.name, &p.fam, FamKind::State, Vec::new());
        }
        for p in &decl.lets {
            decl_one(self, &p.name, &p.fam, FamKind::Let, Vec::new());
        }
        for c in &decl.contacts {
            let outs: Vec<&Ident> = c.outputs().into_iter().flatten().collect();
            decl_one(
                self,
                &c.name,
                &c.fam,
                FamKind::Contact,
                outs.iter().map(|o| o.to_string()).collect(),
            );
            if c.fam.is_none() {
                for o in outs {
                    self.scalars.insert(o.to_string(), "a contact output");
                }
            }
        }
        own
    }

    /// The family's index values of declaration `name` (one `None` element for a scalar).
    fn elements(&self, name: &Ident, fam: &Option<Binder>) -> Vec<Option<i64>> {
        if fam.is_none() {
            return vec![None];
        }
        match self.fams.map.get(&name.to_string()) {
            Some(f) => f.indices.iter().map(|i| Some(*i)).collect(),
            None => Vec::new(), // its range failed: reported
        }
    }

    /// `name` or its element `name__i`.
    fn decl_name(name: &Ident, index: Option<i64>) -> Ident {
        match index {
            None => name.clone(),
            Some(i) => Ident::new(&element(&name.to_string(), i), name.span()),
        }
    }

    /// Run `f` for every element of a declaration, with the family's variable bound.
    fn each<T>(
        &mut self,
        name: &Ident,
        fam: &Option<Binder>,
        mut f: impl FnMut(&mut Self, Ident) -> Option<T>,
    ) -> Vec<T> {
        let mut out = Vec::new();
        for ix in self.elements(name, fam) {
            if let (Some(v), Some(b)) = (ix, fam) {
                self.push_var(b, v, VarKind::Decl);
            }
            let r = f(self, Self::decl_name(name, ix));
            if ix.is_some() {
                self.pop_var();
            }
            out.extend(r);
        }
        out
    }

    fn param(&mut self, p: &ParamDecl) -> Vec<ParamDecl> {
        let n = self.elements(&p.name, &p.fam).len();
        if let (Some(list), true) = (&p.defaults, p.fam.is_some()) {
            if list.len() != n && n > 0 {
                self.cx.push(syn::Error::new(
                    p.default_span,
                    format!(
                        "`{}` has {n} elements but {} default values",
                        p.name,
                        list.len()
                    ),
                ));
                return Vec::new();
            }
        }
        let mut k = 0;
        self.each(&p.name, &p.fam, |_, name| {
            let (default, default_span) = match &p.defaults {
                Some(list) => list[k],
                None => (p.default, p.default_span),
            };
            k += 1;
            Some(ParamDecl {
                docs: p.docs.clone(),
                name,
                fam: None,
                unit: p.unit.clone(),
                default,
                default_span,
                defaults: None,
                constraint: p.constraint,
            })
        })
    }

    fn dof(&mut self, d: &DofDecl) -> Vec<DofDecl> {
        self.each(&d.name, &d.fam, |u, name| {
            Some(DofDecl {
                docs: d.docs.clone(),
                name,
                fam: None,
                kind: d.kind,
                init: u.opt_expr(&d.init)?,
            })
        })
    }

    fn state(&mut self, d: &StateDecl) -> Vec<StateDecl> {
        self.each(&d.name, &d.fam, |u, name| {
            Some(StateDecl {
                docs: d.docs.clone(),
                name,
                fam: None,
                unit: d.unit.clone(),
                init: u.opt_expr(&d.init)?,
            })
        })
    }

    fn let_(&mut self, d: &LetDecl) -> Vec<LetDecl> {
        self.each(&d.name, &d.fam, |u, name| {
            Some(LetDecl {
                docs: d.docs.clone(),
                name,
                fam: None,
                unit: d.unit.clone(),
                expr: u.expr(&d.expr, false)?,
            })
        })
    }

    fn contact(&mut self, c: &ContactDecl) -> Vec<ContactDecl> {
        let is_fam = c.fam.is_some();
        self.each(&c.name, &c.fam, |u, name| {
            let out = |o: &Option<Ident>| {
                o.as_ref().map(|o| {
                    if is_fam {
                        Ident::new(&format!("{name}{QUAL_SEP}{o}"), o.span())
                    } else {
                        o.clone()
                    }
                })
            };
            let stator = u.face(&c.stator);
            let rotor = u.face(&c.rotor);
            let annulus = match &c.annulus {
                None => Some(None),
                Some((a, b)) => {
                    let (a, b) = (u.expr(a, false), u.expr(b, false));
                    a.zip(b).map(Some)
                }
            };
            let mut range = |r: &Option<(Expr, Expr)>| match r {
                None => Some(None),
                Some((a, b)) => {
                    let (a, b) = (u.expr(a, false), u.expr(b, false));
                    a.zip(b).map(Some)
                }
            };
            let line = range(&c.line);
            let sector = match &c.sector {
                None => Some(None),
                Some((a, b, t1, t2)) => {
                    let v = [a, b, t1, t2].map(|e| u.expr(e, false));
                    match v {
                        [Some(a), Some(b), Some(t1), Some(t2)] => Some(Some((a, b, t1, t2))),
                        _ => None,
                    }
                }
            };
            let stress = match &c.stress {
                None => Some(None),
                Some(s) => u.expr(s, true).map(Some),
            };
            let law = match &c.law {
                None => Some(None),
                Some(s) => u.expr(s, true).map(Some),
            };
            let friction = u.opt_expr(&c.friction);
            let sliding = match &c.sliding {
                None => Some(None),
                Some((s, eps)) => {
                    let (s, eps) = (u.expr(s, false), u.opt_expr(eps));
                    s.zip(eps).map(Some)
                }
            };
            Some(ContactDecl {
                docs: c.docs.clone(),
                name: name.clone(),
                fam: None,
                stator: stator?,
                rotor: rotor?,
                annulus: annulus?,
                sector: sector?,
                line: line?,
                point: c.point.clone(),
                stress: stress?,
                law: law?,
                friction: friction?,
                sliding: sliding?,
                normal: out(&c.normal),
                moment: out(&c.moment),
                torque: out(&c.torque),
                // the contact law is one (scalar) parameter for every member of a family
                mode: c.mode.clone(),
                fraction: out(&c.fraction),
                moment2: out(&c.moment2),
                friction_force: out(&c.friction_force),
            })
        })
    }

    // ----- equations and elements

    fn eq_lines(&mut self, eq: &EqDecl, name: Name) -> Option<EqDecl> {
        let mut lines = Vec::new();
        let mut ok = true;
        for (line, cond) in eq.lines.iter().zip(&eq.conds) {
            match self.holds(cond) {
                Some(true) => {}
                Some(false) => continue,
                None => {
                    ok = false;
                    continue;
                }
            }
            match self.eq_line(line) {
                Some(l) => lines.push(l),
                None => ok = false,
            }
        }
        let n = lines.len();
        ok.then_some(EqDecl {
            name,
            fam: None,
            lines,
            conds: vec![None; n],
        })
    }

    fn eq_line(&mut self, line: &EqLine) -> Option<EqLine> {
        let to = |u: &mut Self, t: &Option<Name>| match t {
            None => Some(None),
            Some(t) => u.name(t).map(Some),
        };
        Some(match line {
            EqLine::Mass(k, e) => EqLine::Mass(k.clone(), self.expr(e, false)?),
            EqLine::Damper(k, e, t) => {
                let (e, t) = (self.expr(e, false), to(self, t));
                EqLine::Damper(k.clone(), e?, t?)
            }
            EqLine::Spring(k, e, t) => {
                let (e, t) = (self.expr(e, false), to(self, t));
                EqLine::Spring(k.clone(), e?, t?)
            }
            EqLine::Coulomb(c) => {
                let CoulombLine {
                    kw,
                    force,
                    rate,
                    eps,
                    equiv,
                } = &**c;
                let f = self.expr(force, false);
                let (r, e, q) = (
                    self.opt_expr(rate),
                    self.opt_expr(eps),
                    self.opt_expr(equiv),
                );
                EqLine::Coulomb(Box::new(CoulombLine {
                    kw: kw.clone(),
                    force: f?,
                    rate: r?,
                    eps: e?,
                    equiv: q?,
                }))
            }
            EqLine::Force(k, e) => EqLine::Force(k.clone(), self.expr(e, false)?),
            EqLine::Rate(k, e) => EqLine::Rate(k.clone(), self.expr(e, false)?),
        })
    }

    /// An `eq` block: one equation, or one per element of `eq x[i in R]`.
    fn eq(&mut self, eq: &EqDecl, out: &mut Vec<EqDecl>) {
        let Some(b) = &eq.fam else {
            let Some(name) = self.name(&eq.name) else {
                return;
            };
            if self.produce(1, eq.name.sp.lo) {
                out.extend(self.eq_lines(eq, name));
            }
            return;
        };
        let head = eq.name.head.to_string();
        let Some(values) = self.binder_values(b) else {
            return;
        };
        match self.fams.map.get(&head) {
            Some(f) if matches!(f.kind, FamKind::Dof | FamKind::State) => {
                if let Some(v) = values.iter().find(|v| !f.indices.contains(v)) {
                    self.cx.push(b.range.sp.error(format!(
                        "index {v} is out of range for `{}[{}]`",
                        crate::ast::public_name(&head),
                        f.describe_range()
                    )));
                    return;
                }
            }
            Some(f) => {
                self.cx.push(eq.name.sp.error(format!(
                    "`{}` is a {} family; equations are written for DOFs and states",
                    crate::ast::public_name(&head),
                    f.kind.describe()
                )));
                return;
            }
            None => {
                self.cx.push(eq.name.sp.error(format!(
                    "`{}` is not a family of DOFs or states; write `eq {} {{ ... }}` for a single one",
                    crate::ast::public_name(&head),
                    crate::ast::public_name(&head)
                )));
                return;
            }
        }
        if !self.produce(values.len(), eq.name.sp.lo) {
            return;
        }
        for v in values {
            self.push_var(b, v, VarKind::Eq);
            let name = Name {
                head: Ident::new(&element(&head, v), eq.name.head.span()),
                subs: Vec::new(),
                sp: eq.name.sp,
            };
            out.extend(self.eq_lines(eq, name));
            self.pop_var();
        }
    }

    fn block(&mut self, b: &BlockDecl) -> Option<BlockDecl> {
        if !self.holds(&b.cond)? || !self.produce(1, b.kw.span()) {
            return None;
        }
        let dofs: Vec<Option<Name>> = b.dofs.iter().map(|d| self.name(d)).collect();
        let mut rows = Vec::new();
        let mut ok = true;
        for r in &b.rows {
            let row: Vec<Option<Expr>> = r.iter().map(|e| self.expr(e, false)).collect();
            ok &= row.iter().all(Option::is_some);
            rows.push(row.into_iter().flatten().collect());
        }
        let dofs: Vec<Name> = dofs.into_iter().collect::<Option<_>>()?;
        ok.then(|| BlockDecl {
            kw: b.kw.clone(),
            is_stiffness: b.is_stiffness,
            dofs,
            rows,
            bracket: b.bracket,
            cond: None,
        })
    }

    fn beam(&mut self, b: &BeamDecl) -> Option<BeamDecl> {
        if !self.holds(&b.cond)? || !self.produce(1, b.kw.span()) {
            return None;
        }
        let e0 = self.pair(&b.ends[0]);
        let e1 = self.pair(&b.ends[1]);
        let (ei, len) = (self.expr(&b.ei, false), self.expr(&b.len, false));
        let mass = b.mass.as_ref().map(|e| self.expr(e, false));
        let damping = b.damping.as_ref().map(|e| self.expr(e, false));
        Some(BeamDecl {
            kw: b.kw.clone(),
            ends: [e0?, e1?],
            ei: ei?,
            len: len?,
            mass: mass.map_or(Some(None), |e| e.map(Some))?,
            damping: damping.map_or(Some(None), |e| e.map(Some))?,
            cond: None,
        })
    }

    fn check(&mut self, c: &CheckDecl) -> Option<CheckDecl> {
        let (l, r) = (self.expr(&c.lhs, false), self.expr(&c.rhs, false));
        Some(CheckDecl {
            lhs: l?,
            op: c.op,
            rhs: r?,
            msg: c.msg.clone(),
            kw: c.kw.clone(),
        })
    }

    /// The items a `for` body may hold (equations, blocks, beams, checks, nested `for`s), into
    /// `out`.
    fn body_items(&mut self, body: &ModelDecl, out: &mut ModelDecl) {
        for eq in &body.eqs {
            self.eq(eq, &mut out.eqs);
        }
        for b in &body.blocks {
            out.blocks.extend(self.block(b));
        }
        for b in &body.beams {
            out.beams.extend(self.beam(b));
        }
        for c in &body.checks {
            out.checks.extend(self.check(c));
        }
        for f in &body.fors {
            self.for_block(f, out);
        }
    }

    fn for_block(&mut self, f: &crate::ast::ForDecl, out: &mut ModelDecl) {
        let body = &f.body;
        let declares: Option<&Ident> = body
            .params
            .first()
            .map(|p| &p.name)
            .or(body.dofs.first().map(|d| &d.name))
            .or(body.states.first().map(|d| &d.name))
            .or(body.lets.first().map(|d| &d.name))
            .or(body.contacts.first().map(|d| &d.name))
            .or(body.consts.first().map(|d| &d.name))
            .or(body.instances.first().map(|d| &d.name))
            .or(body.ports.first().map(|d| &d.name))
            .or(body.includes.first().map(|d| &d.kw));
        if let Some(n) = declares {
            self.cx.error_spanned_by(
                n,
                format!("`{n}`: a `for` block repeats equations, blocks, beams and checks; declare a family instead (e.g. `let {n}[k in 1..=N]: ...`)"),
            );
            return;
        }
        if body.analysis.is_some()
            || body.name.is_some()
            || body.defaults.is_some()
            || body.export.is_some()
            || !body.shared.is_empty()
            || !body.own.is_empty()
            || !body.connects.is_empty()
            || !body.replaces.is_empty()
            || !body.extends.is_empty()
        {
            self.cx.error_spanned_by(
                &f.kw,
                "a `for` block holds equations, blocks, beams, checks and `for` blocks only",
            );
            return;
        }
        let Some(values) = self.binder_values(&f.binder) else {
            return;
        };
        if !self.produce(values.len(), f.kw.span()) {
            return;
        }
        let mut used = false;
        for v in values {
            self.push_var(&f.binder, v, VarKind::For);
            match self.holds(&f.cond) {
                Some(true) => self.body_items(body, out),
                Some(false) => {}
                None => {
                    self.pop_var();
                    return;
                }
            }
            used |= self.pop_var();
        }
        if !used {
            self.cx.error_spanned_by(
                &f.binder.var,
                format!(
                    "index variable `{}` is not used in the `for` block: every iteration would be the same",
                    f.binder.var
                ),
            );
        }
    }

    // ----- the model

    fn analysis(&mut self, a: &AnalysisDecl) -> AnalysisDecl {
        let axis = |u: &mut Self, x: &AxisDecl| {
            u.name(&x.name).map(|name| AxisDecl {
                name,
                start: x.start,
                stop: x.stop,
                count: x.count,
                span: x.span,
            })
        };
        let map = a.map.as_ref().and_then(|[x, y]| {
            let (x, y) = (axis(self, x), axis(self, y));
            Some([x?, y?])
        });
        let sweep = a.sweep.as_ref().and_then(|s| axis(self, s));
        let signal = a.signal.as_ref().and_then(|s| self.name(s));
        let columns = a.columns.iter().filter_map(|c| self.name(c)).collect();
        let hints = a
            .hints
            .iter()
            .filter_map(|h| {
                let (l, r) = (self.expr(&h.lhs, false), self.expr(&h.rhs, false));
                Some(HintDecl {
                    kw: h.kw.clone(),
                    lhs: l?,
                    op: h.op,
                    rhs: r?,
                    msg: h.msg.clone(),
                })
            })
            .collect();
        AnalysisDecl {
            kw: a.kw.clone(),
            map,
            sweep,
            signal,
            columns,
            pair: a.pair.clone(),
            hints,
        }
    }

    fn model(&mut self, d: &ModelDecl) -> ModelDecl {
        let mut out = ModelDecl::empty(d.docs.clone(), d.vis.clone(), d.ident.clone());
        out.name = d.name.clone();
        out.defaults = d.defaults.clone();
        out.export = d.export.clone();
        out.instances = d.instances.clone();
        out.includes = d.includes.clone();
        out.shared = d.shared.clone();
        out.own = d.own.clone();
        out.composed = d.composed;
        for p in &d.params {
            out.params.extend(self.param(p));
        }
        for c in &d.checks {
            out.checks.extend(self.check(c));
        }
        for x in &d.dofs {
            out.dofs.extend(self.dof(x));
        }
        for x in &d.ports {
            out.ports.extend(self.dof(x));
        }
        for x in &d.states {
            out.states.extend(self.state(x));
        }
        for q in &d.quantity_order {
            match *q {
                Qty::Let(i) => {
                    for l in self.let_(&d.lets[i]) {
                        out.quantity_order.push(Qty::Let(out.lets.len()));
                        out.lets.push(l);
                    }
                }
                Qty::Contact(i) => {
                    for c in self.contact(&d.contacts[i]) {
                        out.quantity_order.push(Qty::Contact(out.contacts.len()));
                        out.contacts.push(c);
                    }
                }
            }
        }
        for eq in &d.eqs {
            self.eq(eq, &mut out.eqs);
        }
        for b in &d.blocks {
            out.blocks.extend(self.block(b));
        }
        for b in &d.beams {
            out.beams.extend(self.beam(b));
        }
        for f in &d.fors {
            self.for_block(f, &mut out);
        }
        for (port, dof) in &d.connects {
            if let (Some(p), Some(x)) = (self.name(port), self.name(dof)) {
                out.connects.push((p, x));
            }
        }
        for r in &d.replaces {
            let (name, expr) = (self.name(&r.name), self.expr(&r.expr, false));
            if let (Some(name), Some(expr)) = (name, expr) {
                out.replaces.push(crate::ast::ReplaceDecl {
                    kw: r.kw.clone(),
                    name,
                    unit: r.unit.clone(),
                    expr,
                });
            }
        }
        for eq in &d.extends {
            self.eq(eq, &mut out.extends);
        }
        out.analysis = d.analysis.as_ref().map(|a| self.analysis(a));
        out
    }
}

/// The offset `c` of a subscript `var + c` (`c > 0`), `var - c` (`-c`) or `var` (0).
fn offset(ix: &Expr, var: &str) -> Option<i64> {
    let is_var =
        |e: &Expr| matches!(&e.kind, ExprKind::Name(n) if n.subs.is_empty() && n.head == var);
    let num = |e: &Expr| match e.kind {
        ExprKind::Num(v) if v.fract() == 0.0 && v > 0.0 => Some(v as i64),
        _ => None,
    };
    match &ix.kind {
        ExprKind::Bin(BinOp::Add, a, b) if is_var(a) => num(b),
        ExprKind::Bin(BinOp::Add, a, b) if is_var(b) => num(a),
        ExprKind::Bin(BinOp::Sub, a, b) if is_var(a) => num(b).map(|c| -c),
        _ if is_var(ix) => Some(0),
        _ => None,
    }
}

/// The condition under which subscript `ix` stays inside family `f`'s range, written for the
/// index variable `var`: for `var ± c` in terms of the range's bound as written (`i < N`,
/// `i <= N - 2`, `i > 1`), otherwise the subscript against that bound (`2 * i <= N`). `above`:
/// the subscript overshoots the last index (else it undershoots the first).
fn guard(ix: &Expr, var: &str, above: bool, f: &Family) -> String {
    let (lo_t, hi_t, inclusive) = match &f.range {
        Some(r) if r.step.is_none() => (r.lo.text(), r.hi.text(), r.inclusive),
        _ => (
            f.indices.first().map_or_else(String::new, i64::to_string),
            f.indices.last().map_or_else(String::new, i64::to_string),
            true,
        ),
    };
    match (above, offset(ix, var)) {
        (true, Some(1)) if inclusive => format!("{var} < {hi_t}"),
        (true, Some(c)) if c > 0 && inclusive => format!("{var} <= {hi_t} - {c}"),
        (true, Some(c)) if c > 0 => format!("{var} < {hi_t} - {c}"),
        (false, Some(-1)) => format!("{var} > {lo_t}"),
        (false, Some(c)) if c < 0 => format!("{var} >= {lo_t} + {}", -c),
        (true, _) if inclusive => format!("{} <= {hi_t}", ix.text()),
        (true, _) => format!("{} < {hi_t}", ix.text()),
        (false, _) => format!("{} >= {lo_t}", ix.text()),
    }
}
