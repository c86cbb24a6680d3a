//! Error collection: every semantic check pushes its error here so that all problems of a model
//! text are reported at once (the pattern of serde_derive_internals' `Ctxt`).

use std::cell::RefCell;

/// Collector of compile errors.
#[derive(Default)]
pub struct Ctxt {
    errors: RefCell<Vec<syn::Error>>,
}

impl Ctxt {
    pub fn new() -> Self {
        Self::default()
    }

    /// Record an error.
    pub fn push(&self, e: syn::Error) {
        self.errors.borrow_mut().push(e);
    }

    /// Record an error at the given tokens.
    pub fn error_spanned_by<T: quote::ToTokens, M: std::fmt::Display>(&self, tokens: T, msg: M) {
        self.push(syn::Error::new_spanned(tokens.into_token_stream(), msg));
    }

    /// Whether any error was recorded so far.
    pub fn has_errors(&self) -> bool {
        !self.errors.borrow().is_empty()
    }

    /// All errors combined into one, or `Ok(())`.
    pub fn check(self) -> syn::Result<()> {
        let mut errs = self.errors.into_inner().into_iter();
        match errs.next() {
            None => Ok(()),
            Some(mut first) => {
                for e in errs {
                    first.combine(e);
                }
                Err(first)
            }
        }
    }
}
