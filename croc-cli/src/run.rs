//! Runs a validated scenario through the kernel: cones from contacts (or
//! given rows), the problem, the duration search.

use std::time::{Duration, Instant};

use croc_kernel::cone::{ConeCache, ConeError, ConeWorkspace};
use croc_kernel::problem::{
    rows_needed, solve, solve_best, solve_first_feasible, AngularWorkspace, Formulation, Problem,
    Solution, Status, Workspace,
};

use crate::capacity::{MAX_ANGULAR_ROWS, MAX_ROWS};
use crate::scenario::kernel::{cone_error, problem_error};
/// The scenario in the kernel's terms, where the runner uses it.
pub use crate::scenario::kernel::{
    kernel_contact, kernel_contacts, kernel_phases, kernel_problem, ConeRows,
};
use crate::scenario::{ContactSpec, Scenario, ScenarioError, Search, SupportSpec};

/// Reusable state: the cone cache (shared by every scenario of a batch)
/// and the kernel's workspaces, on the heap.
#[derive(Default)]
pub struct Runner {
    cones: Box<ConeCache<f64, 32, 1024>>,
    cone_workspace: Box<ConeWorkspace<f64, 4096>>,
    workspace: Box<Workspace<f64, MAX_ROWS>>,
    /// For the variants with angular momentum (six unknowns), made when
    /// the first such scenario runs.
    angular_workspace: Option<Box<AngularWorkspace<f64, MAX_ANGULAR_ROWS>>>,
}

/// The answer to a scenario.
pub struct Outcome {
    /// The kernel's answer for the winning (or last tried) durations.
    pub solution: Solution<f64>,
    /// Index of the winning combination, if any was feasible.
    pub winner: Option<usize>,
    /// The durations of `solution`.
    pub durations: Vec<f64>,
    /// Wall-clock time of the solve (cones included).
    pub elapsed: Duration,
    /// Rows a workspace needs for every combination of the scenario.
    pub workspace_rows: usize,
}

/// The corners or points of a contact, in space (a rectangle's corners in
/// order around it), as the kernel places them.
pub fn outline(c: &ContactSpec) -> Vec<[f64; 3]> {
    let contacts = [kernel_contact(c)];
    match croc_kernel::cone::contact_points(&contacts) {
        Ok(points) => points.as_slice().iter().map(|(p, _, _)| *p).collect(),
        Err(_) => Vec::new(),
    }
}

impl Runner {
    /// A runner with every workspace made, the one for angular momentum
    /// too (a megabyte, built by value before it is boxed: call this on a
    /// thread with a large stack, and later solves on any thread never
    /// build one).
    pub fn complete() -> Runner {
        Runner {
            angular_workspace: Some(Box::default()),
            ..Runner::default()
        }
    }

    /// The rows `H w_full <= h` of every phase (`None` in flight).
    pub fn cones(&mut self, s: &Scenario) -> Result<Vec<Option<ConeRows>>, ScenarioError> {
        s.phases
            .iter()
            .enumerate()
            .map(|(i, ph)| match &ph.support {
                SupportSpec::Rows { h, rhs } => Ok(Some((h.clone(), rhs.clone()))),
                SupportSpec::Flight => Ok(None),
                SupportSpec::Contacts(specs) => {
                    let contacts = kernel_contacts(specs);
                    let cone = self
                        .cones
                        .cone(&contacts, &mut self.cone_workspace)
                        .map_err(|e| cone_error(i, specs, e))?;
                    Ok(Some((cone.rows().to_vec(), vec![0.0; cone.rows().len()])))
                }
            })
            .collect()
    }

    /// Solves the scenario.
    pub fn run(&mut self, s: &Scenario) -> Result<Outcome, ScenarioError> {
        let started = Instant::now();
        let cones = self.cones(s)?;
        let phases = kernel_phases(s, &cones);
        let problem = kernel_problem(s, &phases);
        let angular = s.problem.variant.info().angular_momentum();
        let capacity = if angular { MAX_ANGULAR_ROWS } else { MAX_ROWS };
        // The adaptive formulation may use its whole row budget.
        let mut workspace_rows = match s.problem.formulation {
            Formulation::Adaptive { max_rows, .. } => max_rows.min(capacity),
            _ => 0,
        };
        for (i, d) in s.durations.iter().enumerate() {
            let needed = rows_needed(&problem, d);
            workspace_rows = workspace_rows.max(needed);
            if needed > capacity {
                return Err(too_many_rows(&problem, d, i, needed, capacity));
            }
        }
        let candidates: Vec<&[f64]> = s.durations.iter().map(Vec::as_slice).collect();
        let result = if angular {
            let ws = self.angular_workspace.get_or_insert_with(Box::default);
            match s.search {
                Search::First => solve_first_feasible(&problem, &candidates, ws),
                Search::Best => solve_best(&problem, &candidates, ws),
            }
        } else {
            let ws = &mut self.workspace;
            match s.search {
                Search::First => solve_first_feasible(&problem, &candidates, ws),
                Search::Best => solve_best(&problem, &candidates, ws),
            }
        };
        // Reading the scenario checked its numbers: what is left to fail
        // depends on the cones (a margin without rows) or the rows (the
        // adaptive budget, the capacity).
        let (solution, winner) = result.map_err(|e| problem_error(&e, None))?;
        let durations = s
            .durations
            .get(winner.unwrap_or(s.durations.len() - 1))
            .cloned()
            .unwrap_or_default();
        Ok(Outcome {
            solution: *solution,
            winner,
            durations,
            elapsed: started.elapsed(),
            workspace_rows,
        })
    }
}

