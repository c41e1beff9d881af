//! Batches: `croc.Solutions`, what `solve_all` returns (the answers, and
//! their statuses, free points, costs and margins as numpy arrays, so
//! that a batch of thousands is not read back one Python object at a
//! time); `croc.solve_iter`, the answers as they come (for a progress bar
//! or an early stop); and `croc.Sweep`, one scenario's start, goal or
//! durations swept over arrays, each item built in Rust from the scenario
//! already read, not validated anew from a Python document.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use croc_cli::batch;
use croc_cli::run::Outcome;
use croc_cli::scenario::{self as cli, ScenarioError as BadScenario};
use croc_kernel::problem::Status;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt, PyList, PyString};
use serde_json::Value;

use crate::document::Scenario;
use crate::error::{scenario_error, ScenarioError};
use crate::pool::{self, with_runner, Answer, Running};
use crate::row::Row;
use crate::solution::Solution;

/// The answers to a batch, in order, with their values as read-only numpy
/// arrays. A sequence of its items (`len`, indexing, iteration, `list()`):
/// a `Solution` each, or with `errors="return"` a `ScenarioError` where
/// an item could not be solved. `feasible` (N,) bool, `status_codes` (N,)
/// int8 (indices into `Solutions.STATUSES`, -1 for an error), `free_points`
/// (N, 3), `costs` (N,) and `margins` (N,), NaN where the answer has none;
/// the arrays are made once and shared (reading one copies nothing).
/// Indexing by an int gives an item; by a slice, an index array or a
/// boolean mask (`batch[batch.feasible]`) a `Solutions` of those items.
/// Equal to another `Solutions`, or a list, of equal items in order;
/// pickles as its items. `Solutions(items)` makes one from Solutions and
/// ScenarioErrors.
#[pyclass(module = "croc", frozen)]
pub struct Solutions {
    items: Vec<Py<PyAny>>,
    rows: Vec<Row>,
    feasible: Py<PyArray1<bool>>,
    status_codes: Py<PyArray1<i8>>,
    free_points: Py<PyArray2<f64>>,
    costs: Py<PyArray1<f64>>,
    margins: Py<PyArray1<f64>>,
}

/// `array`, made read-only: the arrays are shared by every reader.
fn frozen<'py, T>(array: Bound<'py, T>) -> PyResult<Py<T>> {
    array
        .as_any()
        .getattr("flags")?
        .setattr("writeable", false)?;
    Ok(array.unbind())
}

impl Solutions {
    pub(crate) fn build(py: Python<'_>, items: Vec<Py<PyAny>>, rows: Vec<Row>) -> PyResult<Self> {
        let feasible: Vec<bool> = rows.iter().map(|r| r.code == 0).collect();
        let codes: Vec<i8> = rows.iter().map(|r| r.code).collect();
        let points: Vec<f64> = rows.iter().flat_map(|r| r.free_point).collect();
        let costs: Vec<f64> = rows.iter().map(|r| r.cost).collect();
        let margins: Vec<f64> = rows.iter().map(|r| r.margin).collect();
        let free_points = PyArray1::from_vec(py, points).reshape([rows.len(), 3])?;
        Ok(Solutions {
            feasible: frozen(PyArray1::from_vec(py, feasible))?,
            status_codes: frozen(PyArray1::from_vec(py, codes))?,
            free_points: frozen(free_points)?,
            costs: frozen(PyArray1::from_vec(py, costs))?,
            margins: frozen(PyArray1::from_vec(py, margins))?,
            items,
            rows,
        })
    }

    /// The items at `positions` (each in range), as a new result set.
    fn subset(&self, py: Python<'_>, positions: &[usize]) -> PyResult<Self> {
        let items = positions
            .iter()
            .filter_map(|&i| self.items.get(i).map(|o| o.clone_ref(py)))
            .collect();
        let rows = positions
            .iter()
            .filter_map(|&i| self.rows.get(i).copied())
            .collect();
        Solutions::build(py, items, rows)
    }
}

