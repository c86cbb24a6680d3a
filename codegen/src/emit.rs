//! Emission of the generated items with `quote`.
//!
//! Each typed expression node becomes `f64` code when it depends on parameters only and code of
//! the generic dual type `D` when it depends on the state; `f64` operands of a `D` operation are
//! lifted with `D::from` where `D op f64` is not available (num-dual 0.15 has `D * f64` but not
//! `f64 * D`).

use crate::ast::{public_name, BinOp, CmpOp, ConstraintKw, DofKindKw, Sp};
use crate::ir::{Func, Model, Quantity, Ref, TExpr, TKind, Ty};
use crate::symbolic::annulus::{self, Integrals};
use crate::symbolic::poly::{Atom, Coef, Poly, Rational};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::cell::RefCell;

/// Table of the parameter-only sub-expressions ("atoms") of a stress polynomial's coefficients.
#[derive(Default, Debug)]
pub struct AtomTable {
    pub exprs: Vec<TExpr>,
    keys: Vec<String>,
}

impl AtomTable {
    /// The atom for a parameter-only expression (structurally equal expressions share one).
    pub fn intern(&mut self, e: &TExpr) -> Atom {
        let k = key(e);
        if let Some(i) = self.keys.iter().position(|x| *x == k) {
            return Atom::Expr(i);
        }
        self.keys.push(k);
        self.exprs.push(e.clone());
        Atom::Expr(self.exprs.len() - 1)
    }
}

/// Structural key of an expression (ignores spans).
fn key(e: &TExpr) -> String {
    match &e.kind {
        TKind::Num(v) => format!("{v:e}"),
        TKind::Ref(r) => format!("{r:?}"),
        TKind::Call(f, a) => format!("{f:?}({})", key(a)),
        TKind::Neg(a) => format!("-({})", key(a)),
        TKind::Bin(op, a, b) => format!("({} {op:?} {})", key(a), key(b)),
        TKind::Pow(a, n) => format!("({})^{n}", key(a)),
    }
}

/// Expand a stress expression into a polynomial in (x, ẋ) with parameter-only coefficients.
/// Errors name the offending sub-expression.
pub fn stress_poly(e: &TExpr, atoms: &mut AtomTable) -> Result<Poly<2>, (Sp, String)> {
    if e.ty == Ty::Const {
        if let TKind::Num(v) = e.kind {
            if v.fract() == 0.0 && v.abs() < 1e15 {
                return Ok(Poly::constant(Coef::rational(Rational::int(v as i128))));
            }
        }
        return Ok(Poly::constant(Coef::atom(atoms.intern(e))));
    }
    Ok(match &e.kind {
        TKind::Num(_) => unreachable!("numbers are parameter-only"),
        TKind::Ref(Ref::X) => Poly::var(0),
        TKind::Ref(Ref::Xdot) => Poly::var(1),
        TKind::Ref(_) => {
            return Err((
                e.sp,
                "the stress coefficients must depend on parameters only; in a stress polynomial use the local relative displacement `x` and velocity `xdot` instead of DOFs, states or state-dependent quantities".into(),
            ))
        }
        TKind::Neg(a) => stress_poly(a, atoms)?.neg(),
        TKind::Bin(op, a, b) => {
            let pa = stress_poly(a, atoms)?;
            match op {
                BinOp::Add => pa.add(&stress_poly(b, atoms)?),
                BinOp::Sub => pa.add(&stress_poly(b, atoms)?.neg()),
                BinOp::Mul => pa.mul(&stress_poly(b, atoms)?),
                BinOp::Div => {
                    if b.ty != Ty::Const {
                        return Err((
                            b.sp,
                            "the stress must be a polynomial in `x` and `xdot`: cannot divide by an expression in `x` or `xdot`".into(),
                        ));
                    }
                    let inv = TExpr {
                        kind: TKind::Bin(
                            BinOp::Div,
                            Box::new(TExpr::num(1.0, b.sp)),
                            Box::new((**b).clone()),
                        ),
                        ty: Ty::Const,
                        sp: b.sp,
                    };
                    pa.mul_coef(&Coef::atom(atoms.intern(&inv)))
                }
            }
        }
        TKind::Pow(a, n) => {
            if *n < 0 {
                return Err((
                    e.sp,
                    "the stress must be a polynomial in `x` and `xdot`: negative powers of `x`/`xdot` are not allowed".into(),
                ));
            }
            if *n > 24 {
                return Err((e.sp, "stress polynomial degree above 24 is not supported".into()));
            }
            stress_poly(a, atoms)?.pow(*n as u32)
        }
        TKind::Call(f, _) => {
            return Err((
                e.sp,
                format!(
                    "the stress must be a polynomial in `x` and `xdot`: `{}` of an expression in `x`/`xdot` is not a polynomial",
                    f.method()
                ),
            ))
        }
    })
}

