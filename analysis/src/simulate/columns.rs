//! The quantities a time history records: state components, their derivatives and the model's
//! outputs, by name; the model's default columns and the signal it analyses.

use squeal_runtime::{DofKind, Model};

use crate::error::{Error, Ref, Result};
use crate::msg;
use crate::state_names::{state_names, state_units};
use crate::suggest::did_you_mean;

/// One recorded quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Col {
    /// State component i.
    State(usize),
    /// Model output j.
    Output(usize),
    /// Derivative of state component i (acceleration of a DOF, rate of a first-order state).
    Deriv(usize),
}

/// The quantity `name` and its unit, if the model has it.
pub fn resolve<M: Model>(name: &str) -> Option<(Col, String)> {
    let n2 = M::N2;
    if let Some(i) = state_names::<M>().iter().position(|s| s == name) {
        return Some((Col::State(i), state_units::<M>()[i].clone()));
    }
    if let Some(j) = M::output_info().iter().position(|o| o.name == name) {
        return Some((Col::Output(j), M::output_info()[j].unit.to_string()));
    }
    if let Some(i) = name
        .strip_suffix("_ddot")
        .and_then(|b| M::dofs()[..n2].iter().position(|d| d.name == b))
    {
        return Some((Col::Deriv(n2 + i), format!("{}/s^2", M::dofs()[i].unit)));
    }
    name.strip_suffix("_dot")
        .and_then(|b| M::dofs()[n2..].iter().position(|d| d.name == b))
        .map(|k| {
            (
                Col::Deriv(2 * n2 + k),
                format!("{}/s", M::dofs()[n2 + k].unit),
            )
        })
}

/// Every name a time-history column may have.
pub fn valid_columns<M: Model>() -> Vec<String> {
    let mut v = state_names::<M>();
    for (i, dof) in M::dofs().iter().enumerate() {
        if dof.kind == DofKind::FirstOrder {
            v.push(format!("{}_dot", dof.name));
        } else if i < M::N2 {
            v.push(format!("{}_ddot", dof.name));
        }
    }
    v.extend(M::output_info().iter().map(|o| o.name.to_string()));
    v
}

/// The columns written when none are asked for: every DOF and first-order state, then the
/// quantities the model declares (`analysis { columns = ...; }`), or all its outputs if it
/// declares none.
pub fn default_columns<M: Model>() -> Vec<String> {
    let mut v: Vec<String> = M::dofs().iter().map(|d| d.name.to_string()).collect();
    let declared = M::analysis().columns;
    if declared.is_empty() {
        v.extend(M::output_info().iter().map(|o| o.name.to_string()));
    } else {
        v.extend(declared.iter().map(|s| s.to_string()));
    }
    v
}

/// The columns `names` (duplicates dropped) as `(column, name, unit)`.
pub fn parse_columns<M: Model>(names: &[String]) -> Result<Vec<(Col, String, String)>> {
    let mut out: Vec<(Col, String, String)> = Vec::new();
    for name in names {
        let Some((col, unit)) = resolve::<M>(name) else {
            let valid = valid_columns::<M>();
            let refs: Vec<&str> = valid.iter().map(String::as_str).collect();
            return Err(Error::input(msg![
                Ref::Output,
                format!(
                    " `{name}`: model `{}` has no such quantity{} (valid: {})",
                    M::NAME,
                    did_you_mean(name, &refs).unwrap_or_default(),
                    valid.join(", ")
                )
            ]));
        };
        if out.iter().any(|(c, _, _)| *c == col) {
            continue;
        }
        out.push((col, name.clone(), unit));
    }
    if out.is_empty() {
        return Err(Error::request(msg![Ref::Output, ": no quantity given"]));
    }
    Ok(out)
}

/// The signal a time history analyses, with its name and unit: the one the model declares
/// (`analysis { signal = ...; }`), else the first state component.
pub fn signal<M: Model>() -> Result<(Col, String, String)> {
    match M::analysis().signal {
        Some(name) => {
            let (col, unit) = resolve::<M>(name).ok_or_else(|| {
                Error::analysis(format!(
                    "model `{}` declares the signal `{name}`, which is not one of its outputs, DOFs or states",
                    M::NAME
                ))
            })?;
            Ok((col, name.to_string(), unit))
        }
        None => Ok((
            Col::State(0),
            state_names::<M>()[0].clone(),
            state_units::<M>()[0].clone(),
        )),
    }
}
