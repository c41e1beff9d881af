//! `croc.cover_durations`: the durations worth trying for the caller's own
//! scenarios (the command's `croc durations --cover`, the same code:
//! `croc_cli::durations`), and its answer, `DurationCover`.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use croc_cli::durations::{self, Grid, Report};
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::batch;
use crate::error::scenario_error;

/// The greedy cover of a family of scenarios by duration combinations:
/// `durations[k]` is the `k`th combination taken (one duration per phase,
/// seconds), `newly[k]` the scenarios it covers that the ones before do
/// not, `covered[k]` the scenarios the first `k + 1` cover; `coverable` the
/// scenarios some combination of the grid makes feasible. Pass
/// `durations` as a scenario's candidates (`search = "first"`).
#[pyclass(module = "croc", frozen)]
pub struct DurationCover {
    report: Report,
    grid: Grid,
}

#[pymethods]
impl DurationCover {
    /// The combinations taken, most covering first.
    #[getter]
    fn durations<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        self.report
            .cover
            .picks
            .iter()
            .map(|p| PyTuple::new(py, &p.durations))
            .collect()
    }

    /// Scenarios each combination covers that the ones before do not.
    #[getter]
    fn newly(&self) -> Vec<usize> {
        self.report.cover.picks.iter().map(|p| p.newly).collect()
    }

    /// Scenarios the combinations up to each one cover.
    #[getter]
    fn covered(&self) -> Vec<usize> {
        self.report.cover.picks.iter().map(|p| p.covered).collect()
    }

    /// Scenarios feasible for some combination of the grid.
    #[getter]
    fn coverable(&self) -> usize {
        self.report.cover.coverable
    }

    /// Feasible combinations of each scenario, in the order given.
    #[getter]
    fn feasible_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let counts: Vec<i64> = self
            .report
            .cases
            .iter()
            .map(|(_, v)| i64::try_from(v.feasible_count).unwrap_or(i64::MAX))
            .collect();
        PyArray1::from_vec(py, counts)
    }

    /// Indices of the scenarios no combination of the grid makes feasible.
    #[getter]
    fn feasible_for_none(&self) -> Vec<usize> {
        self.report.feasible_for_none().collect()
    }

    /// The grid, `(min, max, step)` in seconds.
    #[getter]
    fn grid(&self) -> (f64, f64, f64) {
        (self.grid.min, self.grid.max, self.grid.step)
    }

    /// Combinations solved for each scenario.
    #[getter]
    fn combinations(&self) -> usize {
        self.report.combinations()
    }

    /// The combinations taken.
    fn __len__(&self) -> usize {
        self.report.cover.picks.len()
    }

    fn __repr__(&self) -> String {
        let picks: Vec<String> = self
            .report
            .cover
            .picks
            .iter()
            .map(|p| format!("{:?}", p.durations))
            .collect();
        format!(
            "DurationCover([{}], covers {} of {} coverable of {} scenarios)",
            picks.join(", "),
            self.report.cover.picks.last().map_or(0, |p| p.covered),
            self.report.cover.coverable,
            self.report.cases.len()
        )
    }
}

/// The durations worth trying for a family of scenarios (all of one phase
/// count): each solved for every combination of the grid `(min, max,
/// step)` (seconds, both ends included; `None`: the paper's 0.2 to 2 s by
/// 50 ms), then the greedy set cover of every scenario some combination
/// makes feasible, at most `most` combinations: a `DurationCover`. The
/// solves run on `threads` workers without the GIL; `progress(done,
/// total)` is called as scenarios finish (if it raises, the cover stops);
/// Ctrl-C stops it within a tenth of a second past the scenarios under
/// way. As `croc durations --cover DIR` (docs/COMMAND.md).
#[pyfunction]
#[pyo3(signature = (scenarios, grid = None, most = 20, threads = None, progress = None))]
pub(crate) fn cover_durations(
    py: Python<'_>,
    scenarios: &Bound<'_, PyAny>,
    grid: Option<(f64, f64, f64)>,
    most: i64,
    threads: Option<i64>,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<DurationCover> {
    let grid = match grid {
        None => Grid::PAPER,
        Some((min, max, step)) => {
            Grid::new(min, max, step).map_err(|e| PyValueError::new_err(format!("grid: {e}")))?
        }
    };
    let most = usize::try_from(most)
        .ok()
        .filter(|n| (1..=10_000).contains(n))
        .ok_or_else(|| PyValueError::new_err(format!("most: from 1 to 10000, found {most}")))?;
    let threads = batch::threads(threads)?;
    let (items, _) = batch::items(scenarios, threads)?;
    let named: Vec<(String, _)> = items
        .into_iter()
        .enumerate()
        .map(|(i, s)| (format!("scenarios[{i}]"), s))
        .collect();
    let total = named.len();
    let finished = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let report = std::thread::scope(|scope| -> PyResult<_> {
        let work = scope.spawn(|| {
            durations::cover(&named, &grid, threads, most, &|n| {
                finished.store(n, Ordering::Relaxed);
                !stop.load(Ordering::Relaxed)
            })
        });
        // Waiting without the GIL, a tenth of a second at a time; between
        // waits, with it: Ctrl-C raises (and stops the workers at their
        // next scenario), and `progress(done, total)` is called when a
        // scenario is done.
        let mut reported = 0;
        let outcome = loop {
            let finished_work = py.detach(|| {
                for _ in 0..10 {
                    if work.is_finished() {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
                work.is_finished()
            });
            let done = finished.load(Ordering::Relaxed);
            let step = py.check_signals().and_then(|()| match progress {
                Some(f) if done != reported => f.call1((done, total)).map(|_| ()),
                _ => Ok(()),
            });
            reported = done;
            if let Err(e) = step {
                stop.store(true, Ordering::Relaxed);
                break Err(e);
            }
            if finished_work {
                break Ok(());
            }
        };
        let joined = py.detach(|| work.join());
        outcome?;
        joined.map_err(|_| PyRuntimeError::new_err("internal error: the cover did not finish"))
    })?;
    let report = report.map_err(|e| scenario_error(py, &e))?;
    Ok(DurationCover { report, grid })
}
