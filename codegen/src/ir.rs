//! Typed intermediate representation of a model.
//!
//! Every expression node carries a [`Ty`]: parameter-only expressions are plain `f64` in the
//! generated code, state-dependent ones are of the generic dual-number type `D`.

use crate::ast::{BinOp, CmpOp, ConstraintKw, DofKindKw, Sp};
use proc_macro2::Ident;
use std::collections::BTreeMap;

/// Type of an expression in the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    /// Depends on parameters only: `f64`.
    Const,
    /// Depends on the state: the generic scalar `D`.
    Dyn,
}

impl Ty {
    /// The join of two types (`Dyn` wins).
    pub fn join(self, o: Ty) -> Ty {
        if self == Ty::Dyn || o == Ty::Dyn {
            Ty::Dyn
        } else {
            Ty::Const
        }
    }
}

/// Built-in functions of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Sqrt,
    Abs,
}

/// `(name in the DSL, function)` for every built-in.
pub const FUNCS: &[(&str, Func)] = &[
    ("sin", Func::Sin),
    ("cos", Func::Cos),
    ("tan", Func::Tan),
    ("asin", Func::Asin),
    ("acos", Func::Acos),
    ("atan", Func::Atan),
    ("sinh", Func::Sinh),
    ("cosh", Func::Cosh),
    ("tanh", Func::Tanh),
    ("exp", Func::Exp),
    ("ln", Func::Ln),
    ("sqrt", Func::Sqrt),
    ("abs", Func::Abs),
];

impl Func {
    /// The method name shared by `f64` and `DualNum`.
    pub fn method(self) -> &'static str {
        FUNCS
            .iter()
            .find(|(_, f)| *f == self)
            .map(|(n, _)| *n)
            .expect("every Func is listed in FUNCS")
    }
}

/// What a name refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ref {
    /// Parameter `i`.
    Param(usize),
    /// Displacement of second-order DOF `i` (state index `i`).
    Q(usize),
    /// Velocity of second-order DOF `i` (state index `n2 + i`).
    V(usize),
    /// First-order state `i` (state index `2 n2 + i`).
    Z(usize),
    /// `let` number `i`.
    Let(usize),
    /// Output `k` (0 normal, 1 moment, 2 torque) of contact `c`.
    Out(usize, usize),
    /// Local relative normal displacement inside a contact stress.
    X,
    /// Local relative normal velocity inside a contact stress.
    Xdot,
}

/// A typed expression.
#[derive(Clone, Debug)]
pub struct TExpr {
    pub kind: TKind,
    pub ty: Ty,
    pub sp: Sp,
}

/// Typed expression nodes.
#[derive(Clone, Debug)]
pub enum TKind {
    Num(f64),
    Ref(Ref),
    Call(Func, Box<TExpr>),
    Neg(Box<TExpr>),
    Bin(BinOp, Box<TExpr>, Box<TExpr>),
    Pow(Box<TExpr>, i32),
    /// `regime(nonlinear = a, linearized = b)` (always of type `Dyn`: the regime is an input
    /// of the force code, like the state).
    Regime(Box<TExpr>, Box<TExpr>),
    /// `sgnpow(u, p)` = sgn(u)·|u|^p, `p` parameter-only.
    SgnPow(Box<TExpr>, Box<TExpr>),
}

impl TExpr {
    /// The first state-dependent reference in the expression (`None` inside it: a
    /// `regime(...)`), for error messages.
    pub fn first_dyn_ref(&self) -> Option<(Option<Ref>, Sp)> {
        if self.ty == Ty::Const {
            return None;
        }
        match &self.kind {
            TKind::Num(_) => None,
            TKind::Ref(r) => Some((Some(*r), self.sp)),
            TKind::Call(_, a) | TKind::Neg(a) | TKind::Pow(a, _) => a.first_dyn_ref(),
            TKind::Bin(_, a, b) => a.first_dyn_ref().or_else(|| b.first_dyn_ref()),
            TKind::SgnPow(a, _) => a.first_dyn_ref(),
            TKind::Regime(a, b) => a
                .first_dyn_ref()
                .or_else(|| b.first_dyn_ref())
                .or(Some((None, self.sp))),
        }
    }

    /// Whether the expression refers to `r` anywhere.
    pub fn refers_to(&self, r: Ref) -> bool {
        match &self.kind {
            TKind::Num(_) => false,
            TKind::Ref(x) => *x == r,
            TKind::Call(_, a) | TKind::Neg(a) | TKind::Pow(a, _) => a.refers_to(r),
            TKind::Bin(_, a, b) | TKind::Regime(a, b) | TKind::SgnPow(a, b) => {
                a.refers_to(r) || b.refers_to(r)
            }
        }
    }

    /// Every parameter the expression refers to (directly).
    pub fn params(&self, out: &mut Vec<usize>) {
        match &self.kind {
            TKind::Num(_) => {}
            TKind::Ref(Ref::Param(i)) => {
                if !out.contains(i) {
                    out.push(*i)
                }
            }
            TKind::Ref(_) => {}
            TKind::Call(_, a) | TKind::Neg(a) | TKind::Pow(a, _) => a.params(out),
            TKind::Bin(_, a, b) | TKind::Regime(a, b) | TKind::SgnPow(a, b) => {
                a.params(out);
                b.params(out);
            }
        }
    }

