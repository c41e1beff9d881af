//! Adaptive refinement ([`Formulation::Adaptive`]): a verdict, not a bound.
//!
//! The control points of a piece of the curve bound it (sufficient), its
//! values at samples are the curve itself (necessary). Each round solves
//! both on the current pieces: feasible on control points is a proof of
//! feasibility at every time, infeasible on samples a proof of
//! infeasibility. Between the two, only the pieces whose rows carry the
//! control-point certificate are halved (at most four a round: the
//! certificate has at most `N + 1` rows), so the rows go where the curve
//! binds, not everywhere as with uniform subdivision. The budgets (rows,
//! rounds, [`MAX_PIECES`], [`super::MAX_LEVEL`]) bound the work; running out of
//! them is [`Status::Undecided`].

use super::layout::Layout;
use super::plan::{Plan, MAX_PIECES};
use super::round::{assemble_and_solve, rows_assembled, Warm};
use super::sizing::rows_with;
use super::workspace::{CurveScratch, RowStore};
use super::{
    ActiveRows, Formulation, Problem, ProblemError, Refinement, RowKind, RowOrigin, Sampling,
    Solution, Status, MAX_PHASES,
};
use crate::real::Real;
use crate::variant::Variant;

/// The rows a plan's layout assembles, as [`super::rows_for`] bounds them.
fn plan_rows<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    counts: &[usize; MAX_PHASES],
    samples: bool,
) -> usize {
    let points = p.variant.info().wrench_degree + 1;
    rows_with(p, |i| {
        let k = counts.get(i).copied().unwrap_or(1);
        if samples {
            Sampling::Samples(k.saturating_mul(points))
        } else {
            Sampling::Subdivided(k)
        }
    })
}

/// Points per piece of each constraint family on the control-point layout.
fn family_points(degree: usize, wrench_degree: usize, kind: RowKind) -> usize {
    match kind {
        RowKind::Dynamic => wrench_degree + 1,
        RowKind::Kinematic | RowKind::Region => degree + 1,
        RowKind::Velocity => degree.max(1),
        RowKind::Acceleration | RowKind::Flight => degree.saturating_sub(1).max(1),
        // Rows of the whole motion: in no piece (see `locate`).
        RowKind::AngularMomentum | RowKind::AngularRate => 1,
    }
}

/// A round that starts cold but records its active rows. The adaptive
/// rounds lay their rows out anew each time and start cold, so that a
/// round solved again (past the budget) gives the same answer.
fn cold(active: &mut ActiveRows) -> Warm<'_> {
    Warm {
        active,
        from_last: false,
    }
}

/// The adaptive solve: rounds of control points and samples on a plan
/// refined where the certificate points, within `budget` rows and
/// `max_rounds` rounds. The answer is left in `solution`, with the rows of
/// the round's last formulation in `rows` (the control points when
/// feasible, the samples otherwise) and the pieces in `plan`.
#[inline(never)]
pub(super) fn solve_adaptive<
    F: Real,
    V: Variant,
    const ROWS: usize,
    const N: usize,
    const K: usize,
