//! The code that parameter derivatives need: `fn forces_params` (the force code of
//! [`crate::emit::forces`] with parameter `k` read as `pv[k]`, a value of the dual type `D`) and
//! `fn mass_matrix_params` (the whole mass matrix M in `D`). With the infinitesimal parts of
//! `pv` set, the dual parts of the results are the derivatives in the parameters — through the
//! K and C entries, the `let`s, the Coulomb terms, the contact integrals (full and partial, the
//! radii included) and the masses — and with `pv` the parameters' values the results are those
//! of `forces` and `mass_matrix` (the same operations in the same order).
//!
//! A contact's `mode` parameter is a discrete selector: it chooses the contact law from `p` and
//! has no derivative (`ParamSet::is_differentiable`).

use super::expr::{dual_path, Emitter};
use proc_macro2::TokenStream;
use quote::quote;

impl Emitter<'_> {
    /// `fn forces_params` and `fn mass_matrix_params` (`self` is the plain emitter; the bodies
    /// come from [`Emitter::params_dual`]).
    pub(crate) fn param_derivative_fns(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let dual = dual_path();
        let (n2, n1) = (m.n2(), m.n1());
        let ns = 2 * n2 + n1;
        let np = m.params.len();
        let pe = Emitter::params_dual(m);
        let forces = pe.forces_body();
        let mass = pe.full_mass();
        let cpre = pe.const_prelude();
        let sets = mass.entries.iter().map(|((i, j), t)| {
            let idx = i * n2 + j;
            let e = pe.matrix_entry(t);
            quote!(out[#idx] = #e;)
        });
        let nn = n2 * n2;
        quote! {
            fn forces_params<D: #dual<Primitive = f64> + Copy>(
                p: &Self::Params,
                pv: &[D],
                regime: #rt::Regime,
                state: &[D],
                force: &mut [D],
                rate: &mut [D],
            ) {
                assert_eq!(pv.len(), #np, "pv must have one entry per parameter (ParamSet::info order)");
                assert_eq!(state.len(), #ns, "state must have N_STATE entries");
                assert_eq!(force.len(), #n2, "force buffer must have n2 entries");
                assert_eq!(rate.len(), #n1, "rate buffer must have n1 entries");
                #forces
            }
            fn mass_matrix_params<D: #dual<Primitive = f64> + Copy>(
                p: &Self::Params,
                pv: &[D],
                out: &mut [D],
            ) {
                assert_eq!(pv.len(), #np, "pv must have one entry per parameter (ParamSet::info order)");
                assert_eq!(out.len(), #nn, "matrix buffer must have n2*n2 entries");
                for o in out.iter_mut() { *o = D::from(0.0f64); }
                #cpre
                #(#sets)*
            }
        }
    }
}