    /// Structural key of the expression (spans ignored): equal keys mean equal expressions, so
    /// that repeated parameter-only sub-expressions share one atom or prepared constant.
    pub fn key(&self) -> String {
        match &self.kind {
            TKind::Num(v) => format!("{v:e}"),
            TKind::Ref(r) => format!("{r:?}"),
            TKind::Call(f, a) => format!("{f:?}({})", a.key()),
            TKind::Neg(a) => format!("-({})", a.key()),
            TKind::Bin(op, a, b) => format!("({} {op:?} {})", a.key(), b.key()),
            TKind::Pow(a, n) => format!("({})^{n}", a.key()),
            TKind::Regime(a, b) => format!("regime({}; {})", a.key(), b.key()),
            TKind::SgnPow(a, b) => format!("sgnpow({}; {})", a.key(), b.key()),
        }
    }

    /// A numeric literal node.
    pub fn num(v: f64, sp: Sp) -> TExpr {
        TExpr {
            kind: TKind::Num(v),
            ty: Ty::Const,
            sp,
        }
    }

    /// A reference node of the given type.
    pub fn reference(r: Ref, ty: Ty, sp: Sp) -> TExpr {
        TExpr {
            kind: TKind::Ref(r),
            ty,
            sp,
        }
    }
}

/// Sparse symbolic matrix (K or C of paper Eq. 29): `(row, col) -> Σ ±expr`, each structurally
/// non-zero entry a signed sum of parameter-only expressions, so the emitted code touches only
/// those entries. Filled by [`crate::assemble`].
#[derive(Clone, Debug, Default)]
pub struct Matrix {
    pub entries: BTreeMap<(usize, usize), Vec<(bool, TExpr)>>,
}

impl Matrix {
    /// Add `+e` (or `−e` if `negate`) to entry `(i, j)`.
    pub fn add(&mut self, i: usize, j: usize, negate: bool, e: TExpr) {
        self.entries.entry((i, j)).or_default().push((negate, e));
    }

    /// Non-zero entries of row `i`, in column order.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (usize, &Vec<(bool, TExpr)>)> {
        self.entries
            .range((i, 0)..(i + 1, 0))
            .map(|((_, j), v)| (*j, v))
    }
}

/// A parameter.
#[derive(Clone, Debug)]
pub struct Param {
    pub name: Ident,
    pub unit: String,
    pub docs: Vec<String>,
    pub default: f64,
    pub constraint: ConstraintKw,
}

/// A second-order DOF.
#[derive(Clone, Debug)]
pub struct Dof {
    pub name: Ident,
    pub kind: DofKindKw,
    pub docs: Vec<String>,
    pub init: Option<TExpr>,
}

impl Dof {
    /// Unit of the DOF value.
    pub fn unit(&self) -> &'static str {
        match self.kind {
            DofKindKw::Translation => "in",
            DofKindKw::Rotation => "rad",
        }
    }
}

/// A first-order state.
#[derive(Clone, Debug)]
pub struct State {
    pub name: Ident,
    pub unit: String,
    pub docs: Vec<String>,
    pub init: Option<TExpr>,
}

/// A named intermediate quantity.
#[derive(Clone, Debug)]
pub struct Let {
    pub name: Ident,
    pub unit: String,
    pub docs: Vec<String>,
    pub expr: TExpr,
}

/// A `check` clause of `validate()`.
#[derive(Clone, Debug)]
pub struct Check {
    pub lhs: TExpr,
    pub op: CmpOp,
    pub rhs: TExpr,
    pub msg: String,
    /// Source text of the condition, e.g. `R_i < R_o`.
    pub text: String,
    pub params: Vec<usize>,
}

/// One face of a contact: its normal translation and its tilts (indices into `Model::dofs`;
/// `None` is the fixed frame).
#[derive(Clone, Debug)]
pub struct Face {
    pub normal: Option<usize>,
    /// None for a point, one for an annulus or a line, two for a sector.
    pub tilts: Vec<Option<usize>>,
}

/// Where a contact's stress acts (model-dsl/README.md, "Contact patches", "Pads, lines and
/// points").
#[derive(Clone, Debug)]
pub enum Shape {
    /// The full annulus R_i ≤ r ≤ R_o (paper Eqs. 3–14).
    Annulus { r_in: TExpr, r_out: TExpr },
    /// The annular sector R_i ≤ r ≤ R_o, θ₁ ≤ θ ≤ θ₂ of a pad.
    Sector {
        r_in: TExpr,
        r_out: TExpr,
        th1: TExpr,
        th2: TExpr,
    },
    /// The segment s₁ ≤ s ≤ s₂ of a line contact.
    Line { s1: TExpr, s2: TExpr },
    /// A point.
    Point,
}

/// Output number `k` of `Ref::Out(c, k)`.
pub const OUT_NORMAL: usize = 0;
pub const OUT_MOMENT: usize = 1;
pub const OUT_TORQUE: usize = 2;
pub const OUT_FRACTION: usize = 3;
pub const OUT_MOMENT2: usize = 4;
pub const OUT_FRICTION: usize = 5;