#[pymethods]
impl Solutions {
    /// The status names in code order: `STATUSES[status_codes[i]]` is item
    /// i's `status`.
    #[classattr]
    #[allow(non_snake_case)]
    fn STATUSES() -> (
        &'static str,
        &'static str,
        &'static str,
        &'static str,
        &'static str,
    ) {
        let [a, b, c, d, e] = Status::ALL.map(Status::name);
        (a, b, c, d, e)
    }

    #[new]
    fn new(py: Python<'_>, items: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut objects = Vec::new();
        let mut rows = Vec::new();
        for (i, item) in items.try_iter()?.enumerate() {
            let item = item?;
            let row = if let Ok(s) = item.cast::<Solution>() {
                s.get().row()
            } else if item.is_instance_of::<ScenarioError>() {
                Row::ERROR
            } else {
                return Err(PyTypeError::new_err(format!(
                    "items[{i}]: a {} is neither a croc.Solution nor a croc.ScenarioError",
                    item.get_type().name()?
                )));
            };
            objects.push(item.unbind());
            rows.push(row);
        }
        Solutions::build(py, objects, rows)
    }

    /// Whether each answer is feasible, (N,) bool.
    #[getter]
    fn feasible(&self, py: Python<'_>) -> Py<PyArray1<bool>> {
        self.feasible.clone_ref(py)
    }

    /// Each answer's status as its index in `Solutions.STATUSES`, (N,)
    /// int8; -1 for an item that is an error.
    #[getter]
    fn status_codes(&self, py: Python<'_>) -> Py<PyArray1<i8>> {
        self.status_codes.clone_ref(py)
    }

    /// Each answer's free control point `y` (m), (N, 3); NaN unless feasible.
    #[getter]
    fn free_points(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.free_points.clone_ref(py)
    }

    /// Each answer's cost (in the cost's unit), (N,); NaN unless feasible.
    #[getter]
    fn costs(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.costs.clone_ref(py)
    }

    /// Each answer's margin (m), (N,); NaN where it has none.
    #[getter]
    fn margins(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.margins.clone_ref(py)
    }

    fn __len__(&self) -> usize {
        self.items.len()
    }

    fn __getitem__(&self, py: Python<'_>, key: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let n = self.items.len();
        if key.is_instance_of::<PyInt>() {
            let i: isize = key.extract()?;
            let at = if i < 0 {
                i.checked_add_unsigned(n)
            } else {
                Some(i)
            };
            return at
                .and_then(|i| usize::try_from(i).ok())
                .and_then(|i| self.items.get(i))
                .map(|o| o.clone_ref(py))
                .ok_or_else(|| {
                    PyIndexError::new_err(format!("index {i}: the batch has {n} item(s)"))
                });
        }
        // A slice, an index array or a boolean mask: numpy's own indexing
        // of the positions, so that every form numpy takes is taken.
        let positions = py
            .import("numpy")?
            .call_method1("arange", (n,))?
            .get_item(key)?;
        let positions: Vec<usize> = positions.call_method0("tolist")?.extract().map_err(|_| {
            PyTypeError::new_err(
                "a batch is indexed by an int, a slice, an index array or a boolean mask",
            )
        })?;
        Ok(Py::new(py, self.subset(py, &positions)?)?.into_any())
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let list = PyList::new(py, self.items.iter().map(|o| o.bind(py)))?;
        Ok(list.try_iter()?.into_any())
    }

    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        let theirs: Vec<Bound<'_, PyAny>> = if let Ok(o) = other.cast::<Solutions>() {
            o.get().items.iter().map(|i| i.bind(py).clone()).collect()
        } else if let Ok(list) = other.cast::<PyList>() {
            list.iter().collect()
        } else {
            return Ok(false);
        };
        if theirs.len() != self.items.len() {
            return Ok(false);
        }
        for (mine, theirs) in self.items.iter().zip(&theirs) {
            if !mine.bind(py).eq(theirs)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Pickled as its items.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyList>,))> {
        let items = PyList::new(py, self.items.iter().map(|o| o.bind(py)))?;
        Ok((py.get_type::<Solutions>().into_any(), (items,)))
    }

    fn __repr__(&self) -> String {
        let count = |code: i8| self.rows.iter().filter(|r| r.code == code).count();
        let others = self.rows.len() - count(0) - count(1) - count(-1);
        let mut parts = vec![
            format!("{} feasible", count(0)),
            format!("{} infeasible", count(1)),
        ];
        if others > 0 {
            parts.push(format!("{others} without a verdict"));
        }
        if count(-1) > 0 {
            parts.push(format!("{} error(s)", count(-1)));
        }
        format!(
            "Solutions({} answer(s): {})",
            self.rows.len(),
            parts.join(", ")
        )
    }
}

