//! Dimensional analysis of the typed model (model-dsl/README.md, "Units and dimensions"): the
//! dimension of every expression is inferred from the declared units ([`super::units`]), and
//! every sum, function argument, `let`, equation term, matrix entry and rate is checked against
//! what it stands for.
//!
//! What names are: a parameter, first-order state or `let` has its declared unit; a translation
//! DOF is a length (in), a rotation DOF an angle (dimensionless), `der(q)` is that per second;
//! contact outputs are a force (normal), moments (yaw moment, torque) and a fraction; inside a
//! stress `x` is a length and `xdot` a velocity. Numbers: an expression made of numbers only
//! (literals, `pi`, constants, index variables) is a bare number. As a factor it is
//! dimensionless; standing alone for a whole value (`init = 0.1`, `force 10.0;`, `mass 1.0;`,
//! a block entry) it is that value in the model's units; in a sum with a dimensioned term only
//! `0` is allowed (`x + 1.0` is an error: give the number a unit as a parameter).
//!
//! What the equations need (paper Eq. 29, `M q̈ + C q̇ + K q + Σ coulomb = Σ force`): on a
//! translation DOF every term is a force (lb), on a rotation DOF a moment (lb·in); so `M_ii` is
//! that per (DOF unit)/s², `K_ij` per unit of DOF `j`, `C_ij` per unit of `der(j)`. A state's
//! rate has the state's unit per second. A contact stress is a pressure (lb/in², so that
//! Eq. 7's ∬ F̂n r dr dθ is a force), its radii lengths, its friction coefficient dimensionless.

use super::units::{self, Dim, Ratio};
use super::{pn, Lower};
use crate::ast::{BinOp, DofKindKw, Sp};
use crate::ir::{self, Func, Matrix, Ref, TExpr, TKind};
use std::cell::RefCell;
use std::collections::HashSet;

/// The inferred dimension of an expression.
#[derive(Clone, Copy, Debug, PartialEq)]
enum D {
    /// Made of numbers only; `zero` if it is the literal 0.
    Num {
        zero: bool,
    },
    Dim(Dim),
    /// Unknown after an error (an unparsable unit, a reported mismatch): checks that need it
    /// are skipped, so that one mistake is reported once.
    Unknown,
}

struct Infer<'a, 'b> {
    l: &'a Lower<'b>,
    m: &'a ir::Model,
    params: Vec<Option<Dim>>,
    states: Vec<Option<Dim>>,
    lets: Vec<Option<Dim>>,
    /// Spans of matrix entries already reported (an element adds its coefficient to several
    /// entries; its first wrong entry is reported).
    reported: RefCell<HashSet<String>>,
}

fn moment() -> Dim {
    Dim::FORCE
        .checked_mul(Dim::LENGTH)
        .expect("small exponents")
}

fn dim_or_unknown(d: Option<Dim>) -> D {
    d.map_or(D::Unknown, D::Dim)
}

impl Lower<'_> {
    /// Check the dimensions of the lowered model, recording every error in the [`Ctxt`].
    ///
    /// [`Ctxt`]: crate::ctxt::Ctxt
    pub(super) fn dimensions(&self, m: &ir::Model) {
        let d = self.decl;
        let parse = |lit: &syn::LitStr| match units::parse(&lit.value()) {
            Ok(d) => Some(d),
            Err(e) => {
                self.cx.error_spanned_by(lit, e);
                None
            }
        };
        let inf = Infer {
            l: self,
            m,
            params: d.params.iter().map(|p| parse(&p.unit)).collect(),
            states: d.states.iter().map(|s| parse(&s.unit)).collect(),
            lets: d.lets.iter().map(|l| parse(&l.unit)).collect(),
            reported: Default::default(),
        };
        inf.run();
    }
}

