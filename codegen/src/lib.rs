//! The squeal model compiler as a plain library (the `model!` proc macro is a thin wrapper).
//!
//! Pipeline: model text → [`ast`] (syn parser, spans kept) → [`check`] (semantic checks, errors
//! collected in [`ctxt::Ctxt`]) → [`ir`] (typed: parameter-only `f64` vs state-dependent `D`) →
//! [`symbolic`] (stress polynomials, closed-form annulus integrals) and [`assemble`] (M, C, K)
//! → [`emit`] (quote-based generation of the `Model` / `ParamSet` implementations).

pub mod assemble;
pub mod ast;
pub mod check;
pub mod compose;
pub mod ctxt;
pub mod defaults;
pub mod emit;
pub mod ir;
pub mod symbolic;

use proc_macro2::TokenStream;
use std::path::{Path, PathBuf};

/// Expand the model text into the generated items; errors become `compile_error!` invocations
/// (all of them, each with its span). Default files are resolved against the
/// `CARGO_MANIFEST_DIR` environment variable (the crate being compiled).
pub fn expand(input: TokenStream) -> TokenStream {
    try_expand(input).unwrap_or_else(|e| e.to_compile_error())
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
    if !compose::is_composite(&input) {
        let decl = &input.model;
        let model = check::lower(decl, &cx);
        if let (Some(dir), Some(lit)) = (manifest_dir, &decl.defaults) {
            check_defaults(decl, dir, lit, &cx);
        }
        cx.check()?;
        let model = model.ok_or_else(|| {
            syn::Error::new(
                decl.ident.span(),
                "internal error: lowering failed without an error",
            )
        })?;
        let mut out = emit::Emitter::new(&model).items();
        if let Some(mac) = &decl.export {
            out.extend(component_macro(mac, &input.model_tokens));
        }
        return Ok(out);
    }
    let Some(mut decl) = compose::flatten(&input, &cx) else {
        cx.check()?;
        return Err(syn::Error::new(
            input.model.ident.span(),
            "internal error: composition failed without an error",
        ));
    };
    let mut resolved = None;
    if let (Some(dir), Some(lit)) = (manifest_dir, decl.defaults.clone()) {
        let instances: Vec<String> = input
            .model
            .instances
            .iter()
            .map(|i| i.name.to_string())
            .collect();
        resolved = defaults::resolve(&mut decl, &instances, dir, &lit, &cx);
    }
    let model = check::lower(&decl, &cx);
    cx.check()?;
    let mut model = model.ok_or_else(|| {
        syn::Error::new(
            decl.ident.span(),
            "internal error: lowering failed without an error",
        )
    })?;
    model.resolved_defaults = resolved;
    model.instances = input
        .model
        .instances
        .iter()
        .map(|i| i.name.to_string())
        .collect();
    Ok(emit::Emitter::new(&model).items())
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

/// The top-level key of a parameter file naming the model it is for (`model = "single_wheel"`).
pub const MODEL_KEY: &str = "model";

/// Line number (1-based) of the first line of `text` that assigns `key`.
fn key_line(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l.trim_start();
            t.strip_prefix(key)
                .map(|rest| rest.trim_start().starts_with('='))
                .unwrap_or(false)
        })
        .map(|i| i + 1)
}

/// Check the defaults TOML file: it must exist and parse, and every key (tables flattened one
/// level, keys unique) must be a declared parameter with a numeric value.
pub fn check_defaults(decl: &ast::ModelDecl, dir: &Path, lit: &syn::LitStr, cx: &ctxt::Ctxt) {
    let rel = lit.value();
    if Path::new(&rel).is_absolute() {
        cx.error_spanned_by(
            lit,
            "the defaults path must be relative to the crate root (CARGO_MANIFEST_DIR), e.g. \"params/model.toml\"",
        );
        return;
    }
    let path = dir.join(&rel);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            cx.error_spanned_by(
                lit,
                format!("cannot read the defaults file `{}`: {e} (the path is relative to the crate root)", path.display()),
            );
            return;
        }
    };
    let table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => {
            cx.error_spanned_by(lit, format!("defaults file `{rel}` is not valid TOML: {e}"));
            return;
        }
    };
    let mut seen: Vec<String> = Vec::new();
    let mut check_key = |key: &str, value: &toml::Value, table: Option<&str>| {
        let line = key_line(&text, key)
            .map(|l| format!("line {l}"))
            .unwrap_or_else(|| "?".into());
        let place = match table {
            Some(t) => format!("`{rel}` {line}, table [{t}]"),
            None => format!("`{rel}` {line}"),
        };
        if seen.iter().any(|s| s == key) {
            cx.error_spanned_by(
                lit,
                format!("key `{key}` appears twice in {place}; keys must be unique across tables"),
            );
            return;
        }
        seen.push(key.to_string());
        if !decl.params.iter().any(|p| p.name == key) {
            let known: Vec<String> = decl.params.iter().map(|p| p.name.to_string()).collect();
            let hint = known
                .iter()
                .filter(|k| k.eq_ignore_ascii_case(key))
                .map(|k| format!(" (did you mean `{k}`?)"))
                .next()
                .unwrap_or_default();
            cx.error_spanned_by(
                lit,
                format!("unknown parameter `{key}` in the defaults file {place}{hint}; model `{}` declares: {}", decl.ident, known.join(", ")),
            );
            return;
        }
        if !matches!(value, toml::Value::Float(_) | toml::Value::Integer(_)) {
            cx.error_spanned_by(
                lit,
                format!("parameter `{key}` in {place} must be a number"),
            );
        }
    };
    for (k, v) in &table {
        if k == MODEL_KEY {
            let want = decl.name.as_ref().map(|n| n.value()).unwrap_or_default();
            let line = key_line(&text, k).unwrap_or(0);
            match v.as_str() {
                Some(n) if n == want => {}
                Some(n) => cx.error_spanned_by(
                    lit,
                    format!("defaults file `{rel}` line {line} is for model `{n}`, not `{want}`"),
                ),
                None => cx.error_spanned_by(
                    lit,
                    format!("`{MODEL_KEY}` in `{rel}` line {line} must be a model name string"),
                ),
            }
            continue;
        }
        match v {
            toml::Value::Table(t) => {
                for (k2, v2) in t {
                    check_key(k2, v2, Some(k));
                }
            }
            other => check_key(k, other, None),
        }
    }
}

#[cfg(test)]
mod tests;
