//! `croc.Scenario`: a validated scenario, read the ways the command reads
//! one (a file, TOML or JSON text) or from Python values (a dict, keyword
//! arguments), always through the command's own parser, so that what is
//! accepted, and every error message, is the same.

use std::path::PathBuf;
use std::sync::Arc;

use croc_cli::run::{generators, ConeRows, Runner};
use croc_cli::scenario::{self, ScenarioError as BadScenario, SupportSpec};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::Value;

use crate::error::scenario_error;
use crate::solution::Solution;

/// A validated scenario. `Scenario(**tables)` takes one keyword argument per
/// top-level table of the schema (`schema`, `robot`, `problem`, `init`,
/// `goal`, `phase`, ...; `schema` may be left out), validated as
/// `from_dict`; with none, it is the shipped flat-ground walking step. Two
/// are equal when both validate to the same problem, however written. A
/// scenario cannot change: it pickles as its JSON, and a copy is itself.
#[pyclass(module = "croc", frozen)]
pub struct Scenario {
    /// Shared with the batches that solve it (no copy per item).
    inner: Arc<scenario::Scenario>,
    /// Where it came from, for `repr`.
    source: String,
    /// What it was read from, for `to_dict`, `to_json`, `replace` and
    /// pickling.
    document: Document,
    /// The document as a JSON value, once asked for.
    value: std::sync::OnceLock<Value>,
}

/// A scenario as it was given: text (read again when asked for as a
/// dict), or the JSON value a dict became.
enum Document {
    Text { text: String, json: bool },
    Value(Value),
}

impl Document {
    /// The document as a JSON value.
    fn value(&self) -> Result<Value, String> {
        match self {
            Document::Value(v) => Ok(v.clone()),
            Document::Text { text, json: true } => {
                serde_json::from_str(text).map_err(|e| e.to_string())
            }
            Document::Text { text, json: false } => toml::from_str(text).map_err(|e| e.to_string()),
        }
    }
}

impl Scenario {
    pub(crate) fn inner(&self) -> &scenario::Scenario {
        &self.inner
    }

    /// The scenario, shared.
    pub(crate) fn shared(&self) -> Arc<scenario::Scenario> {
        Arc::clone(&self.inner)
    }

    fn parse(py: Python<'_>, text: &str, json: bool, source: &str) -> PyResult<Self> {
        scenario::parse(text, json, source)
            .map(|inner| Scenario {
                inner: Arc::new(inner),
                source: source.to_string(),
                document: Document::Text {
                    text: text.to_string(),
                    json,
                },
                value: std::sync::OnceLock::new(),
            })
            .map_err(|e| scenario_error(py, &e))
    }

    fn document_value(&self) -> PyResult<&Value> {
        if let Some(v) = self.value.get() {
            return Ok(v);
        }
        let v = self.document.value().map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!(
                "internal error: the scenario's own text reads back as {e}"
            ))
        })?;
        Ok(self.value.get_or_init(|| v))
    }

    /// The scenario with `patch` applied to its document (a JSON merge
    /// patch), validated anew.
    pub(crate) fn replaced(&self, py: Python<'_>, patch: Value) -> PyResult<Self> {
        let mut document = self.document_value()?.clone();
        merge_patch(&mut document, patch);
        let source = if self.source.ends_with(" (replaced)") {
            self.source.clone()
        } else {
            format!("{} (replaced)", self.source)
        };
        Self::from_value(py, document, &source)
    }

    /// A scenario from a JSON value (a dict converted, or a document
    /// changed).
    fn from_value(py: Python<'_>, value: Value, source: &str) -> PyResult<Self> {
        scenario::from_value(value.clone(), source)
            .map(|inner| Scenario {
                inner: Arc::new(inner),
                source: source.to_string(),
                document: Document::Value(value),
                value: std::sync::OnceLock::new(),
            })
            .map_err(|e| scenario_error(py, &e))
    }
}

/// The source the shipped walking step is reported under (in `repr`).
const SHIPPED: &str = "<the shipped walking step>";

