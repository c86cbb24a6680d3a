//! Opening a study of a model chosen by name at run time: the registry's visitor
//! (`squeal_models::with_model`) resolves the parameters of the model it finds and boxes its
//! [`Study`] as a [`squeal_analysis::AnyStudy`], so that one Python class serves every model.

use std::path::Path;

use squeal_analysis::{AnyStudy, Result, Study};
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::params::{resolve_named_set, Catalog};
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

/// `name = value` as a number: a number as it is, a string through the parameter's named values
/// (`contact_mode = "partial"`), as the CLI's `--set name=value` takes it. `None` if the registry
/// has no model `model`; `Err` with a one-line message naming the parameter.
pub fn override_value(model: &str, name: &str, value: &str) -> Option<Result<f64, String>> {
    struct Named<'a>(&'a str, &'a str);
    impl ModelVisitor for Named<'_> {
        type Output = Result<f64, String>;
        fn visit<M: Model>(self) -> Self::Output {
            let Named(name, value) = self;
            let shown = format!("params: `{name}` = {value:?}");
            let resolved =
                resolve_named_set::<M::Params>(&format!("{name}={value}")).map_err(|e| {
                    // the runtime names the flag; here the argument is `params`
                    let e = e.to_string();
                    match e.split_once(": ") {
                        Some((_, why)) => format!("{shown}: {why}"),
                        None => format!("{shown}: {e}"),
                    }
                })?;
            let number = resolved.split_once('=').map_or(value, |(_, v)| v);
            number
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("{shown}: expected a number"))
        }
    }
    with_model(model, Named(name, value))
}

/// The study of model `name`; `None` if the registry has no such model.
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[(String, f64)],
) -> Option<Result<Box<dyn AnyStudy>>> {
    with_model(name, Open { file, sets })
}
