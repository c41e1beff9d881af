//! One round: the rows of a layout assembled into the workspace, the QP
//! on them, and the answer written in place (status, curve, cost, margin,
//! certificate).

use super::assembly::{assemble, boundary, y_scale};
use super::certificate::{infeasibility, reach_widths, single_row_certificate, Proof};
use super::cost::objective;
use super::family::{violated_rows, WrenchRows, WrenchScale};
use super::layout::{phase_spans, Layout};
use super::margin::{dynamic_margin, max_margin, MarginOutcome};
use super::rows::{first_three, widen, Assembler};
use super::workspace::{CurveScratch, RowStore};
use super::{
    curve_piece, ActiveRows, Cost, Problem, ProblemError, Solution, Status, CERTIFICATE_REACH,
    MAX_ACTIVE,
};
use crate::curve::{BoundaryConditions, ControlPoints};
use crate::real::Real;
use crate::solver::dense::{dot, greater};
use crate::solver::{scan_columns, solve_qp, solve_qp_from, DenseRows, QpSolution, RowSet, Scan};
use crate::variant::Variant;

/// What [`fill_rows`] did.
struct Filled<F> {
    bc: BoundaryConditions<F>,
    total: F,
    /// The rows the layout needs (those past the capacity only counted).
    needed: usize,
    /// The first row violated whatever the unknowns.
    contradiction: Option<usize>,
    /// The wrench curve's magnitudes; `None` when a point lacked the form
    /// the assembly needs (the answer is then a numerical error).
    wrench_scale: Option<WrenchScale<F>>,
    /// The wrench rows left out ([`WrenchRows::Deferred`]).
    unformed: usize,
}

/// Assembles the rows of `layout` into `rows` (past their capacity, only
/// counted), the curve's control points into `points`.
#[inline(always)]
fn fill_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    layout: Layout<'_>,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
    points: &mut ControlPoints<F>,
    wrench_rows: WrenchRows,
) -> Filled<F> {
    rows.len = 0;
    rows.margin = problem.margin;
    let total = durations.iter().fold(F::ZERO, |a, d| a + *d);
    let bc = boundary(problem, total);
    problem.variant.control_points_into(&bc, points);
    let mut asm = Assembler::new(rows, y_scale(points), problem.settings.tolerance);
    asm.defers_wrench = wrench_rows.deferred();
    let wrench_scale = assemble(problem, durations, &bc, layout, curve, &mut asm);
    Filled {
        bc,
        total,
        needed: asm.needed,
        contradiction: asm.contradiction,
        wrench_scale,
        unformed: asm.unformed,
    }
}

/// The rows `layout` assembles, after those independent of the unknowns
/// are dropped (what [`super::rows_for`] cannot know), counted by
/// assembling them into `rows`: their content is then `layout`'s.
#[inline(never)]
pub(super) fn rows_assembled<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    layout: Layout<'_>,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
) -> usize {
    let mut points = ControlPoints::EMPTY;
    fill_rows(
        problem,
        durations,
        layout,
        rows,
        curve,
        &mut points,
        WrenchRows::All,
    )
    .needed
}

/// The rows active at the last answer, where a round records its own
/// (`active`), and whether it starts from them (`from_last`).
pub(super) struct Warm<'a> {
    pub(super) active: &'a mut ActiveRows,
    pub(super) from_last: bool,
}

/// Assembles the rows of `layout` into `rows` and solves them, the answer
/// written into `solution` field by field (it is built in place, not on
/// the stack). Inlined into its two callers (the one-round solve and the
/// adaptive rounds), so that a solve is one frame, as firmware budgets it.
#[inline(always)]
pub(super) fn assemble_and_solve<
    F: Real,
    V: Variant,
    const ROWS: usize,
    const N: usize,
    const K: usize,
