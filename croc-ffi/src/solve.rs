//! The solve entry points: one set of durations, the best of several, the
//! first feasible.

use croc_kernel::problem::{
    self, Kinematics, Phase, Problem, ProblemError, Support, Workspace, WrenchCone, MAX_PHASES,
};
use croc_kernel::Real;

use crate::built::VariantId;
use crate::error::{info, problem_error, report, CrocError, CrocErrorInfo};
use crate::limits::{CROC_MAX_CANDIDATES, CROC_MAX_PHASES};
use crate::pointer::{self, slice};
#[cfg(feature = "f32")]
use crate::problem::CrocProblemF32;
#[cfg(feature = "f64")]
use crate::problem::CrocProblemF64;
use crate::problem::{
    choices, kernel_problem, CrocPhase, CrocProblem, CROC_SUPPORT_CONE_ROWS, CROC_SUPPORT_CONTACTS,
    CROC_SUPPORT_FLIGHT,
};
#[cfg(feature = "f32")]
use crate::solution::CrocSolutionF32;
#[cfg(feature = "f64")]
use crate::solution::CrocSolutionF64;
use crate::solution::{write_solution, CrocSolution};
#[cfg(feature = "f32")]
use crate::solver::CrocSolverF32;
#[cfg(feature = "f64")]
use crate::solver::CrocSolverF64;
use crate::solver::{CrocSolver, RowsOf};

/// The kernel's problem for `p`, solved as `search` says, the answer
/// written to `out`.
///
/// Every input is checked before any work: pointers and counts, the
/// variant against the solver's layout, each phase's support and rows,
/// every scalar of the problem and each duration (the kernel's own
/// validation, the phases given by contacts standing in with one row
/// `0 <= 1`), and the contacts themselves. Only then are the cones of
/// the phases given by contacts computed into the solver, and the problem
/// solved on them.
///
/// # Safety
/// Every pointer of `p` is null or valid for its count.
pub(crate) unsafe fn solve<F: Real>(
    solver: *mut CrocSolver<F>,
    p: *const CrocProblem<F>,
    durations: *const F,
    search: Search,
    out: *mut CrocSolution<F>,
    winner: *mut i32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let result = (|| {
        // SAFETY: `solver` and `p` are null or misaligned (refused by
        // `write`/`read`) or valid, by the entry points' contract: a solver
        // from `croc_solver_init_*` in memory the caller gives it alone (so
        // this `&mut` is the only reference during the call), and a problem
        // valid for reads.
        let (solver, p) = unsafe { (pointer::write(solver), pointer::read(p)) };
        let Some(solver) = solver else {
            return Err(info(CrocError::NullPointer, 0, "solver"));
        };
        let Some(p) = p else {
            return Err(info(CrocError::NullPointer, 0, "problem"));
        };
        if !pointer::usable(out.cast_const()) {
            return Err(info(CrocError::NullPointer, 0, "out"));
        }
        if p.phase_count > CROC_MAX_PHASES {
            return Err(info(CrocError::Capacity, p.phase_count, "phases"));
        }
        // SAFETY: `p.phases` is null or valid for `p.phase_count` phases (the
        // contract: every pointer of the problem null or valid for its count);
        // `slice` refuses a null or misaligned one.
        let phases = unsafe { slice(p.phases, p.phase_count) }
            .ok_or_else(|| info(CrocError::NullPointer, 0, "phases"))?;
        let count = match search {
            Search::One => 1,
            Search::Best(n) | Search::FirstFeasible(n) => n,
        };
        if count > CROC_MAX_CANDIDATES {
            return Err(info(CrocError::BadCount, count, "candidates"));
        }
        // SAFETY: the contract makes `durations` valid for one duration per
        // phase and candidate: `phase_count` numbers for `croc_solve_*`
        // (`count` is 1), `candidate_count * phase_count` for the searches.
        // Both factors are bounded (checked above), so the product does not
        // overflow.
        let durations = unsafe { slice(durations, p.phase_count.saturating_mul(count)) }
            .ok_or_else(|| info(CrocError::NullPointer, 0, "durations"))?;
        let variant = usize::try_from(p.variant)
            .ok()
            .and_then(|i| VariantId::ALL.get(i).copied())
            .ok_or_else(|| info(CrocError::BadChoice, 0, "variant"))?;
        let CrocSolver { workspace, cones } = solver;
        let workspace = workspace.get();
        if variant.info().angular_momentum() != RowsOf::six(&workspace) {
            return Err(info(
                CrocError::VariantMismatch,
                p.variant as usize,
                "angular_momentum",
            ));
        }
        // The phases as given, the ones by contacts standing in with a
        // row that always holds: every scalar and row checked by the
        // kernel's validation, for each set of durations.
        let (row, rhs) = ([[F::ZERO; 6]], [F::ONE]);
        let stand_in = Support::Contact(WrenchCone {
            h_rows: &row,
            h_rhs: &rhs,
        });
        let mut kernel = [Phase::flight(); MAX_PHASES];
        // SAFETY: every pointer of `phases` is null or valid for its count (the
        // contract), what `read_phases` needs.
        unsafe { read_phases(phases, &mut kernel, stand_in) }?;
        let choices = choices(p, workspace.capacity())?;
        {
            let given = kernel.get(..phases.len()).unwrap_or(&[]);
            let problem = kernel_problem(p, variant, choices, given);
            for set in durations.chunks(phases.len().max(1)) {
                problem.validate(set).map_err(|e| problem_error(&e))?;
            }
            if durations.is_empty() {
                problem.validate(&[]).map_err(|e| problem_error(&e))?;
            }
        }
        // SAFETY: each phase's `contacts` is null or valid for its
        // `contact_count` (the contract), what `check` needs.
        unsafe { cones.check(phases) }?;
        // The cones of the contact phases, into the solver's cone
        // storage, which the phases then read.
        // SAFETY: each phase's `contacts` is null or valid for its
        // `contact_count` (the contract), what `compute` needs.
        unsafe { cones.compute(phases) }?;
        // The phases given by contacts take their cones; the rest stay as
        // read.
        for (i, (slot, ph)) in kernel.iter_mut().zip(phases).enumerate() {
            if ph.support == CROC_SUPPORT_CONTACTS {
                slot.support = cones.support(i)?;
            }
        }
        let phases = kernel.get(..phases.len()).unwrap_or(&[]);
        let problem = kernel_problem(p, variant, choices, phases);
        let (answer, won) = match workspace {
            RowsOf::Three(w) => run(&problem, durations, search, w),
            #[cfg(feature = "angular")]
            RowsOf::Six(w) => run(&problem, durations, search, w),
        }
        .map_err(|e| problem_error(&e))?;
        // SAFETY: `out` is non-null and aligned (checked at the start) and, by the
        // contract, valid for one write of a solution, with no other reference
        // to it during the call.
        unsafe { write_solution(answer, &mut *out) };
        // SAFETY: `winner` is null (`croc_solve_*` passes null; nothing is
        // written), misaligned (refused: nothing written) or valid for one
        // write (the searches' contract).
        if let Some(slot) = unsafe { pointer::write(winner) } {
            *slot = won.and_then(|i| i32::try_from(i).ok()).unwrap_or(-1);
        }
        Ok(())
    })();
    // SAFETY: `error` is null or valid for one write (the contract), what
    // `report` needs.
    unsafe { report(result, error) }
}

