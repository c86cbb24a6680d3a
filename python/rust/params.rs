//! Parameter values from Python as typed assignments, resolved by the same library call as
//! the CLI's `--params` / `--set` (`squeal_registry::open`, `Study::resolve_in`), names
//! checked before values.

use pyo3::prelude::*;
use squeal_analysis::{msg, Assignment, Ref, Value};
use squeal_input::echo;

use crate::errors;

/// Parameter overrides from Python as typed assignments ([`assignment`]): a number, or
/// a string (a named value, `{"contact_mode": "partial"}`, as `--set contact_mode=partial`);
/// anything else an `InputError` naming the parameter.
pub fn overrides(
    py: Python<'_>,
    params: Vec<(String, Bound<'_, PyAny>)>,
) -> PyResult<Vec<Assignment>> {
    params
        .into_iter()
        .map(|(name, v)| {
            let value = if let Ok(text) = v.extract::<String>() {
                Value::Named(text)
            } else if let Ok(x) = v.extract::<f64>() {
                Value::Number(x)
            } else {
                let ty = v
                    .get_type()
                    .name()
                    .map_or_else(|_| "?".to_string(), |n| n.to_string());
                return Err(errors::raise(
                    py,
                    "InputError",
                    format!(
                        "params: `{}`: expected a number or a named value, got {ty}",
                        echo(&name)
                    ),
                ));
            };
            Ok(assignment(name, value))
        })
        .collect()
}

/// The Python parameter `name = value` as an assignment: a number as it is, a string as a
/// named value (`contact_mode = "partial"`) or a number in text, as the CLI's `--set` takes
/// them. Messages quote a number as the CLI does (``params `P_net=1` ``, the keyword argument
/// for the flag) and a string as Python wrote it (``params: `contact_mode` = "partal"``).
fn assignment(name: String, value: Value) -> Assignment {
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
