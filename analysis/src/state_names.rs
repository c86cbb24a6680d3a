//! Names and units of a model's state components, in state order (runtime/src/model.rs): the
//! second-order DOFs `q`, their rates `<dof>_dot`, then the first-order states `z`.

use squeal_runtime::Model;

use crate::error::{Error, Message, Result};
use crate::msg;
use crate::suggest::did_you_mean;

/// Name and unit of every state component: DOFs, `<dof>_dot` rates (unit/s), first-order
/// states ([`squeal_runtime::state_component`], the one naming the runtime's messages use too).
pub fn state_components<M: Model>() -> Vec<(String, String)> {
    (0..M::N_STATE)
        .map(squeal_runtime::state_component::<M>)
        .collect()
}

/// Names of the state components ([`state_components`]).
pub fn state_names<M: Model>() -> Vec<String> {
    state_components::<M>().into_iter().map(|c| c.0).collect()
}

/// Units of the state components, in the order of [`state_names`].
pub fn state_units<M: Model>() -> Vec<String> {
    state_components::<M>().into_iter().map(|c| c.1).collect()
}

/// `state` by name, in state order.
pub fn named_state<M: Model>(state: &[f64]) -> Vec<(String, f64)> {
    state_names::<M>()
        .into_iter()
        .zip(state.iter().copied())
        .collect()
}

/// Index of state component `name`; the error names `origin` (where the name came from) and
/// lists the valid names.
pub fn state_index<M: Model>(origin: Message, name: &str) -> Result<usize> {
    let names = state_names::<M>();
    names.iter().position(|n| n == name).ok_or_else(|| {
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        Error::input(origin.then(msg![format!(
            ": no state component `{name}`{} (valid: {})",
            did_you_mean(name, &refs).unwrap_or_default(),
            names.join(", ")
        )]))
    })
}