/// The kernel's phases for the C `phases` into `kernel`: each support as
/// given (cone rows, at least one; flight), `contacts` for the phases
/// given by contacts (a stand-in until their cones are computed), and the
/// kinematic rows.
///
/// # Safety
/// Every pointer of `phases` is null or valid for its count.
unsafe fn read_phases<'a, F: Real>(
    phases: &'a [CrocPhase<F>],
    kernel: &mut [Phase<'a, F>; MAX_PHASES],
    contacts: Support<'a, F>,
) -> Result<(), CrocErrorInfo> {
    for (i, (slot, ph)) in kernel.iter_mut().zip(phases).enumerate() {
        let support = match ph.support {
            CROC_SUPPORT_CONTACTS => contacts,
            CROC_SUPPORT_CONE_ROWS => {
                // No row would mean no constraint: a planner that lost its
                // rows would be told any motion holds.
                if ph.cone_count == 0 {
                    return Err(info(CrocError::BadCount, i, "cone_count"));
                }
                // SAFETY: `ph.cone_rows` is null or valid for `ph.cone_count`
                // rows (the contract: every pointer of a phase null or valid
                // for its count); `slice` refuses a null or misaligned one.
                let h_rows = unsafe { slice(ph.cone_rows, ph.cone_count) }
                    .ok_or_else(|| info(CrocError::NullPointer, i, "cone_rows"))?;
                // SAFETY: `ph.cone_rhs` is null or valid for `ph.cone_count`
                // numbers (the contract), as for `cone_rows`.
                let h_rhs = unsafe { slice(ph.cone_rhs, ph.cone_count) }
                    .ok_or_else(|| info(CrocError::NullPointer, i, "cone_rhs"))?;
                Support::Contact(WrenchCone { h_rows, h_rhs })
            }
            CROC_SUPPORT_FLIGHT => Support::Flight,
            _ => return Err(info(CrocError::BadChoice, i, "support")),
        };
        // SAFETY: `ph.kinematic_rows` is null or valid for `ph.kinematic_count`
        // rows (the contract); `slice` refuses a null or misaligned one, and
        // takes no pointer for a count of 0.
        let k_rows = unsafe { slice(ph.kinematic_rows, ph.kinematic_count) }
            .ok_or_else(|| info(CrocError::NullPointer, i, "kinematic_rows"))?;
        // SAFETY: `ph.kinematic_rhs` is null or valid for `ph.kinematic_count`
        // numbers (the contract), as for `kinematic_rows`.
        let k_rhs = unsafe { slice(ph.kinematic_rhs, ph.kinematic_count) }
            .ok_or_else(|| info(CrocError::NullPointer, i, "kinematic_rhs"))?;
        *slot = Phase {
            support,
            kinematics: (!k_rows.is_empty()).then_some(Kinematics {
                rows: k_rows,
                rhs: k_rhs,
            }),
        };
    }
    Ok(())
}