impl Infer<'_, '_> {
    fn run(&self) {
        let m = self.m;
        for c in &m.checks {
            self.same(&c.lhs, &c.rhs, "the two sides of a `check`");
        }
        for h in &m.analysis.hints {
            self.same(&h.lhs, &h.rhs, "the two sides of a `hint`");
        }
        for (i, x) in m.dofs.iter().enumerate() {
            if let Some(e) = &x.init {
                self.expect(
                    e,
                    self.dof(i),
                    &format!("the `init` of DOF `{}`", pn(&x.name)),
                );
            }
        }
        for (k, s) in m.states.iter().enumerate() {
            if let (Some(e), Some(want)) = (&s.init, self.states[k]) {
                self.expect(e, want, &format!("the `init` of state `{}`", pn(&s.name)));
            }
        }
        for q in &m.order {
            match *q {
                ir::Quantity::Let(i) => {
                    let l = &m.lets[i];
                    if let Some(want) = self.lets[i] {
                        let unit = self.l.decl.lets[i].unit.value();
                        self.expect(&l.expr, want, &format!("`let {}: \"{unit}\"`", pn(&l.name)));
                    } else {
                        self.infer(&l.expr);
                    }
                }
                ir::Quantity::Contact(c) => self.contact(&m.contacts[c]),
            }
        }
        for i in 0..m.dofs.len() {
            self.equation(i);
        }
        for (k, r) in m.rates.iter().enumerate() {
            let Some(want) = self.states[k].and_then(|z| z.checked_div(Dim::TIME)) else {
                self.infer(r);
                continue;
            };
            let unit = self.l.decl.states[k].unit.value();
            self.expect(
                r,
                want,
                &format!(
                    "the `rate` of state `{}` (unit \"{unit}\", so its rate is per second)",
                    pn(&m.states[k].name)
                ),
            );
        }
        self.matrix(&m.stiffness, "stiffness", 0);
        self.matrix(&m.damping, "damping", 1);
        self.matrix(&m.beam_mass, "beam mass", 2);
    }

    /// The unit of DOF `i`'s displacement: a length or an angle (dimensionless).
    fn dof(&self, i: usize) -> Dim {
        match self.m.dofs[i].kind {
            DofKindKw::Translation => Dim::LENGTH,
            DofKindKw::Rotation => Dim::ONE,
        }
    }

    /// What every term of DOF `i`'s equation is: a force or a moment.
    fn load(&self, i: usize) -> (Dim, &'static str) {
        match self.m.dofs[i].kind {
            DofKindKw::Translation => (Dim::FORCE, "a force"),
            DofKindKw::Rotation => (moment(), "a moment"),
        }
    }

    fn dof_desc(&self, i: usize) -> String {
        let kind = match self.m.dofs[i].kind {
            DofKindKw::Translation => "translation",
            DofKindKw::Rotation => "rotation",
        };
        format!("{kind} DOF `{}`", pn(&self.m.dofs[i].name))
    }

    /// The equation of second-order DOF `i`: its mass, Coulomb terms and forces.
    fn equation(&self, i: usize) {
        let m = self.m;
        let (load, what) = self.load(i);
        let per = |d: Dim| load.checked_div(d).expect("small exponents");
        let accel = self
            .dof(i)
            .checked_div(Dim::TIME.pow(Ratio::int(2)).expect("small exponents"))
            .expect("small exponents");
        let dof = self.dof_desc(i);
        self.expect(
            &m.mass[i],
            per(accel),
            &format!("the `mass` of {dof} (its terms are {what})"),
        );
        for c in &m.coulombs[i] {
            self.expect(
                &c.force,
                load,
                &format!("a `coulomb` force on {dof} (it is {what})"),
            );
            let rate = self.infer(&c.rate);
            self.width(
                rate,
                &c.eps,
                "the `eps` of a `coulomb` term (the width of tanh(rate/eps): its rate's dimension)",
            );
            if let Some(want) = match rate {
                D::Dim(r) => load.checked_div(r),
                _ => None,
            } {
                self.expect(
                    &c.equiv,
                    want,
                    &format!(
                        "the `equiv` damper of a `coulomb` term on {dof} ({what} per unit of its rate)"
                    ),
                );
            } else {
                self.infer(&c.equiv);
            }
        }
        for f in &m.forces[i] {
            self.expect(
                f,
                load,
                &format!("a `force` on {dof} (every term of its equation is {what})"),
            );
        }
    }

