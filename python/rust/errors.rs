//! Analysis errors as Python exceptions: the [`squeal_analysis::Error`] variant picks the class
//! of the `squeal.SquealError` hierarchy (defined in `squeal/_errors.py`, so that it can inherit
//! from `ValueError` as well), the message is the analysis's own, its inputs named as the Python
//! API names them ([`name`]): the CLI's `--dt` is `dt`, `--set` is `params`.

use pyo3::prelude::*;
use pyo3::types::PyType;
use squeal_analysis::{Error, Message, Ref};

/// The keyword argument (or attribute) of the Python API an analysis input comes from.
pub fn name(r: Ref, model: &str) -> String {
    match r {
        Ref::Set => "params".into(),
        Ref::Params => "params_file".into(),
        Ref::Ensemble => "param".into(),
        Ref::Output => "outputs".into(),
        Ref::Perturb => "perturb".into(),
        // `start` of the branch analyses is the interval's start
        Ref::CycleStart => "start_from".into(),
        Ref::ParamList => format!("`squeal.Model({model:?}).params`"),
        r => r.name().into(),
    }
}

/// `m` with its inputs named by the Python API.
pub fn render(m: &Message, model: &str) -> String {
    m.render(&|r| name(r, model))
}

/// An exception of class `class` (of `squeal._errors`) with message `msg`.
pub fn raise(py: Python<'_>, class: &str, msg: String) -> PyErr {
    let cls = py
        .import("squeal._errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match cls {
        Ok(cls) => PyErr::from_type(cls, msg),
        Err(e) => e,
    }
}

/// The exception class of an analysis error.
pub fn class(e: &Error) -> &'static str {
    match e {
        Error::Request(_) => "RequestError",
        Error::Input(_) => "InputError",
        Error::NoOperatingPoint(_) => "NoOperatingPointError",
        Error::Analysis(_) => "AnalysisError",
        Error::Output(_) => "OutputError",
        Error::Cancelled => "CancelledError",
    }
}

/// An analysis error of model `model` as a Python exception.
pub fn to_py(py: Python<'_>, e: &Error, model: &str) -> PyErr {
    raise(py, class(e), render(&e.message(), model))
}

/// [`to_py`] with the inputs `renamed` named otherwise: `(Ref::Output, "output")` where an
/// analysis takes one quantity where `simulate` takes the list `outputs`.
pub fn to_py_renamed(py: Python<'_>, e: &Error, model: &str, renamed: &[(Ref, &str)]) -> PyErr {
    let msg = e.message().render(&|r| {
        renamed
            .iter()
            .find(|(k, _)| *k == r)
            .map_or_else(|| name(r, model), |(_, n)| n.to_string())
    });
    raise(py, class(e), msg)
}