/// How a solve picks its durations: the one set given, or the best or
/// first feasible of `n` candidates.
#[derive(Clone, Copy)]
pub(crate) enum Search {
    One,
    Best(usize),
    FirstFeasible(usize),
}

/// `problem` solved as `search` says over `durations` (one set, or the
/// candidates one after another): the answer and the winning candidate.
pub(crate) fn run<'w, F: Real, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, VariantId>,
    durations: &[F],
    search: Search,
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<(&'w problem::Solution<F>, Option<usize>), ProblemError> {
    match search {
        Search::One => problem::solve(problem, durations, workspace).map(|s| (s, Some(0))),
        Search::Best(_) | Search::FirstFeasible(_) => {
            candidates(problem, durations, search, workspace)
        }
    }
}

/// The searches over candidates, in a frame of their own (their list of
/// slices stays off a single solve's stack).
#[inline(never)]
pub(crate) fn candidates<'w, F: Real, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, VariantId>,
    durations: &[F],
    search: Search,
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<(&'w problem::Solution<F>, Option<usize>), ProblemError> {
    let per = problem.phases.len().max(1);
    let mut list: [&[F]; CROC_MAX_CANDIDATES] = [&[]; CROC_MAX_CANDIDATES];
    let mut count = 0;
    for (slot, chunk) in list.iter_mut().zip(durations.chunks_exact(per)) {
        *slot = chunk;
        count += 1;
    }
    let list = list.get(..count).unwrap_or(&[]);
    match search {
        Search::FirstFeasible(_) => problem::solve_first_feasible(problem, list, workspace),
        _ => problem::solve_best(problem, list, workspace),
    }
}

/// Solves `problem` (one duration per phase) in f32 and writes the answer
/// to `out`. Returns `CROC_ERROR_OK` or the error, also written to `error`
/// when it is not null.
///
/// Worst case, with n the rows (at most `CROC_MAX_ROWS`; the answer's
/// `rows`), k the active-set iterations (its `iterations`: at most
/// `max_iterations`) and m the phases (at most `CROC_MAX_PHASES`). Measured for the continuous, points-per-phase and
/// time-step formulations, no cost, the acceleration and the distance
/// cost, with and without kinematic rows, the variants without angular
/// momentum; not for the adaptive formulation's rounds or the margin
/// cost's LPs. The constants are croc-ffi/qemu/bounds', measured on QEMU
/// in the harness image and checked on 300 random stances in CI
/// (croc-ffi/README.md, "Worst case"):
/// - M4F (f32): 3710 + 511 n + 75.9 n k + 905 k + 36400 m instructions, stack 4496 B
/// - M7 (f64): 12200 + 536 n + 72.6 n k + 1530 k + 42400 m instructions, stack 7504 B
///
/// and from contacts, the cones of its phases (`croc_cone_f32`) on top:
/// - M4F (f32): cones + solve instructions, stack 5952 B
/// - M7 (f64): cones + solve instructions, stack 9936 B
///
/// # Safety
/// `solver` comes from `croc_solver_init_f32`; every pointer is null or
/// valid for its count; `out` is valid for one write.
#[cfg(feature = "f32")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_f32(
    solver: *mut CrocSolverF32,
    problem: *const CrocProblemF32,
    durations: *const f32,
    out: *mut CrocSolutionF32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    // SAFETY: the arguments go to `solve` as given, with a null `winner` (which
    // it accepts); the rest is what this function's contract gives: `solver`
    // from `croc_solver_init_f32`, every pointer of `problem` null or valid for
    // its count, `durations` for `phase_count` numbers, `out` for one write,
    // `error` null or valid.
    unsafe {
        solve(
            solver,
            problem,
            durations,
            Search::One,
            out,
            core::ptr::null_mut(),
            error,
        )
    }
}

