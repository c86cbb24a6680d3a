//! Error collection: every semantic check pushes its error here so that all problems of a model
//! text are reported at once (the pattern of serde_derive_internals' `Ctxt`). A `Ctxt` must be
//! consumed by [`Ctxt::check`]: dropping one whose errors were never taken is a bug in the
//! compiler (errors would be lost) and panics.

use std::cell::RefCell;

/// Collector of compile errors; consume it with [`Ctxt::check`].
pub struct Ctxt {
    /// `None` once the errors have been taken by [`Ctxt::check`].
    errors: RefCell<Option<Vec<syn::Error>>>,
    /// (span, message) of every recorded error: a check that runs once per element of an
    /// unrolled family reports a mistake in the family's text once, not once per element.
    seen: RefCell<std::collections::HashSet<(String, String)>>,
}

impl Default for Ctxt {
    fn default() -> Self {
        Self::new()
    }
}

impl Ctxt {
    pub fn new() -> Self {
        Ctxt {
            errors: RefCell::new(Some(Vec::new())),
            seen: RefCell::default(),
        }
    }

    /// Record an error (an identical one at the same span is recorded once).
    pub fn push(&self, e: syn::Error) {
        let key = (format!("{:?}", e.span()), e.to_string());
        if !self.seen.borrow_mut().insert(key) {
            return;
        }
        self.errors
            .borrow_mut()
            .as_mut()
            .expect("Ctxt used after check()")
            .push(e);
    }

    /// Record an error at the given tokens.
    pub fn error_spanned_by<T: quote::ToTokens, M: std::fmt::Display>(&self, tokens: T, msg: M) {
        self.push(syn::Error::new_spanned(tokens.into_token_stream(), msg));
    }

    /// How many errors were recorded so far: a pass that must stop after its own errors, not
    /// after those of an independent one, compares it with the count where it started.
    pub fn count(&self) -> usize {
        self.errors.borrow().as_ref().map_or(0, Vec::len)
    }

    /// Whether any error was recorded so far.
    pub fn has_errors(&self) -> bool {
        self.errors.borrow().as_ref().is_some_and(|e| !e.is_empty())
    }

    /// All errors combined into one, or `Ok(())`; consumes the collector.
    pub fn check(self) -> syn::Result<()> {
        let errors = self.errors.borrow_mut().take().expect("Ctxt checked twice");
        let mut errs = errors.into_iter();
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

impl Drop for Ctxt {
    fn drop(&mut self) {
        if !std::thread::panicking() && self.errors.borrow().is_some() {
            panic!("a Ctxt was dropped without check(): its errors would be lost");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Ctxt;

    #[test]
    fn check_returns_every_error_in_order() {
        let cx = Ctxt::new();
        assert!(!cx.has_errors());
        cx.push(syn::Error::new(proc_macro2::Span::call_site(), "first"));
        cx.push(syn::Error::new(proc_macro2::Span::call_site(), "second"));
        assert!(cx.has_errors());
        let msgs: Vec<String> = cx
            .check()
            .unwrap_err()
            .into_iter()
            .map(|e| e.to_string())
            .collect();
        assert_eq!(msgs, ["first", "second"]);
        assert!(Ctxt::new().check().is_ok());
    }

    #[test]
    #[should_panic(expected = "dropped without check()")]
    fn dropping_an_unchecked_ctxt_panics() {
        let cx = Ctxt::new();
        cx.push(syn::Error::new(proc_macro2::Span::call_site(), "lost"));
        drop(cx);
    }
}
