//! `croc.Scenario`'s methods: a validated scenario, read the ways the
//! command reads one (a file, TOML or JSON text) or from Python values (a
//! dict, keyword arguments), always through the command's own parser, so
//! that what is accepted, and every error message, is the same. The type
//! itself is [`crate::document::Scenario`].

use std::path::PathBuf;

use croc_cli::run::{generators, ConeRows, Runner};
use croc_cli::scenario::{self, ScenarioError as BadScenario, SupportSpec};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;

use crate::document::{to_value, Scenario, SHIPPED};
use crate::error::scenario_error;
use crate::solution::Solution;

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
        self.inner.problem.kind.name()
    }

    /// The curve variant its constraints select (`"c0_dc0_ddc0_ddc1_dc1_c1"`).
    #[getter]
    fn variant(&self) -> &'static str {
        self.inner.problem.variant.name()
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
        self.inner.problem.mass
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
            self.inner.problem.kind.name(),
            self.inner.phases.len(),
            self.inner.problem.variant.name()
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
        scenario::from_value(&value, "<contacts>").map_err(|e| scenario_error(py, &unwrap(e)))?;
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
