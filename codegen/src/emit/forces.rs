//! The force code: `fn forces` (paper Eq. 29's right-hand side `−C q̇ − K q + F_nonlinear` and
//! the first-order rates), `fn prepare` (the parameter-only constants, once per parameter set)
//! with `fn prepared_info` (the `let` and the parameters each comes from) and
//! `fn forces_prepared` (the same code reading them).

use super::expr::{dual_path, safe_tanh, signed_sum, Emitter};
use crate::ast::public_name;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

impl Emitter<'_> {
    /// The body shared by `forces`, `forces_prepared` and `forces_params`
    /// ([`crate::emit::param_derivatives`]).
    pub(crate) fn forces_body(&self) -> TokenStream {
        let m = self.m;
        let pre = self.dyn_prelude(false);
        let mut body = TokenStream::new();
        for (name, mat) in [("K", &m.stiffness), ("C", &m.damping)] {
            for ((i, j), t) in &mat.entries {
                let n = format_ident!("__{}_{}_{}", name, i, j);
                if self.is_params_dual() {
                    let e = self.matrix_entry(t);
                    body.extend(quote!(let #n: D = #e;));
                    continue;
                }
                let plain = Emitter::new(self.m).matrix_entry(t);
                let from: Vec<&_> = t.iter().map(|(_, e)| e).collect();
                let e = self.slot(format!("{name} {plain}"), plain, &from);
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

    /// `fn forces`, `fn prepare`, `fn prepared_info` and `fn forces_prepared`.
    pub(crate) fn force_fns(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let dual = dual_path();
        let (n2, n1) = (m.n2(), m.n1());
        let ns = 2 * n2 + n1;
        let cpre = self.const_prelude();
        let forces = self.forces_body();
        // forces_prepared: the same code with parameter-only expressions read from `prepare`
        let pe = Emitter::prepared(m);
        let forces_pc = pe.forces_body();
        let slots = pe.take_slots();
        let n_slots = slots.len();
        let slot_values = slots.iter().map(|s| &s.plain);
        let slot_infos = slots.iter().map(|s| {
            let name = match &s.name {
                Some(n) => quote!(::core::option::Option::Some(#n)),
                None => quote!(::core::option::Option::None),
            };
            let params = s
                .params
                .iter()
                .map(|&i| public_name(&m.params[i].name.to_string()));
            quote!(#rt::PreparedInfo { name: #name, params: &[#(#params),*] },)
        });
        let contact_consts = (0..m.contacts.len()).map(|ci| self.contact_consts_of(ci));
        quote! {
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
            fn prepared_info() -> &'static [#rt::PreparedInfo] {
                const INFO: &[#rt::PreparedInfo] = &[#(#slot_infos)*];
                INFO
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
        }
    }
}
