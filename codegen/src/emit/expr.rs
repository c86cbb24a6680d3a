//! Expressions: each typed expression node becomes `f64` code when it depends on parameters
//! only and code of the generic dual type `D` when it depends on the state; `f64` operands of a
//! `D` operation are lifted with `D::from` where `D op f64` is not available (num-dual 0.15 has
//! `D * f64` but not `f64 * D`). Also the preludes that bind the state and evaluate the `let`s
//! and contacts in dependency order, shared by every generated function that needs them.

use crate::ast::{public_name, BinOp};
use crate::ir::{Func, Model, Quantity, Ref, TExpr, TKind, Ty};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::cell::RefCell;

pub(crate) fn lit(v: f64) -> TokenStream {
    if v < 0.0 || (v == 0.0 && v.is_sign_negative()) {
        let l = Literal::f64_suffixed(-v);
        quote!((-#l))
    } else {
        let l = Literal::f64_suffixed(v);
        quote!(#l)
    }
}

/// Signed sum `±a ± b …` of f64 or D token streams (`zero` when empty).
pub(crate) fn signed_sum(terms: Vec<(bool, TokenStream)>, zero: TokenStream) -> TokenStream {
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
pub(crate) fn safe_tanh(u: TokenStream) -> TokenStream {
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
        TKind::Bin(_, a, b) | TKind::Regime(a, b) => has_call(a) || has_call(b),
        TKind::SgnPow(..) => true,
    }
}

/// Whether an expression refers to any name (parameter, `let`, DOF, state, contact output).
fn has_ref(e: &TExpr) -> bool {
    match &e.kind {
        TKind::Num(_) => false,
        TKind::Ref(_) => true,
        TKind::Call(_, a) | TKind::Neg(a) | TKind::Pow(a, _) => has_ref(a),
        TKind::Bin(_, a, b) | TKind::Regime(a, b) | TKind::SgnPow(a, b) => has_ref(a) || has_ref(b),
    }
}

const DUAL: &str = "::squeal_runtime::num_dual::DualNum";

pub(crate) fn dual_path() -> TokenStream {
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
    slots: Option<RefCell<Vec<Slot>>>,
    /// The emitter of `forces_params` and `mass_matrix_params` ([`Emitter::params_dual`]):
    /// parameters are read from `pv` as `D` values.
    params_dual: bool,
}

/// One prepared constant (prepared mode).
pub(crate) struct Slot {
    /// Structural key: equal keys share the slot.
    key: String,
    /// Its `f64` code.
    pub plain: TokenStream,
    /// The parameters it is computed from (indices into `Model::params`, through
    /// parameter-only `let`s), in declaration order.
    pub params: Vec<usize>,
    /// The public name of the `let` whose value it is, if any.
    pub name: Option<String>,
}

impl<'a> Emitter<'a> {
    /// The plain emitter: parameter-only expressions are computed where they are used.
    pub fn new(m: &'a Model) -> Self {
        Emitter {
            m,
            slots: None,
            params_dual: false,
        }
    }

    /// The emitter of `forces_prepared`: parameter-only compound expressions become slots.
    pub fn prepared(m: &'a Model) -> Self {
        Emitter {
            m,
            slots: Some(RefCell::new(Vec::new())),
            params_dual: false,
        }
    }

    /// The emitter of the parameter-derivative code (`forces_params`, `mass_matrix_params`,
    /// [`crate::emit::param_derivatives`]): parameter `k` is read as `pv[k]` of the dual type
    /// `D`, so every expression that depends on a parameter is a `D` value; the code has the
    /// structure of [`Emitter::new`]'s, operation for operation, so that its values are those
    /// of `forces`.
    pub fn params_dual(m: &'a Model) -> Self {
        Emitter {
            m,
            slots: None,
            params_dual: true,
        }
    }

    /// Whether this is the parameter-derivative emitter ([`Emitter::params_dual`]).
    pub(crate) fn is_params_dual(&self) -> bool {
        self.params_dual
    }

    /// The type an expression has in the emitted code: its IR type, except that in the
    /// parameter-derivative emitter every parameter-only expression that refers to a name
    /// (a parameter or a parameter-only `let`) is a `D` value; only literal arithmetic stays
    /// `f64`.
    pub(crate) fn ty(&self, e: &TExpr) -> Ty {
        if self.params_dual && e.ty == Ty::Const && has_ref(e) {
            Ty::Dyn
        } else {
            e.ty
        }
    }

    /// In prepared mode, the read of the slot holding the f64 value `plain` (structurally equal
    /// values share a slot), computed from the parameter-only expressions `from`; otherwise
    /// `plain` itself.
    pub(crate) fn slot(&self, key: String, plain: TokenStream, from: &[&TExpr]) -> TokenStream {
        let Some(slots) = &self.slots else {
            return plain;
        };
        let mut slots = slots.borrow_mut();
        let i = match slots.iter().position(|s| s.key == key) {
            Some(i) => i,
            None => {
                let mut params = Vec::new();
                for e in from {
                    self.const_params(e, &mut params);
                }
                params.sort_unstable();
                slots.push(Slot {
                    key,
                    plain,
                    params,
                    name: None,
                });
                slots.len() - 1
            }
        };
        quote!(__pc[#i])
    }

    /// The parameters the parameter-only expression `e` is computed from, through
    /// parameter-only `let`s (indices into `Model::params`, each added to `out` once).
    pub(crate) fn const_params(&self, e: &TExpr, out: &mut Vec<usize>) {
        match &e.kind {
            TKind::Num(_) => {}
            TKind::Ref(Ref::Param(i)) => {
                if !out.contains(i) {
                    out.push(*i);
                }
            }
            TKind::Ref(Ref::Let(i)) => self.const_params(&self.m.lets[*i].expr, out),
            TKind::Ref(_) => {}
            TKind::Call(_, a) | TKind::Neg(a) | TKind::Pow(a, _) => self.const_params(a, out),
            TKind::Bin(_, a, b) | TKind::Regime(a, b) | TKind::SgnPow(a, b) => {
                self.const_params(a, out);
                self.const_params(b, out);
            }
        }
    }

    /// In prepared mode, name the slot of key `key` (if there is one) after the `let` `name`
    /// whose value it is.
    fn name_slot(&self, key: &str, name: &str) {
        if let Some(slots) = &self.slots {
            if let Some(s) = slots.borrow_mut().iter_mut().find(|s| s.key == key) {
                s.name.get_or_insert_with(|| public_name(name));
            }
        }
    }

    /// The recorded slots (prepared mode), in slot order.
    pub(crate) fn take_slots(self) -> Vec<Slot> {
        self.slots.map(RefCell::into_inner).unwrap_or_default()
    }

    pub(crate) fn ref_tokens(&self, r: Ref) -> TokenStream {
        let m = self.m;
        match r {
            Ref::Param(i) if self.params_dual => quote!(pv[#i]),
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
            Ref::Out(c, 3) => match m.contacts[c].fraction() {
                Some(f) => {
                    let n = format_ident!("__l_{}", f);
                    quote!(#n)
                }
                None => quote!(::core::compile_error!(
                    "internal: contact without a fraction output"
                )),
            },
            Ref::Out(c, k) => {
                let n = format_ident!("__l_{}", m.contacts[c].out(k));
                quote!(#n)
            }
            Ref::X | Ref::Xdot => {
                quote!(::core::compile_error!("internal: x/xdot outside a stress"))
            }
        }
    }

    /// The expression in its own type ([`Emitter::ty`]: `f64` if parameter-only, `D`
    /// otherwise).
    pub fn expr(&self, e: &TExpr) -> TokenStream {
        if self.slots.is_some()
            && e.ty == Ty::Const
            && !matches!(e.kind, TKind::Num(_) | TKind::Ref(_))
        {
            return self.slot(e.key(), Emitter::new(self.m).expr(e), &[e]);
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
                match self.ty(a) {
                    Ty::Const => quote!(f64::powi(#ea, #n)),
                    Ty::Dyn => quote!(#dual::powi(&#ea, #n)),
                }
            }
            TKind::Call(f, a) => {
                let ea = self.expr(a);
                let mname = format_ident!("{}", f.method());
                match (self.ty(a), f) {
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
            TKind::SgnPow(a, p) => self.sgnpow(a, p),
            TKind::Regime(a, b) => {
                let (ea, eb) = (self.dyn_expr(a), self.dyn_expr(b));
                quote!(match regime {
                    ::squeal_runtime::Regime::Nonlinear => #ea,
                    ::squeal_runtime::Regime::Linearized => #eb,
                })
            }
            TKind::Bin(op, a, b) => {
                let (ea, eb) = (self.expr(a), self.expr(b));
                let o = match op {
                    BinOp::Add => quote!(+),
                    BinOp::Sub => quote!(-),
                    BinOp::Mul => quote!(*),
                    BinOp::Div => quote!(/),
                    BinOp::Rem => unreachable!("`%` is evaluated when unrolling"),
                };
                // A parameter-only factor that is zero (e.g. the tire curvature factor E = 0 of
                // Eq. 19) skips the transcendental functions of the other factor. Not in the
                // parameter-derivative code: there the product's derivative in that parameter
                // is the other factor, which must be evaluated.
                if *op == BinOp::Mul && !self.params_dual {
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
                match (self.ty(a), self.ty(b)) {
                    // f64 op D does not compile: commute + and *, lift otherwise
                    (Ty::Const, Ty::Dyn) if matches!(op, BinOp::Add | BinOp::Mul) => {
                        quote!((#eb #o #ea))
                    }
                    (Ty::Const, Ty::Dyn) => quote!((D::from(#ea) #o #eb)),
                    // state / parameter: multiply by the reciprocal (a prepared constant in
                    // `forces_prepared`), ≤ 1 ulp from the quotient and no division on the
                    // critical path; decided by the IR types, so that the parameter-derivative
                    // code divides where `forces` divides
                    (Ty::Dyn, _) if *op == BinOp::Div && a.ty == Ty::Dyn && b.ty == Ty::Const => {
                        let inv = self.recip(b);
                        quote!((#ea * #inv))
                    }
                    _ => quote!((#ea #o #eb)),
                }
            }
        }
    }

    /// `sgnpow(u, p)` = sgn(u)·|u|^p (model-dsl/README.md, "Expressions"): `powf` where both
    /// are parameter-only, `squeal_runtime::elementary::sgnpow_d` otherwise; in the
    /// parameter-derivative code with the same values and, where the exponent depends on a
    /// parameter, its derivative in the exponent (`elementary::sgnpow_dp`).
    fn sgnpow(&self, a: &TExpr, p: &TExpr) -> TokenStream {
        let (ea, ep) = (self.expr(a), self.expr(p));
        let rt = quote!(::squeal_runtime::elementary);
        let (ta, tp) = (self.ty(a), self.ty(p));
        if ta == Ty::Const && tp == Ty::Const {
            return quote!({
                let __u: f64 = #ea;
                let __p: f64 = #ep;
                if __u < 0.0 { -f64::powf(-__u, __p) } else { f64::powf(__u, __p) }
            });
        }
        if !self.params_dual {
            // the IR: `u` depends on the state, `p` is parameter-only
            return quote!(#rt::sgnpow_d::<D>(#ea, #ep));
        }
        let (da, dp) = (self.dyn_expr(a), self.dyn_expr(p));
        // the value `forces` computes, with the derivatives of the D arithmetic
        let value = if a.ty == Ty::Const {
            quote!(if __ur < 0.0 {
                -f64::powf(-__ur, __pr)
            } else {
                f64::powf(__ur, __pr)
            })
        } else {
            quote!(#rt::sgnpow_d::<f64>(__ur, __pr))
        };
        if a.ty == Ty::Dyn && tp == Ty::Const {
            return quote!(#rt::sgnpow_d::<D>(#ea, #ep));
        }
        quote!({
            let __u: D = #da;
            let __p: D = #dp;
            let (__ur, __pr) = (__u.re(), __p.re());
            let __r: D = #rt::sgnpow_dp::<D>(__u, __p);
            __r - __r.re() + (#value)
        })
    }

    /// `1 / e` of a parameter-only expression (a prepared constant in prepared mode).
    pub(crate) fn recip(&self, e: &TExpr) -> TokenStream {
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
        match self.ty(e) {
            Ty::Const => quote!(D::from(#t)),
            Ty::Dyn => t,
        }
    }

    /// The binding of a parameter-only `let`: an `f64` local, or in the parameter-derivative
    /// code a `D` local (a reference to a `let` is a `D` value there, [`Emitter::ty`]).
    fn const_let(&self, n: proc_macro2::Ident, e: &TExpr) -> TokenStream {
        if self.params_dual {
            let e = self.dyn_expr(e);
            quote!(let #n: D = #e;)
        } else {
            let e = self.expr(e);
            quote!(let #n: f64 = #e;)
        }
    }

    /// `let`s that depend on parameters only, as f64 locals (dependency order; `D` locals in
    /// the parameter-derivative code).
    pub fn const_prelude(&self) -> TokenStream {
        let m = self.m;
        let mut out = TokenStream::new();
        for q in &m.order {
            if let Quantity::Let(i) = q {
                let l = &m.lets[*i];
                if l.expr.ty == Ty::Const {
                    let n = format_ident!("__l_{}", l.name);
                    out.extend(self.const_let(n, &l.expr));
                }
            }
        }
        out
    }

    /// State bindings and every let / contact in dependency order (inside a generic fn over D).
    /// `fractions`: compute every contact's fraction output (`outputs`, hints); otherwise only
    /// those the other quantities refer to (the force code).
    pub fn dyn_prelude(&self, fractions: bool) -> TokenStream {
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
                    out.extend(match l.expr.ty {
                        Ty::Const => {
                            let t = self.const_let(n, &l.expr);
                            self.name_slot(&l.expr.key(), &l.name.to_string());
                            t
                        }
                        Ty::Dyn => {
                            let e = self.expr(&l.expr);
                            quote!(let #n: D = #e;)
                        }
                    });
                }
                Quantity::Contact(c) => {
                    let with = fractions || self.fraction_referenced(*c);
                    out.extend(self.contact(*c, with))
                }
            }
        }
        out
    }
}