/// Why a Python value is not a scenario value.
pub(crate) enum NotAValue {
    /// A number that is NaN or infinite, at the field named.
    NonFinite(String),
    /// A value of no scenario type (a Python error, raised as it is).
    Other(PyErr),
}

impl NotAValue {
    pub(crate) fn into_py_err(self, py: Python<'_>) -> PyErr {
        match self {
            NotAValue::NonFinite(field) => scenario_error(
                py,
                &BadScenario::new(field, "not a finite number (NaN or infinite)"),
            ),
            NotAValue::Other(e) => e,
        }
    }
}

impl From<PyErr> for NotAValue {
    fn from(e: PyErr) -> Self {
        NotAValue::Other(e)
    }
}

/// Where a value sits in the scenario, written out only when an error
/// names it (a path string per element cost more than the conversion).
#[derive(Clone, Copy)]
enum Path<'a> {
    /// A field given as text: the top level (`""`) or a named one.
    Root(&'a str),
    Key(&'a Path<'a>, &'a str),
    Index(&'a Path<'a>, usize),
}

impl std::fmt::Display for Path<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Path::Root(name) => f.write_str(name),
            Path::Key(Path::Root(""), key) => f.write_str(key),
            Path::Key(parent, key) => write!(f, "{parent}.{key}"),
            Path::Index(parent, i) => write!(f, "{parent}[{i}]"),
        }
    }
}

/// A Python value (dicts, lists, tuples, numbers, strings, numpy arrays
/// and scalars) as a JSON value, or why not: a NaN or infinity names its
/// field (`field` is the path of `value`, empty at the top level).
pub(crate) fn to_value(value: &Bound<'_, PyAny>, field: &str) -> Result<Value, NotAValue> {
    convert(value, &Path::Root(field))
}

fn convert(value: &Bound<'_, PyAny>, path: &Path<'_>) -> Result<Value, NotAValue> {
    use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyTuple};
    let named = |path: &Path<'_>| field_or_top(&path.to_string());
    // The common types first, each by an exact check: a list must not be
    // asked for `tolist` (the failed lookup raises, and costs a microsecond).
    if let Ok(f) = value.cast_exact::<PyFloat>() {
        return number(f.value(), path);
    }
    if let Ok(list) = value.cast_exact::<PyList>() {
        let mut out = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            out.push(convert(&item, &Path::Index(path, i))?);
        }
        return Ok(Value::Array(out));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key = k.cast::<PyString>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{}: keys are strings, found a {}",
                    named(path),
                    k.get_type()
                        .name()
                        .map_or_else(|_| "?".into(), |n| n.to_string())
                ))
            })?;
            let key = key.to_cow()?;
            let item = convert(&v, &Path::Key(path, &key))?;
            map.insert(key.into_owned(), item);
        }
        return Ok(Value::Object(map));
    }
    if value.is_none() {
        return Ok(Value::Null);
    }
    // (A bool is an int in Python: asked first.)
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if value.cast::<PyInt>().is_ok() {
        return match (value.extract::<i64>(), value.extract::<u64>()) {
            (Ok(i), _) => Ok(Value::from(i)),
            (_, Ok(u)) => Ok(Value::from(u)),
            _ => Ok(Value::from(value.extract::<f64>()?)),
        };
    }
    if let Ok(f) = value.cast::<PyFloat>() {
        return number(f.value(), path);
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(t) = value.cast::<PyTuple>() {
        let mut out = Vec::with_capacity(t.len());
        for (i, item) in t.iter().enumerate() {
            out.push(convert(&item, &Path::Index(path, i))?);
        }
        return Ok(Value::Array(out));
    }
    // numpy arrays and scalars: their Python lists and numbers.
    if let Ok(tolist) = value.getattr("tolist") {
        if let Ok(array) = value.cast::<numpy::PyUntypedArray>() {
            points_layout(array, path)?;
        }
        return convert(&tolist.call0()?, path);
    }
    // An SE3 placement (pinocchio's `SE3`, or any object with a 4x4
    // `homogeneous`): its homogeneous matrix. Asked only of values of no
    // other type, so that no list or array pays for the lookup.
    if let Ok(homogeneous) = value.getattr("homogeneous") {
        return convert(&homogeneous, path);
    }
    if let Ok(items) = value.try_iter() {
        let mut out = Vec::new();
        for (i, item) in items.enumerate() {
            out.push(convert(&item?, &Path::Index(path, i))?);
        }
        return Ok(Value::Array(out));
    }
    Err(NotAValue::Other(PyTypeError::new_err(format!(
        "{}: a {} is not a scenario value (numbers, strings, lists, dicts, numpy arrays)",
        named(path),
        value.get_type().name()?
    ))))
}

