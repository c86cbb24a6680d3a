//! The squeal model compiler as a plain library (the `model!` proc macro is a thin wrapper).
//!
//! Pipeline: model text → [`parse`] into the [`ast`] (spans kept) → [`unroll`] (constants,
//! families, `for` blocks, conditions, sums) → [`compose`] (a composite's instances flattened
//! into one model) → [`check`] (semantic checks, errors collected in
//! [`ctxt::Ctxt`]) → [`ir`] (typed: parameter-only `f64` vs state-dependent `D`), with
//! [`symbolic`] (stress polynomials, closed-form annulus integrals) and [`assemble`] (K, C) →
//! [`emit`] (quote-based generation of the `Model` / `ParamSet` implementations). A model text
//! with errors yields the errors and stub items ([`emit::fallback`]).

pub mod assemble;
pub mod ast;
pub mod check;
pub mod compose;
pub mod ctxt;
pub mod defaults;
pub mod emit;
pub mod ir;
pub mod parse;
pub mod suggest;
pub mod symbolic;
pub mod unroll;

use proc_macro2::TokenStream;
use std::path::{Path, PathBuf};

/// The top-level key of a parameter file naming the model it is for (`model = "single_wheel"`).
pub const MODEL_KEY: &str = "model";

/// The first token of a `model!` input produced by the component macro of a component whose
/// own text failed to compile: only stubs are emitted (its errors are reported once, where the
/// component is compiled).
const FAILED_COMPONENT: &str = "__failed_component";

/// Expand the model text into the generated items; errors become `compile_error!` invocations
/// (all of them, each with its span) followed by stub items ([`emit::fallback`]), so that code
/// using the model reports no follow-up errors. Default files are resolved against the
/// `CARGO_MANIFEST_DIR` environment variable (the crate being compiled).
pub fn expand(input: TokenStream) -> TokenStream {
    if let Some(rest) = after_failed_component(&input) {
        return stub(&rest).map(|s| s.items()).unwrap_or_default();
    }
    match try_expand(input.clone()) {
        Ok(out) => out,
        Err(e) => {
            let mut out = e.to_compile_error();
            if let Some(s) = stub(&input) {
                out.extend(s.items());
            }
            out
        }
    }
}

/// [`expand`], returning the combined error instead of `compile_error!` tokens.
pub fn try_expand(input: TokenStream) -> syn::Result<TokenStream> {
    let dir = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    expand_in(input, dir.as_deref())
}

/// [`expand`] with an explicit manifest directory (`None`: the defaults file is not checked).
pub fn expand_in(input: TokenStream, manifest_dir: Option<&Path>) -> syn::Result<TokenStream> {
    let input: ast::Input = syn::parse2(input)?;
    let cx = ctxt::Ctxt::new();
    let out = compile(&input, manifest_dir, &cx);
    cx.check()?;
    out.ok_or_else(|| {
        syn::Error::new(
            input.model.ident.span(),
            "internal error: compilation failed without an error",
        )
    })
}

/// Compile a parsed input; `None` after recording errors in `cx`.
fn compile(
    input: &ast::Input,
    manifest_dir: Option<&Path>,
    cx: &ctxt::Ctxt,
) -> Option<TokenStream> {
    if !compose::is_composite(input) {
        let consts = unroll::constants(&input.model, &[], cx);
        let (decl, _) = unroll::unroll(&input.model, consts, &Default::default(), cx);
        if cx.has_errors() {
            return None;
        }
        let decl = &decl;
        let model = check::lower(decl, cx);
        if let (Some(dir), Some(lit)) = (manifest_dir, &decl.defaults) {
            defaults::check_file(decl, dir, lit, cx);
        }
        if cx.has_errors() {
            return None;
        }
        let mut out = emit::Emitter::new(&model?).items();
        if let Some(mac) = &decl.export {
            out.extend(component_macro(mac, &input.model_tokens));
        }
        return Some(out);
    }
    let mut decl = compose::flatten(input, cx)?;
    let instances: Vec<String> = input
        .model
        .instances
        .iter()
        .map(|i| i.name.to_string())
        .collect();
    let mut resolved = None;
    if let (Some(dir), Some(lit)) = (manifest_dir, decl.defaults.clone()) {
        resolved = defaults::resolve(&mut decl, &instances, dir, &lit, cx);
    }
    let model = check::lower(&decl, cx);
    if cx.has_errors() {
        return None;
    }
    let mut model = model?;
    model.resolved_defaults = resolved;
    model.instances = instances;
    Some(emit::Emitter::new(&model).items())
}

/// The input after a leading [`FAILED_COMPONENT`] marker, if it has one.
fn after_failed_component(input: &TokenStream) -> Option<TokenStream> {
    let mut it = input.clone().into_iter();
    match it.next() {
        Some(proc_macro2::TokenTree::Ident(i)) if i == FAILED_COMPONENT => Some(it.collect()),
        _ => None,
    }
}

/// The stub items' description of whatever of the input parses (see [`emit::fallback`]).
fn stub(input: &TokenStream) -> Option<emit::fallback::Stub> {
    let Ok(input) = syn::parse2::<ast::Input>(input.clone()) else {
        return emit::fallback::scan(input);
    };
    let m = &input.model;
    let mut s = emit::fallback::Stub::new(m.vis.clone(), m.ident.clone());
    s.name = m.name.as_ref().map(|n| n.value()).unwrap_or_default();
    s.export = m.export.clone();
    let params = compose::param_names(&input);
    Some(s.with_params(params.iter()))
}

/// `export MACRO;`: a `macro_rules!` component macro carrying the model text, so that another
/// module of the crate can compose it: `crate::path::MACRO! { pub model Pair { instance a = X; ... } }`
/// expands to `model! { component <this model's text> pub model Pair { ... } }`.
fn component_macro(mac: &syn::Ident, model_tokens: &TokenStream) -> TokenStream {
    quote::quote! {
        #[doc(hidden)]
        #[allow(unused_macros)]
        macro_rules! #mac {
            ($($composite:tt)*) => {
                ::squeal_model_dsl::model! { component #model_tokens $($composite)* }
            };
        }
        #[allow(unused_imports)]
        pub(crate) use #mac;
    }
}

#[cfg(test)]
mod tests;
