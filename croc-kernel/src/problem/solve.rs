//! Solving: the cost as a QP objective, the active-set solve, the robust
//! margin LP, certificates, and the search over duration combinations.

use super::assembly::{
    assemble, boundary, first_three, phase_spans, widen, y_scale, Assembler, Layout,
};
use super::refine::{solve_adaptive, Plan};
use super::validate::validate;
use super::workspace::{CurveScratch, RowStore};
use super::{
    curve_piece, rows_needed, Cost, Formulation, Infeasibility, Present, Problem, ProblemError,
    RowKind, RowOrigin, Solution, Status, Workspace, CERTIFICATE_REACH, MAX_CERTIFICATE_ROWS,
};
use crate::curve::{BoundaryConditions, ControlPoints};
use crate::real::Real;
use crate::solver::dense::{dot, solve_square};
use crate::solver::qp::largest_magnitude;
use crate::solver::{reach, scan_columns, solve_qp, DenseRows, QpSolution, RowSet, Scan, Settings};
use crate::variant::Variant;

/// Solves `problem` with one duration per phase. The answer is written
/// into the workspace, which also keeps the assembled rows (for
/// inspection, and for the certificate's row indices); the reference
/// returned points there.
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
    let (rows, curve, solution, _) = prepare(problem, durations, workspace)?;
    assemble_and_solve::<F, V, ROWS, N, K>(
        problem,
        durations,
        Layout::Formulation,
        rows,
        curve,
        solution,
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
    let (rows, curve, solution, plan) = prepare(problem, durations, workspace)?;
    solve_adaptive::<F, V, ROWS, N, K>(problem, durations, rows, curve, plan, solution)?;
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
    ),
    ProblemError,