>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
    plan: &mut Plan,
    solution: &mut Solution<F>,
    active: &mut ActiveRows,
) -> Result<(), ProblemError> {
    let (budget, max_rounds) = match problem.formulation {
        Formulation::Adaptive {
            max_rows,
            max_rounds,
        } => (max_rows.min(ROWS), max_rounds.max(1)),
        _ => (ROWS, 1),
    };
    let info = problem.variant.info();
    let phases = problem.phases.len().min(MAX_PHASES);
    plan.reset(phases);
    let mut report = Refinement::default();
    // The plan of the last round that ran in full, and how it went: the
    // answer stands on it when the next round's rows exceed the budget.
    let mut previous = (*plan, report);
    loop {
        report.rounds += 1;
        report.pieces = plan.pieces().len();
        report.necessary_rows = 0;
        let mut blamed = None;
        // The control points, then (if they fail) the samples, through one
        // call site: the solve's frame is inlined here once.
        for sampled in [false, true] {
            let layout = if sampled {
                Layout::Samples(plan)
            } else {
                Layout::Pieces(plan)
            };
            if report.rounds > 1 && !fits(problem, durations, plan, sampled, budget, rows, curve) {
                // Past the budget: the last full round's answer stands,
                // assembled and solved again (the same rows, the same
                // answer) since this round's first layout overwrote it.
                (*plan, report) = previous;
                assemble_and_solve::<F, V, ROWS, N, K>(
                    problem,
                    durations,
                    Layout::Samples(plan),
                    rows,
                    curve,
                    solution,
                    cold(active),
                )?;
                solution.refinement = Some(report);
                solution.status = Status::Undecided;
                return Ok(());
            }
            assemble_and_solve::<F, V, ROWS, N, K>(
                problem,
                durations,
                layout,
                rows,
                curve,
                solution,
                cold(active),
            )?;
            // The first round is what it is: a budget it exceeds bounds
            // nothing.
            if report.rounds == 1 && solution.rows > budget {
                return Err(ProblemError::AdaptiveBudget {
                    needed: solution.rows,
                    max_rows: budget,
                });
            }
            if sampled {
                report.necessary_rows = solution.rows;
                solution.refinement = Some(report);
                if solution.status != Status::Feasible {
                    // Infeasible at the samples: proved (the certificate is
                    // on these rows); or no verdict from the solver.
                    return Ok(());
                }
            } else {
                report.sufficient_rows = solution.rows;
                if solution.status == Status::Feasible {
                    // Proved feasible at every time.
                    solution.refinement = Some(report);
                    return Ok(());
                }
                // Infeasible at the control points (blamed on the pieces
                // of its certificate), or no verdict there (no piece
                // blamed: each is split): the samples may still prove
                // infeasibility, since they are necessary conditions.
                blamed = match solution.status {
                    Status::Infeasible => solution.certificate.map(|c| (c.len, c.origins)),
                    _ => None,
                };
            }
        }
        // Feasible at the samples, not proved at every time: undecided
        // unless the plan can be refined within the budgets.
        solution.status = Status::Undecided;
        if report.rounds >= max_rounds {
            return Ok(());
        }
        // The pieces to split, one bit each: those of the control-point
        // certificate, or every piece when that round gave no verdict.
        let marked: u64 = match blamed {
            Some((len, origins)) => origins.iter().take(len).fold(0, |bits, o| {
                match locate(plan, o, info.degree, info.wrench_degree) {
                    Some(k) if k < MAX_PIECES => bits | 1 << k,
                    _ => bits,
                }
            }),
            None if plan.pieces().len() >= MAX_PIECES => u64::MAX,
            None => (1 << plan.pieces().len()) - 1,
        };
        previous = (*plan, report);
        let mut splits = 0;
        for k in pieces_of(marked) {
            splits += usize::from(plan.split(k));
        }
        if splits == 0 {
            return Ok(());
        }
    }
}

/// Whether a layout of `plan` stays within `budget` rows: by the rows it
/// can take ([`plan_rows`]) or, when that bound exceeds the budget, by the
/// rows it does take once those independent of `y` (at the curve's fixed
/// ends) are dropped, counted by assembling them into `rows`.
fn fits<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    plan: &Plan,
    sampled: bool,
    budget: usize,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
) -> bool {
    let mut counts = [0usize; MAX_PHASES];
    for (i, c) in counts.iter_mut().enumerate() {
        *c = plan.count_in_phase(i);
    }
    if plan_rows(problem, &counts, sampled) <= budget {
        return true;
    }
    let layout = if sampled {
        Layout::Samples(plan)
    } else {
        Layout::Pieces(plan)
    };
    rows_assembled(problem, durations, layout, rows, curve) <= budget
}

/// The pieces whose bits are set, the last first (so that splitting one
/// keeps the earlier indices valid).
fn pieces_of(bits: u64) -> impl Iterator<Item = usize> {
    (0..MAX_PIECES).rev().filter(move |k| bits >> k & 1 == 1)
}

const _: () = assert!(
    MAX_PIECES <= 64,
    "the pieces to split are the bits of a u64"
);

/// The plan index of the piece a control-point row came from.
fn locate(plan: &Plan, o: &RowOrigin, degree: usize, wrench_degree: usize) -> Option<usize> {
    if o.kind.whole_motion() {
        // Exact at every `t`: no piece to halve.
        return None;
    }
    let per_piece = family_points(degree, wrench_degree, o.kind);
    let ordinal = usize::from(o.point) / per_piece.max(1);
    plan.index_of(usize::from(o.phase), ordinal)
}
