//! `fn outputs`: every `let` and contact output at a state, in declaration order.

use super::expr::{dual_path, Emitter};
use crate::ir::{Ref, Ty};
use proc_macro2::TokenStream;
use quote::quote;

impl Emitter<'_> {
    /// `fn outputs`.
    pub(crate) fn outputs_fn(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let dual = dual_path();
        let ns = 2 * m.n2() + m.n1();
        let dpre = self.dyn_prelude(true);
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
        quote! {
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
        }
    }
}
