//! `import croc`: CROC from Python.
//!
//! The API mirrors the scenario schema and the `croc` command: a
//! [`Scenario`] is read from a file, TOML or JSON text, a dict or keyword
//! arguments, and validated exactly as the command validates it (a bad
//! field raises `croc.ScenarioError`, a `ValueError`, whose message names
//! the field as the command does); `croc.solve` runs it (cones, duration
//! search, the kernel) and returns a [`Solution`] with numpy arrays;
//! `croc.solve_all` runs many on every core with the GIL released;
//! `croc.cone` gives a stance's wrench cone and generators.

mod error;
mod pool;
mod scenario;
mod solution;

use std::sync::Arc;
use std::time::Duration;

use croc_cli::batch;
use croc_cli::scenario::ScenarioError as BadScenario;
use croc_kernel::problem::Status;
use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use error::{scenario_error, ScenarioError};
use scenario::Scenario;
use solution::Solution;

use pool::with_runner;

/// Solves one scenario: its cones, its duration search, the kernel.
#[pyfunction]
fn solve(py: Python<'_>, scenario: &Scenario) -> PyResult<Solution> {
    scenario.solve(py)
}

/// Solves many scenarios on `threads` workers (every core by default; 1 to
/// 1024, else `ValueError`), without the GIL; the answers in order. The
/// workers and their runners are kept between calls, so a small batch
/// costs about its solves. A scenario that cannot be solved (a bad cone)
/// raises `ScenarioError` naming it (`scenarios[i]...`), or with
/// `errors="return"` takes that error's place in the list. Ctrl-C (any
/// signal whose handler raises) stops the batch within a tenth of a second.
#[pyfunction]
#[pyo3(signature = (scenarios, threads = None, errors = "raise"))]
fn solve_all(
    py: Python<'_>,
    scenarios: &Bound<'_, PyAny>,
    threads: Option<i64>,
    errors: &str,
) -> PyResult<Vec<Py<PyAny>>> {
    let keep_errors = match errors {
        "raise" => false,
        "return" => true,
        other => {
            return Err(PyValueError::new_err(format!(
                "errors: \"raise\" or \"return\", found {other:?}"
            )))
        }
    };
    // Any iterable of scenarios (a list, a generator, ...).
    let mut inner = Vec::new();
    for (i, item) in scenarios.try_iter()?.enumerate() {
        let item = item?;
        let s = item.cast::<Scenario>().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "scenarios[{i}]: a {} is not a croc.Scenario",
                item.get_type()
                    .name()
                    .map_or_else(|_| "?".into(), |n| n.to_string())
            ))
        })?;
        inner.push(s.get().shared());
    }
    let threads = match threads {
        None => batch::cores(),
        Some(n) => usize::try_from(n)
            .ok()
            .filter(|n| (1..=1024).contains(n))
            .ok_or_else(|| PyValueError::new_err(format!("threads: from 1 to 1024, found {n}")))?,
    };
    let count = inner.len();
    if let [only] = inner.as_slice() {
        // One item: solved on this thread, as `solve` does (no hand-off).
        let outcome = py
            .detach(|| with_runner(|runner| runner.run(only)))
            .map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
        return Ok(vec![item(py, 0, Arc::clone(only), outcome, keep_errors)?]);
    }
    let mut running =
        pool::start(inner, threads).map_err(pyo3::exceptions::PyRuntimeError::new_err)?;
    let mut out: Vec<Option<Py<PyAny>>> = (0..count).map(|_| None).collect();
    let mut received = 0;
    while received < count {
        // Without the GIL while waiting; with it, between waits, to turn
        // the answers into Python objects and to let a signal handler
        // (Ctrl-C) raise, which drops the batch and so stops it.
        // (Moved in and out: the answers' receiver is not `Sync`.)
        let (answers, back) = py.detach(move || {
            let answers = running.wait(Duration::from_millis(100), 256);
            (answers, running)
        });
        running = back;
        py.check_signals()?;
        let Ok(answers) = answers else { break };
        for (i, answer) in answers {
            let object = match (answer, running.items().get(i)) {
                (Some(outcome), Some(s)) => item(py, i, Arc::clone(s), outcome, keep_errors)?,
                (None, _) | (_, None) => return Err(unfinished(i)),
            };
            if let Some(slot) = out.get_mut(i) {
                *slot = Some(object);
                received += 1;
            }
        }
    }
    out.into_iter()
        .enumerate()
        .map(|(i, o)| o.ok_or_else(|| unfinished(i)))
        .collect()
}