fn lit(v: f64) -> TokenStream {
    if v < 0.0 || (v == 0.0 && v.is_sign_negative()) {
        let l = Literal::f64_suffixed(-v);
        quote!((-#l))
    } else {
        let l = Literal::f64_suffixed(v);
        quote!(#l)
    }
}

fn rational(r: Rational) -> TokenStream {
    let n = lit(r.num() as f64);
    if r.den() == 1 {
        n
    } else {
        let d = lit(r.den() as f64);
        quote!((#n / #d))
    }
}

/// Signed sum `±a ± b …` of f64 or D token streams (`zero` when empty).
fn signed_sum(terms: Vec<(bool, TokenStream)>, zero: TokenStream) -> TokenStream {
    let mut it = terms.into_iter();
    let Some((neg, first)) = it.next() else {
        return zero;
    };
    let mut out = if neg { quote!(-(#first)) } else { first };
    for (neg, t) in it {
        out = if neg {
            quote!(#out - #t)
        } else {
            quote!(#out + #t)
        };
    }
    quote!((#out))
}

/// `tanh(u)` of a `D` value through `squeal_runtime::elementary::tanh_d`: no libm call where
/// |u| > 20 (tanh = ±1 to f64 precision), one `tanh` and closed-form derivatives otherwise, and
/// finite derivatives for any `u` — num-dual evaluates tanh through cosh, whose overflow
/// (|u| ≳ 710, e.g. a sliding speed far above its regularization width) would make the
/// derivative NaN.
fn safe_tanh(u: TokenStream) -> TokenStream {
    quote!(::squeal_runtime::elementary::tanh_d::<D>(#u))
}

/// Whether a state-dependent expression evaluates a transcendental function (worth a branch
/// that skips it when a parameter-only factor is zero).
fn has_call(e: &TExpr) -> bool {
    if e.ty == Ty::Const {
        return false;
    }
    match &e.kind {
        TKind::Num(_) | TKind::Ref(_) => false,
        TKind::Call(f, a) => !matches!(f, Func::Abs) || has_call(a),
        TKind::Neg(a) | TKind::Pow(a, _) => has_call(a),
        TKind::Bin(_, a, b) => has_call(a) || has_call(b),
    }
}

/// `a * b * …` of a non-empty list.
fn product(fs: Vec<TokenStream>) -> TokenStream {
    let mut it = fs.into_iter();
    let mut out = it.next().unwrap_or_else(|| quote!(1.0f64));
    for f in it {
        out = quote!(#out * #f);
    }
    out
}

const DUAL: &str = "::squeal_runtime::num_dual::DualNum";

fn dual_path() -> TokenStream {
    DUAL.parse().expect("valid path")
}

/// The expression emitter of one model.
///
/// In *prepared* mode ([`Emitter::prepared`]) every parameter-only compound sub-expression of
/// the force code (the contact coefficients `c·K_j·A_k` of Eqs. 11–13, the entries of K and C,
/// parameter-only `let`s, …) becomes a read `__pc[i]` of the constants that the generated
/// `Model::prepare` computes once per parameter set; the slots are recorded as they are met.
pub struct Emitter<'a> {
    pub m: &'a Model,
    slots: Option<RefCell<Vec<(String, TokenStream)>>>,
}

impl<'a> Emitter<'a> {
    /// The plain emitter: parameter-only expressions are computed where they are used.
    pub fn new(m: &'a Model) -> Self {
        Emitter { m, slots: None }
    }

    /// The emitter of `forces_prepared`: parameter-only compound expressions become slots.
    pub fn prepared(m: &'a Model) -> Self {
        Emitter {
            m,
            slots: Some(RefCell::new(Vec::new())),
        }
    }

    /// In prepared mode, the read of the slot holding the f64 value `plain` (structurally equal
    /// values share a slot); otherwise `plain` itself.
    fn slot(&self, key: String, plain: TokenStream) -> TokenStream {
        let Some(slots) = &self.slots else {
            return plain;
        };
        let mut slots = slots.borrow_mut();
        let i = match slots.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                slots.push((key, plain));
                slots.len() - 1
            }
        };
        quote!(__pc[#i])
    }

    /// The recorded slots (prepared mode), in slot order.
    fn take_slots(self) -> Vec<TokenStream> {
        self.slots
            .map(|s| s.into_inner().into_iter().map(|(_, t)| t).collect())
            .unwrap_or_default()
    }

    fn ref_tokens(&self, r: Ref) -> TokenStream {
        let m = self.m;
        match r {
            Ref::Param(i) => {
                let n = &m.params[i].name;
                quote!(p.#n)
            }
            Ref::Q(i) => {
                let n = format_ident!("__q_{}", m.dofs[i].name);
                quote!(#n)
            }
            Ref::V(i) => {
                let n = format_ident!("__v_{}", m.dofs[i].name);
                quote!(#n)
            }
            Ref::Z(i) => {
                let n = format_ident!("__z_{}", m.states[i].name);
                quote!(#n)
            }
            Ref::Let(i) => {
                let n = format_ident!("__l_{}", m.lets[i].name);
                quote!(#n)
            }
            Ref::Out(c, k) => {
                let n = format_ident!("__l_{}", m.contacts[c].outs[k]);
                quote!(#n)
            }
            Ref::X | Ref::Xdot => {
                quote!(::core::compile_error!("internal: x/xdot outside a stress"))
            }
        }
    }

    /// The expression in its own type (`f64` if parameter-only, `D` otherwise).
    pub fn expr(&self, e: &TExpr) -> TokenStream {
        if self.slots.is_some()
            && e.ty == Ty::Const
            && !matches!(e.kind, TKind::Num(_) | TKind::Ref(_))
        {
            return self.slot(key(e), Emitter::new(self.m).expr(e));
        }
        let dual = dual_path();
        match &e.kind {
            TKind::Num(v) => lit(*v),
            TKind::Ref(r) => self.ref_tokens(*r),
            TKind::Neg(a) => {
                let a = self.expr(a);
                quote!((-#a))
            }
            TKind::Pow(a, n) => {
                let ea = self.expr(a);
                let n = Literal::i32_suffixed(*n);
                match a.ty {
                    Ty::Const => quote!(f64::powi(#ea, #n)),
                    Ty::Dyn => quote!(#dual::powi(&#ea, #n)),
                }
            }
            TKind::Call(f, a) => {
                let ea = self.expr(a);
                let mname = format_ident!("{}", f.method());
                match (a.ty, f) {
                    (Ty::Const, _) => quote!(f64::#mname(#ea)),
                    (Ty::Dyn, Func::Abs) => {
                        quote!({ let __t: D = #ea; if __t < 0.0 { -__t } else { __t } })
                    }
                    (Ty::Dyn, Func::Tanh) => safe_tanh(ea),
                    // closed-form derivatives (runtime::elementary) instead of num-dual's chain rule
                    (Ty::Dyn, Func::Atan | Func::Sin | Func::Cos | Func::Exp) => {
                        let fname = format_ident!("{}_d", f.method());
                        quote!(::squeal_runtime::elementary::#fname::<D>(#ea))
                    }
                    (Ty::Dyn, _) => quote!(#dual::#mname(&#ea)),
                }
            }
            TKind::Bin(op, a, b) => {
                let (ea, eb) = (self.expr(a), self.expr(b));
                let o = match op {
                    BinOp::Add => quote!(+),
                    BinOp::Sub => quote!(-),
                    BinOp::Mul => quote!(*),
                    BinOp::Div => quote!(/),
                };
                // A parameter-only factor that is zero (e.g. the tire curvature factor E = 0 of
                // Eq. 19) skips the transcendental functions of the other factor.
                if *op == BinOp::Mul {
                    let (c, d) = match (a.ty, b.ty) {
                        (Ty::Const, Ty::Dyn) => (Some(&ea), &eb),
                        (Ty::Dyn, Ty::Const) => (Some(&eb), &ea),
                        _ => (None, &ea),
                    };
                    if let Some(c) = c {
                        if has_call(if a.ty == Ty::Dyn { a } else { b }) {
                            return quote!({
                                let __cf: f64 = #c;
                                if __cf == 0.0 { D::from(0.0f64) } else { #d * __cf }
                            });
                        }
                    }
                }
                match (a.ty, b.ty) {
                    // f64 op D does not compile: commute + and *, lift otherwise
                    (Ty::Const, Ty::Dyn) if matches!(op, BinOp::Add | BinOp::Mul) => {
                        quote!((#eb #o #ea))
                    }
                    (Ty::Const, Ty::Dyn) => quote!((D::from(#ea) #o #eb)),
                    // state / parameter: multiply by the reciprocal (a prepared constant in
                    // `forces_prepared`), ≤ 1 ulp from the quotient and no division on the
                    // critical path
                    (Ty::Dyn, Ty::Const) if *op == BinOp::Div => {
                        let inv = self.recip(b);
                        quote!((#ea * #inv))
                    }
                    _ => quote!((#ea #o #eb)),
                }
            }
        }
    }

    /// `1 / e` of a parameter-only expression (a prepared constant in prepared mode).
    fn recip(&self, e: &TExpr) -> TokenStream {
        let inv = TExpr {
            kind: TKind::Bin(
                BinOp::Div,
                Box::new(TExpr::num(1.0, e.sp)),
                Box::new(e.clone()),
            ),
            ty: Ty::Const,
            sp: e.sp,
        };
        self.expr(&inv)
    }

    /// The expression as a `D` value.
    pub fn dyn_expr(&self, e: &TExpr) -> TokenStream {
        let t = self.expr(e);
        match e.ty {
            Ty::Const => quote!(D::from(#t)),
            Ty::Dyn => t,
        }
    }

    /// `let`s that depend on parameters only, as f64 locals (dependency order).
    pub fn const_prelude(&self) -> TokenStream {
        let m = self.m;
        let mut out = TokenStream::new();
        for q in &m.order {
            if let Quantity::Let(i) = q {
                let l = &m.lets[*i];
                if l.expr.ty == Ty::Const {
                    let n = format_ident!("__l_{}", l.name);
                    let e = self.expr(&l.expr);
                    out.extend(quote!(let #n: f64 = #e;));
                }
            }
        }
        out
    }

    /// State bindings and every let / contact in dependency order (inside a generic fn over D).
    pub fn dyn_prelude(&self) -> TokenStream {
        let m = self.m;
        let n2 = m.n2();
        let mut out = TokenStream::new();
        for (i, d) in m.dofs.iter().enumerate() {
            let q = format_ident!("__q_{}", d.name);
            let v = format_ident!("__v_{}", d.name);
            let iv = n2 + i;
            out.extend(quote!(let #q: D = state[#i]; let #v: D = state[#iv];));
        }
        for (k, s) in m.states.iter().enumerate() {
            let z = format_ident!("__z_{}", s.name);
            let iz = 2 * n2 + k;
            out.extend(quote!(let #z: D = state[#iz];));
        }
        for q in &m.order {
            match q {
                Quantity::Let(i) => {
                    let l = &m.lets[*i];
                    let n = format_ident!("__l_{}", l.name);
                    let e = self.expr(&l.expr);
                    out.extend(match l.expr.ty {
                        Ty::Const => quote!(let #n: f64 = #e;),
                        Ty::Dyn => quote!(let #n: D = #e;),
                    });
                }
                Quantity::Contact(c) => out.extend(self.contact(*c)),
            }
        }
        out
    }

    /// Stress polynomial (with its atom table) and closed-form integrals of contact `ci`.
    fn contact_integrals(&self, ci: usize) -> (AtomTable, Integrals) {
        let c = &self.m.contacts[ci];
        let mut atoms = AtomTable::default();
        let poly = stress_poly(&c.stress, &mut atoms).expect("checked in lowering");
        let integ = annulus::integrate(&poly);
        (atoms, integ)
    }

    /// The parameter-only constants of contact `ci`: the radii, the annulus constants
    /// `A_k = π (R_o^k − R_i^k)` and the stress coefficients' atoms.
    fn contact_consts(&self, ci: usize, atoms: &AtomTable, integ: &Integrals) -> TokenStream {
        let c = &self.m.contacts[ci];
        let id = ci;
        let ri = format_ident!("__ri_{}", id);
        let ro = format_ident!("__ro_{}", id);
        let (eri, ero) = (self.expr(&c.r_in), self.expr(&c.r_out));
        let mut out = quote!(let #ri: f64 = #eri; let #ro: f64 = #ero;);
        // annulus constants A_k = π (R_o^k − R_i^k), each once
        for k in integ.areas() {
            let a = format_ident!("__A{}_{}", k, id);
            let kk = Literal::i32_suffixed(k as i32);
            out.extend(quote!(
                let #a: f64 = ::core::f64::consts::PI * (f64::powi(#ro, #kk) - f64::powi(#ri, #kk));
            ));
        }
        for (j, e) in atoms.exprs.iter().enumerate() {
            let n = format_ident!("__k{}_{}", j, id);
            let t = self.expr(e);
            out.extend(quote!(let #n: f64 = #t;));
        }
        out
    }

    /// The closed-form contact integrals of contact `ci` (Eqs. 7–13, any degree).
    fn contact(&self, ci: usize) -> TokenStream {
        let c = &self.m.contacts[ci];
        let dual = dual_path();
        let (atoms, integ) = self.contact_integrals(ci);
        let id = ci;
        let mut out = self.contact_consts(ci, &atoms, &integ);
        // relative displacement and velocity of Eqs. 5–6
        let nm = |i: usize| &self.m.dofs[i].name;
        let (sx, sy) = c.stator;
        let (rx, ry) = c.rotor;
        let qa = (
            format_ident!("__q_{}", nm(sx)),
            format_ident!("__q_{}", nm(rx)),
        );
        let qb = (
            format_ident!("__q_{}", nm(sy)),
            format_ident!("__q_{}", nm(ry)),
        );
        let va = (
            format_ident!("__v_{}", nm(sx)),
            format_ident!("__v_{}", nm(rx)),
        );
        let vb = (
            format_ident!("__v_{}", nm(sy)),
            format_ident!("__v_{}", nm(ry)),
        );
        let vars = [
            format_ident!("__a_{}", id),
            format_ident!("__b_{}", id),
            format_ident!("__ad_{}", id),
            format_ident!("__bd_{}", id),
        ];
        let [a, b, ad, bd] = &vars;
        let (qa0, qa1, qb0, qb1) = (&qa.0, &qa.1, &qb.0, &qb.1);
        let (va0, va1, vb0, vb1) = (&va.0, &va.1, &vb.0, &vb.1);
        out.extend(quote!(
            let #a: D = #qa0 - #qa1;
            let #b: D = #qb0 - #qb1;
            let #ad: D = #va0 - #va1;
            let #bd: D = #vb0 - #vb1;
        ));
        let coef = |cf: &Coef| -> TokenStream {
            let terms: Vec<(bool, TokenStream)> = cf
                .terms
                .iter()
                .map(|(atoms_k, r)| {
                    let neg = r.num() < 0;
                    let mag = if neg { -*r } else { *r };
                    let mut fs: Vec<TokenStream> = Vec::new();
                    if mag != Rational::one() || atoms_k.is_empty() {
                        fs.push(rational(mag));
                    }
                    for at in atoms_k {
                        fs.push(match at {
                            Atom::Expr(j) => {
                                let n = format_ident!("__k{}_{}", j, id);
                                quote!(#n)
                            }
                            Atom::Area(k) => {
                                let n = format_ident!("__A{}_{}", k, id);
                                quote!(#n)
                            }
                        });
                    }
                    (neg, product(fs))
                })
                .collect();
            let plain = signed_sum(terms, quote!(0.0f64));
            self.slot(format!("contact {id}: {plain}"), plain)
        };
        let poly_d = |p: &Poly<4>| -> TokenStream {
            let terms: Vec<(bool, TokenStream)> = p
                .terms
                .iter()
                .map(|(e, cf)| {
                    let c = coef(cf);
                    let mut fs: Vec<TokenStream> = Vec::new();
                    for (v, k) in vars.iter().zip(e.iter()) {
                        match *k {
                            0 => {}
                            1 => fs.push(quote!(#v)),
                            k => {
                                let k = Literal::i32_suffixed(k as i32);
                                fs.push(quote!(#dual::powi(&#v, #k)))
                            }
                        }
                    }
                    if fs.is_empty() {
                        (false, quote!(D::from(#c)))
                    } else {
                        {
                            let prod = product(fs);
                            (false, quote!((#prod * #c)))
                        }
                    }
                })
                .collect();
            signed_sum(terms, quote!(D::from(0.0f64)))
        };
        let [on, om, ot] = [
            format_ident!("__l_{}", c.outs[0]),
            format_ident!("__l_{}", c.outs[1]),
            format_ident!("__l_{}", c.outs[2]),
        ];
        let (pn, pm, pt) = (
            poly_d(&integ.normal),
            poly_d(&integ.moment),
            poly_d(&integ.torque),
        );
        let sgn = format_ident!("__sgn_{}", id);
        let sgn_e = match &c.sliding {
            None => quote!(D::from(1.0f64)),
            Some((s, eps)) => {
                let s = self.dyn_expr(s);
                let inv_eps = self.recip(eps);
                let sgn_tanh = safe_tanh(quote!((#s * #inv_eps)));
                quote!(match regime {
                    ::squeal_runtime::Regime::Nonlinear => #sgn_tanh,
                    ::squeal_runtime::Regime::Linearized => D::from(1.0f64),
                })
            }
        };
        let mu = self.dyn_expr(&c.friction);
        out.extend(quote!(
            // Eq. 7 (-> Eq. 11 for the cubic)
            let #on: D = #pn;
            // Eq. 10 with the sign of Eq. 12 (ERRATA.md)
            let #om: D = #pm;
            // Eq. 9 (-> Eq. 13, corrected 1/5 A5 term)
            let #sgn: D = #sgn_e;
            let #ot: D = #sgn * #mu * #pt;
        ));
        out
    }

    fn matrix_entry(&self, terms: &[(bool, TExpr)]) -> TokenStream {
        signed_sum(
            terms.iter().map(|(n, e)| (*n, self.expr(e))).collect(),
            quote!(0.0f64),
        )
    }

    fn matrix_fn(&self, mat: &crate::assemble::Matrix) -> TokenStream {
        let n = self.m.n2();
        let pre = self.const_prelude();
        let sets = mat.entries.iter().map(|((i, j), t)| {
            let idx = i * n + j;
            let e = self.matrix_entry(t);
            quote!(out[#idx] = #e;)
        });
        let nn = n * n;
        quote!(
            assert_eq!(out.len(), #nn, "matrix buffer must have n2*n2 entries");
            for o in out.iter_mut() { *o = 0.0; }
            #pre
            #(#sets)*
        )
    }

    fn forces_body(&self) -> TokenStream {
        let m = self.m;
        let pre = self.dyn_prelude();
        let mut body = TokenStream::new();
        for (name, mat) in [("K", &m.stiffness), ("C", &m.damping)] {
            for ((i, j), t) in &mat.entries {
                let n = format_ident!("__{}_{}_{}", name, i, j);
                let plain = Emitter::new(self.m).matrix_entry(t);
                let e = self.slot(format!("{name} {plain}"), plain);
                body.extend(quote!(let #n: f64 = #e;));
            }
        }
        for i in 0..m.n2() {
            let mut terms: Vec<(bool, TokenStream)> = Vec::new();
            for (j, _) in m.damping.row(i) {
                let c = format_ident!("__C_{}_{}", i, j);
                let v = format_ident!("__v_{}", m.dofs[j].name);
                terms.push((true, quote!(#v * #c)));
            }
            for (j, _) in m.stiffness.row(i) {
                let k = format_ident!("__K_{}_{}", i, j);
                let q = format_ident!("__q_{}", m.dofs[j].name);
                terms.push((true, quote!(#q * #k)));
            }
            for (k, cl) in m.coulombs[i].iter().enumerate() {
                let n = format_ident!("__coulomb_{}_{}", i, k);
                let f = self.dyn_expr(&cl.force);
                let r = self.dyn_expr(&cl.rate);
                let inv_eps = self.recip(&cl.eps);
                let eq = self.expr(&cl.equiv);
                let th = safe_tanh(quote!((#r * #inv_eps)));
                body.extend(quote!(
                    // Coulomb term (paper Sec. IV.B): tanh-regularized sgn, or its equivalent damper
                    let #n: D = match regime {
                        ::squeal_runtime::Regime::Nonlinear => #f * #th,
                        ::squeal_runtime::Regime::Linearized => #r * #eq,
                    };
                ));
                terms.push((true, quote!(#n)));
            }
            for f in &m.forces[i] {
                let f = self.dyn_expr(f);
                terms.push((false, f));
            }
            let rhs = signed_sum(terms, quote!(D::from(0.0f64)));
            body.extend(quote!(force[#i] = #rhs;));
        }
        for (k, r) in m.rates.iter().enumerate() {
            let r = self.dyn_expr(r);
            body.extend(quote!(rate[#k] = #r;));
        }
        quote!(#pre #body)
    }

    /// All generated items.
    /// The `&'static AnalysisInfo` of the model's `analysis { ... }` block.
    fn analysis_info(&self) -> TokenStream {
        let a = &self.m.analysis;
        let rt = quote!(::squeal_runtime);
        let opt = |t: Option<TokenStream>| match t {
            Some(t) => quote!(::core::option::Option::Some(#t)),
            None => quote!(::core::option::Option::None),
        };
        let axis = |x: &crate::ir::Axis| {
            let (n, a, b, c) = (&x.name, lit(x.start), lit(x.stop), x.count as usize);
            quote!(#rt::AxisDefault { name: #n, start: #a, stop: #b, count: #c })
        };
        let map = opt(a.map.as_ref().map(|[x, y]| {
            let (x, y) = (axis(x), axis(y));
            quote!([#x, #y])
        }));
        let sweep = opt(a.sweep.as_ref().map(axis));
        let signal = opt(a.signal.as_ref().map(|s| quote!(#s)));
        let columns = &a.columns;
        let pair = opt(a.pair.as_ref().map(|p| {
            let [i0, i1] = &p.instances;
            let ph = &p.phase;
            let load = match &p.load {
                Some(l) => quote!(::core::option::Option::Some(#l)),
                None => quote!(::core::option::Option::None),
            };
            quote!(#rt::PairRoles { instances: [#i0, #i1], phase: #ph, load: #load })
        }));
        let hints = a.hints.iter().map(|h| {
            let (l, r, msg) = (&h.lhs_text, &h.rhs_text, &h.msg);
            let op = h.op.as_str();
            quote!(#rt::Hint { lhs: #l, op: #op, rhs: #r, message: #msg },)
        });
        quote!({
            const INFO: #rt::AnalysisInfo = #rt::AnalysisInfo {
                map: #map,
                sweep: #sweep,
                signal: #signal,
                columns: &[#(#columns),*],
                pair: #pair,
                hints: &[#(#hints)*],
            };
            &INFO
        })
    }

    pub fn items(&self) -> TokenStream {
        let m = self.m;
        let ident = &m.ident;
        let vis = &m.vis;
        let params_ident = format_ident!("{}Params", ident);
        let name = &m.name;
        let doc = m.docs.first().cloned().unwrap_or_default();
        let docs = &m.docs;
        let n2 = m.n2();
        let n1 = m.n1();
        let ns = 2 * n2 + n1;
        let rt = quote!(::squeal_runtime);

        // --- parameter struct
        let fields = m.params.iter().map(|p| {
            let n = &p.name;
            let d = format!(" {} [{}]", p.docs.join(" "), p.unit);
            let public = public_name(&n.to_string());
            if *n == public {
                quote!(#[doc = #d] pub #n: f64,)
            } else {
                quote!(#[doc = #d] #[serde(rename = #public)] pub #n: f64,)
            }
        });
        let defaults = m.params.iter().map(|p| {
            let n = &p.name;
            let v = lit(p.default);
            quote!(#n: #v,)
        });
        let infos = m.params.iter().map(|p| {
            let n = public_name(&p.name.to_string());
            let u = &p.unit;
            let d = p.docs.join(" ");
            let v = lit(p.default);
            let c = match p.constraint {
                ConstraintKw::Finite => quote!(#rt::Constraint::Finite),
                ConstraintKw::Positive => quote!(#rt::Constraint::Positive),
                ConstraintKw::NonNeg => quote!(#rt::Constraint::NonNegative),
            };
            quote!(#rt::ParamInfo { name: #n, unit: #u, doc: #d, default: #v, constraint: #c },)
        });
        let gets = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            quote!(#s => ::core::option::Option::Some(self.#n),)
        });
        let get_muts = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            quote!(#s => ::core::option::Option::Some(&mut self.#n),)
        });
        let sign_checks = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            let u = &p.unit;
            let cons = match p.constraint {
                ConstraintKw::Finite => quote!(),
                ConstraintKw::Positive => quote!(else if !(v > 0.0) {
                    errs.push(::std::format!("parameter `{}` = {} {} must be positive", #s, v, #u));
                }),
                ConstraintKw::NonNeg => quote!(else if !(v >= 0.0) {
                    errs.push(::std::format!("parameter `{}` = {} {} must be zero or positive", #s, v, #u));
                }),
            };
            quote!({
                let v: f64 = self.#n;
                if !v.is_finite() {
                    errs.push(::std::format!("parameter `{}` = {} is not a finite number", #s, v));
                } #cons
            })
        });
        let cpre = self.const_prelude();
        let checks = m.checks.iter().map(|c| {
            let l = self.expr(&c.lhs);
            let r = self.expr(&c.rhs);
            let op = match c.op {
                CmpOp::Lt => quote!(<),
                CmpOp::Le => quote!(<=),
                CmpOp::Gt => quote!(>),
                CmpOp::Ge => quote!(>=),
            };
            let msg = &c.msg;
            let text = &c.text;
            let vals = c.params.iter().map(|i| {
                let p = &m.params[*i];
                let n = &p.name;
                let s = format!("{} = {{}} {}", public_name(&n.to_string()), p.unit);
                quote!(::std::format!(#s, p.#n))
            });
            quote!(
                if !((#l) #op (#r)) {
                    let vals: ::std::vec::Vec<::std::string::String> = ::std::vec![#(#vals),*];
                    errs.push(::std::format!("{}: requires `{}`, but {}", #msg, #text, vals.join(", ")));
                }
            )
        });

        // --- DOF / output tables
        let dof_infos = m
            .dofs
            .iter()
            .map(|d| {
                let n = public_name(&d.name.to_string());
                let k = match d.kind {
                    DofKindKw::Translation => quote!(#rt::DofKind::Translation),
                    DofKindKw::Rotation => quote!(#rt::DofKind::Rotation),
                };
                let u = d.unit();
                let doc = d.docs.join(" ");
                quote!(#rt::DofInfo { name: #n, kind: #k, unit: #u, doc: #doc },)
            })
            .chain(m.states.iter().map(|s| {
                let n = public_name(&s.name.to_string());
                let u = &s.unit;
                let doc = s.docs.join(" ");
                quote!(#rt::DofInfo { name: #n, kind: #rt::DofKind::FirstOrder, unit: #u, doc: #doc },)
            }));
        let out_infos = m.outputs.iter().map(|o| {
            let (n, u, d) = (&o.name, &o.unit, &o.doc);
            quote!(#rt::OutputInfo { name: #n, unit: #u, doc: #d },)
        });
        let default_toml = match (&m.resolved_defaults, &m.defaults) {
            (Some((text, files)), _) => {
                let tracked = files.iter().map(|f| {
                    quote!(
                        const _: &str = ::core::include_str!(#f);
                    )
                });
                quote!({
                    // the source files, so that editing them rebuilds the model
                    #(#tracked)*
                    ::core::option::Option::Some(#text)
                })
            }
            (None, Some(path)) => {
                let rel = format!("/{}", path.trim_start_matches('/'));
                quote!(::core::option::Option::Some(::core::include_str!(
                    ::core::concat!(::core::env!("CARGO_MANIFEST_DIR"), #rel)
                )))
            }
            (None, None) => quote!(::core::option::Option::None),
        };
        let inits = m
            .dofs
            .iter()
            .enumerate()
            .filter_map(|(i, d)| d.init.as_ref().map(|e| (i, e)))
            .chain(
                m.states
                    .iter()
                    .enumerate()
                    .filter_map(|(k, s)| s.init.as_ref().map(|e| (2 * n2 + k, e))),
            )
            .map(|(i, e)| {
                let e = self.expr(e);
                quote!(state[#i] = #e;)
            })
            .collect::<Vec<_>>();
        let masses = m.mass.iter().enumerate().map(|(i, e)| {
            let e = self.expr(e);
            quote!(out[#i] = #e;)
        });
        let kfn = self.matrix_fn(&m.stiffness);
        let cfn = self.matrix_fn(&m.damping);
        let forces = self.forces_body();
        // forces_prepared: the same code with parameter-only expressions read from `prepare`
        let pe = Emitter::prepared(m);
        let forces_pc = pe.forces_body();
        let slot_values = pe.take_slots();
        let n_slots = slot_values.len();
        let contact_consts = (0..m.contacts.len()).map(|ci| {
            let (atoms, integ) = self.contact_integrals(ci);
            self.contact_consts(ci, &atoms, &integ)
        });
        let dpre = self.dyn_prelude();
        let outs = m.outputs.iter().enumerate().map(|(k, o)| {
            let t = self.ref_tokens(o.src);
            let ty = match o.src {
                Ref::Let(i) => m.lets[i].expr.ty,
                _ => Ty::Dyn,
            };
            match ty {
                Ty::Const => quote!(out[#k] = D::from(#t);),
                Ty::Dyn => quote!(out[#k] = #t;),
            }
        });
        let n_out = m.outputs.len();
        let mcc = if m.contacts.is_empty() {
            quote!(::core::option::Option::None)
        } else {
            let parts = m.contacts.iter().map(|c| {
                let ro = self.expr(&c.r_out);
                let (sx, sy) = c.stator;
                let (rx, ry) = c.rotor;
                quote!({
                    let a: f64 = state[#sx] - state[#rx];
                    let b: f64 = state[#sy] - state[#ry];
                    a - (#ro) * b.abs()
                })
            });
            quote!(
                #cpre
                let mut min = f64::INFINITY;
                #( min = min.min(#parts); )*
                ::core::option::Option::Some(min)
            )
        };
        let analysis = self.analysis_info();
        let n_hint_sides = 2 * m.analysis.hints.len();
        let hint_sides = m.analysis.hints.iter().enumerate().map(|(k, h)| {
            let side = |e: &TExpr| {
                let t = self.expr(e);
                match e.ty {
                    Ty::Const => quote!(D::from(#t)),
                    Ty::Dyn => quote!(#t),
                }
            };
            let (l, r) = (side(&h.lhs), side(&h.rhs));
            let (il, ir) = (2 * k, 2 * k + 1);
            quote!(out[#il] = #l; out[#ir] = #r;)
        });
        let instance_names = &m.instances;
        let model_name = &m.name;
        let dual = dual_path();
        let lints = quote!(#[allow(non_snake_case, unused_variables, unused_parens, clippy::all, clippy::pedantic)]);

        quote! {
            #(#[doc = #docs])*
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            #vis struct #ident;

            #[doc = ::core::concat!(" Parameters of [`", ::core::stringify!(#ident), "`] (units in brackets).")]
            #[derive(Clone, Debug, PartialEq, ::squeal_runtime::serde::Serialize, ::squeal_runtime::serde::Deserialize)]
            #[serde(crate = "::squeal_runtime::serde", deny_unknown_fields, default)]
            #[allow(non_snake_case)]
            #vis struct #params_ident {
                #(#fields)*
            }

            impl ::core::default::Default for #params_ident {
                fn default() -> Self {
                    Self { #(#defaults)* }
                }
            }

            #lints
            impl #rt::ParamSet for #params_ident {
                const MODEL: &'static str = #model_name;
                fn instances() -> &'static [&'static str] {
                    &[#(#instance_names),*]
                }
                fn info() -> &'static [#rt::ParamInfo] {
                    const INFO: &[#rt::ParamInfo] = &[#(#infos)*];
                    INFO
                }
                fn get(&self, name: &str) -> ::core::option::Option<f64> {
                    match name { #(#gets)* _ => ::core::option::Option::None }
                }
                fn get_mut(&mut self, name: &str) -> ::core::option::Option<&mut f64> {
                    match name { #(#get_muts)* _ => ::core::option::Option::None }
                }
                fn validate(&self) -> ::core::result::Result<(), ::std::vec::Vec<::std::string::String>> {
                    let mut errs: ::std::vec::Vec<::std::string::String> = ::std::vec::Vec::new();
                    #(#sign_checks)*
                    let p = self;
                    #cpre
                    #(#checks)*
                    if errs.is_empty() { ::core::result::Result::Ok(()) } else { ::core::result::Result::Err(errs) }
                }
            }

            #lints
            impl #rt::Model for #ident {
                type Params = #params_ident;
                const NAME: &'static str = #name;
                const DOC: &'static str = #doc;
                const N2: usize = #n2;
                const N1: usize = #n1;

                fn dofs() -> &'static [#rt::DofInfo] {
                    const DOFS: &[#rt::DofInfo] = &[#(#dof_infos)*];
                    DOFS
                }
                fn output_info() -> &'static [#rt::OutputInfo] {
                    const OUTS: &[#rt::OutputInfo] = &[#(#out_infos)*];
                    OUTS
                }
                fn default_toml() -> ::core::option::Option<&'static str> {
                    #default_toml
                }
                fn initial_state(p: &Self::Params, state: &mut [f64]) {
                    assert_eq!(state.len(), #ns, "state buffer must have N_STATE entries");
                    for s in state.iter_mut() { *s = 0.0; }
                    #cpre
                    #(#inits)*
                }
                fn mass_diag(p: &Self::Params, out: &mut [f64]) {
                    assert_eq!(out.len(), #n2, "mass buffer must have n2 entries");
                    #cpre
                    #(#masses)*
                }
                fn stiffness_matrix(p: &Self::Params, out: &mut [f64]) {
                    #kfn
                }
                fn damping_matrix(p: &Self::Params, out: &mut [f64]) {
                    #cfn
                }
                fn forces<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    regime: #rt::Regime,
                    state: &[D],
                    force: &mut [D],
                    rate: &mut [D],
                ) {
                    assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                    assert_eq!(force.len(), #n2, "force buffer must have n2 entries");
                    assert_eq!(rate.len(), #n1, "rate buffer must have n1 entries");
                    #forces
                }
                fn prepare(p: &Self::Params) -> ::std::vec::Vec<f64> {
                    #cpre
                    #(#contact_consts)*
                    ::std::vec![#(#slot_values),*]
                }
                fn forces_prepared<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    prepared: &[f64],
                    regime: #rt::Regime,
                    state: &[D],
                    force: &mut [D],
                    rate: &mut [D],
                ) {
                    let __pc: &[f64; #n_slots] = match <&[f64; #n_slots]>::try_from(prepared) {
                        ::core::result::Result::Ok(c) => c,
                        ::core::result::Result::Err(_) => ::core::panic!(
                            "forces_prepared: {} prepared constants given, {} expected (use Model::prepare of the same parameters)",
                            prepared.len(), #n_slots
                        ),
                    };
                    assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                    assert_eq!(force.len(), #n2, "force buffer must have n2 entries");
                    assert_eq!(rate.len(), #n1, "rate buffer must have n1 entries");
                    #forces_pc
                }
                fn outputs<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    regime: #rt::Regime,
                    state: &[D],
                    out: &mut [D],
                ) {
                    assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                    assert_eq!(out.len(), #n_out, "output buffer must have one entry per output");
                    #dpre
                    #(#outs)*
                }
                fn min_contact_compression(p: &Self::Params, state: &[f64]) -> ::core::option::Option<f64> {
                    #mcc
                }
                fn analysis() -> &'static #rt::AnalysisInfo {
                    #analysis
                }
                fn hint_sides(p: &Self::Params, regime: #rt::Regime, state: &[f64], out: &mut [f64]) {
                    #lints
                    fn __sides<D: #dual<Primitive = f64> + Copy>(
                        p: &#params_ident,
                        regime: #rt::Regime,
                        state: &[D],
                        out: &mut [D],
                    ) {
                        #dpre
                        #(#hint_sides)*
                    }
                    assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                    assert_eq!(out.len(), #n_hint_sides, "hint buffer must have two entries per hint");
                    __sides::<f64>(p, regime, state, out)
                }
            }
        }
    }
}