/// `errors=`: whether an item's error takes its place (`"return"`) or is
/// raised (`"raise"`).
pub(crate) fn keep_errors(errors: &str) -> PyResult<bool> {
    match errors {
        "raise" => Ok(false),
        "return" => Ok(true),
        other => Err(PyValueError::new_err(format!(
            "errors: \"raise\" or \"return\", found {other:?}"
        ))),
    }
}

/// `threads=`: every core by default, else 1 to 1024.
pub(crate) fn threads(threads: Option<i64>) -> PyResult<usize> {
    match threads {
        None => Ok(batch::cores()),
        Some(n) => usize::try_from(n)
            .ok()
            .filter(|n| (1..=1024).contains(n))
            .ok_or_else(|| PyValueError::new_err(format!("threads: from 1 to 1024, found {n}"))),
    }
}

/// The scenarios of a batch: a `Sweep`'s items as they are, or any
/// iterable of `Scenario`s. Also how many a worker takes at a time: a
/// sweep's neighbours in runs, for its warm starts.
pub(crate) fn items(
    scenarios: &Bound<'_, PyAny>,
    threads: usize,
) -> PyResult<(Vec<Arc<cli::Scenario>>, usize)> {
    if let Ok(sweep) = scenarios.cast::<Sweep>() {
        let items = sweep.get().items.clone();
        // Eight runs a worker: long enough that most items follow their
        // neighbour, enough of them that the workers end together.
        let chunk = items.len() / (threads * 8).max(1);
        return Ok((items, chunk.max(1)));
    }
    let mut inner = Vec::new();
    for (i, item) in scenarios.try_iter()?.enumerate() {
        let item = item?;
        let s = item.cast::<Scenario>().map_err(|_| {
            PyTypeError::new_err(format!(
                "scenarios[{i}]: a {} is not a croc.Scenario",
                item.get_type()
                    .name()
                    .map_or_else(|_| "?".into(), |n| n.to_string())
            ))
        })?;
        inner.push(s.get().shared());
    }
    Ok((inner, 1))
}

/// Item `i`'s answer as a Python object (its `Solution`, or its error
/// named `scenarios[i]...`, raised or with `keep_errors` returned) and
/// its row of the arrays.
fn item(
    py: Python<'_>,
    i: usize,
    s: Arc<cli::Scenario>,
    outcome: Result<Outcome, BadScenario>,
    keep_errors: bool,
) -> PyResult<(Py<PyAny>, Row)> {
    match outcome {
        Ok(o) => {
            let row = Row::of(&o);
            Ok((Py::new(py, Solution::new(s, o))?.into_any(), row))
        }
        Err(e) => {
            let e = BadScenario {
                field: format!("scenarios[{i}].{}", e.field),
                message: e.message,
            };
            if keep_errors {
                Ok((scenario_error(py, &e).into_value(py).into_any(), Row::ERROR))
            } else {
                Err(scenario_error(py, &e))
            }
        }
    }
}