>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    layout: Layout<'_>,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
    solution: &mut Solution<F>,
    warm: Warm<'_>,
) -> Result<(), ProblemError> {
    let mut points = ControlPoints::EMPTY;
    let settings = problem.settings;
    // Rows on demand: a first pass without the wrench rows, then passes
    // that form those the QP's point violates; the full assembly decides
    // what they do not (and every solve without the setting).
    let on_demand = rows_on_demand(problem);
    let wrench_rows = if on_demand {
        WrenchRows::Deferred
    } else {
        WrenchRows::All
    };
    let mut filled = fill_rows(
        problem,
        durations,
        layout,
        rows,
        curve,
        &mut points,
        wrench_rows,
    );
    if filled.needed > ROWS {
        rows.len = 0;
        return Err(ProblemError::Capacity {
            needed: filled.needed,
            capacity: ROWS,
        });
    }
    // The QP: cost x^T G x / 2 + a^T x, x = y (or (y, z)).
    let objective = objective::<F, V, N>(problem, &filled.bc, &points);
    let mut qp: QpSolution<F, N, K> = first_qp(&filled, &objective, rows, &settings, &warm);
    let mut unformed = None;
    if on_demand {
        unformed = form_on_demand(
            problem, durations, layout, rows, curve, &points, &filled, &objective, &mut qp,
        );
        if unformed.is_none() {
            every_row(
                problem,
                durations,
                layout,
                (rows, curve, &mut points),
                &objective,
                &warm,
                (&mut filled, &mut qp),
            )?;
        }
    }
    if unformed.is_none()
        && qp.status == Status::Infeasible
        && filled.contradiction.is_none()
        && !proves(rows, &qp, problem.mass, &settings)
    {
        let (hessian, linear, _) = &objective;
        within_tolerance(hessian, linear, rows, problem.mass, &settings, &mut qp);
    }
    let Filled {
        bc,
        total,
        contradiction,
        wrench_scale,
        ..
    } = filled;
    let contradiction = match unformed.and_then(|u| u.contradiction) {
        Some(row) => {
            qp = contradicted(&objective, &settings);
            Some(row)
        }
        None => contradiction,
    };
    let (bc, points) = (&bc, &points);
    let rows: &RowStore<F, ROWS, N> = rows;
    let mut unbounded_margin = None;
    if problem.cost == Cost::RobustMargin && qp.status == Status::Feasible {
        let margin = max_margin(rows, first_three(&qp.x), &settings);
        qp.iterations += margin.iterations;
        match margin.outcome {
            MarginOutcome::Maximum(y) => {
                qp.x = widen(y);
                qp.max_violation = max_violation(rows, &qp.x);
            }
            MarginOutcome::Unbounded(d) => unbounded_margin = Some(d),
            MarginOutcome::NoDynamicRows => {}
            MarginOutcome::Failed(status) => qp.status = status,
        }
    }
    let x = qp.x;
    let y = first_three(&x);
    // Field by field: the answer is built in place, not on the stack.
    let s = solution;
    s.status = if wrench_scale.is_some() {
        qp.status
    } else {
        Status::NumericalError
    };
    s.y = y;
    // L's points are l0, z, l1 (docs/MATH.md section 9).
    s.angular = match x.as_slice() {
        [_, _, _, z0, z1, z2, ..] => Some([bc.l0, [*z0, *z1, *z2], bc.l1]),
        _ => None,
    };
    s.curve = curve_piece(points, &y, F::ZERO, total);
    s.phase_count = problem.phases.len();
    // Every cost is a squared norm or an integral of one: rounding in
    // `y^T G y / 2 + a^T y + c` below zero carries no information.
    s.cost = match problem.cost {
        Cost::None | Cost::RobustMargin => None,
        _ => Some((qp.objective + objective.2).max(F::ZERO)),
    };
    // On demand, the slack of the rows never formed is not known.
    s.margin = match unformed {
        Some(_) => None,
        None => dynamic_margin(rows, &x),
    };
    s.unbounded_margin = unbounded_margin;
    // Measured by the QP at its answer (and again after the margin moved it).
    s.max_violation = if contradiction.is_some() {
        max_violation(rows, &x)
    } else {
        qp.max_violation
    };
    s.tolerance = settings.tolerance;
    s.iterations = qp.iterations;
    s.rows = rows.len;
    s.deferred_rows = unformed.map_or(0, |u| u.rows);
    warm.active.record(
        qp.active.get(..qp.active_len).unwrap_or(&[]),
        rows.origins(),
    );
    s.points = *points;
    s.spans = phase_spans(durations, total);
    if s.status == Status::Feasible && s.max_violation > settings.tolerance {
        s.status = Status::NumericalError;
    }
    let proof = Proof {
        centre: qp.start,
        widths: reach_widths(problem.mass),
        tolerance: settings.tolerance,
    };
    s.certificate = match (contradiction, qp.certificate) {
        (Some(row), _) => Some(single_row_certificate(rows, row, &proof)),
        (None, Some(cert)) => Some(infeasibility(rows, &cert, &proof)),
        (None, None) => None,
    };
    // An infeasibility claim stands only with a certificate that reaches
    // far enough.
    if let Some(cert) = &s.certificate {
        let proved = cert.reach >= F::from_f64(CERTIFICATE_REACH);
        if !proved {
            s.status = Status::NumericalError;
        }
    }
    Ok(())
}

