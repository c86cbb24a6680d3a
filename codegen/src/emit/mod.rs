//! Emission of the generated items with `quote`, one module per thing emitted:
//!
//! * [`expr`] — expressions (`f64` or dual `D`), prepared-constant slots, the preludes;
//! * [`params`] — the parameter struct and `impl ParamSet`;
//! * [`tables`] — `dofs`, `output_info`, `default_toml`;
//! * [`matrices`] — `initial_state`, `mass_diag`, `stiffness_matrix`, `damping_matrix`;
//! * [`forces`] — `forces`, `prepare`, `forces_prepared`;
//! * [`contact`] — the contact integrals and `min_contact_compression`;
//! * [`outputs`] — `outputs`;
//! * [`param_derivatives`] — `forces_params`, `mass_matrix_params` (parameters as dual numbers);
//! * [`analysis`] — `analysis`, `hint_sides`;
//! * [`fallback`] — the stub items emitted when the model text has errors.
//!
//! This module assembles them into the model struct, the parameter items and `impl Model`.

pub mod analysis;
pub mod contact;
pub mod expr;
pub mod fallback;
pub mod forces;
pub mod matrices;
pub mod outputs;
pub mod param_derivatives;
pub mod params;
pub mod tables;

pub use expr::Emitter;

use proc_macro2::TokenStream;
use quote::quote;

/// The lints allowed on the generated impls (generated names follow the model text).
pub(crate) fn lints() -> TokenStream {
    quote!(#[allow(non_snake_case, unused_variables, unused_parens, clippy::all, clippy::pedantic)])
}

impl Emitter<'_> {
    /// All generated items: the model struct, the parameter items and `impl Model`.
    pub fn items(&self) -> TokenStream {
        let m = self.m;
        let ident = &m.ident;
        let vis = &m.vis;
        let docs = &m.docs;
        let params = self.params_items();
        let model_impl = self.model_impl();
        quote! {
            #(#[doc = #docs])*
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            #vis struct #ident;

            #params

            #model_impl
        }
    }

    fn model_impl(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let ident = &m.ident;
        let params_ident = quote::format_ident!("{}Params", ident);
        let name = &m.name;
        let doc = m.docs.first().cloned().unwrap_or_default();
        let (n2, n1) = (m.n2(), m.n1());
        let tables = self.table_fns();
        let matrices = self.matrix_fns();
        let forces = self.force_fns();
        let outputs = self.outputs_fn();
        let mcc = self.min_contact_compression_fn();
        let contact_state = self.contact_state_fns();
        let analysis = self.analysis_fns();
        let param_derivatives = self.param_derivative_fns();
        let lints = lints();
        quote! {
            #lints
            impl #rt::Model for #ident {
                type Params = #params_ident;
                const NAME: &'static str = #name;
                const DOC: &'static str = #doc;
                const N2: usize = #n2;
                const N1: usize = #n1;

                #tables
                #matrices
                #forces
                #outputs
                #mcc
                #contact_state
                #analysis
                #param_derivatives
            }
        }
    }
}
