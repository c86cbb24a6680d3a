//! The static descriptions of a model: `fn dofs` (the DOF and state table in state order),
//! `fn output_info` and `fn default_toml` (the embedded defaults file, or a composite's
//! resolved defaults text).

use super::expr::Emitter;
use crate::ast::{public_name, DofKindKw};
use proc_macro2::TokenStream;
use quote::quote;

impl Emitter<'_> {
    /// `fn dofs`, `fn output_info` and `fn default_toml`.
    pub(crate) fn table_fns(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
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
        quote! {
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
        }
    }
}
