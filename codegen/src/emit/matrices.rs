//! The constant matrices of paper Eq. 29 and the nominal state: `fn initial_state` (the `init`
//! clauses), `fn mass_diag` (M), `fn stiffness_matrix` (K) and `fn damping_matrix` (C), the
//! last two written sparsely (only structurally non-zero entries).

use super::expr::{signed_sum, Emitter};
use crate::ir::{Matrix, TExpr};
use proc_macro2::TokenStream;
use quote::quote;

impl Emitter<'_> {
    /// A matrix entry `±e₁ ± e₂ …` as `f64` code.
    pub(crate) fn matrix_entry(&self, terms: &[(bool, TExpr)]) -> TokenStream {
        signed_sum(
            terms.iter().map(|(n, e)| (*n, self.expr(e))).collect(),
            quote!(0.0f64),
        )
    }

    fn matrix_fn(&self, mat: &Matrix) -> TokenStream {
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

    /// `fn initial_state`, `fn mass_diag`, `fn stiffness_matrix` and `fn damping_matrix`.
    pub(crate) fn matrix_fns(&self) -> TokenStream {
        let m = self.m;
        let n2 = m.n2();
        let ns = 2 * n2 + m.n1();
        let cpre = self.const_prelude();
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
        quote! {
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
        }
    }
}