fn unfinished(i: usize) -> PyErr {
    PyRuntimeError::new_err(format!(
        "internal error: the worker of scenarios[{i}] did not finish"
    ))
}

/// Solves `inner` on `threads` workers without the GIL, calling
/// `callback(i, answer)` (when given) for each answer as it arrives, and
/// returns them in order. A callback that raises stops the batch.
pub(crate) fn run(
    py: Python<'_>,
    inner: Vec<Arc<cli::Scenario>>,
    threads: usize,
    chunk: usize,
    keep_errors: bool,
    callback: Option<&Bound<'_, PyAny>>,
) -> PyResult<Solutions> {
    let count = inner.len();
    let call = |i: usize, object: &Py<PyAny>| -> PyResult<()> {
        if let Some(f) = callback {
            f.call1((i, object.bind(py)))?;
        }
        Ok(())
    };
    if let [only] = inner.as_slice() {
        // One item: solved on this thread, as `solve` does (no hand-off).
        let outcome = py
            .detach(|| with_runner(|runner| runner.run(only)))
            .map_err(PyRuntimeError::new_err)?;
        let (object, row) = item(py, 0, Arc::clone(only), outcome, keep_errors)?;
        call(0, &object)?;
        return Solutions::build(py, vec![object], vec![row]);
    }
    let mut running = pool::start(inner, threads, chunk).map_err(PyRuntimeError::new_err)?;
    let mut out: Vec<Option<(Py<PyAny>, Row)>> = (0..count).map(|_| None).collect();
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
            let (object, row) = match (answer, running.items().get(i)) {
                (Some(outcome), Some(s)) => item(py, i, Arc::clone(s), outcome, keep_errors)?,
                (None, _) | (_, None) => return Err(unfinished(i)),
            };
            call(i, &object)?;
            if let Some(slot) = out.get_mut(i) {
                *slot = Some((object, row));
                received += 1;
            }
        }
    }
    let mut objects = Vec::with_capacity(count);
    let mut rows = Vec::with_capacity(count);
    for (i, slot) in out.into_iter().enumerate() {
        let (object, row) = slot.ok_or_else(|| unfinished(i))?;
        objects.push(object);
        rows.push(row);
    }
    Solutions::build(py, objects, rows)
}

/// A batch's answers as they come: each `next()` gives `(i, answer)` for
/// the next item solved, in the order the workers finish them (not the
/// items' order); `len()` is the batch's size, so that
/// `tqdm(croc.solve_iter(batch))` knows its total. The workers solve ahead
/// while the caller handles an answer. Dropping it (leaving the loop)
/// stops the batch; Ctrl-C raises from `next()`.
#[pyclass(module = "croc", frozen)]
pub struct SolveIter {
    state: Mutex<IterState>,
    total: usize,
    keep_errors: bool,
}

struct IterState {
    /// The batch under way (`None` once every answer was given, or when
    /// the batch was empty).
    running: Option<Running>,
    /// Answers received and not yet given.
    ready: VecDeque<Answer>,
    given: usize,
}

#[pymethods]
impl SolveIter {
    fn __iter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    fn __len__(&self) -> usize {
        self.total
    }

    fn __next__(&self, py: Python<'_>) -> PyResult<Option<(usize, Py<PyAny>)>> {
        loop {
            let next = {
                let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
                if state.given >= self.total {
                    state.running = None;
                    return Ok(None);
                }
                let state = &mut *state;
                match (state.ready.pop_front(), &state.running) {
                    (Some((i, answer)), Some(running)) => {
                        state.given += 1;
                        let s = running.items().get(i).map(Arc::clone);
                        Some((i, answer, s))
                    }
                    _ => None,
                }
            };
            if let Some((i, answer, s)) = next {
                let (Some(outcome), Some(s)) = (answer, s) else {
                    return Err(unfinished(i));
                };
                let (object, _) = item(py, i, s, outcome, self.keep_errors)?;
                return Ok(Some((i, object)));
            }
            // Wait without the GIL (and take the lock without it, so that a
            // thread waiting for the lock never holds the GIL the waiter
            // needs back).
            let waited = py.detach(|| {
                let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
                let answers = match &state.running {
                    Some(running) => running.wait(Duration::from_millis(100), 256),
                    None => Err(()),
                };
                match answers {
                    Ok(answers) => {
                        state.ready.extend(answers);
                        Ok(())
                    }
                    Err(()) => Err(state.given),
                }
            });
            py.check_signals()?;
            if let Err(given) = waited {
                return Err(unfinished(given));
            }
        }
    }
}