/// A contact: the rotor–stator patch of the paper (Eqs. 3–14), a pad sector, a line or a point.
#[derive(Clone, Debug)]
pub struct Contact {
    pub name: Ident,
    pub docs: Vec<String>,
    pub shape: Shape,
    /// The stator's (first) and the rotor's (second) face: a = normal₁ − normal₂, the tilt
    /// differences b (and c).
    pub faces: [Face; 2],
    /// The stress (annulus, sector) or force law (line, point) polynomial in x, xdot
    /// (param-only coefficients).
    pub stress: TExpr,
    pub friction: TExpr,
    /// Sliding speed and regularization width; `None` = sliding direction always +1.
    pub sliding: Option<(TExpr, TExpr)>,
    /// Output names by output number ([`OUT_NORMAL`] ..= [`OUT_FRICTION`]).
    pub outs: [Option<Ident>; 6],
    /// The parameter selecting the contact law at run time (0 full contact, the paper's;
    /// 1 compression-only, docs/contact.md); `None` = always full contact.
    pub mode: Option<usize>,
}

impl Contact {
    /// The name of output `k`; the checker guarantees those the shape has.
    pub fn out(&self, k: usize) -> &Ident {
        self.outs[k].as_ref().expect("output checked in lowering")
    }

    /// The fraction output's name, if declared.
    pub fn fraction(&self) -> Option<&Ident> {
        self.outs[OUT_FRACTION].as_ref()
    }
}

/// A quantity evaluated in dependency order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Let(usize),
    Contact(usize),
}

/// A Coulomb friction term on the left-hand side of a second-order equation.
#[derive(Clone, Debug)]
pub struct Coulomb {
    pub force: TExpr,
    pub rate: TExpr,
    pub eps: TExpr,
    pub equiv: TExpr,
}

/// One model output.
#[derive(Clone, Debug)]
pub struct Output {
    pub name: String,
    pub unit: String,
    pub doc: String,
    pub src: Ref,
}

/// The typed model.
#[derive(Clone, Debug)]
pub struct Model {
    pub vis: syn::Visibility,
    pub ident: Ident,
    pub docs: Vec<String>,
    pub name: String,
    pub defaults: Option<String>,
    /// A composite's defaults resolved at build time (`base` chain and instance tables
    /// followed): the self-contained TOML text `default_toml()` returns, and the absolute paths
    /// of the files it came from.
    pub resolved_defaults: Option<(String, Vec<String>)>,
    pub params: Vec<Param>,
    pub checks: Vec<Check>,
    pub dofs: Vec<Dof>,
    pub states: Vec<State>,
    pub lets: Vec<Let>,
    pub contacts: Vec<Contact>,
    /// Evaluation order of lets and contacts (dependencies first).
    pub order: Vec<Quantity>,
    /// Mass / inertia of each second-order DOF.
    pub mass: Vec<TExpr>,
    /// Consistent mass matrices of `beam ... mass = ρA` elements: M = diag(mass) + beam_mass.
    /// Empty: M is diagonal (`Model::MASS_DIAGONAL`).
    pub beam_mass: Matrix,
    pub stiffness: Matrix,
    pub damping: Matrix,
    pub coulombs: Vec<Vec<Coulomb>>,
    /// Right-hand-side `force` lines of each second-order DOF.
    pub forces: Vec<Vec<TExpr>>,
    /// Rate expression of each first-order state.
    pub rates: Vec<TExpr>,
    pub outputs: Vec<Output>,
    /// The `analysis { ... }` block (defaults for the analyses).
    pub analysis: Analysis,
    /// Instance names of a composite, in declaration order (empty for a plain model).
    pub instances: Vec<String>,
}

/// A default grid axis (public parameter name).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub start: f64,
    pub stop: f64,
    pub count: u64,
}

/// Two-instance mode families: the instances, the DOF (of each) whose relative phase classifies
/// a mode, and the output (of each) whose sum is the load on what they share.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub instances: [String; 2],
    pub phase: String,
    pub load: Option<String>,
}

/// A diagnostic the analyses print when no operating point exists and the condition holds.
#[derive(Clone, Debug)]
pub struct Hint {
    pub lhs: TExpr,
    pub op: CmpOp,
    pub rhs: TExpr,
    pub msg: String,
    /// Source text of each side, e.g. `T` and `F_drag * R_r`.
    pub lhs_text: String,
    pub rhs_text: String,
}

/// What the analyses use of a model by default (all names public: `fore.F_rod`).
#[derive(Clone, Debug, Default)]
pub struct Analysis {
    pub map: Option<[Axis; 2]>,
    pub sweep: Option<Axis>,
    pub signal: Option<String>,
    pub columns: Vec<String>,
    pub pair: Option<Pair>,
    pub hints: Vec<Hint>,
}

impl Model {
    /// Number of second-order DOFs.
    pub fn n2(&self) -> usize {
        self.dofs.len()
    }
    /// Number of first-order states.
    pub fn n1(&self) -> usize {
        self.states.len()
    }
}
