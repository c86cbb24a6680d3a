//! Stub items for a model text with errors (thiserror's `fallback` approach): beside the
//! `compile_error!`s, the model struct, its parameter struct (with every parameter field the
//! text declares) and `impl ParamSet` / `impl Model` with bodies that are never run, so code
//! naming `Model`, `ModelParams` or their fields still type-checks and the model's own errors
//! are the only ones reported. An `export`ed model's component macro expands to stubs of the
//! composite (no second report of the component's errors).

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// What the stubs are made from: whatever of the model item could be parsed.
#[derive(Clone, Debug)]
pub struct Stub {
    pub vis: syn::Visibility,
    pub ident: Ident,
    /// The model's command-line name (empty if unknown).
    pub name: String,
    /// Parameter fields (internal identifiers, duplicates removed).
    pub params: Vec<Ident>,
    /// `export MACRO;`: a component macro expanding to the composite's stubs.
    pub export: Option<Ident>,
    /// A component-only model: only its component macro is emitted (no model items).
    pub component_only: bool,
}

impl Stub {
    /// A stub with no parameter fields.
    pub fn new(vis: syn::Visibility, ident: Ident) -> Stub {
        Stub {
            vis,
            ident,
            name: String::new(),
            params: Vec::new(),
            export: None,
            component_only: false,
        }
    }

    /// Add parameter fields, skipping names already present.
    pub fn with_params<'a>(mut self, names: impl IntoIterator<Item = &'a Ident>) -> Stub {
        for n in names {
            if !self.params.iter().any(|p| p == n) {
                self.params.push(n.clone());
            }
        }
        self
    }

    /// The stub items.
    pub fn items(&self) -> TokenStream {
        let rt = quote!(::squeal_runtime);
        let dual: TokenStream = quote!(::squeal_runtime::num_dual::DualNum);
        let (vis, ident, name) = (&self.vis, &self.ident, &self.name);
        let params_ident = format_ident!("{}Params", ident);
        let fields = &self.params;
        let never = quote!(::core::unreachable!(
            "the model text of `{}` has compile errors",
            ::core::stringify!(#ident)
        ));
        let export = self.export.as_ref().map(|mac| {
            quote! {
                #[doc(hidden)]
                #[allow(unused_macros)]
                macro_rules! #mac {
                    ($($composite:tt)*) => {
                        ::squeal_model_dsl::model! { __failed_component $($composite)* }
                    };
                }
                #[allow(unused_imports)]
                pub(crate) use #mac;
            }
        });
        if self.component_only {
            return export.unwrap_or_default();
        }
        quote! {
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            #vis struct #ident;

            #[derive(Clone, Debug, Default, PartialEq, ::squeal_runtime::serde::Serialize, ::squeal_runtime::serde::Deserialize)]
            #[serde(crate = "::squeal_runtime::serde", default)]
            #[allow(non_snake_case)]
            #vis struct #params_ident {
                #(pub #fields: f64,)*
            }

            #[allow(non_snake_case, unused_variables, clippy::all)]
            impl #rt::ParamSet for #params_ident {
                const MODEL: &'static str = #name;
                fn info() -> &'static [#rt::ParamInfo] { #never }
                fn get(&self, name: &str) -> ::core::option::Option<f64> { #never }
                fn get_mut(&mut self, name: &str) -> ::core::option::Option<&mut f64> { #never }
                fn validate(&self) -> ::core::result::Result<(), ::std::vec::Vec<::std::string::String>> { #never }
            }

            #[allow(non_snake_case, unused_variables, clippy::all)]
            impl #rt::Model for #ident {
                type Params = #params_ident;
                const NAME: &'static str = #name;
                const DOC: &'static str = "";
                const N2: usize = 0;
                const N1: usize = 0;
                fn dofs() -> &'static [#rt::DofInfo] { #never }
                fn output_info() -> &'static [#rt::OutputInfo] { #never }
                fn default_toml() -> ::core::option::Option<&'static str> { #never }
                fn initial_state(p: &Self::Params, state: &mut [f64]) { #never }
                fn mass_diag(p: &Self::Params, out: &mut [f64]) { #never }
                fn stiffness_matrix(p: &Self::Params, out: &mut [f64]) { #never }
                fn damping_matrix(p: &Self::Params, out: &mut [f64]) { #never }
                fn forces<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    regime: #rt::Regime,
                    state: &[D],
                    force: &mut [D],
                    rate: &mut [D],
                ) { #never }
                fn outputs<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    regime: #rt::Regime,
                    state: &[D],
                    out: &mut [D],
                ) { #never }
                fn min_contact_compression(p: &Self::Params, state: &[f64]) -> ::core::option::Option<f64> { #never }
                fn forces_params<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    pv: &[D],
                    regime: #rt::Regime,
                    state: &[D],
                    force: &mut [D],
                    rate: &mut [D],
                ) { #never }
                fn mass_matrix_params<D: #dual<Primitive = f64> + Copy>(
                    p: &Self::Params,
                    pv: &[D],
                    out: &mut [D],
                ) { #never }
            }

            #export
        }
    }
}

/// The `[pub] model IDENT` of the last top-level model item of unparsable model text (after
/// any `component` items), so that even a syntax error gets its stubs (none if that item is a
/// `component`: a component-only model has no model items).
pub fn scan(input: &TokenStream) -> Option<Stub> {
    use proc_macro2::TokenTree;
    let toks: Vec<TokenTree> = input.clone().into_iter().collect();
    let mut found = None;
    for (i, t) in toks.iter().enumerate() {
        let TokenTree::Ident(kw) = t else { continue };
        if kw != "model" {
            continue;
        }
        let Some(TokenTree::Ident(ident)) = toks.get(i + 1) else {
            continue;
        };
        let is_pub = matches!(i.checked_sub(1).and_then(|j| toks.get(j)), Some(TokenTree::Ident(p)) if p == "pub");
        let vis: syn::Visibility = if is_pub {
            syn::parse_quote!(pub)
        } else {
            syn::Visibility::Inherited
        };
        // back over `pub` and doc attributes (`# [doc = ..]`) to a `component` keyword
        let mut j = i;
        while j > 0 {
            match &toks[j - 1] {
                TokenTree::Ident(p) if p == "pub" => j -= 1,
                TokenTree::Group(_)
                    if j >= 2
                        && matches!(&toks[j - 2], TokenTree::Punct(h) if h.as_char() == '#') =>
                {
                    j -= 2
                }
                _ => break,
            }
        }
        let mut s = Stub::new(vis, ident.clone());
        s.component_only = matches!(j.checked_sub(1).map(|k| &toks[k]), Some(TokenTree::Ident(c)) if c == "component");
        found = Some(s);
    }
    found
}
