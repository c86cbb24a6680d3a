//! Fuzz harness of the model compiler: random token streams (bytes → UTF-8 → TokenStream) into
//! `squeal_codegen::expand_in` (the `model!` macro's body) must give a compile error, never a
//! panic; what is emitted — the model's items, or `compile_error!`s and stub items — is valid
//! Rust syntax.
//!
//! Shared (by `#[path]`) between the libFuzzer target `fuzz/fuzz_targets/model_text.rs` and the
//! corpus replay in `codegen/tests/model_text_corpus.rs`.

use std::str::FromStr as _;

/// Run one input.
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(tokens) = proc_macro2::TokenStream::from_str(text) else {
        return;
    };
    match squeal_codegen::expand_in(tokens.clone(), None) {
        Ok(out) => {
            syn::parse2::<syn::File>(out).expect("generated code is valid Rust syntax");
        }
        Err(e) => assert!(!e.to_string().is_empty(), "an error without a message"),
    }
    // With the errors as `compile_error!` and the fallback stubs. A defaults file would be
    // resolved against CARGO_MANIFEST_DIR (set under `cargo test`): skip reading files.
    if !text.contains("defaults") {
        let out = squeal_codegen::expand(tokens);
        syn::parse2::<syn::File>(out).expect("expand emits valid Rust syntax");
    }
}