/// Starts `inner` and gives its answers as they come.
pub(crate) fn iterate(
    inner: Vec<Arc<cli::Scenario>>,
    threads: usize,
    chunk: usize,
    keep_errors: bool,
) -> PyResult<SolveIter> {
    let total = inner.len();
    let running = if total == 0 {
        None
    } else {
        Some(pool::start(inner, threads, chunk).map_err(PyRuntimeError::new_err)?)
    };
    Ok(SolveIter {
        state: Mutex::new(IterState {
            running,
            ready: VecDeque::new(),
            given: 0,
        }),
        total,
        keep_errors,
    })
}

/// Which part of which state a swept column sets.
#[derive(Clone, Copy, PartialEq, Eq)]
enum End {
    Init,
    Goal,
}

impl End {
    fn table(self) -> &'static str {
        match self {
            End::Init => "init",
            End::Goal => "goal",
        }
    }
}

/// A swept part of a state: `init.dc = values[i]` for item `i`.
struct Column {
    end: End,
    part: &'static str,
    values: Vec<[f64; 3]>,
}

/// The state parts a sweep may set, by their schema names.
const PARTS: [&str; 5] = ["c", "dc", "ddc", "dddc", "L"];

fn part_mut<'s>(
    state: &'s mut croc_kernel::problem::State<f64>,
    part: &str,
) -> Option<&'s mut [f64; 3]> {
    match part {
        "c" => Some(&mut state.c),
        "dc" => Some(&mut state.dc),
        "ddc" => Some(&mut state.ddc),
        "dddc" => Some(&mut state.dddc),
        "L" => Some(&mut state.l),
        _ => None,
    }
}

/// One scenario solved over arrays of starts, goals or durations (from
/// `Scenario.sweep`): item `i` is the scenario with row `i` of each array
/// in place (`init.dc = init["dc"][i]`, ...). Its items are built from the
/// scenario already read, each one's numbers checked as a scenario's are
/// (errors name `sweep[i]` and the field); only the first is validated
/// as a whole document, which it shares with the rest. `solve()` answers
/// it (a `Solutions`), `croc.solve_all` and `croc.solve_iter` take it as
/// a batch; workers take runs of neighbouring items, so that with warm
/// starts each item starts from the rows active at its neighbour's answer.
/// `sweep[i]` is item `i` as a `Scenario`, `len(sweep)` their number.
#[pyclass(module = "croc", frozen)]
pub struct Sweep {
    base: Py<Scenario>,
    columns: Vec<Column>,
    /// Each item's duration combinations, when swept.
    durations: Option<Vec<Vec<Vec<f64>>>>,
    warm_start: bool,
    items: Vec<Arc<cli::Scenario>>,
}

impl Sweep {
    /// Item `i`'s changes to the scenario, as a JSON merge patch.
    fn patch(&self, i: usize) -> Value {
        let mut patch = serde_json::Map::new();
        for column in &self.columns {
            if let Some(v) = column.values.get(i) {
                let table = patch
                    .entry(column.end.table())
                    .or_insert_with(|| Value::Object(serde_json::Map::new()));
                if let Value::Object(t) = table {
                    t.insert(column.part.to_string(), serde_json::json!(v));
                }
            }
        }
        let mut problem = serde_json::Map::new();
        problem.insert("warm_start".into(), Value::Bool(self.warm_start));
        if let Some(d) = self.durations.as_ref().and_then(|d| d.get(i)) {
            problem.insert("durations".into(), serde_json::json!(d));
        }
        patch.insert("problem".into(), Value::Object(problem));
        Value::Object(patch)
    }
}

