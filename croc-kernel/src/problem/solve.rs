//! The entry points: a solve with given durations (one round, or the
//! adaptive rounds of [`super::refine`]), and the searches over duration
//! combinations. A round itself is [`super::round`].

use super::layout::Layout;
use super::plan::Plan;
use super::refine::solve_adaptive;
use super::round::{assemble_and_solve, Warm};
use super::validate::validate;
use super::workspace::{CurveScratch, RowStore};
use super::{
    rows_needed, ActiveRows, Cost, Formulation, Problem, ProblemError, Solution, Status, Workspace,
};
use crate::real::Real;
use crate::variant::Variant;

/// Solves `problem` with one duration per phase. The answer is written
/// into the workspace, which also keeps the assembled rows (for
/// inspection, and for the certificate's row indices); the reference
/// returned points there.
///
/// ```
/// use croc_kernel::cone::{rectangle_cone, Contact, Orientation};
/// use croc_kernel::problem::{solve, Phase, Problem, ProblemKind, State, Status, Workspace};
/// use croc_kernel::VariantId;
///
/// // One flat foot's cone, as its 16 rows `H w <= 0` (the closed form).
/// let foot = Contact::Rectangle {
///     center: [0.0; 3],
///     orientation: Orientation::Normal([0.0, 0.0, 1.0]),
///     length: 0.2172,
///     width: 0.138,
///     mu: 0.5,
/// };
/// let rows = rectangle_cone(&foot)?.ok_or("not a lined-up rectangle")?;
/// let phases = [Phase::contact(&rows, &[0.0; 16])];
/// let variant = VariantId::from_name("c0_dc0_dc1_ddc1").unwrap();
/// let mut workspace = Box::new(Workspace::<f64, 1024>::new());
/// for (speed, expected) in [(0.1, Status::Feasible), (3.0, Status::Infeasible)] {
///     let problem = Problem::new(50.0, ProblemKind::ZeroStep, variant, &phases)
///         .with_start(State { c: [0.0, 0.0, 0.8], dc: [speed, 0.0, 0.0], ..State::default() });
///     let answer = solve(&problem, &[1.0], &mut workspace)?;
///     assert_eq!(answer.status, expected);
///     // Infeasible: a certificate whose rows name where they came from.
///     assert_eq!(answer.certificate.is_some(), expected == Status::Infeasible);
/// }
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[inline(always)]
pub fn solve<'w, F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<&'w Solution<F>, ProblemError> {
    // The adaptive rounds in a function of their own: a solve of any other
    // formulation keeps the one frame it had before they existed.
    if let Formulation::Adaptive { .. } = problem.formulation {
        solve_refined(problem, durations, workspace)
    } else {
        solve_once(problem, durations, workspace)
    }
}

/// [`solve`] on the problem's own formulation, in one round.
fn solve_once<'w, F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<&'w Solution<F>, ProblemError> {
    let from_last = problem.settings.warm_start;
    let (rows, curve, solution, _, active) = prepare(problem, durations, workspace)?;
    assemble_and_solve::<F, V, ROWS, N, K>(
        problem,
        durations,
        Layout::Formulation,
        rows,
        curve,
        solution,
        Warm { active, from_last },
    )?;
    Ok(solution)
}

/// [`solve`] for [`Formulation::Adaptive`].
#[inline(never)]
fn solve_refined<'w, F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<&'w Solution<F>, ProblemError> {
    let (rows, curve, solution, plan, active) = prepare(problem, durations, workspace)?;
    solve_adaptive::<F, V, ROWS, N, K>(problem, durations, rows, curve, plan, solution, active)?;
    Ok(solution)
}

/// The workspace's parts, emptied (no answer of an earlier problem stays
/// behind), once the problem is valid and fits.
#[allow(clippy::type_complexity)]
fn prepare<'w, F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<
    (
        &'w mut RowStore<F, ROWS, N>,
        &'w mut CurveScratch<F>,
        &'w mut Solution<F>,
        &'w mut Plan,
        &'w mut ActiveRows,
    ),
    ProblemError,
> {
    let Workspace {
        rows,
        curve,
        solution,
        active,
        plan,
    } = workspace;
    rows.len = 0;
    *solution = Solution::EMPTY;
    plan.clear();
    validate(problem, durations)?;
    // Six unknowns with angular momentum, three without: the workspace's
    // columns must match (a zero z block would leave the QP singular).
    let angular = problem.variant.info().angular_momentum();
    let unknowns = if angular { 6 } else { 3 };
    if unknowns != N {
        return Err(ProblemError::Unknowns {
            variant: unknowns,
            workspace: N,
        });
    }
    let needed = rows_needed(problem, durations);
    if needed > ROWS {
        return Err(ProblemError::Capacity {
            needed,
            capacity: ROWS,
        });
    }
    Ok((rows, curve, solution, plan, active))
}

/// Tries each duration combination in order and returns the first feasible
/// answer, with the index of the combination that won (or the last answer
/// and `None` when none is feasible). The answer lives in the workspace, as
/// for [`solve`].
pub fn solve_first_feasible<
    'w,
    F: Real,
    V: Variant,
    const ROWS: usize,
    const N: usize,
    const K: usize,
>(
    problem: &Problem<'_, F, V>,
    candidates: &[&[F]],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<(&'w Solution<F>, Option<usize>), ProblemError> {
    let mut winner = None;
    for (i, durations) in candidates.iter().enumerate() {
        if solve(problem, durations, workspace)?.status == Status::Feasible {
            winner = Some(i);
            break;
        }
    }
    if candidates.is_empty() {
        return Err(ProblemError::NoDurations);
    }
    Ok((&workspace.solution, winner))
}

/// Tries every duration combination and returns the feasible answer of
/// lowest cost (for [`Cost::RobustMargin`], of largest margin), with the
/// index of the combination that won; the last answer and `None` when none
/// is feasible.
///
/// The workspace holds one answer: when the best is not the last one
/// tried, its combination is solved again at the end (solves are
/// deterministic, so the answer is the same), which costs at most one
/// solve and no storage for a second answer.
pub fn solve_best<'w, F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    candidates: &[&[F]],
    workspace: &'w mut Workspace<F, ROWS, N, K>,
) -> Result<(&'w Solution<F>, Option<usize>), ProblemError> {
    // Lower is better; an unbounded margin beats every finite one.
    let score = |s: &Solution<F>| match problem.cost {
        Cost::RobustMargin if s.unbounded_margin.is_some() => (0u8, F::ZERO),
        Cost::RobustMargin => (1, -s.margin.unwrap_or(F::ZERO)),
        _ => (1, s.cost.unwrap_or(F::ZERO)),
    };
    let better = |a: (u8, F), b: (u8, F)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
    let mut best: Option<(usize, (u8, F))> = None;
    for (i, durations) in candidates.iter().enumerate() {
        let s = solve(problem, durations, workspace)?;
        if s.status == Status::Feasible && best.is_none_or(|(_, b)| better(score(s), b)) {
            best = Some((i, score(s)));
        }
    }
    let last = candidates
        .len()
        .checked_sub(1)
        .ok_or(ProblemError::NoDurations)?;
    match best {
        Some((i, _)) => {
            if i != last {
                if let Some(durations) = candidates.get(i) {
                    solve(problem, durations, workspace)?;
                }
            }
            Ok((&workspace.solution, Some(i)))
        }
        None => Ok((&workspace.solution, None)),
    }
}
