//! Syntax tree of the model text (parsed by [`crate::parse`]).
//!
//! Every declared name keeps its [`struct@Ident`] (and so its span); every reference is a [`Name`]
//! and every expression node keeps the span range [`Sp`] of the tokens it was parsed from, so
//! later passes can point at the offending text.
//!
//! The tree has two forms. As parsed, it may contain compile-time constants, indexed families
//! (`x[i in 1..=N]`), `for` blocks, subscripts (`x[i + 1]`), conditions (`if i < N`) and sums.
//! [`crate::unroll`] turns it into the *flat* form every later pass works on: no constants,
//! families, `for` blocks, conditions or sums, and every [`Name`] a plain identifier (element
//! `k` of family `x` is the identifier `x__k`, see [`QUAL_SEP`]).

use proc_macro2::{Span, TokenStream};
use quote::ToTokens;
use syn::{Ident, LitStr};

/// Separator of the segments of an internal identifier: the model text's instance member
/// `fore.x_s` is `fore__x_s`, the family element `x[3]` is `x__3`, the contact family output
/// `face[4].F_n` is `face__4__F_n`, and `fore.x[3]` is `fore__x__3`. Every public name (DOF,
/// output and parameter names, TOML keys, `--set`) is the [`public_name`]: `fore.x_s`, `x[3]`,
/// `face[4].F_n`. Names in the model text may not contain it.
pub const QUAL_SEP: &str = "__";

/// The public spelling of an internal name: a segment of digits is an index (`x__3` →
/// `x[3]`), any other segment a member (`fore__x_s` → `fore.x_s`).
pub fn public_name(name: &str) -> String {
    let mut out = String::new();
    for (k, seg) in name.split(QUAL_SEP).enumerate() {
        if k > 0 && !seg.is_empty() && seg.bytes().all(|b| b.is_ascii_digit()) {
            out.push('[');
            out.push_str(seg);
            out.push(']');
        } else {
            if k > 0 {
                out.push('.');
            }
            out.push_str(seg);
        }
    }
    out
}

/// `(instance, member)` of an instance-qualified internal name (`fore__x_s` → `("fore",
/// "x_s")`); `None` for a plain name or a family element (`x__3`, `face__4__F_n`).
pub fn split_qualified(name: &str) -> Option<(&str, &str)> {
    let (inst, member) = name.split_once(QUAL_SEP)?;
    if member.starts_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    Some((inst, member))
}

/// The family an internal element name belongs to (`K_sp__2` → `K_sp`, `fore__x__3` →
/// `fore__x`, `face__4__F_n` → `face`); a name that is no family element is its own family.
pub fn family_of(name: &str) -> &str {
    let mut end = 0;
    for seg in name.split(QUAL_SEP) {
        if end > 0 && seg.starts_with(|c: char| c.is_ascii_digit()) {
            return &name[..end];
        }
        end += if end == 0 {
            seg.len()
        } else {
            QUAL_SEP.len() + seg.len()
        };
    }
    name
}

/// A span range (first token .. last token) of a piece of model text.
#[derive(Clone, Copy, Debug)]
pub struct Sp {
    pub lo: Span,
    pub hi: Span,
}

impl Sp {
    /// The range of one token.
    pub fn one(s: Span) -> Sp {
        Sp { lo: s, hi: s }
    }
    /// The range from `self` to `other`.
    pub fn to(self, other: Sp) -> Sp {
        Sp {
            lo: self.lo,
            hi: other.hi,
        }
    }
    /// Two tokens spanning the range, for `syn::Error::new_spanned`.
    fn tokens(&self) -> TokenStream {
        let mut ts = TokenStream::new();
        ts.extend([
            proc_macro2::TokenTree::Ident(Ident::new("lo", self.lo)),
            proc_macro2::TokenTree::Ident(Ident::new("hi", self.hi)),
        ]);
        ts
    }
    /// A `syn::Error` underlining the whole range.
    pub fn error(&self, msg: impl std::fmt::Display) -> syn::Error {
        syn::Error::new_spanned(self.tokens(), msg)
    }
}

