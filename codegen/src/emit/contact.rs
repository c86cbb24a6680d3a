//! Contact patches (paper Eqs. 3–14): the stress polynomial integrated over the annulus in
//! closed form, its parameter-only constants (radii, A_k = π(R_o^k − R_i^k), stress atoms), the
//! relative displacement and velocity of Eqs. 5–6, the outputs F_n, M_b, T, and
//! `min_contact_compression`. Everything a contact mode emits lives here.

use super::expr::{dual_path, lit, safe_tanh, signed_sum, Emitter};
use crate::ir::{Ref, TExpr};
use crate::symbolic::annulus::{self, Integrals};
use crate::symbolic::cut;
use crate::symbolic::poly::{Atom, Coef, Poly, Rational};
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
    /// Stress polynomial (with its atom table) and closed-form integrals of contact `ci`.
    pub(crate) fn contact_integrals(&self, ci: usize) -> (AtomTable, Integrals) {
        let c = &self.m.contacts[ci];
        let mut atoms = AtomTable::default();
        let poly = stress_poly(&c.stress, &mut atoms).expect("checked in lowering");
        let integ = annulus::integrate(&poly);
        (atoms, integ)
    }

    /// The parameter-only constants of contact `ci`: the radii, the annulus constants
    /// `A_k = π (R_o^k − R_i^k)` and the stress coefficients' atoms.
    pub(crate) fn contact_consts(
        &self,
        ci: usize,
        atoms: &AtomTable,
        integ: &Integrals,
    ) -> TokenStream {
        let c = &self.m.contacts[ci];
        let id = ci;
        let ri = format_ident!("__ri_{}", id);
        let ro = format_ident!("__ro_{}", id);
        if self.is_params_dual() {
            // the same constants as `D` values of the parameters (derivatives in the radii
            // and the stress coefficients)
            let dual = dual_path();
            let (eri, ero) = (self.dyn_expr(&c.r_in), self.dyn_expr(&c.r_out));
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

    /// Whether anything but the outputs refers to the fraction output of contact `ci` (then
    /// the force code computes it too).
    pub(crate) fn fraction_referenced(&self, ci: usize) -> bool {
        let m = self.m;
        let r = Ref::Out(ci, 3);
        m.contacts[ci].fraction.is_some()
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
                        Atom::Area(_) => from.extend([&c.r_in, &c.r_out]),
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
        let with_fraction = with_fraction && c.fraction.is_some();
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
        let frac_bind = match (&c.fraction, with_fraction) {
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

    /// `Some(min over the patches of a ± R_o |b|)` (`op`: `+` or `-`), with the constant prelude.
    fn min_over_patches(&self, op: TokenStream) -> TokenStream {
        let cpre = self.const_prelude();
        let parts = self.m.contacts.iter().map(|c| {
            let ro = self.expr(&c.r_out);
            let (sx, sy) = c.stator;
            let (rx, ry) = c.rotor;
            quote!({
                let a: f64 = state[#sx] - state[#rx];
                let b: f64 = state[#sy] - state[#ry];
                a #op (#ro) * b.abs()
            })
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
