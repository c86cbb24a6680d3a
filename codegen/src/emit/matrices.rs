//! The constant matrices of paper Eq. 29 and the nominal state: `fn initial_state` (the `init`
//! clauses), `fn mass_diag` (M), `fn stiffness_matrix` (K) and `fn damping_matrix` (C), the
//! last two written sparsely (only structurally non-zero entries); with consistent-mass beams
//! also `fn mass_matrix` (the whole M) and `MASS_DIAGONAL = false`.

use super::expr::{signed_sum, Emitter};
use crate::ir::{Matrix, TExpr};
use proc_macro2::TokenStream;
use quote::quote;

impl Emitter<'_> {
    /// A matrix entry `±e₁ ± e₂ …` as `f64` code.
    /// In the parameter-derivative code a `D` value (every term lifted to `D`).
    pub(crate) fn matrix_entry(&self, terms: &[(bool, TExpr)]) -> TokenStream {
        if self.is_params_dual() {
            return signed_sum(
                terms.iter().map(|(n, e)| (*n, self.dyn_expr(e))).collect(),
                quote!(D::from(0.0f64)),
            );
        }
        signed_sum(
            terms.iter().map(|(n, e)| (*n, self.expr(e))).collect(),
            quote!(0.0f64),
        )
    }

    /// The whole mass matrix M: the `mass` lines on the diagonal (first in each diagonal sum,
    /// the order of `mass_diag`) plus the beams' consistent mass matrices.
    pub(crate) fn full_mass(&self) -> Matrix {
        let m = self.m;
        let mut full = m.beam_mass.clone();
        for (i, e) in m.mass.iter().enumerate() {
            full.entries
                .entry((i, i))
                .or_default()
                .insert(0, (false, e.clone()));
        }
        full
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
        // M = diag(mass lines) + the beams' consistent mass matrices
        let masses = m.mass.iter().enumerate().map(|(i, e)| {
            // the same sum, in the same order, as the diagonal of `mass_matrix` below
            let e = match m.beam_mass.entries.get(&(i, i)) {
                None => self.expr(e),
                Some(t) => {
                    let mut terms = vec![(false, e.clone())];
                    terms.extend(t.iter().cloned());
                    self.matrix_entry(&terms)
                }
            };
            quote!(out[#i] = #e;)
        });
        let kfn = self.matrix_fn(&m.stiffness);
        let cfn = self.matrix_fn(&m.damping);
        let full_mass = (!m.beam_mass.entries.is_empty()).then(|| {
            let mfn = self.matrix_fn(&self.full_mass());
            quote! {
                const MASS_DIAGONAL: bool = false;
                fn mass_matrix(p: &Self::Params, out: &mut [f64]) {
                    #mfn
                }
            }
        });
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
            #full_mass
        }
    }
}