/// `value` as a float64 array, or a `ValueError` naming `field`.
fn array<'py>(
    py: Python<'py>,
    value: &Bound<'py, PyAny>,
    field: &str,
) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    py.import("numpy")?
        .call_method("asarray", (value,), Some(&kwargs))
        .and_then(|a| a.extract::<PyReadonlyArrayDyn<'py, f64>>())
        .map_err(|e| {
            scenario_error(
                py,
                &BadScenario::new(field, format!("not an array of numbers ({e})")),
            )
        })
}

/// Checks that every number is finite, naming the first that is not.
fn finite(py: Python<'_>, field: &str, values: &[f64], per_item: usize) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(scenario_error(
            py,
            &BadScenario::new(
                format!("{field}[{}]", k / per_item.max(1)),
                "not a finite number (NaN or infinite)",
            ),
        )),
    }
}

/// Builds a sweep of `base` (see `Scenario.sweep`).
pub(crate) fn sweep(
    py: Python<'_>,
    base: &Bound<'_, Scenario>,
    init: Option<&Bound<'_, PyDict>>,
    goal: Option<&Bound<'_, PyDict>>,
    durations: Option<&Bound<'_, PyAny>>,
    warm_start: bool,
) -> PyResult<Sweep> {
    let mut columns = Vec::new();
    // How many items, and which array said so first.
    let mut count: Option<(usize, String)> = None;
    let mut agree = |n: usize, field: &str| -> PyResult<()> {
        match &count {
            Some((m, first)) if *m != n => Err(PyValueError::new_err(format!(
                "{field}: {n} item(s), but {first} has {m}: every swept array has one row per item"
            ))),
            Some(_) => Ok(()),
            None => {
                count = Some((n, field.to_string()));
                Ok(())
            }
        }
    };
    for (end, table) in [(End::Init, init), (End::Goal, goal)] {
        let Some(table) = table else { continue };
        for (key, value) in table.iter() {
            let key: String = key
                .cast::<PyString>()
                .map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{}: keys are state parts ({})",
                        end.table(),
                        PARTS.join(", ")
                    ))
                })?
                .to_cow()?
                .into_owned();
            let field = format!("{}.{key}", end.table());
            let part = PARTS.iter().find(|p| **p == key).copied().ok_or_else(|| {
                scenario_error(
                    py,
                    &BadScenario::new(
                        &field,
                        format!("not a state part that can be swept ({})", PARTS.join(", ")),
                    ),
                )
            })?;
            let a = array(py, &value, &field)?;
            let shape = a.shape().to_vec();
            if shape.len() != 2 || shape[1] != 3 {
                return Err(scenario_error(
                    py,
                    &BadScenario::new(
                        &field,
                        format!("an (N, 3) array, one row per item, found shape {shape:?}"),
                    ),
                ));
            }
            let flat: Vec<f64> = a.as_array().iter().copied().collect();
            finite(py, &field, &flat, 3)?;
            agree(shape[0], &field)?;
            let values = flat.chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect();
            columns.push(Column { end, part, values });
        }
    }
    let phases = base.get().inner().phases.len();
    let durations = match durations {
        None => None,
        Some(d) => {
            let field = "problem.durations";
            let a = array(py, d, field)?;
            let shape = a.shape().to_vec();
            // (N, phases): one combination an item; (N, K, phases): K
            // candidates an item, searched as the scenario searches.
            let (n, k) = match shape.as_slice() {
                [n, p] if *p == phases => (*n, 1),
                [n, k, p] if *p == phases && *k > 0 => (*n, *k),
                _ => {
                    return Err(scenario_error(py, &BadScenario::new(field, format!(
                        "an (N, {phases}) array (one combination an item) or (N, K, {phases}) (K candidates an item) for {phases} phase(s), found shape {shape:?}"
                    ))))
                }
            };
            let flat: Vec<f64> = a.as_array().iter().copied().collect();
            finite(py, field, &flat, k * phases)?;
            agree(n, field)?;
            let per_item = (k * phases).max(1);
            Some(
                flat.chunks_exact(per_item)
                    .map(|item| {
                        item.chunks_exact(phases.max(1))
                            .map(<[f64]>::to_vec)
                            .collect()
                    })
                    .collect::<Vec<Vec<Vec<f64>>>>(),
            )
        }
    };
    let Some((n, _)) = count else {
        return Err(PyValueError::new_err(
            "nothing to sweep: give init, goal (dicts of (N, 3) arrays) or durations",
        ));
    };
    let mut made = Sweep {
        base: base.clone().unbind(),
        columns,
        durations,
        warm_start,
        items: Vec::with_capacity(n),
    };
    if n == 0 {
        return Ok(made);
    }
    // The whole document once, with the first item's values: what only
    // reading a document checks (a part no constraint uses, a goal for a
    // capture) is the same for every item.
    let first = base.get().replaced(py, made.patch(0))?;
    let template = first.inner().clone();
    for i in 0..n {
        let mut s = template.clone();
        for column in &made.columns {
            let state = match column.end {
                End::Init => &mut s.problem.start,
                End::Goal => &mut s.problem.goal,
            };
            if let (Some(slot), Some(v)) = (part_mut(state, column.part), column.values.get(i)) {
                *slot = *v;
            }
        }
        if let Some(d) = made.durations.as_ref().and_then(|d| d.get(i)) {
            s.durations.clone_from(d);
        }
        cli::check(&s).map_err(|e| {
            scenario_error(
                py,
                &BadScenario::new(format!("sweep[{i}].{}", e.field), e.message),
            )
        })?;
        made.items.push(Arc::new(s));
    }
    Ok(made)
}