/// Solves `problem` in f64 (see `croc_solve_f32`).
///
/// # Safety
/// As for `croc_solve_f32`.
#[cfg(feature = "f64")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_f64(
    solver: *mut CrocSolverF64,
    problem: *const CrocProblemF64,
    durations: *const f64,
    out: *mut CrocSolutionF64,
    error: *mut CrocErrorInfo,
) -> CrocError {
    // SAFETY: as in `croc_solve_f32`: the arguments go to `solve` as given,
    // with a null `winner`, under the same contract (the solver from
    // `croc_solver_init_f64`).
    unsafe {
        solve(
            solver,
            problem,
            durations,
            Search::One,
            out,
            core::ptr::null_mut(),
            error,
        )
    }
}

/// Solves `problem` at each of `candidate_count` duration sets (`durations`
/// holds `candidate_count * phase_count` numbers, one set after another;
/// at most `CROC_MAX_CANDIDATES`) and writes the feasible answer of lowest
/// cost (for `CROC_COST_MARGIN`, of largest margin) to `out`, its index to
/// `winner`; -1 and the last answer when none is feasible. The kernel's
/// `solve_best`.
///
/// Worst case: the cones once, each candidate's solve, and the best one's
/// again (when it is not the last); as for `croc_solve_f32`:
/// - M4F (f32): cones + solves + largest solve instructions, stack 5992 B
/// - M7 (f64): cones + solves + largest solve instructions, stack 9976 B
///
/// # Safety
/// As for `croc_solve_f32`; `winner` is null or valid for one write.
#[cfg(feature = "f32")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_best_f32(
    solver: *mut CrocSolverF32,
    problem: *const CrocProblemF32,
    durations: *const f32,
    candidate_count: usize,
    out: *mut CrocSolutionF32,
    winner: *mut i32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let search = Search::Best(candidate_count);
    // SAFETY: the arguments go to `solve` as given: this function's contract
    // gives what it needs, `croc_solve_f32`'s with `durations` valid for
    // `candidate_count * phase_count` numbers and `winner` null or valid for
    // one write.
    unsafe { solve(solver, problem, durations, search, out, winner, error) }
}

/// As `croc_solve_best_f32`, but stops at the first feasible candidate
/// (the kernel's `solve_first_feasible`): at most the cones and each
/// candidate's solve, within `croc_solve_best_f32`'s bound.
///
/// # Safety
/// As for `croc_solve_best_f32`.
#[cfg(feature = "f32")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_first_feasible_f32(
    solver: *mut CrocSolverF32,
    problem: *const CrocProblemF32,
    durations: *const f32,
    candidate_count: usize,
    out: *mut CrocSolutionF32,
    winner: *mut i32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let search = Search::FirstFeasible(candidate_count);
    // SAFETY: as in `croc_solve_best_f32`: the arguments go to `solve` as
    // given, under the same contract.
    unsafe { solve(solver, problem, durations, search, out, winner, error) }
}

/// `croc_solve_best_f32` in f64.
///
/// # Safety
/// As for `croc_solve_best_f32`.
#[cfg(feature = "f64")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_best_f64(
    solver: *mut CrocSolverF64,
    problem: *const CrocProblemF64,
    durations: *const f64,
    candidate_count: usize,
    out: *mut CrocSolutionF64,
    winner: *mut i32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let search = Search::Best(candidate_count);
    // SAFETY: as in `croc_solve_best_f32`: the arguments go to `solve` as
    // given, under the same contract (the solver from `croc_solver_init_f64`).
    unsafe { solve(solver, problem, durations, search, out, winner, error) }
}

/// `croc_solve_first_feasible_f32` in f64.
///
/// # Safety
/// As for `croc_solve_best_f32`.
#[cfg(feature = "f64")]
#[no_mangle]
pub unsafe extern "C" fn croc_solve_first_feasible_f64(
    solver: *mut CrocSolverF64,
    problem: *const CrocProblemF64,
    durations: *const f64,
    candidate_count: usize,
    out: *mut CrocSolutionF64,
    winner: *mut i32,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let search = Search::FirstFeasible(candidate_count);
    // SAFETY: as in `croc_solve_best_f32`: the arguments go to `solve` as
    // given, under the same contract (the solver from `croc_solver_init_f64`).
    unsafe { solve(solver, problem, durations, search, out, winner, error) }
}
