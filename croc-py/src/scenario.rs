//! `croc.Scenario`: a validated scenario, read the ways the command reads
//! one (a file, TOML or JSON text) or from Python values (a dict, keyword
//! arguments), always through the command's own parser, so that what is
//! accepted, and every error message, is the same.

use std::path::PathBuf;

use croc_cli::report;
use croc_cli::run::{generators, ConeRows, Runner};
use croc_cli::scenario::{self, ScenarioError as BadScenario, SupportSpec};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::scenario_error;

/// A validated scenario (see the README's scenario schema).
#[pyclass(module = "croc", frozen)]
pub struct Scenario {
    inner: scenario::Scenario,
    /// Where it came from, for `repr`.
    source: String,
}

impl Scenario {
    pub(crate) fn inner(&self) -> &scenario::Scenario {
        &self.inner
    }

    fn parse(py: Python<'_>, text: &str, json: bool, source: &str) -> PyResult<Self> {
        scenario::parse(text, json, source)
            .map(|inner| Scenario {
                inner,
                source: source.to_string(),
            })
            .map_err(|e| scenario_error(py, &e))
    }
}

/// `value` as JSON text by Python's `json` module; numpy arrays and
/// scalars (anything with `tolist`) become lists and numbers. A value JSON
/// cannot hold raises `TypeError`.
pub(crate) fn to_json(value: &Bound<'_, PyAny>) -> PyResult<String> {
    let py = value.py();
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("default", wrap_pyfunction!(tolist, py)?)?;
    let text = json.call_method("dumps", (value,), Some(&kwargs))?;
    Ok(text.cast::<PyString>()?.to_cow()?.into_owned())
}

/// `json.dumps`' fallback: `o.tolist()` where it exists.
#[pyfunction]
fn tolist<'py>(o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    match o.getattr("tolist") {
        Ok(method) => method.call0(),
        Err(_) => Err(PyTypeError::new_err(format!(
            "a {} is not a scenario value (numbers, strings, lists, dicts, numpy arrays)",
            o.get_type().name()?
        ))),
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
        scenario::load(&path)
            .map(|inner| Scenario { inner, source })
            .map_err(|e| scenario_error(py, &e))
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
        let text = to_json(scenario.as_any())?;
        Self::parse(py, &text, true, "<dict>")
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
    let contacts = to_json(contacts)?;
    let text = format!(
        r#"{{"schema": {}, "robot": {{"mass": 1.0}},
            "problem": {{"kind": "zero_step", "constraints": ["init_pos", "init_vel"], "durations": [[1.0]]}},
            "init": {{"c": [0.0, 0.0, 1.0], "dc": [0.0, 0.0, 0.0]}},
            "phase": [{{"contacts": {contacts}}}]}}"#,
        scenario::SCHEMA
    );
    let unwrap = |e: BadScenario| BadScenario {
        field: e
            .field
            .strip_prefix("phase[0].")
            .map_or(e.field.clone(), str::to_string),
        message: e.message,
    };
    let s =
        scenario::parse(&text, true, "<contacts>").map_err(|e| scenario_error(py, &unwrap(e)))?;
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
