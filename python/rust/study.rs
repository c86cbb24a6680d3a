//! Opening a study of a model chosen by name at run time: the registry's visitor
//! (`squeal_models::with_model`) resolves the parameters of the model it finds and boxes its
//! [`Study`] as a [`squeal_analysis::AnyStudy`], so that one Python class serves every model.
//! Parameter values come as Python gives them ([`assignment`]): typed, resolved by the same
//! library call as the CLI's `--params` / `--set` (`Study::resolve_in`), names checked before
//! values.

use std::path::Path;

use squeal_analysis::{msg, AnyStudy, Assignment, Catalog, Ref, Result, Study, Value};
use squeal_input::echo;
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::Model;

/// Resolves the parameters of the model the registry finds (embedded defaults, then the file,
/// then the assignments, as the CLI's `--params` / `--set`).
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

/// The Python parameter `name = value` as an assignment: a number as it is, a string as a
/// named value (`contact_mode = "partial"`) or a number in text, as the CLI's `--set` takes
/// them. Messages quote a number as the CLI does (``params `P_net=1` ``, the keyword argument
/// for the flag) and a string as Python wrote it (``params: `contact_mode` = "partal"``).
pub fn assignment(name: String, value: Value) -> Assignment {
    match value {
        Value::Number(x) => Assignment::number(name, x),
        Value::Named(text) => {
            let cite = msg![
                Ref::Set,
                format!(": `{}` = {:?}", echo(&name), echo(&text).as_ref())
            ];
            Assignment::named(name, text).cited(cite)
        }
    }
}

/// The study of model `name`; `None` if the registry has no such model.
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[Assignment],
) -> Option<Result<Box<dyn AnyStudy>>> {
    with_model(name, Open { file, sets })
}
