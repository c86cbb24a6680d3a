//! `model!`: the squeal model DSL as a proc macro.
//!
//! A thin entry point: the model text is handed to [`squeal_codegen::expand`], which parses,
//! checks, expands and emits the `Model` / `ParamSet` implementations; every error becomes a
//! `compile_error!` with a span on the offending token (all errors are reported at once).
//! The DSL is described in this crate's README.md.

use proc_macro::TokenStream;

/// Compile a brake model written in the squeal DSL (see README.md for the language).
#[proc_macro]
pub fn model(input: TokenStream) -> TokenStream {
    squeal_codegen::expand(input.into()).into()
}