    /// Every entry of K (`which` 0), C (1) or the beams' mass matrix (2): `X_ij` times the
    /// (displacement, velocity, acceleration) of DOF `j` is a load on DOF `i`.
    fn matrix(&self, x: &Matrix, name: &str, which: i32) {
        for ((i, j), terms) in &x.entries {
            let (load, what) = self.load(*i);
            let motion = self
                .dof(*j)
                .checked_div(Dim::TIME.pow(Ratio::int(which as i64)).expect("small"))
                .expect("small exponents");
            let want = load.checked_div(motion).expect("small exponents");
            for (_, e) in terms {
                let key = format!("{:?}", e.sp);
                if self.reported.borrow().contains(&key) {
                    continue;
                }
                let got = self.infer(e);
                if let D::Dim(g) = got {
                    if g != want {
                        self.reported.borrow_mut().insert(key);
                        let of = ["displacement", "velocity", "acceleration"][which as usize];
                        self.l.cx.push(e.sp.error(format!(
                            "this {name} coefficient has dimension {g}, but its entry in row `{}`, column `{}` needs {want}: {what} on the {} per unit {of} of the {}",
                            pn(&self.m.dofs[*i].name),
                            pn(&self.m.dofs[*j].name),
                            self.dof_desc(*i),
                            self.dof_desc(*j),
                        )));
                    }
                }
            }
        }
    }

    fn contact(&self, c: &ir::Contact) {
        let name = pn(&c.name);
        let per_length = |d: Dim, k: i64| {
            d.checked_div(Dim::LENGTH.pow(Ratio::int(k)).expect("small"))
                .expect("small exponents")
        };
        let (law, what) = match &c.shape {
            ir::Shape::Annulus { r_in, r_out } => {
                for r in [r_in, r_out] {
                    self.expect(
                        r,
                        Dim::LENGTH,
                        &format!("a radius of the annulus of contact `{name}`"),
                    );
                }
                (
                    per_length(Dim::FORCE, 2),
                    format!("the stress of contact `{name}` (a pressure, so that F_n = ∬ F̂n r dr dθ is a force, Eq. 7)"),
                )
            }
            ir::Shape::Sector {
                r_in,
                r_out,
                th1,
                th2,
            } => {
                for r in [r_in, r_out] {
                    self.expect(
                        r,
                        Dim::LENGTH,
                        &format!("a radius of the sector of contact `{name}`"),
                    );
                }
                for t in [th1, th2] {
                    self.expect(
                        t,
                        Dim::ONE,
                        &format!("an angle of the sector of contact `{name}` (rad)"),
                    );
                }
                (
                    per_length(Dim::FORCE, 2),
                    format!("the stress of contact `{name}` (a pressure, so that F_n = ∬ F̂n r dr dθ is a force)"),
                )
            }
            ir::Shape::Line { s1, s2 } => {
                for s in [s1, s2] {
                    self.expect(
                        s,
                        Dim::LENGTH,
                        &format!("an end of the line of contact `{name}`"),
                    );
                }
                (
                    per_length(Dim::FORCE, 1),
                    format!("the force law of line contact `{name}` (a force per length, so that F_n = ∫ f ds is a force)"),
                )
            }
            ir::Shape::Point => (
                Dim::FORCE,
                format!("the force law of point contact `{name}` (a force)"),
            ),
        };
        self.expect(&c.stress, law, &what);
        self.expect(
            &c.friction,
            Dim::ONE,
            &format!("the friction coefficient of contact `{name}`"),
        );
        if let Some((s, eps)) = &c.sliding {
            let sd = self.infer(s);
            self.width(sd, eps, "the `eps` of a sliding speed (the width of tanh(speed/eps): the speed's dimension)");
        }
    }

    /// The width `eps` of a regularization `tanh(v/eps)` has the dimension of `v` (`dv`).
    fn width(&self, dv: D, eps: &TExpr, what: &str) {
        match dv {
            D::Dim(v) => self.expect(eps, v, what),
            _ => {
                self.infer(eps);
            }
        }
    }

    /// `e` must have dimension `want` (a bare number is taken as that value in lb-in-s).
    fn expect(&self, e: &TExpr, want: Dim, what: &str) {
        if let D::Dim(got) = self.infer(e) {
            if got != want {
                self.l
                    .cx
                    .push(e.sp.error(format!("{what} needs {want}, but this has dimension {got}")));
            }
        }
    }

    /// `a` and `b` must have the same dimension.
    fn same(&self, a: &TExpr, b: &TExpr, what: &str) {
        let (da, db) = (self.infer(a), self.infer(b));
        if let (D::Dim(x), D::Dim(y)) = (da, db) {
            if x != y {
                self.l.cx.push(b.sp.error(format!(
                    "{what} have unlike dimensions: the left is {x}, the right {y}"
                )));
            }
        }
    }