/// Refuses a numpy array of points whose layout cannot be told: points are
/// rows, `(n, 3)`, but the reference implementation and ndcurves take them
/// as columns, `(3, n)`; a `(3, 3)` array reads either way, and a `(3, n)`
/// one would fail on its row length with a message that does not say why.
/// (A list of lists is unambiguous: each inner list is a point.)
fn points_layout(
    array: &Bound<'_, numpy::PyUntypedArray>,
    path: &Path<'_>,
) -> Result<(), NotAValue> {
    use numpy::PyUntypedArrayMethods;
    if !matches!(path, Path::Key(_, "points")) || array.ndim() != 2 {
        return Ok(());
    }
    let message = match array.shape() {
        [3, 3] => "a (3, 3) array is ambiguous: points are rows, (n, 3), one point per row; \
                   give them as a list of points (`array.tolist()`), or as `array.T.tolist()` \
                   if the columns are the points"
            .to_string(),
        [3, n] if *n != 3 => format!(
            "a (3, {n}) array: points are rows, (n, 3), one point per row; \
             transpose it (`array.T`) if its columns are the points"
        ),
        _ => return Ok(()),
    };
    Err(NotAValue::Other(crate::error::scenario_error(
        array.py(),
        &BadScenario::new(path.to_string(), message),
    )))
}

/// Applies a JSON merge patch (RFC 7396) to `target`.
fn merge_patch(target: &mut Value, patch: Value) {
    let Value::Object(patch) = patch else {
        *target = patch;
        return;
    };
    if !target.is_object() {
        *target = Value::Object(serde_json::Map::new());
    }
    if let Value::Object(map) = target {
        for (key, value) in patch {
            if value.is_null() {
                map.remove(&key);
            } else {
                merge_patch(map.entry(key).or_insert(Value::Null), value);
            }
        }
    }
}

/// A finite float as a JSON number; NaN and infinities name their field.
fn number(v: f64, path: &Path<'_>) -> Result<Value, NotAValue> {
    serde_json::Number::from_f64(v)
        .map(Value::Number)
        .ok_or_else(|| NotAValue::NonFinite(field_or_top(&path.to_string())))
}

/// The field, or "the scenario" for the top level.
fn field_or_top(field: &str) -> String {
    if field.is_empty() {
        "the scenario".to_string()
    } else {
        field.to_string()
    }
}

