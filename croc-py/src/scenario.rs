//! `croc.Scenario`: a validated scenario, read the ways the command reads
//! one (a file, TOML or JSON text) or from Python values (a dict, keyword
//! arguments), always through the command's own parser, so that what is
//! accepted, and every error message, is the same.

use std::path::PathBuf;
use std::sync::Arc;

use croc_cli::report;
use croc_cli::run::{generators, ConeRows, Runner};
use croc_cli::scenario::{self, ScenarioError as BadScenario, SupportSpec};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde_json::Value;

use crate::scenario_error;

/// A validated scenario (see the README's scenario schema).
#[pyclass(module = "croc", frozen)]
pub struct Scenario {
    /// Shared with the batches that solve it (no copy per item).
    inner: Arc<scenario::Scenario>,
    /// Where it came from, for `repr`.
    source: String,
    /// What it was read from, for `to_dict`, `to_json` and pickling.
    document: Document,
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
            })
            .map_err(|e| scenario_error(py, &e))
    }

    fn document_value(&self) -> PyResult<Value> {
        self.document.value().map_err(|e| {
            pyo3::exceptions::PyRuntimeError::new_err(format!(
                "internal error: the scenario's own text reads back as {e}"
            ))
        })
    }
}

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

/// `value` as the JSON value the command's parser reads, built directly
/// (no text in between, so that a NaN or an infinity is named by its
/// field, `field`, instead of failing at an offset into text nobody
/// wrote). Dicts, lists, tuples, other iterables, numbers, strings,
/// booleans and None; numpy arrays and scalars (anything with `tolist`)
/// as their lists and numbers. Anything else is a `TypeError`.
pub(crate) fn to_value(value: &Bound<'_, PyAny>, field: &str) -> Result<Value, NotAValue> {
    use pyo3::types::{PyBool, PyFloat, PyInt};
    let at = |key: &dyn std::fmt::Display, index: bool| match (field.is_empty(), index) {
        (_, true) => format!("{field}[{key}]"),
        (true, false) => key.to_string(),
        (false, false) => format!("{field}.{key}"),
    };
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
        let v = f.value();
        return serde_json::Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| NotAValue::NonFinite(field_or_top(field)));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key = k.cast::<PyString>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{}: keys are strings, found a {}",
                    field_or_top(field),
                    k.get_type()
                        .name()
                        .map_or_else(|_| "?".into(), |n| n.to_string())
                ))
            })?;
            let key = key.to_cow()?.into_owned();
            let item = to_value(&v, &at(&key, false))?;
            map.insert(key, item);
        }
        return Ok(Value::Object(map));
    }
    // numpy arrays and scalars: their Python lists and numbers.
    if let Ok(tolist) = value.getattr("tolist") {
        return to_value(&tolist.call0()?, field);
    }
    if let Ok(items) = value.try_iter() {
        let mut out = Vec::new();
        for (i, item) in items.enumerate() {
            out.push(to_value(&item?, &at(&i, true))?);
        }
        return Ok(Value::Array(out));
    }
    Err(NotAValue::Other(PyTypeError::new_err(format!(
        "{}: a {} is not a scenario value (numbers, strings, lists, dicts, numpy arrays)",
        field_or_top(field),
        value.get_type().name()?
    ))))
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
                scenario::DEFAULT_SCENARIO_FILE,
            ),
        }
    }

    /// Reads a scenario file (JSON with a `.json` extension, else TOML).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| scenario_error(py, &BadScenario::new(&source, e.to_string())))?;
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        Self::parse(py, &text, json, &source)
    }

    /// A scenario from TOML text.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<toml>"))]
    fn from_toml(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, false, source)
    }

    /// A scenario from JSON text.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<json>"))]
    fn from_json(py: Python<'_>, text: &str, source: &str) -> PyResult<Self> {
        Self::parse(py, text, true, source)
    }

    /// A scenario from a dict shaped as the JSON form of the schema
    /// (numpy arrays allowed wherever a list of numbers is).
    #[staticmethod]
    fn from_dict(py: Python<'_>, scenario: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = to_value(scenario.as_any(), "").map_err(|e| e.into_py_err(py))?;
        let source = "<dict>";
        scenario::from_value(value.clone(), source)
            .map(|inner| Scenario {
                inner: Arc::new(inner),
                source: source.to_string(),
                document: Document::Value(value),
            })
            .map_err(|e| scenario_error(py, &e))
    }

    /// The scenario as a dict in the JSON form of the schema, as it was
    /// given (`Scenario.from_dict(s.to_dict())` is the same scenario).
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

    /// Equal when they validate to the same problem (however written).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scenario>()
            .is_ok_and(|o| *o.get().inner == *self.inner)
    }

    /// The question: `"transition"`, `"zero_step"` or `"one_step"`.
    #[getter]
    fn kind(&self) -> &'static str {
        report::kind_name(self.inner.kind)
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

    /// The robot's mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass
    }

    /// Solves it (as `croc.solve(self)`).
    fn solve(&self, py: Python<'_>) -> PyResult<crate::Solution> {
        crate::solve(py, self)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({}, {} with {} phase(s), curve {})",
            self.source,
            report::kind_name(self.inner.kind),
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
        .detach(|| crate::with_runner(|runner: &mut Runner| runner.cones(&s)))
        .map_err(pyo3::exceptions::PyRuntimeError::new_err)?
        .map_err(|e| scenario_error(py, &unwrap(e)))?;
    let (h, rhs) = cones.into_iter().flatten().next().unwrap_or_default();
    let generators = generators(list)
        .map_err(|e| scenario_error(py, &BadScenario::new("contacts", e.to_string())))?;
    Ok(StanceCone { h, rhs, generators })
}
