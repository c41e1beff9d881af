//! `croc.ScenarioError`: a scenario (or contact list) the command would
//! reject, raised with the field the command names; and
//! `croc.ScenarioFileNotFoundError`, a scenario file that is not there,
//! which is both that error and Python's `FileNotFoundError`, so that code
//! written for either catches it.

use croc_cli::scenario::ScenarioError as BadScenario;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

create_exception!(
    croc,
    ScenarioError,
    PyValueError,
    "A scenario (or contact list) the command would reject: `field` names the \
     field exactly as `croc solve` does, the message says what is wrong."
);

/// The docstring of `croc.ScenarioFileNotFoundError` (the stub's too).
const FILE_NOT_FOUND_DOC: &str = "A scenario file that does not exist: a `ScenarioError` \
     (its `field` is the path) and a `FileNotFoundError` (`errno`, `strerror`, `filename`).";

/// The Python exception for a bad scenario, with its `field` attribute.
pub(crate) fn scenario_error(py: Python<'_>, e: &BadScenario) -> PyErr {
    let err = ScenarioError::new_err(e.to_string());
    // Setting an attribute on a fresh exception object cannot fail in
    // practice; if it did, the message still names the field.
    let _ = err.value(py).setattr("field", e.field.clone());
    err
}

/// `croc.ScenarioFileNotFoundError`, made once per interpreter. Both bases
/// are needed and pyo3's `create_exception!` takes one: the class is made
/// as Python makes one (`type(name, bases, namespace)`). The two can be
/// combined because `ValueError` adds nothing to the layout `OSError` has;
/// `FileNotFoundError` comes first so that its `__init__` is the one that
/// runs (it sets `errno`, `strerror` and `filename` from the arguments).
pub(crate) fn file_not_found_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    static TYPE: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    let made = TYPE.get_or_try_init(py, || {
        let bases = PyTuple::new(
            py,
            [
                py.get_type::<pyo3::exceptions::PyFileNotFoundError>()
                    .into_any(),
                py.get_type::<ScenarioError>().into_any(),
            ],
        )?;
        let namespace = PyDict::new(py);
        namespace.set_item("__module__", "croc")?;
        namespace.set_item("__doc__", FILE_NOT_FOUND_DOC)?;
        let made =
            py.get_type::<PyType>()
                .call1(("ScenarioFileNotFoundError", bases, namespace))?;
        Ok::<_, PyErr>(made.cast_into::<PyType>()?.unbind())
    })?;
    Ok(made.bind(py))
}

/// The error for a scenario file that cannot be read: a missing one is a
/// `ScenarioFileNotFoundError` (with `errno`, `strerror` and `filename` as
/// Python's own), any other failure a `ScenarioError` naming the file.
pub(crate) fn unreadable(py: Python<'_>, path: &str, e: &std::io::Error) -> PyErr {
    if e.kind() != std::io::ErrorKind::NotFound {
        return scenario_error(py, &BadScenario::new(path, e.to_string()));
    }
    let made = file_not_found_type(py).and_then(|t| {
        // ENOENT is 2 on every platform the wheel is built for.
        let err = t.call1((
            e.raw_os_error().unwrap_or(2),
            "No such file or directory",
            path,
        ))?;
        err.setattr("field", path)?;
        Ok(PyErr::from_value(err))
    });
    made.unwrap_or_else(|failed| failed)
}