#[pymethods]
impl Scenario {
    /// A scenario from keyword arguments, one per top-level table of the
    /// schema: `Scenario(schema=1, robot={...}, problem={...}, init={...},
    /// phase=[...])`; with none, the shipped walking step.
    #[new]
    #[pyo3(signature = (**tables))]
    fn new(py: Python<'_>, tables: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        match tables {
            Some(tables) if !tables.is_empty() => Self::from_dict(py, tables),
            _ => Self::parse(
                py,
                scenario::DEFAULT_SCENARIO,
                false,
                // Not the file it is built from: the user has no such path.
                SHIPPED,
            ),
        }
    }

    /// A scenario file: JSON with a `.json` extension, else TOML. A path
    /// that does not exist raises `ScenarioFileNotFoundError` (a
    /// `FileNotFoundError` and a `ScenarioError`).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| crate::error::unreadable(py, &source, &e))?;
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        Self::parse(py, &text, json, &source)
    }

    /// A scenario from TOML text; `source` names it in errors
    /// (`source:line:column` for syntax) and in `repr`.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<toml>"))]
    fn from_toml(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, false, source)
    }

    /// A scenario from JSON text; `source` names it in errors
    /// (`source:line:column` for syntax) and in `repr`.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<json>"))]
    fn from_json(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, true, source)
    }

    /// The JSON form of the schema as a dict; numpy arrays are accepted
    /// wherever a list of numbers is. `schema` may be left out: it is then
    /// the one version this package reads, 1 (`to_dict` has it written).
    #[staticmethod]
    fn from_dict(py: Python<'_>, scenario: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut value = to_value(scenario.as_any(), "").map_err(|e| e.into_py_err(py))?;
        // A dict is written in this process, against the schema of the
        // package that reads it: there is no older file whose version could
        // be misread. Files keep stating theirs (the command requires it).
        if let Value::Object(map) = &mut value {
            map.entry("schema").or_insert(Value::from(scenario::SCHEMA));
        }
        Self::from_value(py, value, "<dict>")
    }

    /// The same scenario with some of its tables changed, as a JSON merge
    /// patch (RFC 7396) changes a document: a dict merges into the table
    /// it names, key by key, any other value replaces it, and `None`
    /// removes it. `s.replace(init={"dc": [0.3, 0, 0]})` keeps `init.c`;
    /// `s.replace(problem={"durations": [[0.5]]})` the rest of `problem`.
    /// Validated as a new scenario (the parts unchanged are not converted
    /// again), errors naming the field.
    #[pyo3(signature = (**tables))]
    fn replace(&self, py: Python<'_>, tables: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let patch = match tables {
            Some(tables) => to_value(tables.as_any(), "").map_err(|e| e.into_py_err(py))?,
            None => Value::Object(serde_json::Map::new()),
        };
        self.replaced(py, patch)
    }

    /// The scenario solved over arrays, one item a row: `init` and `goal`
    /// map state parts (`c`, `dc`, `ddc`, `dddc`, `L`) to `(N, 3)` arrays,
    /// `durations` is `(N, phases)` (one combination an item) or
    /// `(N, K, phases)` (K candidates an item); what is not swept is the
    /// scenario's. With `warm_start` (the default) each item starts from
    /// the rows active at the answer to the one its worker solved before,
    /// its neighbour: the same verdicts, and free points to rounding, as
    /// cold starts. Returns a `Sweep` (its `solve()` answers it); errors
    /// name the field, `sweep[i].init.dc` for item `i`'s numbers.
    #[pyo3(signature = (*, init = None, goal = None, durations = None, warm_start = true))]
    fn sweep(
        slf: &Bound<'_, Self>,
        init: Option<&Bound<'_, PyDict>>,
        goal: Option<&Bound<'_, PyDict>>,
        durations: Option<&Bound<'_, PyAny>>,
        warm_start: bool,
    ) -> PyResult<crate::batch::Sweep> {
        crate::batch::sweep(slf.py(), slf, init, goal, durations, warm_start)
    }

    /// The scenario as it was given, in the JSON form of the schema, as a
    /// dict (`Scenario.from_dict(s.to_dict())` is the same scenario).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.document_value()?.to_string();
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The scenario as JSON text in the schema (`Scenario.from_json`
    /// reads it back).
    fn to_json(&self) -> PyResult<String> {
        Ok(self.document_value()?.to_string())
    }

    /// Pickled as its JSON text and its source.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String, String))> {
        let from_json = py.get_type::<Scenario>().getattr("from_json")?;
        Ok((from_json, (self.to_json()?, self.source.clone())))
    }

    /// A scenario cannot change: a copy is itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    /// Equal when both validate to the same problem, however written.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scenario>()
            .is_ok_and(|o| *o.get().inner == *self.inner)
    }

    /// The question: `"transition"`, `"zero_step"` or `"one_step"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind.name()
    }

    /// The curve variant its constraints select (`"c0_dc0_ddc0_ddc1_dc1_c1"`).
    #[getter]
    fn variant(&self) -> &'static str {
        self.inner.variant.name()
    }

    /// Number of phases.
    #[getter]
    fn phases(&self) -> usize {
        self.inner.phases.len()
    }

    /// The candidate duration combinations, in search order.
    #[getter]
    fn durations(&self) -> Vec<Vec<f64>> {
        self.inner.durations.clone()
    }

    /// The robot's mass `robot.mass` (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass
    }

    /// The contacts of phase `phase`, each as its corners (a rectangle's,
    /// in order around it) or its points: a list of `(k, 3)` arrays, empty
    /// for a phase in flight or given by its cone's rows. `IndexError` past
    /// the last phase.
    fn contacts<'py>(
        &self,
        py: Python<'py>,
        phase: usize,
    ) -> PyResult<Vec<Bound<'py, numpy::PyArray2<f64>>>> {
        let spec = self.inner.phases.get(phase).ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "phase {phase}: the scenario has {} phase(s)",
                self.inner.phases.len()
            ))
        })?;
        let SupportSpec::Contacts(list) = &spec.support else {
            return Ok(Vec::new());
        };
        list.iter()
            .map(|c| {
                let rows: Vec<Vec<f64>> = croc_cli::run::outline(c)
                    .iter()
                    .map(|p| p.to_vec())
                    .collect();
                Ok(numpy::PyArray2::from_vec2(py, &rows)?)
            })
            .collect()
    }

    /// Solves it: its cones, its duration search, the kernel (as
    /// `croc.solve(self)`).
    pub(crate) fn solve(&self, py: Python<'_>) -> PyResult<Solution> {
        let s = self.inner();
        let outcome = py
            .detach(|| crate::pool::with_runner(|runner| runner.run(s)))
            .map_err(pyo3::exceptions::PyRuntimeError::new_err)?
            .map_err(|e| scenario_error(py, &e))?;
        Ok(Solution::new(self.shared(), outcome))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({}, {} with {} phase(s), curve {})",
            self.source,
            self.inner.kind.name(),
            self.inner.phases.len(),
            self.inner.variant.name()
        )
    }
}

