//! `croc.Solution`: the answer to a scenario, holding the same values as
//! `croc solve --json` (built by the command's own report), with the curve
//! as numpy arrays and its evaluation at times given as numpy arrays.

use croc_cli::report;
use croc_cli::run::Outcome;
use croc_cli::scenario;
use croc_kernel::problem::CurvePiece;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;
use std::sync::{Arc, OnceLock};

/// The answer to a scenario: the values of `croc solve --json`. Two are
/// equal when every value of both is the same. An answer cannot change: it
/// pickles as its JSON, and a copy is itself.
#[pyclass(module = "croc", frozen)]
pub struct Solution {
    /// `croc solve --json`'s object, built when first read: a solve whose
    /// caller reads only the status does not pay for it (building and
    /// dropping it cost a zero-step twice the kernel's instructions).
    report: OnceLock<Value>,
    /// What the report is built from (`None` when read from JSON, whose
    /// report is set at once).
    answer: Option<Answer>,
    /// The status's name, as the report has it.
    status: String,
    /// The whole curve (empty unless feasible), on `[0, duration]`.
    points: Vec<[f64; 3]>,
    duration: f64,
}

/// A scenario and the kernel's answer to it.
struct Answer {
    scenario: Arc<scenario::Scenario>,
    outcome: Outcome,
}

impl Solution {
    pub(crate) fn new(s: Arc<scenario::Scenario>, o: Outcome) -> Self {
        let curve = &o.solution.curve;
        let feasible = o.solution.status == croc_kernel::problem::Status::Feasible;
        Solution {
            report: OnceLock::new(),
            status: o.solution.status.name().to_string(),
            points: if feasible {
                curve.control_points().to_vec()
            } else {
                Vec::new()
            },
            duration: curve.t_max,
            answer: Some(Answer {
                scenario: s,
                outcome: o,
            }),
        }
    }

    /// Its values as a result set's arrays hold them (from the kernel's
    /// answer when there is one, else from the report it was read from).
    pub(crate) fn row(&self) -> crate::row::Row {
        match &self.answer {
            Some(a) => crate::row::Row::of(&a.outcome),
            None => {
                let y = floats(self.field("free_point"));
                crate::row::Row::from_values(
                    &self.status,
                    (y.len() == 3).then(|| [y[0], y[1], y[2]]),
                    self.field("cost").as_f64(),
                    self.field("margin").as_f64(),
                )
            }
        }
    }

    /// `croc solve --json`'s object.
    fn report(&self) -> &Value {
        self.report.get_or_init(|| match &self.answer {
            Some(a) => report::json(&a.scenario, &a.outcome),
            None => Value::Null,
        })
    }

    fn field(&self, name: &str) -> &Value {
        self.report().get(name).unwrap_or(&Value::Null)
    }

