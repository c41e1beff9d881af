//! `croc.ScenarioError`: a scenario (or contact list) the command would
//! reject, raised with the field the command names.

use croc_cli::scenario::ScenarioError as BadScenario;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    croc,
    ScenarioError,
    PyValueError,
    "A scenario (or contact list) the command would reject: `field` names the \
     field exactly as `croc solve` does, the message says what is wrong."
);

/// The Python exception for a bad scenario, with its `field` attribute.
pub(crate) fn scenario_error(py: Python<'_>, e: &BadScenario) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    // Setting an attribute on a fresh exception object cannot fail in
    // practice; if it did, the message still names the field.
    let _ = err.value(py).setattr("field", e.field.clone());
    err
}