/// A reference to a declared name: `x_s`, `fore.x_s` (head `fore__x_s`), `x[i + 1]`,
/// `face[j].F_n`, `fore.face[2].F_n`. In the flat tree ([`crate::unroll`]) `subs` is empty and
/// `head` is the internal identifier; the `Deref` to it is meant for that form.
#[derive(Clone, Debug)]
pub struct Name {
    pub head: Ident,
    pub subs: Vec<Sub>,
    /// The whole reference.
    pub sp: Sp,
}

/// A subscript or member after a family name.
#[derive(Clone, Debug)]
pub enum Sub {
    /// `[INDEX]`.
    Index(Expr),
    /// `.member` after a subscript (a contact family's output: `face[j].F_n`).
    Member(Ident),
}

impl Name {
    /// A plain name (no subscripts).
    pub fn plain(head: Ident) -> Name {
        let sp = Sp::one(head.span());
        Name {
            head,
            subs: Vec::new(),
            sp,
        }
    }
}

impl std::ops::Deref for Name {
    type Target = Ident;
    fn deref(&self) -> &Ident {
        debug_assert!(self.subs.is_empty(), "Name used before unrolling");
        &self.head
    }
}

impl std::fmt::Display for Name {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.head)
    }
}

impl PartialEq for Name {
    fn eq(&self, o: &Name) -> bool {
        self.head == o.head && self.subs.is_empty() && o.subs.is_empty()
    }
}

impl PartialEq<Ident> for Name {
    fn eq(&self, o: &Ident) -> bool {
        self.head == *o && self.subs.is_empty()
    }
}

impl ToTokens for Name {
    fn to_tokens(&self, ts: &mut TokenStream) {
        ts.extend(self.sp.tokens());
    }
}

/// Binary arithmetic operator (`%` only in index expressions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
}

impl BinOp {
    pub fn as_str(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Rem => "%",
        }
    }
}

/// An expression of the model text.
#[derive(Clone, Debug)]
pub struct Expr {
    pub kind: ExprKind,
    pub sp: Sp,
}

/// The kinds of expression nodes.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// A numeric literal.
    Num(f64),
    /// A name: parameter, DOF, state, `let`, contact output, constant, index variable, `pi`,
    /// or `x`/`xdot` inside a stress.
    Name(Name),
    /// `der(dof)`: the velocity of a second-order DOF.
    Der(Name),
    /// `f(args)` for one of the built-in functions.
    Call(Ident, Vec<Expr>),
    /// Unary minus.
    Neg(Box<Expr>),
    /// `a op b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `a ^ n` with an integer literal exponent.
    Pow(Box<Expr>, i32),
    /// `sum(j in RANGE [if COND], EXPR)` (unrolled into a sum of terms).
    Sum(Box<SumExpr>),
    /// `regime(nonlinear = E1, linearized = E2)`: `E1` in time integration, `E2` in the
    /// linearization (as for the Coulomb terms, paper Sec. IV.B).
    Regime(Box<Expr>, Box<Expr>),
}

/// The parts of a `sum(...)`.
#[derive(Clone, Debug)]
pub struct SumExpr {
    pub binder: Binder,
    pub cond: Option<Cond>,
    pub body: Expr,
}

impl Expr {
    /// Every name the expression refers to (including the argument of `der`).
    pub fn names<'a>(&'a self, out: &mut Vec<&'a Name>) {
        match &self.kind {
            ExprKind::Num(_) => {}
            ExprKind::Name(i) | ExprKind::Der(i) => out.push(i),
            ExprKind::Call(_, args) => args.iter().for_each(|a| a.names(out)),
            ExprKind::Neg(a) | ExprKind::Pow(a, _) => a.names(out),
            ExprKind::Bin(_, a, b) | ExprKind::Regime(a, b) => {
                a.names(out);
                b.names(out);
            }
            ExprKind::Sum(s) => s.body.names(out),
        }
    }

    /// Plain-text rendering for messages and generated descriptions (`F_drag * R_r`,
    /// public names: `fore.F_rod`).
    pub fn text(&self) -> String {
        fn paren(e: &Expr) -> String {
            match e.kind {
                ExprKind::Bin(..) | ExprKind::Neg(_) => format!("({})", e.text()),
                _ => e.text(),
            }
        }
        match &self.kind {
            ExprKind::Num(v) => format!("{v}"),
            ExprKind::Name(i) => public_name(&i.head.to_string()),
            ExprKind::Der(i) => format!("der({})", public_name(&i.head.to_string())),
            ExprKind::Call(f, a) => format!(
                "{f}({})",
                a.iter().map(Expr::text).collect::<Vec<_>>().join(", ")
            ),
            ExprKind::Neg(a) => format!("-{}", paren(a)),
            ExprKind::Bin(op, a, b) => format!("{} {} {}", paren(a), op.as_str(), paren(b)),
            ExprKind::Pow(a, n) => format!("{}^{n}", paren(a)),
            ExprKind::Sum(s) => format!("sum({}, {})", s.binder.var, s.body.text()),
            ExprKind::Regime(a, b) => format!(
                "regime(nonlinear = {}, linearized = {})",
                a.text(),
                b.text()
            ),
        }
    }
}

