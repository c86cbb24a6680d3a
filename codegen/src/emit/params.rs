//! The parameter set: `struct <Model>Params` (serde, one `pub f64` per parameter, docs with
//! units), its `Default` (the model text's defaults) and `impl ParamSet` (`info`, `get`,
//! `get_mut`, `named_values` of contact-law parameters, `validate` with the sign constraints,
//! the contact-law values and the `check` clauses).

use super::expr::{lit, Emitter};
use crate::ast::{public_name, CmpOp, ConstraintKw};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

impl Emitter<'_> {
    /// The parameter struct, its `Default` and its `ParamSet` implementation.
    pub(crate) fn params_items(&self) -> TokenStream {
        let m = self.m;
        let vis = &m.vis;
        let ident = &m.ident;
        let params_ident = format_ident!("{}Params", ident);
        let fields = m.params.iter().map(|p| {
            let n = &p.name;
            let d = format!(" {} [{}]", p.docs.join(" "), p.unit);
            let public = public_name(&n.to_string());
            if *n == public {
                quote!(#[doc = #d] pub #n: f64,)
            } else {
                quote!(#[doc = #d] #[serde(rename = #public)] pub #n: f64,)
            }
        });
        let defaults = m.params.iter().map(|p| {
            let n = &p.name;
            let v = lit(p.default);
            quote!(#n: #v,)
        });
        let param_set = self.param_set_impl();
        quote! {
            #[doc = ::core::concat!(" Parameters of [`", ::core::stringify!(#ident), "`] (units in brackets).")]
            #[derive(Clone, Debug, PartialEq, ::squeal_runtime::serde::Serialize, ::squeal_runtime::serde::Deserialize)]
            #[serde(crate = "::squeal_runtime::serde", deny_unknown_fields, default)]
            #[allow(non_snake_case)]
            #vis struct #params_ident {
                #(#fields)*
            }

            impl ::core::default::Default for #params_ident {
                fn default() -> Self {
                    Self { #(#defaults)* }
                }
            }

            #param_set
        }
    }

    fn param_set_impl(&self) -> TokenStream {
        let m = self.m;
        let rt = quote!(::squeal_runtime);
        let params_ident = format_ident!("{}Params", m.ident);
        let infos = m.params.iter().map(|p| {
            let n = public_name(&p.name.to_string());
            let u = &p.unit;
            let d = p.docs.join(" ");
            let v = lit(p.default);
            let c = match p.constraint {
                ConstraintKw::Finite => quote!(#rt::Constraint::Finite),
                ConstraintKw::Positive => quote!(#rt::Constraint::Positive),
                ConstraintKw::NonNeg => quote!(#rt::Constraint::NonNegative),
            };
            quote!(#rt::ParamInfo { name: #n, unit: #u, doc: #d, default: #v, constraint: #c },)
        });
        let gets = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            quote!(#s => ::core::option::Option::Some(self.#n),)
        });
        let get_muts = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            quote!(#s => ::core::option::Option::Some(&mut self.#n),)
        });
        let fields_in_order: Vec<&proc_macro2::Ident> = m.params.iter().map(|p| &p.name).collect();
        let validate = self.validate_body();
        // contact-law parameters (`mode` of a contact): named values full = 0, partial = 1
        let mut mode_params: Vec<usize> = m.contacts.iter().filter_map(|c| c.mode).collect();
        mode_params.sort();
        mode_params.dedup();
        let named = mode_params.iter().map(|&i| {
            let s = public_name(&m.params[i].name.to_string());
            quote!(#s => &[("full", 0.0), ("partial", 1.0)],)
        });
        let instance_names = &m.instances;
        let model_name = &m.name;
        let lints = super::lints();
        quote! {
            #lints
            impl #rt::ParamSet for #params_ident {
                const MODEL: &'static str = #model_name;
                fn instances() -> &'static [&'static str] {
                    &[#(#instance_names),*]
                }
                fn named_values(name: &str) -> &'static [(&'static str, f64)] {
                    match name { #(#named)* _ => &[] }
                }
                fn values(&self) -> ::std::vec::Vec<f64> {
                    ::std::vec![#(self.#fields_in_order),*]
                }
                fn info() -> &'static [#rt::ParamInfo] {
                    const INFO: &[#rt::ParamInfo] = &[#(#infos)*];
                    INFO
                }
                fn get(&self, name: &str) -> ::core::option::Option<f64> {
                    match name { #(#gets)* _ => ::core::option::Option::None }
                }
                fn get_mut(&mut self, name: &str) -> ::core::option::Option<&mut f64> {
                    match name { #(#get_muts)* _ => ::core::option::Option::None }
                }
                fn validate(&self) -> ::core::result::Result<(), ::std::vec::Vec<::std::string::String>> {
                    #validate
                }
            }
        }
    }

    /// Body of `validate`: every sign constraint, then every `check` clause, all violations
    /// collected.
    fn validate_body(&self) -> TokenStream {
        let m = self.m;
        let sign_checks = m.params.iter().map(|p| {
            let n = &p.name;
            let s = public_name(&n.to_string());
            let u = &p.unit;
            let cons = match p.constraint {
                ConstraintKw::Finite => quote!(),
                ConstraintKw::Positive => quote!(else if !(v > 0.0) {
                    errs.push(::std::format!("parameter `{}` = {} {} must be positive", #s, v, #u));
                }),
                ConstraintKw::NonNeg => quote!(else if !(v >= 0.0) {
                    errs.push(::std::format!("parameter `{}` = {} {} must be zero or positive", #s, v, #u));
                }),
            };
            quote!({
                let v: f64 = self.#n;
                if !v.is_finite() {
                    errs.push(::std::format!("parameter `{}` = {} is not a finite number", #s, v));
                } #cons
            })
        });
        // a contact's `mode` parameter is 0 (full contact) or 1 (compression-only)
        let mut mode_checks = Vec::new();
        for (i, p) in m.params.iter().enumerate() {
            let users: Vec<String> = m
                .contacts
                .iter()
                .filter(|c| c.mode == Some(i))
                .map(|c| format!("`{}`", public_name(&c.name.to_string())))
                .collect();
            if users.is_empty() {
                continue;
            }
            let n = &p.name;
            let s = public_name(&n.to_string());
            let users = users.join(", ");
            mode_checks.push(quote!({
                let v: f64 = self.#n;
                if v.is_finite() && v != 0.0 && v != 1.0 {
                    errs.push(::std::format!(
                        "parameter `{}` = {} selects the contact law of contact {}: it must be 0 (full, the whole annulus) or 1 (partial, compression only); `--set {}=full` / `partial` also work",
                        #s, v, #users, #s
                    ));
                }
            }));
        }
        let cpre = self.const_prelude();
        let checks = m.checks.iter().map(|c| {
            let l = self.expr(&c.lhs);
            let r = self.expr(&c.rhs);
            let op = match c.op {
                CmpOp::Lt => quote!(<),
                CmpOp::Le => quote!(<=),
                CmpOp::Gt => quote!(>),
                CmpOp::Ge => quote!(>=),
            };
            let msg = &c.msg;
            let text = &c.text;
            let vals = c.params.iter().map(|i| {
                let p = &m.params[*i];
                let n = &p.name;
                let s = format!("{} = {{}} {}", public_name(&n.to_string()), p.unit);
                quote!(::std::format!(#s, p.#n))
            });
            quote!(
                if !((#l) #op (#r)) {
                    let vals: ::std::vec::Vec<::std::string::String> = ::std::vec![#(#vals),*];
                    errs.push(::std::format!("{}: requires `{}`, but {}", #msg, #text, vals.join(", ")));
                }
            )
        });
        quote! {
            let mut errs: ::std::vec::Vec<::std::string::String> = ::std::vec::Vec::new();
            #(#sign_checks)*
            #(#mode_checks)*
            let p = self;
            #cpre
            #(#checks)*
            if errs.is_empty() { ::core::result::Result::Ok(()) } else { ::core::result::Result::Err(errs) }
        }
    }
}
