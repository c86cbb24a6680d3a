//! Contact patches (paper Eqs. 3–14): the stress polynomial integrated over the annulus in
//! closed form, its parameter-only constants (radii, A_k = π(R_o^k − R_i^k), stress atoms), the
//! relative displacement and velocity of Eqs. 5–6, the outputs F_n, M_b, T, and
//! `min_contact_compression`. Everything a contact mode emits lives here.

use super::expr::{dual_path, lit, safe_tanh, signed_sum, Emitter};
use crate::ir::{
    Contact, Ref, Shape, TExpr, OUT_FRACTION, OUT_FRICTION, OUT_MOMENT, OUT_MOMENT2, OUT_NORMAL,
    OUT_TORQUE,
};
use crate::symbolic::annulus::{self, Integrals};
use crate::symbolic::cut;
use crate::symbolic::poly::{Atom, Coef, Poly, Rational};
use crate::symbolic::shapes::{self, Geo, ShapeIntegrals};
use crate::symbolic::stress::{stress_poly, AtomTable};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

fn rational(r: Rational) -> TokenStream {
    let n = lit(r.num() as f64);
    if r.den() == 1 {
        n
    } else {
        let d = lit(r.den() as f64);
        quote!((#n / #d))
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

impl Emitter<'_> {
    /// The sign of the sliding speed in the friction terms of every contact shape: its
    /// regularisation tanh(s / eps) in the nonlinear regime, 1 in the linearized one (sliding
    /// at the operating point, docs/conventions.md), 1 without a declared `sliding`.
    fn sliding_sign(&self, c: &Contact) -> TokenStream {
        match &c.sliding {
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
        }
    }
}

impl Emitter<'_> {
    /// Stress polynomial (with its atom table) and closed-form integrals of annulus `ci`.
    pub(crate) fn contact_integrals(&self, ci: usize) -> (AtomTable, Integrals) {
        let c = &self.m.contacts[ci];
        let mut atoms = AtomTable::default();
        let poly = stress_poly(&c.stress, &mut atoms).expect("checked in lowering");
        let integ = annulus::integrate(&poly);
        (atoms, integ)
    }

    /// The radii of annulus `ci`.
    fn radii(&self, ci: usize) -> (&TExpr, &TExpr) {
        match &self.m.contacts[ci].shape {
            Shape::Annulus { r_in, r_out } => (r_in, r_out),
            _ => unreachable!("an annulus"),
        }
    }

    /// The parameter-only constants of contact `ci`, whatever its shape (in `prepare` and
    /// ahead of the contact's force code).
    pub(crate) fn contact_consts_of(&self, ci: usize) -> TokenStream {
        match self.m.contacts[ci].shape {
            Shape::Annulus { .. } => {
                let (atoms, integ) = self.contact_integrals(ci);
                self.contact_consts(ci, &atoms, &integ)
            }
            _ => {
                let (atoms, si) = self.shape_integrals(ci);
                self.shape_consts(ci, &atoms, &si)
            }
        }
    }

    /// The parameter-only constants of contact `ci`: the radii, the annulus constants
    /// `A_k = π (R_o^k − R_i^k)` and the stress coefficients' atoms.
    pub(crate) fn contact_consts(
        &self,
        ci: usize,
        atoms: &AtomTable,
        integ: &Integrals,
    ) -> TokenStream {
        let id = ci;
        let (r_in, r_out) = self.radii(ci);
        let ri = format_ident!("__ri_{}", id);
        let ro = format_ident!("__ro_{}", id);
        if self.is_params_dual() {
            // the same constants as `D` values of the parameters (derivatives in the radii
            // and the stress coefficients)
            let dual = dual_path();
            let (eri, ero) = (self.dyn_expr(r_in), self.dyn_expr(r_out));
            let mut out = quote!(let #ri: D = #eri; let #ro: D = #ero;);
            for k in integ.areas() {
                let a = format_ident!("__A{}_{}", k, id);
                let kk = Literal::i32_suffixed(k as i32);
                out.extend(quote!(
                    let #a: D = (#dual::powi(&#ro, #kk) - #dual::powi(&#ri, #kk)) * ::core::f64::consts::PI;
                ));
            }
            for (j, e) in atoms.exprs.iter().enumerate() {
                let n = format_ident!("__k{}_{}", j, id);
                let t = self.dyn_expr(e);
                out.extend(quote!(let #n: D = #t;));
            }
            return out;
        }
        let (eri, ero) = (self.expr(r_in), self.expr(r_out));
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

    /// Whether anything but the outputs refers to the fraction output of contact `ci` (then
    /// the force code computes it too).
    pub(crate) fn fraction_referenced(&self, ci: usize) -> bool {
        let m = self.m;
        let r = Ref::Out(ci, 3);
        m.contacts[ci].fraction().is_some()
            && (m.lets.iter().any(|l| l.expr.refers_to(r))
                || m.forces.iter().flatten().any(|e| e.refers_to(r))
                || m.rates.iter().any(|e| e.refers_to(r))
                || m.coulombs.iter().flatten().any(|c| {
                    [&c.force, &c.rate, &c.eps, &c.equiv]
                        .iter()
                        .any(|e| e.refers_to(r))
                })
                || m.contacts.iter().any(|c| {
                    c.friction.refers_to(r)
                        || c.sliding
                            .as_ref()
                            .is_some_and(|(s, e)| s.refers_to(r) || e.refers_to(r))
                }))
    }

    /// The contact integrals of contact `ci`: the closed forms over the whole annulus (Eqs.
    /// 7–13, any degree) and, with a `mode` parameter, the compression-only law over the part of
    /// the annulus in compression (docs/contact.md); `with_fraction`: also the fraction output.
    pub(crate) fn contact(&self, ci: usize, with_fraction: bool) -> TokenStream {
        if !matches!(self.m.contacts[ci].shape, Shape::Annulus { .. }) {
            return self.shape_contact(ci, with_fraction);
        }
        let c = &self.m.contacts[ci];
        let dual = dual_path();
        let (atoms, integ) = self.contact_integrals(ci);
        let id = ci;
        let (r_in, r_out) = self.radii(ci);
        let mut out = self.contact_consts(ci, &atoms, &integ);
        // relative displacement and velocity of Eqs. 5–6
        let vars = [
            format_ident!("__a_{}", id),
            format_ident!("__b_{}", id),
            format_ident!("__ad_{}", id),
            format_ident!("__bd_{}", id),
        ];
        let [a, b, ad, bd] = &vars;
        let (ka, kb) = (self.kinematic(ci, 0, false), self.kinematic(ci, 1, false));
        let (kad, kbd) = (self.kinematic(ci, 0, true), self.kinematic(ci, 1, true));
        out.extend(quote!(
            let #a: D = #ka;
            let #b: D = #kb;
            let #ad: D = #kad;
            let #bd: D = #kbd;
        ));
        let params_dual = self.is_params_dual();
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
                            Atom::Geo(_) => unreachable!("an annulus has no geometric moments"),
                        });
                    }
                    if params_dual {
                        // the atoms are `D` values: a rational factor second (`r·k = k·r`
                        // exactly), a rational alone lifted
                        if atoms_k.is_empty() {
                            let r = product(fs);
                            return (neg, quote!(D::from(#r)));
                        }
                        if fs.len() > 1 && mag != Rational::one() {
                            fs.swap(0, 1);
                        }
                    }
                    (neg, product(fs))
                })
                .collect();
            if params_dual {
                return signed_sum(terms, quote!(D::from(0.0f64)));
            }
            let plain = signed_sum(terms, quote!(0.0f64));
            // computed from the stress coefficients' atoms and the annulus radii it multiplies
            let mut from: Vec<&TExpr> = Vec::new();
            for atoms_k in cf.terms.keys() {
                for at in atoms_k {
                    match at {
                        Atom::Expr(j) => from.push(&atoms.exprs[*j]),
                        Atom::Area(_) => from.extend([r_in, r_out]),
                        Atom::Geo(_) => unreachable!("an annulus has no geometric moments"),
                    }
                }
            }
            self.slot(format!("contact {id}: {plain}"), plain, &from)
        };
        // a coefficient as a `D` value
        let coef_d = |c: TokenStream| -> TokenStream {
            if params_dual {
                c
            } else {
                quote!(D::from(#c))
            }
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
                        (false, coef_d(c))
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
            format_ident!("__l_{}", c.out(OUT_NORMAL)),
            format_ident!("__l_{}", c.out(OUT_MOMENT)),
            format_ident!("__l_{}", c.out(OUT_TORQUE)),
        ];
        let (pn, pm, pt) = (
            poly_d(&integ.normal),
            poly_d(&integ.moment),
            poly_d(&integ.torque),
        );
        let sgn = format_ident!("__sgn_{}", id);
        let sgn_e = self.sliding_sign(c);
        let mu = self.dyn_expr(&c.friction);
        let with_fraction = with_fraction && c.fraction().is_some();
        if c.mode.is_none() && !with_fraction {
            out.extend(quote!(
                // Eq. 7 (-> Eq. 11 for the cubic)
                let #on: D = #pn;
                // Eq. 10 with the sign of Eq. 12 (docs/errata.md)
                let #om: D = #pm;
                // Eq. 9 (-> Eq. 13, corrected 1/5 A5 term)
                let #sgn: D = #sgn_e;
                let #ot: D = #sgn * #mu * #pt;
            ));
            return out;
        }
        // The contact law chosen at run time (docs/contact.md): the full-contact closed forms
        // above, exactly as without a `mode`, or the compression-only law — the stress only
        // where x > 0, F_n = Σ p_k Y_k, M_b = Σ p_k Y_{k+1}, T/(sgn μ) = Σ p_k Z_k over the
        // cut-annulus moments Y_k, Z_k, with F̂n = Σ p_k y^k (y = r sinθ).
        let rt = quote!(::squeal_runtime);
        let ann = format_ident!("__ann_{}", id);
        let st = format_ident!("__st_{}", id);
        let tq = format_ident!("__tq_{}", id);
        let ri = format_ident!("__ri_{}", id);
        let ro = format_ident!("__ro_{}", id);
        let (ys, zs) = (format_ident!("__y_{}", id), format_ident!("__z_{}", id));
        let compression_only = match c.mode {
            Some(pi) => {
                let n = &self.m.params[pi].name;
                quote!((p.#n != 0.0))
            }
            None => quote!(false),
        };
        let partial = {
            let mut atoms2 = AtomTable::default();
            let poly = stress_poly(&c.stress, &mut atoms2).expect("checked in lowering");
            let pk = cut::y_expansion(&poly);
            let nt = pk.len() + 1; // Y_0 ..= Y_{deg+1}
            let names: Vec<_> = (0..pk.len())
                .map(|k| format_ident!("__p{}_{}", k, id))
                .collect();
            let defs = pk.iter().zip(&names).map(|(p, n)| {
                let e = poly_d(p);
                quote!(let #n: D = #e;)
            });
            let sum = |off: usize, tab: &proc_macro2::Ident| {
                let terms: Vec<(bool, TokenStream)> = names
                    .iter()
                    .enumerate()
                    .map(|(k, n)| {
                        let j = k + off;
                        (false, quote!(#n * #tab[#j]))
                    })
                    .collect();
                signed_sum(terms, quote!(D::from(0.0f64)))
            };
            let (sf, sm, st_) = (sum(0, &ys), sum(1, &ys), sum(0, &zs));
            let frac = if with_fraction {
                quote!(, #ys[0] / #ann.area())
            } else {
                quote!()
            };
            let moments = if params_dual {
                quote!(partial_moments::<#nt>)
            } else {
                quote!(partial_moments::<D, #nt>)
            };
            quote!({
                let (#ys, #zs) = #ann.#moments(#a, #b);
                #(#defs)*
                (#sf, #sm, #st_ #frac)
            })
        };
        let (zero_frac, full_frac) = if with_fraction {
            (
                quote!(, D::from(0.0f64)),
                quote!(, #ann.compressed_fraction(#a, #b)),
            )
        } else {
            (quote!(), quote!())
        };
        let frac_bind = match (c.fraction(), with_fraction) {
            (Some(f), true) => {
                let f = format_ident!("__l_{}", f);
                quote!(, #f)
            }
            _ => quote!(),
        };
        // in the parameter-derivative code the radii are `D` values (derivatives in them)
        let annulus = if params_dual {
            quote!(#rt::cut_annulus::DualAnnulus::<D>::new(#ri, #ro))
        } else {
            quote!(#rt::cut_annulus::Annulus::new(#ri, #ro))
        };
        out.extend(quote!(
            let #ann = #annulus;
            let #st = #ann.state(#a.re(), #b.re());
            let (#on, #om, #tq #frac_bind) = match (#compression_only, #st) {
                (true, #rt::cut_annulus::ContactState::Separated) => {
                    (D::from(0.0f64), D::from(0.0f64), D::from(0.0f64) #zero_frac)
                }
                (true, #rt::cut_annulus::ContactState::Partial) => #partial,
                // Eqs. 7, 10/12, 9 over the whole annulus (-> Eqs. 11–13 for the cubic)
                _ => (#pn, #pm, #pt #full_frac),
            };
            let #sgn: D = #sgn_e;
            let #ot: D = #sgn * #mu * #tq;
        ));
        out
    }

    /// `fn min_peak_contact_compression` (the minimum over the patches of `a + R_o |b|`, ≤ 0
    /// for a patch separated completely), `fn compression_only` (whether a patch's `mode`
    /// parameter selects the compression-only law) and `fn full_contact` (the parameters with
    /// every `mode` on the full law).
    pub(crate) fn contact_state_fns(&self) -> TokenStream {
        let m = self.m;
        let peak = if m.contacts.is_empty() {
            quote!()
        } else {
            let body = self.min_over_patches(quote!(+));
            quote!(
                fn min_peak_contact_compression(p: &Self::Params, state: &[f64]) -> ::core::option::Option<f64> {
                    #body
                }
            )
        };
        let modes: Vec<TokenStream> = m
            .contacts
            .iter()
            .filter_map(|c| c.mode)
            .map(|i| {
                let n = &m.params[i].name;
                quote!(p.#n != 0.0)
            })
            .collect();
        let mut mode_params: Vec<usize> = m.contacts.iter().filter_map(|c| c.mode).collect();
        mode_params.sort();
        mode_params.dedup();
        let resets = mode_params.iter().map(|&i| {
            let n = &m.params[i].name;
            quote!(q.#n = 0.0;)
        });
        let co = if modes.is_empty() {
            quote!()
        } else {
            quote!(
                fn compression_only(p: &Self::Params) -> bool {
                    false #(|| #modes)*
                }
                fn full_contact(p: &Self::Params) -> Self::Params {
                    let mut q = ::core::clone::Clone::clone(p);
                    #(#resets)*
                    q
                }
            )
        };
        quote!(#peak #co)
    }

    /// `Some(min over the patches of a ± R_o |b|)` (`op`: `+` or `-`), with the constant prelude;
    /// for a sector, line or point the least (`-`) or greatest (`+`) compression over it.
    fn min_over_patches(&self, op: TokenStream) -> TokenStream {
        let cpre = self.const_prelude();
        let rt = quote!(::squeal_runtime::contact_shapes);
        let parts = (0..self.m.contacts.len()).map(|ci| {
            let c = &self.m.contacts[ci];
            let kin = |k: usize| self.kinematic_f64(ci, k);
            // the least (`-`) or greatest (`+`) compression over the patch
            let pick = if op.to_string() == "+" {
                quote!(.1)
            } else {
                quote!(.0)
            };
            match &c.shape {
                Shape::Annulus { r_out, .. } => {
                    let ro = self.expr(r_out);
                    let (ka, kb) = (kin(0), kin(1));
                    quote!({
                        let a: f64 = #ka;
                        let b: f64 = #kb;
                        a #op (#ro) * b.abs()
                    })
                }
                Shape::Point => kin(0),
                Shape::Line { s1, s2 } => {
                    let (s1, s2) = (self.expr(s1), self.expr(s2));
                    let (ka, kb) = (kin(0), kin(1));
                    quote!(#rt::segment_extremes(#s1, #s2, #ka, #kb)#pick)
                }
                Shape::Sector {
                    r_in,
                    r_out,
                    th1,
                    th2,
                } => {
                    let [ri, ro, t1, t2] = [r_in, r_out, th1, th2].map(|e| self.expr(e));
                    let (ka, kb, kc) = (kin(0), kin(1), kin(2));
                    quote!(#rt::sector_extremes(#ri, #ro, #t1, #t2, #ka, #kb, #kc)#pick)
                }
            }
        });
        quote!(
            #cpre
            let mut min = f64::INFINITY;
            #( min = min.min(#parts); )*
            ::core::option::Option::Some(min)
        )
    }

    /// `fn min_contact_compression`: the minimum over the patches of `a − R_o |b|`.
    pub(crate) fn min_contact_compression_fn(&self) -> TokenStream {
        let m = self.m;
        let mcc = if m.contacts.is_empty() {
            quote!(::core::option::Option::None)
        } else {
            self.min_over_patches(quote!(-))
        };
        quote!(
            fn min_contact_compression(p: &Self::Params, state: &[f64]) -> ::core::option::Option<f64> {
                #mcc
            }
        )
    }
}

/// Sector, line and point contacts (model-dsl/README.md, "Pads, lines and points"): the
/// closed forms of codegen/src/symbolic/shapes.rs over the geometric moments of
/// `squeal_runtime::contact_shapes`, and for a line or point with a `mode` the
/// compression-only law.
impl Emitter<'_> {
    /// The member `k` (0 the normal translation, 1.. the tilts) of face `f` of contact `ci`.
    fn member(&self, ci: usize, f: usize, k: usize) -> Option<usize> {
        let face = &self.m.contacts[ci].faces[f];
        if k == 0 {
            face.normal
        } else {
            face.tilts.get(k - 1).copied().flatten()
        }
    }

    /// The difference of member `k` of the two faces, displacement or (`vel`) velocity, as a
    /// `D` value; `ground` is 0.
    fn kinematic(&self, ci: usize, k: usize, vel: bool) -> TokenStream {
        let id = |i: usize| {
            let n = &self.m.dofs[i].name;
            if vel {
                format_ident!("__v_{}", n)
            } else {
                format_ident!("__q_{}", n)
            }
        };
        match (self.member(ci, 0, k), self.member(ci, 1, k)) {
            (Some(i), Some(j)) => {
                let (i, j) = (id(i), id(j));
                quote!(#i - #j)
            }
            (Some(i), None) => {
                let i = id(i);
                quote!(#i)
            }
            (None, Some(j)) => {
                let j = id(j);
                quote!(-#j)
            }
            (None, None) => quote!(D::from(0.0f64)),
        }
    }

    /// [`Emitter::kinematic`] of the displacements in an `f64` state slice `state`.
    fn kinematic_f64(&self, ci: usize, k: usize) -> TokenStream {
        match (self.member(ci, 0, k), self.member(ci, 1, k)) {
            (Some(i), Some(j)) => quote!((state[#i] - state[#j])),
            (Some(i), None) => quote!(state[#i]),
            (None, Some(j)) => quote!((-state[#j])),
            (None, None) => quote!(0.0f64),
        }
    }

    /// The law's polynomial and atoms and the integrals of a sector, line or point.
    pub(crate) fn shape_integrals(&self, ci: usize) -> (AtomTable, ShapeIntegrals) {
        let c = &self.m.contacts[ci];
        let mut atoms = AtomTable::default();
        let poly = stress_poly(&c.stress, &mut atoms).expect("checked in lowering");
        let si = shapes::integrate(&poly, &c.shape);
        (atoms, si)
    }

    /// The parameter-only extent of a sector or line (radii, angles; ends).
    fn extent(&self, ci: usize) -> Vec<&TExpr> {
        match &self.m.contacts[ci].shape {
            Shape::Sector {
                r_in,
                r_out,
                th1,
                th2,
            } => vec![r_in, r_out, th1, th2],
            Shape::Line { s1, s2 } => vec![s1, s2],
            Shape::Annulus { r_in, r_out } => vec![r_in, r_out],
            Shape::Point => Vec::new(),
        }
    }

    /// The constants of a sector, line or point: the law's atoms `__k{j}` and the geometric
    /// moments `__G{g}` (`f64`, or `D` in the parameter-derivative code).
    fn shape_consts(&self, ci: usize, atoms: &AtomTable, si: &ShapeIntegrals) -> TokenStream {
        let id = ci;
        let rt = quote!(::squeal_runtime::contact_shapes);
        let pd = self.is_params_dual();
        let (ty, e): (TokenStream, Vec<TokenStream>) = if pd {
            (
                quote!(D),
                self.extent(ci).iter().map(|e| self.dyn_expr(e)).collect(),
            )
        } else {
            (
                quote!(f64),
                self.extent(ci).iter().map(|e| self.expr(e)).collect(),
            )
        };
        let mut out = TokenStream::new();
        for (j, ex) in atoms.exprs.iter().enumerate() {
            let n = format_ident!("__k{}_{}", j, id);
            let t = if pd { self.dyn_expr(ex) } else { self.expr(ex) };
            out.extend(quote!(let #n: #ty = #t;));
        }
        for (g, geo) in si.geo.iter().enumerate() {
            let n = format_ident!("__G{}_{}", g, id);
            let v = match *geo {
                Geo::Sector { cos, sin, w } => {
                    let (ri, ro, t1, t2) = (&e[0], &e[1], &e[2], &e[3]);
                    quote!(#rt::sector_moment::<#ty>(#ri, #ro, #t1, #t2, #cos, #sin, #w))
                }
                Geo::Segment { k } => {
                    let (s1, s2) = (&e[0], &e[1]);
                    quote!(#rt::segment_moment::<#ty>(#s1, #s2, #k))
                }
            };
            out.extend(quote!(let #n: #ty = #v;));
        }
        out
    }

    /// A coefficient of a sector, line or point polynomial: Σ rational · Π atoms (a prepared
    /// constant in prepared mode; a `D` value in the parameter-derivative code).
    fn shape_coef(&self, ci: usize, atoms: &AtomTable, cf: &Coef) -> TokenStream {
        let id = ci;
        let pd = self.is_params_dual();
        let terms: Vec<(bool, TokenStream)> = cf
            .terms
            .iter()
            .map(|(atoms_k, r)| {
                let neg = r.num() < 0;
                let mag = if neg { -*r } else { *r };
                let mut fs: Vec<TokenStream> = Vec::new();
                for at in atoms_k {
                    fs.push(match at {
                        Atom::Expr(j) => {
                            let n = format_ident!("__k{}_{}", j, id);
                            quote!(#n)
                        }
                        Atom::Geo(g) => {
                            let n = format_ident!("__G{}_{}", g, id);
                            quote!(#n)
                        }
                        Atom::Area(_) => unreachable!("only an annulus has A_k"),
                    });
                }
                // a rational factor last, so that a `D` atom comes first
                if mag != Rational::one() || fs.is_empty() {
                    let r = rational(mag);
                    if fs.is_empty() && pd {
                        fs.push(quote!(D::from(#r)));
                    } else {
                        fs.push(r);
                    }
                }
                (neg, product(fs))
            })
            .collect();
        if pd {
            return signed_sum(terms, quote!(D::from(0.0f64)));
        }
        let plain = signed_sum(terms, quote!(0.0f64));
        let mut from: Vec<&TExpr> = Vec::new();
        for atoms_k in cf.terms.keys() {
            for at in atoms_k {
                match at {
                    Atom::Expr(j) => from.push(&atoms.exprs[*j]),
                    Atom::Geo(_) => from.extend(self.extent(ci)),
                    Atom::Area(_) => {}
                }
            }
        }
        let c = self.slot(format!("contact {id}: {plain}"), plain, &from);
        quote!(D::from(#c))
    }

    /// A polynomial in (a, b, ȧ, ḃ, c, ċ) of a sector, line or point as a `D` expression.
    fn shape_poly(
        &self,
        ci: usize,
        atoms: &AtomTable,
        p: &Poly<6>,
        vars: &[proc_macro2::Ident; 6],
    ) -> TokenStream {
        let dual = dual_path();
        let terms: Vec<(bool, TokenStream)> = p
            .terms
            .iter()
            .map(|(e, cf)| {
                let c = self.shape_coef(ci, atoms, cf);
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
                    (false, c)
                } else {
                    let prod = product(fs);
                    (false, quote!((#prod * #c)))
                }
            })
            .collect();
        signed_sum(terms, quote!(D::from(0.0f64)))
    }

    /// The force code of a sector, line or point `ci`.
    fn shape_contact(&self, ci: usize, with_fraction: bool) -> TokenStream {
        let c = &self.m.contacts[ci];
        let id = ci;
        let rt = quote!(::squeal_runtime::contact_shapes);
        let (atoms, si) = self.shape_integrals(ci);
        let mut out = self.shape_consts(ci, &atoms, &si);
        let vars = [
            format_ident!("__a_{}", id),
            format_ident!("__b_{}", id),
            format_ident!("__ad_{}", id),
            format_ident!("__bd_{}", id),
            format_ident!("__c_{}", id),
            format_ident!("__cd_{}", id),
        ];
        // (variable, face member, velocity)
        let n_members = 1 + c.faces[0].tilts.len();
        for (v, k, vel) in [
            (&vars[0], 0, false),
            (&vars[1], 1, false),
            (&vars[2], 0, true),
            (&vars[3], 1, true),
            (&vars[4], 2, false),
            (&vars[5], 2, true),
        ] {
            let e = if k < n_members {
                self.kinematic(ci, k, vel)
            } else {
                quote!(D::from(0.0f64))
            };
            out.extend(quote!(let #v: D = #e;));
        }
        let [a, b, ..] = &vars;
        // every output is bound, declared or not (an undeclared one is unused)
        let local = |k: usize, tag: &str| match &c.outs[k] {
            Some(o) => format_ident!("__l_{}", o),
            None => format_ident!("__{}_{}", tag, id),
        };
        let (on, om, om2, otq, ofr, of) = (
            local(OUT_NORMAL, "fn"),
            local(OUT_MOMENT, "mo"),
            local(OUT_MOMENT2, "mo2"),
            local(OUT_TORQUE, "tq"),
            local(OUT_FRACTION, "fr"),
            local(OUT_FRICTION, "ff"),
        );
        let full = |k: usize| {
            si.out(k)
                .map(|p| self.shape_poly(ci, &atoms, p, &vars))
                .unwrap_or(quote!(D::from(0.0f64)))
        };
        let compression_only = match c.mode {
            Some(pi) => {
                let n = &self.m.params[pi].name;
                quote!((p.#n != 0.0))
            }
            None => quote!(false),
        };
        let zero = quote!(D::from(0.0f64));
        let one = quote!(D::from(1.0f64));
        let with_fraction = with_fraction && c.fraction().is_some();
        let sgn_e = self.sliding_sign(c);
        let mu = self.dyn_expr(&c.friction);
        let sgn = format_ident!("__sgn_{}", id);
        match &c.shape {
            Shape::Point => {
                let fnorm = full(OUT_NORMAL);
                // the law where x > 0; under the compression-only law nothing where x ≤ 0
                out.extend(quote!(
                    let #on: D = if #compression_only && !(#a.re() > 0.0) { #zero } else { #fnorm };
                ));
                if with_fraction {
                    out.extend(quote!(let #ofr: D = if #a.re() > 0.0 { #one } else { #zero };));
                }
            }
            Shape::Line { s1, s2 } => {
                let (fnorm, fmom) = (full(OUT_NORMAL), full(OUT_MOMENT));
                let ends = if self.is_params_dual() {
                    [self.dyn_expr(s1), self.dyn_expr(s2)]
                } else {
                    let (e1, e2) = (self.expr(s1), self.expr(s2));
                    [quote!(D::from(#e1)), quote!(D::from(#e2))]
                };
                let [e1, e2] = &ends;
                let st = format_ident!("__st_{}", id);
                let (lo, hi) = (format_ident!("__lo_{}", id), format_ident!("__hi_{}", id));
                let (s1v, s2v) = (format_ident!("__s1_{}", id), format_ident!("__s2_{}", id));
                // Σ P_k S_k and Σ P_k S_{k+1} over the compressed part [lo, hi]
                let pk: Vec<TokenStream> = si
                    .s_powers
                    .iter()
                    .map(|p| self.shape_poly(ci, &atoms, p, &vars))
                    .collect();
                let names: Vec<_> = (0..pk.len())
                    .map(|k| format_ident!("__p{}_{}", k, id))
                    .collect();
                let sums = |off: u32| {
                    let terms: Vec<(bool, TokenStream)> = names
                        .iter()
                        .enumerate()
                        .map(|(k, n)| {
                            let kk = k as u32 + off;
                            (false, quote!(#n * #rt::segment_moment::<D>(#lo, #hi, #kk)))
                        })
                        .collect();
                    signed_sum(terms, quote!(D::from(0.0f64)))
                };
                let (pn_, pm_) = (sums(0), sums(1));
                let frac_partial = quote!((#hi - #lo) / (#s2v - #s1v));
                let frac_full = quote!(match #st {
                    #rt::SegmentState::Full => #one,
                    #rt::SegmentState::Separated => #zero,
                    #rt::SegmentState::Partial => {
                        let (#lo, #hi) = #rt::compressed_segment::<D>(#s1v, #s2v, #a, #b);
                        #frac_partial
                    }
                });
                let (fr_bind, fr_zero, fr_part, fr_full) = if with_fraction {
                    (
                        quote!(, #ofr),
                        quote!(, #zero),
                        quote!(, #frac_partial),
                        quote!(, #frac_full),
                    )
                } else {
                    (quote!(), quote!(), quote!(), quote!())
                };
                if c.mode.is_none() && !with_fraction {
                    out.extend(quote!(
                        let #on: D = #fnorm;
                        let #om: D = #fmom;
                    ));
                } else {
                    out.extend(quote!(
                        let #s1v: D = #e1;
                        let #s2v: D = #e2;
                        let #st = #rt::segment_state(#s1v.re(), #s2v.re(), #a.re(), #b.re());
                        let (#on, #om #fr_bind) = match (#compression_only, #st) {
                            (true, #rt::SegmentState::Separated) => (#zero, #zero #fr_zero),
                            (true, #rt::SegmentState::Partial) => {
                                let (#lo, #hi) = #rt::compressed_segment::<D>(#s1v, #s2v, #a, #b);
                                #(let #names: D = #pk;)*
                                (#pn_, #pm_ #fr_part)
                            }
                            _ => (#fnorm, #fmom #fr_full),
                        };
                    ));
                }
            }
            Shape::Sector { .. } => {
                let [fnorm, fm1, fm2, ftq] =
                    [OUT_NORMAL, OUT_MOMENT, OUT_MOMENT2, OUT_TORQUE].map(full);
                out.extend(quote!(
                    let #on: D = #fnorm;
                    let #om: D = #fm1;
                    let #om2: D = #fm2;
                    let #sgn: D = #sgn_e;
                    let #otq: D = #sgn * #mu * #ftq;
                ));
                return out;
            }
            Shape::Annulus { .. } => unreachable!("the annulus has its own code"),
        }
        if c.outs[OUT_FRICTION].is_some() {
            out.extend(quote!(
                let #sgn: D = #sgn_e;
                let #of: D = #sgn * #mu * #on;
            ));
        }
        out
    }
}