/// A compile-time integer range `LO..=HI`, `LO..HI`, optionally `step S` (bounds and step are
/// constant integer expressions).
#[derive(Clone, Debug)]
pub struct Range {
    pub lo: Expr,
    pub hi: Expr,
    pub inclusive: bool,
    pub step: Option<Expr>,
    pub sp: Sp,
}

/// `VAR in RANGE`: the index variable of a family, `for` block or sum.
#[derive(Clone, Debug)]
pub struct Binder {
    pub var: Ident,
    pub range: Range,
}

/// Comparison of a compile-time condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CondOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

impl CondOp {
    pub fn as_str(self) -> &'static str {
        match self {
            CondOp::Eq => "==",
            CondOp::Ne => "!=",
            CondOp::Lt => "<",
            CondOp::Le => "<=",
            CondOp::Gt => ">",
            CondOp::Ge => ">=",
        }
    }

    /// Whether `a OP b` holds.
    pub fn holds(self, a: i64, b: i64) -> bool {
        match self {
            CondOp::Eq => a == b,
            CondOp::Ne => a != b,
            CondOp::Lt => a < b,
            CondOp::Le => a <= b,
            CondOp::Gt => a > b,
            CondOp::Ge => a >= b,
        }
    }
}

/// A compile-time condition over constants and index variables (`if i % 2 == 0 && i > 1`).
#[derive(Clone, Debug)]
pub enum Cond {
    Cmp(Box<Expr>, CondOp, Box<Expr>),
    And(Box<Cond>, Box<Cond>),
    Or(Box<Cond>, Box<Cond>),
    Not(Box<Cond>),
}

/// Sign constraint of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintKw {
    Finite,
    Positive,
    NonNeg,
}

/// `/// doc  NAME: "unit" = value (constraint)`, or a family `NAME[i in R]: "unit" = value`
/// (`= [v1, v2, ...]`: one value per element).
#[derive(Clone, Debug)]
pub struct ParamDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub fam: Option<Binder>,
    pub unit: LitStr,
    pub default: f64,
    pub default_span: Span,
    /// `= [v1, v2, ...]` of a family: one default per element.
    pub defaults: Option<Vec<(f64, Span)>>,
    pub constraint: ConstraintKw,
}

/// Kind of a second-order DOF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofKindKw {
    Translation,
    Rotation,
}

/// `/// doc  NAME: translation|rotation [, init = EXPR]` (or a family `NAME[i in R]: ...`).
#[derive(Clone, Debug)]
pub struct DofDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub fam: Option<Binder>,
    pub kind: DofKindKw,
    pub init: Option<Expr>,
}

/// `/// doc  NAME: "unit" [, init = EXPR]` (or a family).
#[derive(Clone, Debug)]
pub struct StateDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub fam: Option<Binder>,
    pub unit: LitStr,
    pub init: Option<Expr>,
}

/// `let NAME: "unit" = EXPR;` (or a family `let NAME[i in R]: "unit" = EXPR;`).
#[derive(Clone, Debug)]
pub struct LetDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub fam: Option<Binder>,
    pub unit: LitStr,
    pub expr: Expr,
}

/// `const NAME = INTEGER EXPRESSION [(OP BOUND, ..)];` — the optional list is the constant's
/// range (`(>= 2)`, `(>= 1, <= 12)`, `(== 5)`), which its value and every override must satisfy.
#[derive(Clone, Debug)]
pub struct ConstDecl {
    pub name: Ident,
    pub expr: Expr,
    pub bounds: Vec<(CondOp, Expr)>,
}

