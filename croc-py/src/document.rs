//! The `croc.Scenario` type and what it is made of: a validated scenario
//! (the command's own), the document it was read from, and the conversion
//! of Python values into that document. Its Python methods are in
//! [`crate::scenario`]; the batches and sweeps read it from here, so that
//! the modules that run scenarios do not import the one that defines the
//! methods which run them.

use std::sync::Arc;

use croc_cli::scenario::{self, ScenarioError as BadScenario};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::Value;

use crate::error::scenario_error;

/// A validated scenario. `Scenario(**tables)` takes one keyword argument per
/// top-level table of the schema (`schema`, `robot`, `problem`, `init`,
/// `goal`, `phase`, ...; `schema` may be left out), validated as
/// `from_dict`; with none, it is the shipped flat-ground walking step. Two
/// are equal when both validate to the same problem, however written. A
/// scenario cannot change: it pickles as its JSON, and a copy is itself.
#[pyclass(module = "croc", frozen)]
pub struct Scenario {
    /// Shared with the batches that solve it (no copy per item).
    pub(crate) inner: Arc<scenario::Scenario>,
    /// Where it came from, for `repr`.
    pub(crate) source: String,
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

    pub(crate) fn parse(py: Python<'_>, text: &str, json: bool, source: &str) -> PyResult<Self> {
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

    pub(crate) fn document_value(&self) -> PyResult<&Value> {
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
    pub(crate) fn from_value(py: Python<'_>, value: Value, source: &str) -> PyResult<Self> {
        scenario::from_value(&value, source)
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
pub(crate) const SHIPPED: &str = "<the shipped walking step>";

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