    /// The dimension of two terms of a sum or two alternatives (dimension, span): equal, or one
    /// of them the number 0. A mismatch is reported at the second (`other` names the first in
    /// the message), a number other than 0 at the number.
    fn join(&self, (da, a): (D, Sp), (db, b): (D, Sp), what: &str, other: &str) -> D {
        match (da, db) {
            (D::Unknown, _) | (_, D::Unknown) => D::Unknown,
            (D::Num { zero: za }, D::Num { zero: zb }) => D::Num { zero: za && zb },
            (D::Dim(x), D::Dim(y)) if x == y => D::Dim(x),
            (D::Dim(x), D::Dim(y)) => {
                self.l.cx.push(b.error(format!(
                    "{what}: this has dimension {y}, but {other} has dimension {x}"
                )));
                D::Unknown
            }
            (D::Dim(x), D::Num { zero }) | (D::Num { zero }, D::Dim(x)) if zero || x.is_one() => {
                D::Dim(x)
            }
            (D::Dim(x), D::Num { .. }) | (D::Num { .. }, D::Dim(x)) => {
                let at = if matches!(da, D::Num { .. }) { a } else { b };
                self.l.cx.push(at.error(format!(
                    "{what}: a number other than 0 beside a quantity of dimension {x}; a number is dimensionless here, so give it a unit as a parameter (`NAME: \"{x}\" = ...`)"
                )));
                D::Unknown
            }
        }
    }

    fn infer(&self, e: &TExpr) -> D {
        match &e.kind {
            TKind::Num(v) => D::Num { zero: *v == 0.0 },
            TKind::Ref(r) => match *r {
                Ref::Param(i) => dim_or_unknown(self.params[i]),
                Ref::Q(i) => D::Dim(self.dof(i)),
                Ref::V(i) => dim_or_unknown(self.dof(i).checked_div(Dim::TIME)),
                Ref::Z(i) => dim_or_unknown(self.states[i]),
                Ref::Let(i) => dim_or_unknown(self.lets[i]),
                Ref::Out(_, k) => D::Dim(match k {
                    ir::OUT_NORMAL | ir::OUT_FRICTION => Dim::FORCE,
                    ir::OUT_MOMENT | ir::OUT_TORQUE | ir::OUT_MOMENT2 => moment(),
                    _ => Dim::ONE,
                }),
                Ref::X => D::Dim(Dim::LENGTH),
                Ref::Xdot => dim_or_unknown(Dim::LENGTH.checked_div(Dim::TIME)),
            },
            TKind::Neg(a) => self.infer(a),
            TKind::Call(f, a) => {
                let da = self.infer(a);
                match (f, da) {
                    (_, D::Unknown) => D::Unknown,
                    (Func::Abs, d) => d,
                    (Func::Sqrt, D::Num { zero }) => D::Num { zero },
                    (Func::Sqrt, D::Dim(x)) => {
                        dim_or_unknown(x.pow(Ratio::new(1, 2).expect("1/2")))
                    }
                    (_, D::Num { .. }) => D::Num { zero: false },
                    (_, D::Dim(x)) if x.is_one() => D::Dim(Dim::ONE),
                    (_, D::Dim(x)) => {
                        self.l.cx.push(a.sp.error(format!(
                            "`{}` needs a dimensionless argument, but this has dimension {x}",
                            f.method()
                        )));
                        D::Unknown
                    }
                }
            }
            TKind::Bin(op, a, b) => {
                let (da, db) = (self.infer(a), self.infer(b));
                match op {
                    BinOp::Add | BinOp::Sub | BinOp::Rem => self.join(
                        (da, a.sp),
                        (db, b.sp),
                        "the terms of a sum have unlike dimensions",
                        "what it is added to",
                    ),
                    BinOp::Mul | BinOp::Div => match (da, db) {
                        (D::Unknown, _) | (_, D::Unknown) => D::Unknown,
                        (D::Num { zero: za }, D::Num { zero: zb }) => D::Num {
                            zero: za || (zb && *op == BinOp::Mul),
                        },
                        (D::Dim(x), D::Num { .. }) => D::Dim(x),
                        (D::Num { .. }, D::Dim(y)) if *op == BinOp::Mul => D::Dim(y),
                        (D::Num { .. }, D::Dim(y)) => dim_or_unknown(Dim::ONE.checked_div(y)),
                        (D::Dim(x), D::Dim(y)) if *op == BinOp::Mul => {
                            dim_or_unknown(x.checked_mul(y))
                        }
                        (D::Dim(x), D::Dim(y)) => dim_or_unknown(x.checked_div(y)),
                    },
                }
            }
            TKind::Pow(a, n) => match self.infer(a) {
                D::Dim(x) => dim_or_unknown(x.pow(Ratio::int(*n as i64))),
                d => d,
            },
            TKind::Regime(a, b) => {
                let (da, db) = (self.infer(a), self.infer(b));
                self.join(
                    (da, a.sp),
                    (db, b.sp),
                    "the two branches of `regime(nonlinear = .., linearized = ..)` have unlike dimensions",
                    "the `nonlinear` branch",
                )
            }
            TKind::SgnPow(u, p) => self.sgnpow(u, p),
        }
    }