/// A stance's cone: rows `H w_full <= h` and the generators.
pub(crate) struct StanceCone {
    pub(crate) h: Vec<[f64; 6]>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) generators: Vec<[f64; 6]>,
}

/// The cone of a contact list, through a one-phase scenario holding it
/// (the command's own validation; its errors name `contacts[...]`).
pub(crate) fn cone(py: Python<'_>, contacts: &Bound<'_, PyAny>) -> PyResult<StanceCone> {
    // Named as the caller gave them: `contacts[...]`.
    let contacts = to_value(contacts, "contacts").map_err(|e| e.into_py_err(py))?;
    let value = serde_json::json!({
        "schema": scenario::SCHEMA,
        "robot": { "mass": 1.0 },
        "problem": { "kind": "zero_step", "constraints": ["init_pos", "init_vel"], "durations": [[1.0]] },
        "init": { "c": [0.0, 0.0, 1.0], "dc": [0.0, 0.0, 0.0] },
        "phase": [{ "contacts": contacts }],
    });
    let unwrap = |e: BadScenario| BadScenario {
        field: e
            .field
            .strip_prefix("phase[0].")
            .map_or(e.field.clone(), str::to_string),
        message: e.message,
    };
    let s =
        scenario::from_value(value, "<contacts>").map_err(|e| scenario_error(py, &unwrap(e)))?;
    let Some(phase) = s.phases.first() else {
        return Err(scenario_error(
            py,
            &BadScenario::new("contacts", "no contact"),
        ));
    };
    let SupportSpec::Contacts(list) = &phase.support else {
        return Err(scenario_error(
            py,
            &BadScenario::new("contacts", "not a contact list"),
        ));
    };
    let cones: Vec<Option<ConeRows>> = py
        .detach(|| crate::pool::with_runner(|runner: &mut Runner| runner.cones(&s)))
        .map_err(pyo3::exceptions::PyRuntimeError::new_err)?
        .map_err(|e| scenario_error(py, &unwrap(e)))?;
    let (h, rhs) = cones.into_iter().flatten().next().unwrap_or_default();
    let generators = generators(list)
        .map_err(|e| scenario_error(py, &BadScenario::new("contacts", e.to_string())))?;
    Ok(StanceCone { h, rhs, generators })
}
