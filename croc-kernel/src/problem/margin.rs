//! The robust margin: the smallest slack over the dynamic rows at an
//! answer, and its maximisation ([`super::Cost::RobustMargin`]), first the
//! recession test (is the margin unbounded?), then proximal steps of the
//! LP in `(y, t)` polished to its vertex.

use super::rows::{first_three, widen};
use super::workspace::RowStore;
use super::{RowKind, Status};
use crate::real::Real;
use crate::solver::dense::{dot, solve_square};
use crate::solver::{solve_qp, QpSolution, RowSet, Settings};

/// Smallest slack over the dynamic rows (the margin already subtracted from
/// their right-hand sides is added back, so this is the distance to the cone).
pub(super) fn dynamic_margin<F: Real, const ROWS: usize, const N: usize>(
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

/// Row `j`'s `y` part, right-hand side, and whether it is dynamic (a
/// contact wrench row, the rows the margin widens): what both row sets
/// below read.
fn y_row<F: Real, const ROWS: usize, const N: usize>(
    ws: &RowStore<F, ROWS, N>,
    j: usize,
) -> Option<([F; 3], F, bool)> {
    let n = first_three(&ws.row(j)?);
    let dynamic = ws.origin.get(j)?.kind == RowKind::Dynamic;
    Some((n, *ws.rhs.get(j)?, dynamic))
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
        let (n, e, dynamic) = y_row(self.ws, j)?;
        let t = if dynamic { F::ONE } else { F::ZERO };
        Some(([n[0], n[1], n[2], t], e))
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
        let (n, _, dynamic) = y_row(self.ws, j)?;
        Some((n, if dynamic { -F::ONE } else { F::ZERO }))
    }
}

/// How the margin maximisation ended.
pub(super) enum MarginOutcome<F> {
    /// The free point of largest margin.
    Maximum([F; 3]),
    /// No maximum: every dynamic slack grows along this unit direction.
    Unbounded([F; 3]),
    /// No dynamic row: there is no margin to maximise.
    NoDynamicRows,
    /// The solver did not finish.
    Failed(Status),
}

pub(super) struct MarginAnswer<F> {
    pub(super) outcome: MarginOutcome<F>,
    pub(super) iterations: usize,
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
pub(super) fn max_margin<F: Real, const ROWS: usize, const N: usize>(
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