    /// A JSON value of the report as a Python object (through `json`).
    fn python<'py>(&self, py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (value.to_string(),))
    }

    /// The CoM curve or `L(t)` on `[0, duration]`, differentiated `order`
    /// times, or why there is no such curve. Evaluated by the kernel (the
    /// verifier keeps an independent evaluation).
    fn derived(&self, which: Curve, order: usize) -> PyResult<CurvePiece<f64>> {
        if self.points.is_empty() {
            return Err(PyValueError::new_err(format!(
                "no curve: the answer is {}",
                self.status()
            )));
        }
        let points =
            match which {
                Curve::Com => self.points.clone(),
                Curve::AngularMomentum => match self.field("angular_momentum") {
                    Value::Null => return Err(PyValueError::new_err(
                        "no angular momentum: its variant has none (constraints init_am, end_am)",
                    )),
                    l => points(&l["control_points"]),
                },
            };
        let mut piece = CurvePiece::new(0.0, self.duration, &points).ok_or_else(|| {
            PyValueError::new_err(format!(
                "{} control points: more than the kernel's curves have",
                points.len()
            ))
        })?;
        for _ in 0..order {
            piece = piece.derivative();
        }
        Ok(piece)
    }

    /// The curve (or a derivative) at `t`: one time (a float) gives a
    /// 3-vector, an array of times an `(n, 3)` array. Times outside the
    /// curve's span are an error, not extrapolated.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        which: Curve,
        order: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let piece = self.derived(which, order)?;
        let at = |t: f64| -> PyResult<[f64; 3]> {
            let slack = 1e-12 * self.duration.max(1.0);
            if !(t >= -slack && t <= self.duration + slack) {
                return Err(PyValueError::new_err(format!(
                    "t = {t} s is outside the curve's [0, {}] s",
                    self.duration
                )));
            }
            Ok(piece.position(t))
        };
        // One time: a number, or a 0-d array (an array of one time is an
        // array, whatever numpy's float() of it says).
        let array_of_times = t
            .cast::<numpy::PyUntypedArray>()
            .is_ok_and(|a| numpy::PyUntypedArrayMethods::ndim(a) > 0);
        if !array_of_times {
            if let Ok(one) = t.extract::<f64>() {
                return Ok(at(one)?.to_pyarray(py).into_any());
            }
        }
        // Any 1-D array-like of times (a list, a float32 array, ...), as
        // numpy reads it in float64.
        let bad = || PyValueError::new_err("t must be a time or a 1-D array-like of times");
        let array = match t.extract::<PyReadonlyArray1<'py, f64>>() {
            Ok(a) => a,
            Err(_) => {
                let kwargs = pyo3::types::PyDict::new(py);
                kwargs.set_item("dtype", "float64")?;
                py.import("numpy")?
                    .call_method("asarray", (t,), Some(&kwargs))
                    .map_err(|_| bad())?
                    .extract::<PyReadonlyArray1<'py, f64>>()
                    .map_err(|_| bad())?
            }
        };
        let times = array;
        let rows = times
            .as_array()
            .iter()
            .map(|t| at(*t).map(|p| p.to_vec()))
            .collect::<PyResult<Vec<_>>>()?;
        if rows.is_empty() {
            return Ok(PyArray2::<f64>::zeros(py, [0, 3], false).into_any());
        }
        Ok(PyArray2::from_vec2(py, &rows)?.into_any())
    }
}

/// Which curve of an answer.
#[derive(Clone, Copy)]
enum Curve {
    /// The centre of mass, `c(t)`.
    Com,
    /// The angular momentum about it, `L(t)`.
    AngularMomentum,
}

/// `rows` as an `(n, 3)` array.
fn matrix<'py>(py: Python<'py>, rows: &[[f64; 3]]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, 3], false));
    }
    let rows: Vec<Vec<f64>> = rows.iter().map(|r| r.to_vec()).collect();
    Ok(PyArray2::from_vec2(py, &rows)?)
}

/// A JSON array of numbers as a vector of floats.
fn floats(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default()
}

/// A JSON array of 3-vectors.
fn points(value: &Value) -> Vec<[f64; 3]> {
    value
        .as_array()
        .map(|a| {
            a.iter()
                .map(|p| {
                    let v = floats(p);
                    [0, 1, 2].map(|k| v.get(k).copied().unwrap_or(f64::NAN))
                })
                .collect()
        })
        .unwrap_or_default()
}

#[pymethods]
impl Solution {
    /// How the solve ended: `"feasible"`, `"infeasible"`, `"iteration_limit"`,
    /// `"numerical_error"` or `"undecided"` (see `Status`).
    #[getter]
    fn status(&self) -> String {
        self.status.clone()
    }

    /// Whether a feasible curve was found.
    #[getter]
    fn feasible(&self) -> bool {
        self.status == croc_kernel::problem::Status::Feasible.name()
    }