impl ConstDecl {
    /// The range as written, `>= 2, <= 12` (empty without one).
    pub fn range_text(&self) -> String {
        self.bounds
            .iter()
            .map(|(op, e)| format!("{} {}", op.as_str(), e.text()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Comparison of a `check` clause.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
}

impl CmpOp {
    pub fn as_str(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
        }
    }
}

/// `check EXPR < EXPR, "message";`
#[derive(Clone, Debug)]
pub struct CheckDecl {
    pub lhs: Expr,
    pub op: CmpOp,
    pub rhs: Expr,
    pub msg: LitStr,
    pub kw: Ident,
}

/// `contact NAME { ... }` (or a family `contact NAME[j in R] { ... }`).
#[derive(Clone, Debug)]
pub struct ContactDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub fam: Option<Binder>,
    /// The first face, `stator = (..)` or the first tuple of `faces = (..), (..)`: a normal
    /// translation followed by the tilts the shape has (none for a point, one for an annulus or
    /// a line, two for a sector); `None` is `ground`.
    pub stator: Option<Vec<Option<Name>>>,
    /// The second face, `rotor = (..)` or the second tuple of `faces`.
    pub rotor: Option<Vec<Option<Name>>>,
    /// `annulus = R_i..R_o;`.
    pub annulus: Option<(Expr, Expr)>,
    /// `sector = R_i..R_o, theta_1..theta_2;`.
    pub sector: Option<(Expr, Expr, Expr, Expr)>,
    /// `line = s_1..s_2;`.
    pub line: Option<(Expr, Expr)>,
    /// `point;` (its keyword).
    pub point: Option<Ident>,
    /// `stress = ..;` (annulus, sector: a pressure).
    pub stress: Option<Expr>,
    /// `law = ..;` (point: a force; line: a force per length).
    pub law: Option<Expr>,
    pub friction: Option<Expr>,
    pub sliding: Option<(Expr, Option<Expr>)>,
    pub normal: Option<Ident>,
    /// `moment = M;`, or the first of a sector's `moments = (M_1, M_2);`.
    pub moment: Option<Ident>,
    pub torque: Option<Ident>,
    /// `mode = PARAM;`: the parameter that selects the contact law (0 full, 1 compression-only).
    pub mode: Option<Ident>,
    /// `fraction = NAME;`: output name of the fraction of the patch in compression.
    pub fraction: Option<Ident>,
    /// The second of a sector's `moments = (M_1, M_2);`.
    pub moment2: Option<Ident>,
    /// `friction_force = NAME;` (point, line): the friction force sgn·μ·F_n.
    pub friction_force: Option<Ident>,
}

impl ContactDecl {
    /// The output names by output number `k` of `Ref::Out(c, k)`: normal force, (first)
    /// moment, torque, fraction, second moment, friction force.
    pub fn outputs(&self) -> [&Option<Ident>; 6] {
        [
            &self.normal,
            &self.moment,
            &self.torque,
            &self.fraction,
            &self.moment2,
            &self.friction_force,
        ]
    }
}

/// One line of an `eq` block.
#[derive(Clone, Debug)]
pub enum EqLine {
    Mass(Ident, Expr),
    Damper(Ident, Expr, Option<Name>),
    Spring(Ident, Expr, Option<Name>),
    Coulomb(Box<CoulombLine>),
    Force(Ident, Expr),
    Rate(Ident, Expr),
}

/// `coulomb FORCE [, rate = EXPR] [, eps = EXPR] [, equiv = EXPR]`.
#[derive(Clone, Debug)]
pub struct CoulombLine {
    pub kw: Ident,
    pub force: Expr,
    pub rate: Option<Expr>,
    pub eps: Option<Expr>,
    pub equiv: Option<Expr>,
}

/// `eq NAME { lines }` (or `eq NAME[i in R] { lines }` for a family, `eq NAME[3] { ... }` for
/// one element).
#[derive(Clone, Debug)]
pub struct EqDecl {
    pub name: Name,
    pub fam: Option<Binder>,
    pub lines: Vec<EqLine>,
    /// The `if COND` of each line (`None`: unconditional); same length as `lines`.
    pub conds: Vec<Option<Cond>>,
}

/// `stiffness (a, b) = [..; ..];` or `damping (..) = [..];`
#[derive(Clone, Debug)]
pub struct BlockDecl {
    pub kw: Ident,
    pub is_stiffness: bool,
    pub dofs: Vec<Name>,
    pub rows: Vec<Vec<Expr>>,
    pub bracket: Sp,
    pub cond: Option<Cond>,
}

/// `beam (y1, s1) -- (y2, s2) EI = EXPR, L = EXPR [, mass = RHO_A] [, damping = BETA];` — an
/// Euler–Bernoulli beam element from end 1 to end 2 (z runs from end 1 to end 2, slope
/// s = dy/dz); either end may be `ground`. `mass` (mass per length) adds the consistent mass
/// matrix to M, `damping` (a time) adds β·K_e to C.
#[derive(Clone, Debug)]
pub struct BeamDecl {
    pub kw: Ident,
    /// (deflection DOF, slope DOF) of each end; `None` = clamped to ground.
    pub ends: [Option<(Name, Name)>; 2],
    pub ei: Expr,
    pub len: Expr,
    /// Mass per length ρA (lb·s²/in²).
    pub mass: Option<Expr>,
    /// Stiffness-proportional damping coefficient β (s).
    pub damping: Option<Expr>,
    pub cond: Option<Cond>,
}

/// `for VAR in RANGE [if COND] { items }`: the items once per index value.
#[derive(Clone, Debug)]
pub struct ForDecl {
    pub kw: Ident,
    pub binder: Binder,
    pub cond: Option<Cond>,
    pub body: Box<ModelDecl>,
}

/// `/// doc  instance NAME = Component[(CONST = EXPR, ...)];` — one instance of a component
/// model, with its constants optionally overridden.
#[derive(Clone, Debug)]
pub struct InstanceDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub component: Ident,
    pub overrides: Vec<(Ident, Expr)>,
}

