//! Opening a study of a model chosen by name at run time: the registry's visitor
//! (`squeal_models::with_model`) resolves the parameters of the model it finds and boxes its
//! [`Study`] as a [`squeal_analysis::AnyStudy`], so that one Python class serves every model.

use std::path::Path;

use squeal_analysis::{AnyStudy, Result, Study};
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::params::Catalog;
use squeal_runtime::Model;

/// Resolves the parameters of the model the registry finds (embedded defaults, then the file,
/// then the overrides, as the CLI's `--params` / `--set`).
struct Open<'a> {
    file: Option<&'a Path>,
    sets: &'a [(String, f64)],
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

/// The study of model `name`; `None` if the registry has no such model.
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[(String, f64)],
) -> Option<Result<Box<dyn AnyStudy>>> {
    with_model(name, Open { file, sets })
}