> {
    let Workspace {
        rows,
        curve,
        solution,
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
    if angular && problem.cost == Cost::RobustMargin {
        return Err(ProblemError::MarginNeedsThreeUnknowns);
    }
    let needed = rows_needed(problem, durations);
    if needed > ROWS {
        return Err(ProblemError::Capacity {
            needed,
            capacity: ROWS,
        });
    }
    Ok((rows, curve, solution, plan))
}

/// What [`fill_rows`] did.
struct Filled<F> {
    bc: BoundaryConditions<F>,
    total: F,
    /// The rows the layout needs (those past the capacity only counted).
    needed: usize,
    /// The first row violated whatever the unknowns.
    contradiction: Option<usize>,
    /// Whether every point had the form the assembly needs.
    assembled: bool,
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
) -> Filled<F> {
    rows.len = 0;
    rows.margin = problem.margin;
    let total = durations.iter().fold(F::ZERO, |a, d| a + *d);
    let bc = boundary(problem, total);
    problem.variant.control_points_into(&bc, points);
    let mut asm = Assembler::new(rows, y_scale(points), problem.settings.tolerance);
    let assembled = assemble(problem, durations, &bc, layout, curve, &mut asm);
    Filled {
        bc,
        total,
        needed: asm.needed,
        contradiction: asm.contradiction,
        assembled,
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
    fill_rows(problem, durations, layout, rows, curve, &mut points).needed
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
) -> Result<(), ProblemError> {
    let mut points = ControlPoints::EMPTY;
    let Filled {
        bc,
        total,
        needed,
        contradiction,
        assembled,
    } = fill_rows(problem, durations, layout, rows, curve, &mut points);
    let (bc, points) = (&bc, &points);
    if needed > ROWS {
        rows.len = 0;
        return Err(ProblemError::Capacity {
            needed,
            capacity: ROWS,
        });
    }
    let rows: &RowStore<F, ROWS, N> = rows;

    // The QP: cost x^T G x / 2 + a^T x, x = y (or (y, z)).
    let (hessian, linear, constant) = objective::<F, V, N>(problem, bc, points);
    let settings = problem.settings;
    let mut qp: QpSolution<F, N, K> = if contradiction.is_some() {
        // Infeasible whatever y: report the unconstrained minimiser.
        let none = DenseRows {
            rows: &[],
            rhs: &[],
        };
        QpSolution {
            status: Status::Infeasible,
            ..solve_qp(&hessian, &linear, &none, &settings)
        }
    } else {
        solve_qp(&hessian, &linear, rows, &settings)
    };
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
    s.status = if assembled {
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
        _ => Some((qp.objective + constant).max(F::ZERO)),
    };
    s.margin = dynamic_margin(rows, &x);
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

/// Where a certificate's [`Infeasibility::reach`] is measured from, and
/// how: the QP's start (the cost's unconstrained optimum), a box as wide
/// in each unknown as [`reach_widths`] says, at the solve's tolerance.
struct Proof<F, const N: usize> {
    centre: [F; N],
    widths: [F; N],
    tolerance: F,
}

impl<F: Real, const N: usize> Proof<F, N> {
    fn reach(&self, combo: &[F; N], gap: F) -> F {
        reach(combo, gap, &self.centre, &self.widths, self.tolerance)
    }

    fn centre_padded(&self) -> [F; MAX_CERTIFICATE_ROWS - 1] {
        core::array::from_fn(|k| self.centre.get(k).copied().unwrap_or(F::ZERO))
    }
}

/// The box of [`CERTIFICATE_REACH`]: `R` metres on the free point, and on
/// an angular-momentum point `R` times the mass at 1 m/s (the angular
/// momentum of the whole robot moving at walking speed `R` metres from
/// its centre of mass: far beyond any a robot reaches).
fn reach_widths<F: Real, const N: usize>(mass: F) -> [F; N] {
    core::array::from_fn(|k| if k < 3 { F::ONE } else { mass })
}

/// One row independent of `y` that can never hold: `E_j ~ 0`, `e_j < 0`
/// (minus its relative violation).
fn single_row_certificate<F: Real, const ROWS: usize, const N: usize>(
    ws: &RowStore<F, ROWS, N>,
    row: usize,
    proof: &Proof<F, N>,
) -> Infeasibility<F> {
    let combo = ws.row(row).unwrap_or([F::ZERO; N]);
    let gap = ws.rhs().get(row).copied().unwrap_or(-F::ONE);
    Infeasibility {
        len: 1,
        rows: [row; MAX_CERTIFICATE_ROWS],
        weights: core::array::from_fn(|k| if k == 0 { F::ONE } else { F::ZERO }),
        origins: [ws.origins().get(row).copied().unwrap_or_default(); MAX_CERTIFICATE_ROWS],
        residual: largest_magnitude(&combo),
        gap,
        reach: proof.reach(&combo, gap),
        centre: proof.centre_padded(),
        present: Present::Yes,
    }
}

/// The QP's Farkas combination, with the rows' origins and its residual,
/// gap and reach recomputed on the assembled rows.
fn infeasibility<F: Real, const ROWS: usize, const N: usize, const K: usize>(
    ws: &RowStore<F, ROWS, N>,
    cert: &crate::solver::Certificate<F, K>,
    proof: &Proof<F, N>,
) -> Infeasibility<F> {
    let mut out = Infeasibility {
        len: 0,
        rows: [0; MAX_CERTIFICATE_ROWS],
        weights: [F::ZERO; MAX_CERTIFICATE_ROWS],
        origins: [RowOrigin::default(); MAX_CERTIFICATE_ROWS],
        // Until recomputed: a certificate that cannot be evaluated proves nothing.
        residual: F::ONE,
        gap: F::ZERO,
        reach: F::ZERO,
        centre: proof.centre_padded(),
        present: Present::Yes,
    };
    for (slot, (j, u)) in cert.terms().enumerate() {
        if let (Some(r), Some(w), Some(o)) = (
            out.rows.get_mut(slot),
            out.weights.get_mut(slot),
            out.origins.get_mut(slot),
        ) {
            *r = j;
            *w = u;
            *o = ws.origins().get(j).copied().unwrap_or_default();
            out.len += 1;
        }
    }
    if let Some((combo, gap)) = cert.combination(ws) {
        out.residual = largest_magnitude(&combo);
        out.gap = gap;
        out.reach = proof.reach(&combo, gap);
    }
    out
}

/// Where the free point is expected: the start for capturability, the
/// midpoint of start and goal for a transition.
fn reference_point<F: Real, V: Variant>(p: &Problem<'_, F, V>) -> [F; 3] {
    if p.variant.info().free_end() {
        p.start.c
    } else {
        combine(p.start.c, p.goal.c, |a, b| (a + b) * F::from_f64(0.5))
    }
}

/// `(G, a, constant)` with cost `x^T G x / 2 + a^T x + constant`: the
/// cost on `y` in the first three unknowns and, with angular momentum,
/// `integral_0^T |dL/dt / m|^2 dt` on `z` in the next three, weighed by
/// [`Cost::Effort`]'s `angular_weight` (1 otherwise): a strictly convex
/// term whatever the cost, the smoothest angular momentum.
fn objective<F: Real, V: Variant, const N: usize>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    points: &ControlPoints<F>,
) -> ([[F; N]; N], [F; N], F) {
    let (g3, a3, c3) = objective_y(p, bc, points);
    let mut g = [[F::ZERO; N]; N];
    let mut a = [F::ZERO; N];
    for ((row, row3), (ai, a3i)) in g.iter_mut().zip(g3).zip(a.iter_mut().zip(a3)) {
        for (v, v3) in row.iter_mut().zip(row3) {
            *v = v3;
        }
        *ai = a3i;
    }
    if N < 6 {
        return (g, a, c3);
    }
    let two = F::from_f64(2.0);
    let angular_weight = match p.cost {
        Cost::Effort { angular_weight } => angular_weight,
        _ => F::ONE,
    };
    let weight = angular_weight / (p.mass * p.mass);
    let q = p.variant.angular_cost(bc);
    for (i, (qrow, qv)) in q.q_matrix.iter().zip(q.q_vector).enumerate() {
        if let Some(row) = g.get_mut(i + 3) {
            for (v, qij) in row.iter_mut().skip(3).zip(qrow) {
                *v = two * weight * *qij;
            }
        }
        if let Some(ai) = a.get_mut(i + 3) {
            *ai = weight * qv;
        }
    }
    (g, a, c3 + weight * q.r)
}

/// The cost on `y`: `(G, a, constant)` with cost `y^T G y / 2 + a^T y + constant`.
fn objective_y<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    points: &ControlPoints<F>,
) -> ([[F; 3]; 3], [F; 3], F) {
    let two = F::from_f64(2.0);
    let identity = |k: F| {
        let mut m = [[F::ZERO; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            if let Some(v) = row.get_mut(i) {
                *v = k;
            }
        }
        m
    };
    let reference = reference_point(p);
    // |y - r|^2 = y.y - 2 r.y + r.r
    let distance = |r: [F; 3], weight: F| {
        let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        (
            identity(two * weight),
            r.map(|v| -two * weight * v),
            weight * rr,
        )
    };
    match p.cost {
        Cost::None | Cost::Distance | Cost::RobustMargin => distance(reference, F::ONE),
        Cost::EndTarget(target) => {
            // c(T) = alpha y + b; |alpha y + b - t|^2 = alpha^2 |y - (t - b)/alpha|^2.
            let end = points.as_slice().last().copied().unwrap_or_default();
            let alpha = end.alpha;
            let shifted = combine(target, end.b, |t, b| (t - b) / alpha);
            distance(shifted, alpha * alpha)
        }
        Cost::EndVelocity(target) => {
            // dc(T) = n / T (P_n - P_{n-1}) = beta y + d, the same square.
            // `beta != 0` without end_vel: P_{n-1} is then fixed and P_n
            // the free point, or the other way round (validated).
            let last = points.as_slice().len().saturating_sub(1);
            let (Some(before), Some(end)) = (points.get(last.wrapping_sub(1)), points.get(last))
            else {
                return distance(reference, F::ONE);
            };
            let factor = F::from_usize(last) / bc.duration;
            let beta = factor * (end.alpha - before.alpha);
            let d = combine(end.b, before.b, |e, b| factor * (e - b));
            let shifted = combine(target, d, |t, d| (t - d) / beta);
            distance(shifted, beta * beta)
        }
        Cost::Acceleration | Cost::Effort { .. } => {
            let q = p.variant.acceleration_cost(bc);
            let g = q.q_matrix.map(|row| row.map(|v| two * v));
            if g.iter().flatten().all(|v| *v == F::ZERO) {
                // Degree < 2: no acceleration at all, the cost is constant.
                // A vanishing pull towards the reference keeps one minimiser.
                let (g, a, c) = distance(reference, F::EPSILON.sqrt());
                return (g, a, c + q.r);
            }
            (g, q.q_vector, q.r)
        }
    }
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

/// Smallest slack over the dynamic rows (the margin already subtracted from
/// their right-hand sides is added back, so this is the distance to the cone).
fn dynamic_margin<F: Real, const ROWS: usize, const N: usize>(
    ws: &RowStore<F, ROWS, N>,
    x: &[F; N],
) -> Option<F> {
    let slack = |e: F, product: F| e + ws.margin - product;
    let dynamic = ws.origins().iter().map(|o| o.kind == RowKind::Dynamic);
    // Three columns: one pass over the contiguous columns (every row is
    // read once per solve); six: row by row.
    if let (Ok([a, b, c]), Ok([x0, x1, x2])) = (
        <[&[F]; 3]>::try_from(&ws.columns()[..]),
        <[F; 3]>::try_from(&x[..]),
    ) {
        return a
            .iter()
            .zip(b)
            .zip(c)
            .zip(ws.rhs())
            .zip(dynamic)
            .filter(|(_, d)| *d)
            .map(|((((a, b), c), e), _)| slack(*e, *a * x0 + *b * x1 + *c * x2))
            .reduce(|p, q| p.min(q));
    }
    ws.rows()
        .zip(ws.rhs())
        .zip(dynamic)
        .filter(|(_, d)| *d)
        .map(|((n, e), _)| slack(*e, dot(&n, x)))
        .reduce(|p, q| p.min(q))
}

/// The assembled rows with a margin column: dynamic rows read
/// `E_j y + t <= e_j`, the others `E_j y <= e_j`.
///
/// Written for three unknowns (validation keeps the margin from a problem
/// with angular momentum); the rows' `y` part is read.
struct MarginRows<'a, F, const ROWS: usize, const N: usize> {
    ws: &'a RowStore<F, ROWS, N>,
}

impl<F: Real, const ROWS: usize, const N: usize> RowSet<F, 4> for MarginRows<'_, F, ROWS, N> {
    fn count(&self) -> usize {
        self.ws.len
    }
    fn row(&self, j: usize) -> Option<([F; 4], F)> {
        let n = first_three(&self.ws.row(j)?);
        let dynamic = self.ws.origin.get(j)?.kind == RowKind::Dynamic;
        let t = if dynamic { F::ONE } else { F::ZERO };
        Some(([n[0], n[1], n[2], t], *self.ws.rhs.get(j)?))
    }
}

/// The rows a direction `d` of unbounded margin satisfies: every dynamic
/// slack grows (`E_j d <= -1`), no other row gets closer (`E_j d <= 0`).
struct RecessionRows<'a, F, const ROWS: usize, const N: usize> {
    ws: &'a RowStore<F, ROWS, N>,
}