/// Item `i`'s answer as a Python object: its `Solution`, or its error
/// (named `scenarios[i]...`) raised or, with `keep_errors`, returned.
fn item(
    py: Python<'_>,
    i: usize,
    s: Arc<croc_cli::scenario::Scenario>,
    outcome: Result<croc_cli::run::Outcome, BadScenario>,
    keep_errors: bool,
) -> PyResult<Py<PyAny>> {
    match outcome {
        Ok(o) => Ok(Py::new(py, Solution::new(s, o))?.into_any()),
        Err(e) => {
            let e = BadScenario {
                field: format!("scenarios[{i}].{}", e.field),
                message: e.message,
            };
            if keep_errors {
                Ok(scenario_error(py, &e).into_value(py).into_any())
            } else {
                Err(scenario_error(py, &e))
            }
        }
    }
}

fn unfinished(i: usize) -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err(format!(
        "internal error: the worker of scenarios[{i}] did not finish"
    ))
}

/// The contact wrench cone of a stance, given as the `contacts` list of a
/// scenario phase (dicts such as `{"rectangle": {...}, "mu": 0.5}`):
/// `(H, h, generators)` with `H w_full <= h` (rows normalised, `h = 0`)
/// and the friction-pyramid generators `[u; p x u]` as columns of a 6 x k
/// array.
#[pyfunction]
fn cone<'py>(py: Python<'py>, contacts: &Bound<'py, PyAny>) -> PyResult<ConeArrays<'py>> {
    let scenario::StanceCone { h, rhs, generators } = scenario::cone(py, contacts)?;
    let rows: Vec<Vec<f64>> = h.iter().map(|r| r.to_vec()).collect();
    let columns: Vec<Vec<f64>> = (0..6)
        .map(|k| generators.iter().map(|g| g[k]).collect())
        .collect();
    let empty = |n: usize| PyArray2::<f64>::zeros(py, [n, 0], false);
    let h_array = if rows.is_empty() {
        empty(0)
    } else {
        PyArray2::from_vec2(py, &rows)?
    };
    let g_array = if generators.is_empty() {
        empty(6)
    } else {
        PyArray2::from_vec2(py, &columns)?
    };
    Ok((h_array, rhs.to_pyarray(py), g_array))
}

/// `(H, h, generators)` as numpy arrays.
type ConeArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// CROC: is there a dynamically feasible centre-of-mass motion between
/// two contact states of a legged robot? `Scenario` reads a problem (a
/// TOML or JSON file or text, a dict, keywords), exactly as the `croc`
/// command does; `solve` answers it with a `Solution` (status, Bezier
/// curve as numpy arrays, cost, margin, certificate); `solve_all` answers
/// many on every core without the GIL; `cone` gives a stance's contact
/// wrench cone. Bad input raises `ScenarioError`, naming the field.
#[pymodule]
fn croc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add(
        "ScenarioFileNotFoundError",
        error::file_not_found_type(m.py())?,
    )?;
    m.add_class::<Scenario>()?;
    m.add_class::<Solution>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(solve_all, m)?)?;
    m.add_function(wrap_pyfunction!(cone, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // `Solution.status`'s values, as a type (typing.Literal).
    let names = pyo3::types::PyTuple::new(
        m.py(),
        [
            Status::Feasible,
            Status::Infeasible,
            Status::IterationLimit,
            Status::NumericalError,
            Status::Undecided,
        ]
        .map(Status::name),
    )?;
    let status = m
        .py()
        .import("typing")?
        .getattr("Literal")?
        .get_item(names)?;
    m.add("Status", status)?;
    m.add(
        "__all__",
        [
            "Scenario",
            "ScenarioError",
            "ScenarioFileNotFoundError",
            "Solution",
            "Status",
            "cone",
            "solve",
            "solve_all",
        ],
    )?;
    Ok(())
}