    /// The durations of the answer (s), one per phase.
    #[getter]
    fn durations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        floats(self.field("durations")).to_pyarray(py)
    }

    /// Index of the winning duration combination, or None.
    #[getter]
    fn winner(&self) -> Option<u64> {
        self.field("winner").as_u64()
    }

    /// The free control point `y` (m), or None unless feasible.
    #[getter]
    fn free_point<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let y = floats(self.field("free_point"));
        (y.len() == 3).then(|| y.to_pyarray(py))
    }

    /// The cost at the answer (its unit is the cost's: m^2/s^3 for the
    /// acceleration integral, m^2 for distances), or None.
    #[getter]
    fn cost(&self) -> Option<f64> {
        self.field("cost").as_f64()
    }

    /// How far (m) the free point can move before a contact constraint
    /// breaks (exactly 0 on the boundary), or None.
    #[getter]
    fn margin(&self) -> Option<f64> {
        self.field("margin").as_f64()
    }

    /// For an infeasible answer, the Farkas certificate as a dict (`terms`:
    /// rows with weight, phase, kind, point and index; `residual`; `gap`;
    /// `reach`, the distance in metres from the cost's unconstrained optimum
    /// within which no free point satisfies the rows, None where none does
    /// anywhere), else None.
    #[getter]
    fn certificate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.python(py, self.field("certificate"))
    }

    /// What a feasible answer should not say silently (a CoM more than a
    /// metre below the lowest contact), as sentences; empty otherwise.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.field("warnings")
            .as_array()
            .map(|w| {
                w.iter()
                    .filter_map(|s| s.as_str().map(String::from))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// For the adaptive formulation, how it went (a dict: `rounds`,
    /// `pieces`, `sufficient_rows`, `necessary_rows`, and when undecided
    /// `candidate`, the free point feasible at the samples, with
    /// `candidate_curve` and `candidate_angular_momentum`), else None.
    #[getter]
    fn refinement<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.python(py, self.field("refinement"))
    }

    /// With angular momentum (constraints `init_am`, `end_am`): the
    /// control points of `L(t)` about the CoM, a `(3, 3)` array in kg m^2/s
    /// (`L(0)`, the solved middle point, `L(T)`); `None` otherwise or
    /// unless feasible.
    #[getter]
    fn angular_momentum<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        match self.field("angular_momentum") {
            Value::Null => Ok(None),
            l => matrix(py, &points(&l["control_points"])).map(Some),
        }
    }

    /// The whole curve's control points, an `(n + 1, 3)` array (empty
    /// unless feasible).
    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.points)
    }

    /// The curve's span `T` (s): it runs on `[0, T]`.
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }

    /// Each phase's piece: dicts with `t_min`, `t_max` and `control_points`
    /// (an `(n + 1, 3)` array on the phase's own span).
    #[getter]
    fn phases<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let pieces = self.field("phases").as_array().cloned().unwrap_or_default();
        pieces
            .iter()
            .map(|piece| {
                let d = PyDict::new(py);
                d.set_item("t_min", piece.get("t_min").and_then(Value::as_f64))?;
                d.set_item("t_max", piece.get("t_max").and_then(Value::as_f64))?;
                let cp = points(piece.get("control_points").unwrap_or(&Value::Null));
                d.set_item("control_points", matrix(py, &cp)?)?;
                Ok(d)
            })
            .collect()
    }

    /// Rows the kernel assembled.
    #[getter]
    fn rows(&self) -> Option<u64> {
        self.field("rows").as_u64()
    }

    /// With `rows_on_demand`: the contact rows checked at the answer and
    /// never formed (each satisfied there to the tolerance); otherwise 0.
    #[getter]
    fn deferred_rows(&self) -> Option<u64> {
        self.field("deferred_rows").as_u64()
    }

    /// Iterations of the QP (and of the margin's LP, with that cost).
    #[getter]
    fn iterations(&self) -> Option<u64> {
        self.field("iterations").as_u64()
    }

    /// The largest violation of a row at the answer (m, in the rows'
    /// normalised units; within the tolerance when feasible).
    #[getter]
    fn max_violation(&self) -> Option<f64> {
        self.field("max_violation").as_f64()
    }

    /// The CoM `c(t)` (m): a 3-vector for one time, an `(n, 3)` array for a
    /// 1-D array-like of times (a list, any float array). Raises
    /// `ValueError` outside `[0, duration]` or when there is no curve.
    fn curve<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, t, Curve::Com, 0)
    }

    /// Its velocity `dc/dt (t)` (m/s), times as for `curve`.
    fn dcurve<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, t, Curve::Com, 1)
    }

    /// Its acceleration `d2c/dt2 (t)` (m/s^2), times as for `curve`.
    fn ddcurve<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, t, Curve::Com, 2)
    }

    /// The angular momentum about the CoM `L(t)` (kg m^2/s), for a variant
    /// with angular momentum (else `ValueError`); times as for `curve`.
    fn angular<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, t, Curve::AngularMomentum, 0)
    }

    /// Its rate `dL/dt (t)` (kg m^2/s^2): the torque about the CoM the
    /// contacts add (the reference's `dL_of_t`); times as for `curve`.
    fn dangular<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.evaluate(py, t, Curve::AngularMomentum, 1)
    }

    /// The curve as ndcurves objects (needs `pip install ndcurves`): an
    /// `ndcurves.bezier` on `[0, duration]`, or with `per_phase=True` an
    /// `ndcurves.piecewise` of one Bezier piece per phase. ndcurves takes
    /// points as the *columns* of a `(3, n + 1)` array: passing
    /// `control_points` (rows are points) would build an `(n + 1)`-dimensional
    /// curve; this does the transposition.
    #[pyo3(signature = (per_phase = false))]
    fn to_ndcurves<'py>(&self, py: Python<'py>, per_phase: bool) -> PyResult<Bound<'py, PyAny>> {
        if self.points.is_empty() {
            return Err(PyValueError::new_err(format!(
                "no curve: the answer is {}",
                self.status()
            )));
        }
        let ndcurves = py.import("ndcurves").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "to_ndcurves needs ndcurves (pip install ndcurves): {e}"
            ))
        })?;
        let bezier = |points: &[[f64; 3]], from: f64, to: f64| -> PyResult<Bound<'py, PyAny>> {
            let columns: Vec<Vec<f64>> = (0..3)
                .map(|k| points.iter().map(|p| p[k]).collect())
                .collect();
            ndcurves.call_method1("bezier", (PyArray2::from_vec2(py, &columns)?, from, to))
        };
        if !per_phase {
            return bezier(&self.points, 0.0, self.duration);
        }
        let whole = ndcurves.call_method0("piecewise")?;
        for piece in self.field("phases").as_array().into_iter().flatten() {
            let at = |key: &str| piece.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN);
            let cp = points(piece.get("control_points").unwrap_or(&Value::Null));
            whole.call_method1("append", (bezier(&cp, at("t_min"), at("t_max"))?,))?;
        }
        Ok(whole)
    }

    /// The answer exactly as `croc solve --json` prints it.
    fn to_json(&self) -> String {
        self.report().to_string()
    }

    /// An answer from the text `to_json` (or `croc solve --json`) gives;
    /// `ValueError` for text that is not one.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let report: Value = serde_json::from_str(text)
            .map_err(|e| PyValueError::new_err(format!("not the JSON of an answer: {e}")))?;
        let status = report.get("status").and_then(Value::as_str).unwrap_or("");
        if !report.is_object() || status.is_empty() {
            return Err(PyValueError::new_err(
                "not the JSON of an answer: no `status`",
            ));
        }
        let feasible = status == croc_kernel::problem::Status::Feasible.name();
        let curve = report.get("curve").unwrap_or(&Value::Null);
        let points = if feasible {
            points(curve.get("control_points").unwrap_or(&Value::Null))
        } else {
            Vec::new()
        };
        // The curve's span, or (without a curve) the durations' sum, added
        // in order as the kernel adds them.
        let duration = match curve.get("t_max").and_then(Value::as_f64) {
            Some(t) => t,
            None => floats(report.get("durations").unwrap_or(&Value::Null))
                .iter()
                .fold(0.0, |a, d| a + d),
        };
        if feasible && points.is_empty() {
            return Err(PyValueError::new_err(
                "not the JSON of an answer: feasible without `curve.control_points`",
            ));
        }
        Ok(Solution {
            status: status.to_string(),
            report: OnceLock::from(report),
            answer: None,
            points,
            duration,
        })
    }

    /// Pickled as its JSON text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_json = py.get_type::<Solution>().getattr("from_json")?;
        Ok((from_json, (self.to_json(),)))
    }

    /// An answer cannot change: a copy is itself.
    fn __copy__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    fn __deepcopy__(slf: Py<Self>, _memo: &Bound<'_, PyAny>) -> Py<Self> {
        slf
    }

    /// Equal when every value of the answer is.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<Solution>().is_ok_and(|o| {
            let o = o.get();
            o.report() == self.report() && o.points == self.points && o.duration == self.duration
        })
    }

    fn __repr__(&self) -> String {
        // `{:?}` of an f64 is the shortest that reads back, as Python's
        // repr; `{:e}` wrote 1.8921717378944471e0.
        let python_float = |v: f64| format!("{v:?}");
        match (self.cost(), self.feasible()) {
            (Some(cost), true) => format!(
                // Python's own float repr: the shortest that reads back.
                "Solution({}, durations {:?}, cost {})",
                self.status(),
                floats(self.field("durations")),
                python_float(cost)
            ),
            _ => format!(
                "Solution({}, durations {:?})",
                self.status(),
                floats(self.field("durations"))
            ),
        }
    }
}