impl<F: Real, const ROWS: usize, const N: usize> RowSet<F, 3> for RecessionRows<'_, F, ROWS, N> {
    fn count(&self) -> usize {
        self.ws.len
    }
    fn row(&self, j: usize) -> Option<([F; 3], F)> {
        let n = first_three(&self.ws.row(j)?);
        let dynamic = self.ws.origin.get(j)?.kind == RowKind::Dynamic;
        Some((n, if dynamic { -F::ONE } else { F::ZERO }))
    }
}

/// How the margin maximisation ended.
enum MarginOutcome<F> {
    /// The free point of largest margin.
    Maximum([F; 3]),
    /// No maximum: every dynamic slack grows along this unit direction.
    Unbounded([F; 3]),
    /// No dynamic row: there is no margin to maximise.
    NoDynamicRows,
    /// The solver did not finish.
    Failed(Status),
}

struct MarginAnswer<F> {
    outcome: MarginOutcome<F>,
    iterations: usize,
}

/// Maximises `t` subject to [`MarginRows`] (the rows are known feasible).
///
/// First the recession test: if some direction makes every dynamic slack
/// grow without another row stopping it, the margin has no maximum and
/// that direction is the answer (no artificial box decides where the
/// search stops). Otherwise the LP in `(y, t)` is solved by proximal
/// steps from `y_start` (the feasible answer), each a strictly convex QP
/// for the same active-set method, polished to the exact LP vertex its
/// active set defines when that vertex is feasible and at least as good.
fn max_margin<F: Real, const ROWS: usize, const N: usize>(
    ws: &RowStore<F, ROWS, N>,
    y_start: [F; 3],
    settings: &Settings<F>,
) -> MarginAnswer<F> {
    if !ws.origins().iter().any(|o| o.kind == RowKind::Dynamic) {
        return MarginAnswer {
            outcome: MarginOutcome::NoDynamicRows,
            iterations: 0,
        };
    }
    let identity = [
        [F::ONE, F::ZERO, F::ZERO],
        [F::ZERO, F::ONE, F::ZERO],
        [F::ZERO, F::ZERO, F::ONE],
    ];
    let recession: QpSolution<F, 3, 4> =
        solve_qp(&identity, &[F::ZERO; 3], &RecessionRows { ws }, settings);
    let mut iterations = recession.iterations;
    match recession.status {
        Status::Feasible => {
            let d = recession.x;
            let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            return MarginAnswer {
                outcome: MarginOutcome::Unbounded(d.map(|v| v / norm)),
                iterations,
            };
        }
        Status::Infeasible => {}
        other => {
            return MarginAnswer {
                outcome: MarginOutcome::Failed(other),
                iterations,
            }
        }
    }
    // Proximal steps: each maximises `t - eps/2 |(y, t) - x_k|^2` from the
    // last point, a strictly convex QP the active-set method solves, then
    // snaps to the exact LP vertex its active set defines. Proximal point
    // iterations reach an LP's optimum in finitely many steps; `eps` keeps
    // each step's unconstrained start (`t_k + 1/eps`) within a few
    // hundred metres in f64 and twenty in f32, where the arithmetic still
    // resolves the tolerance (a tiny `eps` puts it at 1/eps: a million,
    // and f32 then misses the rows by centimetres).
    let eps = F::EPSILON.sqrt().sqrt();
    let mut g4 = [[F::ZERO; 4]; 4];
    for (i, row) in g4.iter_mut().enumerate() {
        if let Some(v) = row.get_mut(i) {
            *v = eps;
        }
    }
    let rows = MarginRows { ws };
    let t0 = dynamic_margin(ws, &widen(y_start)).map_or(F::ZERO, |m| m - ws.margin);
    let mut best = [y_start[0], y_start[1], y_start[2], t0];
    for _ in 0..PROXIMAL_STEPS {
        let a4 = [
            -eps * best[0],
            -eps * best[1],
            -eps * best[2],
            -eps * best[3] - F::ONE,
        ];
        let lp: QpSolution<F, 4, 5> = solve_qp(&g4, &a4, &rows, settings);
        iterations += lp.iterations;
        if lp.status != Status::Feasible {
            let status = match lp.status {
                // The rows were feasible: an infeasible (y, t) problem is a breakdown.
                Status::Infeasible => Status::NumericalError,
                other => other,
            };
            return MarginAnswer {
                outcome: MarginOutcome::Failed(status),
                iterations,
            };
        }
        let step = vertex_of(&rows, &lp, settings.tolerance)
            .filter(|v| v[3] >= lp.x[3])
            .unwrap_or(lp.x);
        let improved = step[3] > best[3] + settings.tolerance;
        if step[3] >= best[3] {
            best = step;
        }
        if !improved {
            break;
        }
    }
    MarginAnswer {
        outcome: MarginOutcome::Maximum([best[0], best[1], best[2]]),
        iterations,
    }
}

