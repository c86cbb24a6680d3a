//! The models of [`squeal_models`] opened by name as trait objects
//! ([`squeal_analysis::AnyStudy`]), for the front ends that choose the model at run time: the
//! command line (`--model NAME`) and the Python package (`squeal.Model(name)`).
//!
//! This is the only crate that names every model's type ([`squeal_models::with_model`]) and
//! instantiates the analyses for it: coercing a `Study<M>` to `Box<dyn AnyStudy>` compiles
//! every analysis of the trait for `M`, here, once. The front ends are not generic over the
//! model, so they compile none of them (the dev/test profile, opt-level 2, does not share
//! generic instantiations between crates; ARCHITECTURE.md, "Invariants").

use std::path::Path;

use squeal_analysis::{AnyStudy, Assignment, Catalog, Result, Study};
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::Model;

pub use squeal_models::{DEFAULT_MODEL, MODELS};

/// Resolves the parameters of the model the registry finds: the embedded defaults, then the
/// file, then the assignments, then the model's constraints ([`Study::resolve_in`]).
struct Open<'a> {
    file: Option<&'a Path>,
    sets: &'a [Assignment],
}

impl ModelVisitor for Open<'_> {
    type Output = Result<Box<dyn AnyStudy>>;
    fn visit<M: Model>(self) -> Self::Output {
        let catalog = instance_catalog();
        let catalog = Catalog { models: &catalog };
        Ok(Box::new(Study::<M>::resolve_in(
            self.file, self.sets, &catalog,
        )?))
    }
}

/// The study of model `name` with the parameter file `file` and the assignments `sets` on
/// top of its embedded defaults, resolved as every front end resolves them
/// ([`Study::resolve_in`] with the registry's catalog of instance names,
/// [`squeal_models::instance_catalog`], so that a file for another composite model is
/// recognized as such); `None` if the registry has no model `name` ([`MODELS`] lists them).
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[Assignment],
) -> Option<Result<Box<dyn AnyStudy>>> {
    with_model(name, Open { file, sets })
}