impl Runner {
    /// The verdict of the scenario for each of `count` duration
    /// combinations, `status(k, verdict)` in order of `k`: the combination
    /// `durations(k, buffer)` writes (one duration per phase), solved alone,
    /// `None` where it needs more rows than the workspace holds. The cones
    /// are computed once; each solve starts from the rows active at the one
    /// before (`warm_start`) and forms its contact rows on demand
    /// (`rows_on_demand`, which the kernel sets aside when the margin is
    /// asked for): the same verdicts, fewer instructions (docs/MATH.md
    /// section 7). For the duration cover.
    pub fn statuses(
        &mut self,
        s: &Scenario,
        count: usize,
        durations: &dyn Fn(usize, &mut [f64]),
        status: &mut dyn FnMut(usize, Option<Status>),
    ) -> Result<(), ScenarioError> {
        let cones = self.cones(s)?;
        let phases = kernel_phases(s, &cones);
        let mut problem = kernel_problem(s, &phases);
        problem.settings.warm_start = true;
        problem.settings.rows_on_demand = true;
        let mut buffer = vec![0.0; s.phases.len()];
        if s.problem.variant.info().angular_momentum() {
            let ws = self.angular_workspace.get_or_insert_with(Box::default);
            each_status(&problem, ws, count, &mut buffer, durations, status)
        } else {
            each_status(
                &problem,
                &mut self.workspace,
                count,
                &mut buffer,
                durations,
                status,
            )
        }
    }
}

/// [`Runner::statuses`] on one workspace.
fn each_status<const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, f64>,
    workspace: &mut Workspace<f64, ROWS, N, K>,
    count: usize,
    buffer: &mut [f64],
    durations: &dyn Fn(usize, &mut [f64]),
    status: &mut dyn FnMut(usize, Option<Status>),
) -> Result<(), ScenarioError> {
    for k in 0..count {
        durations(k, buffer);
        if rows_needed(problem, buffer) > ROWS {
            status(k, None);
            continue;
        }
        let answer = solve(problem, buffer, workspace).map_err(|e| {
            let mut e = problem_error(&e, None);
            e.message = format!("durations {buffer:?}: {}", e.message);
            e
        })?;
        status(k, Some(answer.status));
    }
    Ok(())
}

/// The wrench generators of a stance (for `croc cone`).
pub fn generators(contacts: &[ContactSpec]) -> Result<Vec<[f64; 6]>, ConeError> {
    let contacts = kernel_contacts(contacts);
    let points = croc_kernel::cone::contact_points(&contacts)?;
    Ok(croc_kernel::cone::generators(&points).as_slice().to_vec())
}

/// The error for a problem of more rows than the workspace holds, naming
/// what sets the count: the durations where they set the sampling (a time
/// step), else the phase with the most rows (its cone and kinematic rows
/// at each point the formulation constrains).
fn too_many_rows<V: croc_kernel::Variant>(
    problem: &Problem<'_, f64, V>,
    durations: &[f64],
    candidate: usize,
    needed: usize,
    capacity: usize,
) -> ScenarioError {
    if let Formulation::TimeStep(_) = problem.formulation {
        return ScenarioError {
            field: format!("problem.durations[{candidate}]"),
            message: format!(
                "needs {needed} constraint rows, at most {capacity}: use a longer time step"
            ),
        };
    }
    let phase_rows = |k: usize| {
        let (Some(phases), Some(d)) = (problem.phases.get(k..=k), durations.get(k..=k)) else {
            return 0;
        };
        rows_needed(&Problem { phases, ..*problem }, d)
    };
    let heaviest = (0..problem.phases.len())
        .max_by_key(|&k| phase_rows(k))
        .unwrap_or(0);
    ScenarioError {
        field: format!("phase[{heaviest}]"),
        message: format!(
            "the problem needs {needed} constraint rows, at most {capacity}; this phase needs {} of them (its cone and kinematic rows at every constrained point)",
            phase_rows(heaviest)
        ),
    }
}