/// `include Component[(CONST = EXPR, ...)];` — the component's items flattened into this model
/// under their own names (no prefix), its constants optionally overridden.
#[derive(Clone, Debug)]
pub struct IncludeDecl {
    pub kw: Ident,
    pub component: Ident,
    pub overrides: Vec<(Ident, Expr)>,
}

/// `replace let NAME [: "unit"] = EXPR;` — a new expression for a `let` of an included
/// component or an instance.
#[derive(Clone, Debug)]
pub struct ReplaceDecl {
    pub kw: Ident,
    pub name: Name,
    pub unit: Option<LitStr>,
    pub expr: Expr,
}

/// A named quantity in declaration order: `let` number `i` or contact number `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Qty {
    Let(usize),
    Contact(usize),
}

/// The whole `model` item.
#[derive(Clone, Debug)]
pub struct ModelDecl {
    pub docs: Vec<String>,
    pub vis: syn::Visibility,
    pub ident: Ident,
    pub name: Option<LitStr>,
    pub defaults: Option<LitStr>,
    pub consts: Vec<ConstDecl>,
    pub params: Vec<ParamDecl>,
    pub checks: Vec<CheckDecl>,
    pub dofs: Vec<DofDecl>,
    pub states: Vec<StateDecl>,
    pub lets: Vec<LetDecl>,
    pub contacts: Vec<ContactDecl>,
    /// Declaration order of lets and contacts.
    pub quantity_order: Vec<Qty>,
    pub eqs: Vec<EqDecl>,
    pub blocks: Vec<BlockDecl>,
    pub beams: Vec<BeamDecl>,
    pub fors: Vec<ForDecl>,
    /// `export MACRO;`: the model text is also emitted as the component macro `MACRO!`.
    pub export: Option<Ident>,
    /// `instance NAME = Component;` items (composition).
    pub instances: Vec<InstanceDecl>,
    /// `include Component;` items (composition without a prefix).
    pub includes: Vec<IncludeDecl>,
    /// `ports { NAME: kind, ... }`: DOFs the model reads but does not own; a composite connects
    /// them to its DOFs (`connect`).
    pub ports: Vec<DofDecl>,
    /// `connect PORT = DOF, ...;`: the ports of included components and instances.
    pub connects: Vec<(Name, Name)>,
    /// `replace let NAME = EXPR;` items.
    pub replaces: Vec<ReplaceDecl>,
    /// `extend eq NAME { lines }` items: lines added to an included or instanced equation.
    pub extends: Vec<EqDecl>,
    /// `shared DOF, ...;`: DOFs of the instances merged into one DOF of this model.
    pub shared: Vec<Ident>,
    /// `own PARAM, ...;`: component parameters each instance has its own copy of.
    pub own: Vec<Ident>,
    /// `analysis { ... }`: what the analyses use of this model by default.
    pub analysis: Option<AnalysisDecl>,
    /// Produced by flattening a composite ([`crate::compose`]): qualified names are legal.
    pub composed: bool,
}

