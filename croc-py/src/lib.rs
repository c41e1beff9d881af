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

mod batch;
mod cover;
mod document;
mod error;
mod pool;
mod row;
mod scenario;
mod solution;

use croc_kernel::problem::Status;
use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;

use document::Scenario;
use error::ScenarioError;
use solution::Solution;

/// Solves one scenario: its cones, its duration search, the kernel.
#[pyfunction]
fn solve(py: Python<'_>, scenario: &Scenario) -> PyResult<Solution> {
    scenario.solve(py)
}

/// Solves many scenarios on `threads` workers (every core by default; 1 to
/// 1024, else `ValueError`), without the GIL; the answers in order, as a
/// `Solutions` (a sequence of them, with their statuses, free points,
/// costs and margins as numpy arrays). `scenarios` is any iterable of
/// scenarios, or a `Sweep`. The workers and their runners are kept between
/// calls, so a small batch costs about its solves. A scenario that cannot
/// be solved (a bad cone) raises `ScenarioError` naming it
/// (`scenarios[i]...`), or with `errors="return"` takes that error's place.
/// `callback(i, answer)`, when given, is called for each answer as it
/// arrives (in the order the workers finish: a progress bar's update); if
/// it raises, the batch stops. Ctrl-C (any signal whose handler raises)
/// stops the batch within a tenth of a second.
#[pyfunction]
#[pyo3(signature = (scenarios, threads = None, errors = "raise", callback = None))]
fn solve_all(
    py: Python<'_>,
    scenarios: &Bound<'_, PyAny>,
    threads: Option<i64>,
    errors: &str,
    callback: Option<&Bound<'_, PyAny>>,
) -> PyResult<batch::Solutions> {
    let keep = batch::keep_errors(errors)?;
    let threads = batch::threads(threads)?;
    let (inner, chunk) = batch::items(scenarios, threads)?;
    batch::run(py, inner, threads, chunk, keep, callback)
}

/// The answers to many scenarios as they come: an iterator of `(i,
/// answer)`, `i` the item's index, in the order the workers finish (not
/// the items'), with `len()` the batch's size, so that
/// `tqdm(croc.solve_iter(batch))` shows its progress. Takes what
/// `solve_all` takes; the workers solve ahead while the loop runs, and
/// leaving the loop (dropping the iterator) stops them. With
/// `errors="return"` an item that cannot be solved gives its
/// `ScenarioError` as its answer.
#[pyfunction]
#[pyo3(signature = (scenarios, threads = None, errors = "raise"))]
fn solve_iter(
    scenarios: &Bound<'_, PyAny>,
    threads: Option<i64>,
    errors: &str,
) -> PyResult<batch::SolveIter> {
    let keep = batch::keep_errors(errors)?;
    let threads = batch::threads(threads)?;
    let (inner, chunk) = batch::items(scenarios, threads)?;
    batch::iterate(inner, threads, chunk, keep)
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
    m.add_class::<batch::Solutions>()?;
    m.add_class::<batch::SolveIter>()?;
    m.add_class::<batch::Sweep>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(solve_all, m)?)?;
    m.add_function(wrap_pyfunction!(solve_iter, m)?)?;
    m.add_function(wrap_pyfunction!(cone, m)?)?;
    m.add_class::<cover::DurationCover>()?;
    m.add_function(wrap_pyfunction!(cover::cover_durations, m)?)?;
    // tests/results/DURATIONS.md's cover (`durations = "steps"`).
    let steps = croc_cli::durations::STEP_DURATIONS
        .iter()
        .map(|d| pyo3::types::PyTuple::new(m.py(), d))
        .collect::<PyResult<Vec<_>>>()?;
    m.add("STEP_DURATIONS", pyo3::types::PyTuple::new(m.py(), steps)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // `Solution.status`'s values, as a type (typing.Literal).
    let names = pyo3::types::PyTuple::new(m.py(), Status::ALL.map(Status::name))?;
    let status = m
        .py()
        .import("typing")?
        .getattr("Literal")?
        .get_item(names)?;
    m.add("Status", status)?;
    m.add(
        "__all__",
        [
            "DurationCover",
            "STEP_DURATIONS",
            "Scenario",
            "ScenarioError",
            "ScenarioFileNotFoundError",
            "Solution",
            "Solutions",
            "SolveIter",
            "Status",
            "Sweep",
            "cone",
            "cover_durations",
            "solve",
            "solve_all",
            "solve_iter",
        ],
    )?;
    Ok(())
}