/// The QP on the rows `filled` assembled, from a warm start's rows if
/// asked for; infeasible at once with a row violated whatever the unknowns.
fn first_qp<F: Real, const ROWS: usize, const N: usize, const K: usize>(
    filled: &Filled<F>,
    objective: &([[F; N]; N], [F; N], F),
    rows: &RowStore<F, ROWS, N>,
    settings: &crate::solver::Settings<F>,
    warm: &Warm<'_>,
) -> QpSolution<F, N, K> {
    if filled.contradiction.is_some() {
        return contradicted(objective, settings);
    }
    let (hessian, linear, _) = objective;
    // A warm start's rows, found among these by index or origin.
    let mut hints = [0; MAX_ACTIVE];
    let found = if warm.from_last {
        warm.active.find_in(rows.origins(), &mut hints)
    } else {
        0
    };
    let hints = hints.get(..found).unwrap_or(&[]);
    solve_qp_from(hessian, linear, rows, settings, hints, F::ZERO)
}

/// Rows on demand left the answer to the full assembly: every row
/// assembled again, and the QP solved on them. (Out of line: only such a
/// solve pays its frame.)
#[inline(never)]
fn every_row<F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    layout: Layout<'_>,
    (rows, curve, points): (
        &mut RowStore<F, ROWS, N>,
        &mut CurveScratch<F>,
        &mut ControlPoints<F>,
    ),
    objective: &([[F; N]; N], [F; N], F),
    warm: &Warm<'_>,
    (filled, qp): (&mut Filled<F>, &mut QpSolution<F, N, K>),
) -> Result<(), ProblemError> {
    *filled = fill_rows(
        problem,
        durations,
        layout,
        rows,
        curve,
        points,
        WrenchRows::All,
    );
    if filled.needed > ROWS {
        rows.len = 0;
        return Err(ProblemError::Capacity {
            needed: filled.needed,
            capacity: ROWS,
        });
    }
    *qp = first_qp(filled, objective, rows, &problem.settings, warm);
    Ok(())
}

/// The answer when a row is violated whatever the unknowns: infeasible,
/// at the cost's unconstrained minimiser.
fn contradicted<F: Real, const N: usize, const K: usize>(
    (hessian, linear, _): &([[F; N]; N], [F; N], F),
    settings: &crate::solver::Settings<F>,
) -> QpSolution<F, N, K> {
    let none = DenseRows {
        rows: &[],
        rhs: &[],
    };
    QpSolution {
        status: Status::Infeasible,
        ..solve_qp(hessian, linear, &none, settings)
    }
}

/// Whether `problem` forms its wrench rows on demand: asked for
/// ([`Settings::rows_on_demand`](crate::solver::Settings::rows_on_demand)),
/// and no margin asked for (the margin is the smallest slack of every
/// dynamic row).
fn rows_on_demand<F: Real, V: Variant>(problem: &Problem<'_, F, V>) -> bool {
    problem.settings.rows_on_demand
        && problem.cost != Cost::RobustMargin
        && problem.margin == F::ZERO
}

/// What the rows-on-demand passes checked and did not form.
#[derive(Clone, Copy)]
struct Unformed {
    /// Wrench rows not formed: checked at the last pass's point, or left
    /// out when the first rows proved infeasibility.
    rows: usize,
    /// A wrench row violated whatever the unknowns (a fixed end of the
    /// curve outside its cone), found by a pass: the answer's proof.
    contradiction: Option<usize>,
}