impl ModelDecl {
    /// An empty model item named `ident`.
    pub fn empty(docs: Vec<String>, vis: syn::Visibility, ident: Ident) -> ModelDecl {
        ModelDecl {
            docs,
            vis,
            ident,
            name: None,
            defaults: None,
            consts: Vec::new(),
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
            fors: Vec::new(),
            export: None,
            instances: Vec::new(),
            includes: Vec::new(),
            ports: Vec::new(),
            connects: Vec::new(),
            replaces: Vec::new(),
            extends: Vec::new(),
            shared: Vec::new(),
            own: Vec::new(),
            analysis: None,
            composed: false,
        }
    }
}

/// A default grid axis `(NAME, START, STOP, COUNT)` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct AxisDecl {
    pub name: Name,
    pub start: f64,
    pub stop: f64,
    pub count: u64,
    /// The whole `( ... )` group.
    pub span: Sp,
}

/// `pair = (a, b), phase = DOF, load = OUTPUT;` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct PairDecl {
    pub kw: Ident,
    pub instances: [Ident; 2],
    pub phase: Ident,
    pub load: Option<Ident>,
}

/// `hint LHS > RHS, "message";` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct HintDecl {
    pub kw: Ident,
    pub lhs: Expr,
    pub op: CmpOp,
    pub rhs: Expr,
    pub msg: LitStr,
}

/// `analysis { map = ..; sweep = ..; signal = ..; columns = ..; pair = ..; hint ..; }`: what
/// the analyses use of this model by default (nothing outside the model text names a
/// quantity of the model).
#[derive(Clone, Debug)]
pub struct AnalysisDecl {
    pub kw: Ident,
    /// Default stability-map axes (x, y).
    pub map: Option<[AxisDecl; 2]>,
    /// Default one-parameter sweep.
    pub sweep: Option<AxisDecl>,
    /// The signal a time history analyses (spectrum, growth rate, limit cycle).
    pub signal: Option<Name>,
    /// Default time-history output columns (after the states).
    pub columns: Vec<Name>,
    pub pair: Option<PairDecl>,
    pub hints: Vec<HintDecl>,
}

/// The input of `model!`: components available for instancing, then the model to compile.
#[derive(Clone, Debug)]
pub struct Input {
    /// `component <model item>` entries (inline, or supplied by a component macro).
    pub components: Vec<ModelDecl>,
    /// The tokens of each component's item (without `component`), in the order of
    /// `components`: a component macro carries those of the components its model uses.
    pub component_tokens: Vec<TokenStream>,
    pub model: ModelDecl,
    /// The tokens of the model item itself (what `export` re-emits).
    pub model_tokens: TokenStream,
    /// The model is a component only: written `component model Name { .. }` with no model
    /// after it, or a model with `ports` and `export`. It is checked and exported as its
    /// component macro, never emitted as a model of its own.
    pub component_only: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_and_public_names() {
        assert_eq!(public_name("fore__x_s"), "fore.x_s");
        assert_eq!(public_name("x__3"), "x[3]");
        assert_eq!(public_name("face__4__F_n"), "face[4].F_n");
        assert_eq!(public_name("fore__face__10__T"), "fore.face[10].T");
        assert_eq!(split_qualified("fore__x__3"), Some(("fore", "x__3")));
        assert_eq!(split_qualified("x__3"), None);
        assert_eq!(split_qualified("x_s"), None);
        assert_eq!(family_of("K_sp__2"), "K_sp");
        assert_eq!(family_of("fore__K_sp__2"), "fore__K_sp");
        assert_eq!(family_of("face__4__F_n"), "face");
        assert_eq!(family_of("fore__x_s"), "fore__x_s");
        assert_eq!(family_of("x"), "x");
    }
}
