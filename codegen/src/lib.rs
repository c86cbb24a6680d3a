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
    if input.component_only {
        return compile_component(input, cx);
    }
    if let Some(port) = input.model.ports.first() {
        cx.error_spanned_by(
                &port.name,
                format!(
                    "port `{port}` is not connected: a model with ports is a component; export it (`export {mac};`) and include it in a composite (`include {m}; connect {port} = DOF;`)",
                    port = crate::ast::public_name(&port.name.to_string()),
                    mac = component_macro_name(&input.model.ident),
                    m = input.model.ident,
                ),
            );
        return None;
    }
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
            out.extend(component_macro(mac, input));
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
    let mut out = emit::Emitter::new(&model).items();
    if let Some(mac) = &input.model.export {
        out.extend(component_macro(mac, input));
    }
    Some(out)
}

/// A component-only model ([`ast::Input::component_only`]): checked as it would be included
/// (its ports standing for DOFs), then emitted as its component macro only.
fn compile_component(input: &ast::Input, cx: &ctxt::Ctxt) -> Option<TokenStream> {
    let m = &input.model;
    let Some(mac) = &m.export else {
        cx.error_spanned_by(
            &m.ident,
            format!(
                "component `{}` is only a component (it is not compiled as a model of its own) but has no component macro to be used through; add `export {};`",
                m.ident,
                component_macro_name(&m.ident)
            ),
        );
        return None;
    };
    compose::check_component(input, cx);
    if cx.has_errors() {
        return None;
    }
    Some(component_macro(mac, input))
}

/// The conventional component macro name of a model (`SingleWheel` → `single_wheel_component`),
/// for messages.
fn component_macro_name(model: &syn::Ident) -> String {
    let mut out = String::new();
    for (k, c) in model.to_string().chars().enumerate() {
        if c.is_ascii_uppercase() {
            if k > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out + "_component"
}

/// The input after a leading [`FAILED_COMPONENT`] marker, if it has one, without what a
/// component macro forwards besides components (`@ [..]`, `use path;` lines): its stubs are
/// made of the rest.
fn after_failed_component(input: &TokenStream) -> Option<TokenStream> {
    use proc_macro2::TokenTree;
    let toks: Vec<TokenTree> = input.clone().into_iter().collect();
    match toks.first() {
        Some(TokenTree::Ident(i)) if i == FAILED_COMPONENT => {}
        _ => return None,
    }
    let mut k = 1;
    if matches!(toks.get(k), Some(TokenTree::Punct(p)) if p.as_char() == '@')
        && matches!(toks.get(k + 1), Some(TokenTree::Group(_)))
    {
        k += 2;
    }
    while matches!(toks.get(k), Some(TokenTree::Ident(i)) if i == "use") {
        while k < toks.len() && !matches!(&toks[k], TokenTree::Punct(p) if p.as_char() == ';') {
            k += 1;
        }
        k += 1;
    }
    Some(toks.into_iter().skip(k).collect())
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
    s.component_only = input.component_only;
    let params = compose::param_names(&input);
    Some(s.with_params(params.iter()))
}

/// `export MACRO;`: a `macro_rules!` component macro carrying the model text, so that another
/// module of the crate can compose it: `crate::path::MACRO! { pub model Pair { instance a = X; ... } }`
/// expands to `model! { component <this model's text> pub model Pair { ... } }`. A model that
/// includes or instances components carries their texts too, before its own (`component B
/// component A` for an `A` that includes `B`), so a composite can include it without naming
/// them; a component that arrives twice with the same text is one component.
///
/// Leading `use path::other_component;` lines bring more components: each macro appends its
/// text to the list carried in `@ [ .. ]` and forwards to the next `use`d macro; the last one
/// calls `model!` with all of them, in `use` order after the first:
/// `a_component! { use b; use c; pub model M { .. } }` → `b! { @ [component A] use c; .. }` →
/// `c! { @ [component A component B] .. }` → `model! { component A component B component C .. }`.
fn component_macro(mac: &syn::Ident, input: &ast::Input) -> TokenStream {
    let model_tokens = &input.model_tokens;
    let deps = compose::dependencies(input, &input.model);
    let model_tokens = quote::quote! { #(#deps component)* #model_tokens };
    quote::quote! {
        #[doc(hidden)]
        #[allow(unused_macros)]
        macro_rules! #mac {
            (@ [$($done:tt)*] use $($next:ident)::+ ; $($rest:tt)*) => {
                $($next)::+ ! { @ [$($done)* component #model_tokens] $($rest)* }
            };
            (@ [$($done:tt)*] $($composite:tt)*) => {
                ::squeal_model_dsl::model! { $($done)* component #model_tokens $($composite)* }
            };
            (use $($next:ident)::+ ; $($rest:tt)*) => {
                $($next)::+ ! { @ [component #model_tokens] $($rest)* }
            };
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