/// The most passes of rows on demand. Each pass but the last forms at
/// least one row, so the rows themselves bound them; this bounds the work
/// (each pass is a QP of at most `max_iterations`), and the full
/// assembly decides a problem that needs more.
const MAX_ON_DEMAND_PASSES: usize = 32;

/// Rows on demand, once `qp` is solved on every family's rows but the
/// wrench's: while the QP's point is feasible, each wrench row is checked
/// at it ([`violated_rows`]) and those it violates beyond the
/// tolerance are formed, and the QP is solved again from its active rows
/// with them. It ends when a point violates no row beyond the tolerance
/// (feasible: the full assembly's QP has the same optimum, those rows
/// being satisfied) or the QP proves the rows formed infeasible (they are
/// some of the full assembly's: infeasible, by the same proof). `None`
/// when the full assembly must decide: the QP ends otherwise (not proved
/// infeasible, a breakdown, the iteration limit: the tolerance band's
/// rounds then see every row), or the passes run out. A row independent
/// of the unknowns found violated ends the passes: the answer is then
/// infeasible by it alone, as in the full assembly. (Out of line: the frame of a solve
/// without the setting stays its own.)
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn form_on_demand<F: Real, V: Variant, const ROWS: usize, const N: usize, const K: usize>(
    problem: &Problem<'_, F, V>,
    durations: &[F],
    layout: Layout<'_>,
    rows: &mut RowStore<F, ROWS, N>,
    curve: &mut CurveScratch<F>,
    points: &ControlPoints<F>,
    first: &Filled<F>,
    (hessian, linear, _): &([[F; N]; N], [F; N], F),
    qp: &mut QpSolution<F, N, K>,
) -> Option<Unformed> {
    let settings = &problem.settings;
    let (total, scale) = (first.total, first.wrench_scale.as_ref()?);
    let mut unformed = Unformed {
        rows: first.unformed,
        contradiction: None,
    };
    // The rows of every other family: wrench rows are formed after them.
    let base = rows.len;
    for _ in 0..MAX_ON_DEMAND_PASSES {
        match qp.status {
            Status::Feasible => {}
            Status::Infeasible if proves(rows, qp, problem.mass, settings) => {
                return Some(unformed)
            }
            _ => return None,
        }
        let before = rows.len;
        let mut asm = Assembler::new(rows, y_scale(points), settings.tolerance);
        violated_rows(
            problem, durations, total, layout, curve, scale, &qp.x, &mut asm,
        );
        let (kept, violation) = (asm.needed, asm.unformed_violation);
        // A row an earlier pass formed is checked again, and not kept.
        unformed.rows = asm.unformed.saturating_sub(before - base);
        let contradiction = asm.contradiction;
        // (Past the capacity, rows are only counted: cannot happen, since
        // they are some of the full assembly's, which fit.)
        if rows.len != before + kept {
            return None;
        }
        if contradiction.is_some() {
            unformed.contradiction = contradiction;
            return Some(unformed);
        }
        if kept == 0 {
            qp.max_violation = qp.max_violation.max(violation);
            return Some(unformed);
        }
        let iterations = qp.iterations;
        let active = qp.active;
        let hints = active.get(..qp.active_len).unwrap_or(&[]);
        *qp = solve_qp_from(hessian, linear, &*rows, settings, hints, F::ZERO);
        qp.iterations += iterations;
    }
    None
}

/// Whether the QP's certificate of infeasibility proves it: it reaches
/// [`CERTIFICATE_REACH`] (see [`infeasibility`]). (Out of line: called
/// only for an infeasible QP, it would only add to the solve's frame.)
#[inline(never)]
fn proves<F: Real, const ROWS: usize, const N: usize, const K: usize>(
    rows: &RowStore<F, ROWS, N>,
    qp: &QpSolution<F, N, K>,
    mass: F,
    settings: &crate::solver::Settings<F>,
) -> bool {
    let proof = Proof {
        centre: qp.start,
        widths: reach_widths(mass),
        tolerance: settings.tolerance,
    };
    qp.certificate.is_some_and(|cert| {
        infeasibility(rows, &cert, &proof).reach >= F::from_f64(CERTIFICATE_REACH)
    })
}