    /// `sgnpow(u, p)`: `dim(u)^p` for a literal `p`; a parameter exponent needs a
    /// dimensionless `u` (the result's dimension would depend on the parameter's value).
    fn sgnpow(&self, u: &TExpr, p: &TExpr) -> D {
        let du = self.infer(u);
        let dp = self.infer(p);
        if let D::Dim(x) = dp {
            if !x.is_one() {
                self.l.cx.push(p.sp.error(format!(
                    "the exponent of `sgnpow` must be dimensionless, but this has dimension {x}"
                )));
                return D::Unknown;
            }
        }
        let D::Dim(x) = du else {
            return match du {
                D::Num { .. } => D::Num { zero: false },
                d => d,
            };
        };
        if x.is_one() {
            return D::Dim(x);
        }
        let exponent = match p.kind {
            TKind::Num(v) => Ratio::from_f64(v),
            _ => None,
        };
        let Some(r) = exponent else {
            let why = match p.kind {
                TKind::Num(v) => format!("{v} is no fraction with a denominator up to 1000"),
                _ => "it is not a number".into(),
            };
            self.l.cx.push(p.sp.error(format!(
                "`sgnpow` of an argument of dimension {x} needs an exponent written as a number (a fraction such as 1.75), so that the result has a dimension; {why}"
            )));
            return D::Unknown;
        };
        dim_or_unknown(x.pow(r))
    }
}