#[pymethods]
impl Sweep {
    fn __len__(&self) -> usize {
        self.items.len()
    }

    /// Item `i` as a `Scenario` (the scenario with item `i`'s values, as
    /// `replace` would make it).
    fn __getitem__(&self, py: Python<'_>, i: isize) -> PyResult<Scenario> {
        let n = self.items.len();
        let at = if i < 0 {
            i.checked_add_unsigned(n)
        } else {
            Some(i)
        }
        .and_then(|i| usize::try_from(i).ok())
        .filter(|i| *i < n)
        .ok_or_else(|| PyIndexError::new_err(format!("index {i}: the sweep has {n} item(s)")))?;
        self.base.get().replaced(py, self.patch(at))
    }

    /// Solves every item on `threads` workers (as `croc.solve_all`).
    #[pyo3(signature = (threads = None, errors = "raise", callback = None))]
    fn solve(
        &self,
        py: Python<'_>,
        threads: Option<i64>,
        errors: &str,
        callback: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Solutions> {
        let keep = keep_errors(errors)?;
        let threads = self::threads(threads)?;
        let chunk = (self.items.len() / (threads * 8).max(1)).max(1);
        run(py, self.items.clone(), threads, chunk, keep, callback)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let mut swept: Vec<String> = self
            .columns
            .iter()
            .map(|c| format!("{}.{}", c.end.table(), c.part))
            .collect();
        if self.durations.is_some() {
            swept.push("problem.durations".into());
        }
        format!(
            "Sweep({} item(s) of {} over {}, warm_start={})",
            self.items.len(),
            self.base
                .bind(py)
                .repr()
                .map_or_else(|_| "?".into(), |r| r.to_string()),
            swept.join(", "),
            if self.warm_start { "True" } else { "False" }
        )
    }
}