/// An infeasible answer whose certificate proves nothing: the rows are
/// inconsistent by less than the tolerance (its gap, `sum u_j b_j` with
/// weights summing to 1 and `sum u_j n_j ~ 0`, is within `(-tolerance,
/// 0)`), where the dual method, which holds its active rows exactly,
/// stops. By the solver's own definition a point violating no row by more
/// than the tolerance satisfies them. Every certificate bounds how far
/// the rows are from consistent (no point violates them all by less than
/// `-gap`): the QP is solved again on the rows relaxed half-way from that
/// bound to the tolerance, to the rest of it. Its point then violates no
/// row by more than the tolerance (feasible); or its certificate proves
/// the rows infeasible by more than it, or raises the bound for another
/// round (at most four). The answer of the first round that decides replaces the
/// QP's; else the QP's stands, with the tightest certificate found.
/// (Out of line: rarely called, it would only add to the solve's frame.)
#[inline(never)]
fn within_tolerance<F: Real, const ROWS: usize, const N: usize, const K: usize>(
    hessian: &[[F; N]; N],
    linear: &[F; N],
    rows: &RowStore<F, ROWS, N>,
    mass: F,
    settings: &crate::solver::Settings<F>,
    qp: &mut QpSolution<F, N, K>,
) {
    let tolerance = settings.tolerance;
    let mut iterations = qp.iterations;
    let mut lower = F::ZERO;
    let mut certificate = qp.certificate;
    for _ in 0..4 {
        // The rows' inconsistency is at least the certificate's `-gap`;
        // relaxed half-way from it to the tolerance, they keep room on
        // both sides (relaxed by the bound alone, they would meet in a
        // point, which the QP cannot be asked to find).
        let bound = certificate
            .and_then(|c| c.combination(rows))
            .map_or(F::ZERO, |(_, gap)| -gap);
        lower = lower.max(bound);
        if !greater(tolerance, lower) {
            break;
        }
        let shift = F::from_f64(0.5) * (lower + tolerance);
        let rest = crate::solver::Settings {
            tolerance: tolerance - shift,
            ..*settings
        };
        let again: QpSolution<F, N, K> = solve_qp_from(hessian, linear, rows, &rest, &[], shift);
        iterations += again.iterations;
        match again.status {
            Status::Feasible => {
                *qp = QpSolution {
                    iterations,
                    // Measured on the rows as they are.
                    max_violation: max_violation(rows, &again.x),
                    ..again
                };
                return;
            }
            Status::Infeasible => {
                if proves(rows, &again, mass, settings) {
                    *qp = QpSolution {
                        iterations,
                        ..again
                    };
                    return;
                }
                certificate = again.certificate;
            }
            _ => break,
        }
    }
    // Undecided: the QP's answer, with the tightest certificate found.
    qp.iterations = iterations;
    qp.certificate = certificate;
}

/// The assembled rows as the QP reads them.
impl<F: Real, const ROWS: usize, const N: usize> RowSet<F, N> for RowStore<F, ROWS, N> {
    fn count(&self) -> usize {
        self.len
    }

    fn row(&self, j: usize) -> Option<([F; N], F)> {
        Some((RowStore::row(self, j)?, *self.rhs.get(j)?))
    }

    fn scan(&self, x: &[F; N], tolerance: F) -> Option<Scan<F>> {
        let columns = self.columns();
        let rhs = self.rhs.get(..self.len)?;
        // Three columns: the pass over contiguous columns the compiler
        // vectorises; six: row by row.
        match (
            <[&[F]; 3]>::try_from(&columns[..]),
            <&[F; 3]>::try_from(&x[..]),
        ) {
            (Ok(three), Ok(x)) => scan_columns(three, rhs, x, tolerance),
            _ => {
                let mut scan = Scan::new();
                for j in 0..self.len {
                    let n = self.row(j)?;
                    scan.offer(j, dot(&n, x) - *rhs.get(j)?, tolerance)?;
                }
                Some(scan)
            }
        }
    }
}

fn max_violation<F: Real, const N: usize>(rows: &impl RowSet<F, N>, x: &[F; N]) -> F {
    (0..rows.count())
        .filter_map(|j| rows.row(j))
        .fold(F::ZERO, |m, (n, e)| m.max(dot(&n, x) - e))
}