/// Most proximal steps of the margin LP (each one QP; from the feasible
/// answer, a handful reach the vertex).
const PROXIMAL_STEPS: usize = 8;

/// The point where the LP's four active rows meet, when they define one and
/// it satisfies every row.
fn vertex_of<F: Real, const ROWS: usize, const N: usize>(
    rows: &MarginRows<'_, F, ROWS, N>,
    lp: &QpSolution<F, 4, 5>,
    tolerance: F,
) -> Option<[F; 4]> {
    if lp.active_len != 4 {
        return None;
    }
    let mut a = [[F::ZERO; 4]; 4];
    let mut b = [F::ZERO; 4];
    for (k, j) in lp.active.iter().enumerate() {
        let (n, e) = rows.row(*j)?;
        *a.get_mut(k)? = n;
        *b.get_mut(k)? = e;
    }
    let vertex = solve_square(&a, &b, F::EPSILON)?;
    let violation = (0..rows.count())
        .filter_map(|j| rows.row(j))
        .fold(F::ZERO, |m, (n, e)| {
            m.max(n[0] * vertex[0] + n[1] * vertex[1] + n[2] * vertex[2] + n[3] * vertex[3] - e)
        });
    (violation <= tolerance).then_some(vertex)
}

/// `[f(a0, b0), f(a1, b1), f(a2, b2)]`.
fn combine<F: Copy>(a: [F; 3], b: [F; 3], f: impl Fn(F, F) -> F) -> [F; 3] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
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