/// Whether two unit strings name the same dimension (`"psi"` and `"lb/in^2"`), for merged
/// parameters and `replace let`; two strings of which one does not parse are compared as text
/// (the parse error is reported where the unit is declared).
pub(crate) fn same_unit(a: &str, b: &str) -> bool {
    match (units::parse(a), units::parse(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a.trim() == b.trim(),
    }
}

/// The dimension of a unit string, for messages (`"psi"` → `lb/in^2`); the string itself if it
/// does not parse.
pub(crate) fn describe_unit(u: &str) -> String {
    match units::parse(u) {
        Ok(d) => d.to_string(),
        Err(_) => u.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use crate::{ast, check, ctxt::Ctxt};
    use proc_macro2::TokenStream;
    use quote::quote;

    /// The errors of lowering a model with parameters `P` (psi), `A` (in²), `R` (in), `k`
    /// (lb/in), `kr` (lb·in/rad), `m` (lb·s²/in), `J` (lb·in·s²), DOFs `x` (translation) and
    /// `phi` (rotation) and the items `extra`.
    fn errors(extra: TokenStream) -> Vec<String> {
        let ts = quote! {
            /// Test model.
            pub model T {
                name = "t";
                params {
                    P: "psi" = 1.0, A: "in^2" = 1.0, R: "in" = 1.0, k: "lb/in" = 1.0,
                    kr: "lb*in/rad" = 1.0, m: "lb*s^2/in" = 1.0, J: "lb*in*s^2" = 1.0,
                }
                dofs { x: translation, phi: rotation }
                #extra
            }
        };
        let decl: ast::ModelDecl = syn::parse2(ts).expect("parses");
        let cx = Ctxt::new();
        let _ = check::lower(&decl, &cx);
        match cx.check() {
            Ok(()) => Vec::new(),
            Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
        }
    }

    #[test]
    fn consistent_models_pass() {
        let errs = errors(quote! {
            states { w: "rad/s", init = 0.0 }
            let F: "lb" = P * A;                      // psi · in² = lb
            let M: "lb*in" = F * R * phi;             // a moment: rad is dimensionless
            let s: "in" = R * phi + x - 0;            // an arc plus a displacement, and 0
            let V: "in/s" = der(x) + R * der(phi);
            let L: "in" = sqrt(A / m * m);
            let q: "lb" = P * A * sgnpow(der(x) / V, 1.75) + P * A * sgnpow(der(x), 1.75) / sgnpow(V, 1.75);
            let n: "-" = 0.5 + 0.5 * tanh(x / R) + sin(phi) + exp(2.0 * 3.14);
            eq x { mass m; spring k; damper 3.0; force F * n - q; force 10.0; }
            eq phi { mass J; spring kr; force M; force -F * R; }
            eq w { rate (M - kr * phi) / J * 0.1 * m / m; }
            check R * L < A, "";
        });
        assert!(errs.is_empty(), "{errs:?}");
    }

    #[test]
    fn each_rule_reports_both_dimensions() {
        let cases = [
            (
                quote!(let F: "lb" = P * A + x; eq x { mass m; } eq phi { mass J; }),
                "the terms of a sum have unlike dimensions: this has dimension in, but what it is added to has dimension lb",
            ),
            (
                quote!(let g: "in" = x + 1.0; eq x { mass m; } eq phi { mass J; }),
                "a number other than 0 beside a quantity of dimension in",
            ),
            (
                quote!(let F: "lb" = P; eq x { mass m; } eq phi { mass J; }),
                "`let F: \"lb\"` needs lb, but this has dimension lb/in^2",
            ),
            (
                quote!(eq x { mass m; force P * A * R; } eq phi { mass J; }),
                "a `force` on translation DOF `x` (every term of its equation is a force) needs lb, but this has dimension lb*in",
            ),
            (
                quote!(eq x { mass m; } eq phi { mass J; force P * A; }),
                "a `force` on rotation DOF `phi` (every term of its equation is a moment) needs lb*in, but this has dimension lb",
            ),
            (
                quote!(eq x { mass J; } eq phi { mass J; }),
                "the `mass` of translation DOF `x` (its terms are a force) needs lb*s^2/in, but this has dimension lb*in*s^2",
            ),
            (
                quote!(eq x { mass m; spring kr; } eq phi { mass J; }),
                "this stiffness coefficient has dimension lb*in, but its entry in row `x`, column `x` needs lb/in",
            ),
            (
                quote!(eq x { mass m; spring k to phi; } eq phi { mass J; }),
                "this stiffness coefficient has dimension lb/in, but its entry in row `x`, column `phi` needs lb",
            ),
            (
                quote!(eq x { mass m; force P * A * tanh(der(x)); } eq phi { mass J; }),
                "`tanh` needs a dimensionless argument, but this has dimension in/s",
            ),
            (
                quote!(states { p: "psi" } eq x { mass m; } eq phi { mass J; } eq p { rate p; }),
                "the `rate` of state `p` (unit \"psi\", so its rate is per second) needs lb/(in^2*s), but this has dimension lb/in^2",
            ),
            (
                quote!(eq x { mass m; } eq phi { mass J; } check R < A, "";),
                "the two sides of a `check` have unlike dimensions: the left is in, the right in^2",
            ),
            (
                quote!(let F: "lb" = P * A * sgnpow(x, m / m); eq x { mass m; } eq phi { mass J; }),
                "`sgnpow` of an argument of dimension in needs an exponent written as a number",
            ),
            (
                quote!(let F: "lb" = regime(nonlinear = P * A, linearized = k); eq x { mass m; } eq phi { mass J; }),
                "the two branches of `regime(nonlinear = .., linearized = ..)` have unlike dimensions: this has dimension lb/in, but the `nonlinear` branch has dimension lb",
            ),
            (
                quote!(eq x { mass m; coulomb P * A, eps = R, equiv = k; } eq phi { mass J; }),
                "the `eps` of a `coulomb` term (the width of tanh(rate/eps): its rate's dimension) needs in/s, but this has dimension in",
            ),
        ];
        for (text, want) in cases {
            let errs = errors(text.clone());
            assert!(
                errs.iter().any(|e| e.contains(want)),
                "{text}\nwant: {want}\ngot: {errs:?}"
            );
        }
    }

    #[test]
    fn a_unit_is_compared_by_its_dimension() {
        assert!(super::same_unit("psi", "lb/in^2"));
        assert!(super::same_unit("lb*in/rad", "lb*in"));
        assert!(!super::same_unit("lb", "psi"));
        assert_eq!(super::describe_unit("psi"), "lb/in^2");
    }
}
