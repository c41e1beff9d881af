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
    // Three columns: four lanes over the contiguous columns (every row is
    // read once per solve); six, and what the lanes leave, row by row.
    if let (Ok(columns), Ok(x)) = (
        <[&[F]; 3]>::try_from(&ws.columns()[..]),
        <[F; 3]>::try_from(&x[..]),
    ) {
        if let Some(answer) = smallest_dynamic_slack(columns, ws.rhs(), ws.origins(), x, ws.margin)
        {
            return answer;
        }
    }
    ws.rows()
        .zip(ws.rhs())
        .zip(dynamic)
        .filter(|(_, d)| *d)
        .map(|((n, e), _)| slack(*e, dot(&n, x)))
        .reduce(|p, q| p.min(q))
}

/// [`dynamic_margin`]'s value over three columns by four running minima,
/// without a branch per row (a row of another kind counts as an infinite
/// slack), so that no comparison waits for the previous row's: half the
/// in-order pass's instructions. `Some(None)` without dynamic rows; `None`
/// where the in-order pass could answer otherwise: dynamic rows but no
/// finite slack, or a smallest slack of zero with a margin of `-0.0`. (A
/// slack `(e + margin) - product` is `-0.0` only when `e + margin` is,
/// which needs both `-0.0`: otherwise every zero slack is `+0.0`, and the
/// smallest value is the same number whatever the order of comparisons.
/// NaN slacks are passed over by both.)
fn smallest_dynamic_slack<F: Real>(
    [a, b, c]: [&[F]; 3],
    rhs: &[F],
    origins: &[super::RowOrigin],
    [x0, x1, x2]: [F; 3],
    margin: F,
) -> Option<Option<F>> {
    let infinity = F::from_f64(f64::INFINITY);
    let slack = |a: F, b: F, c: F, e: F, o: &super::RowOrigin| {
        let s = e + margin - (a * x0 + b * x1 + c * x2);
        if o.kind == RowKind::Dynamic {
            s
        } else {
            infinity
        }
    };
    let smaller = |m: F, s: F| if s < m { s } else { m };
    let n = a
        .len()
        .min(b.len())
        .min(c.len())
        .min(rhs.len())
        .min(origins.len());
    let (a, b, c, e, o) = (
        a.get(..n)?,
        b.get(..n)?,
        c.get(..n)?,
        rhs.get(..n)?,
        origins.get(..n)?,
    );
    let mut lanes = [infinity; 4];
    let quads = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .zip(c.chunks_exact(4))
        .zip(e.chunks_exact(4))
        .zip(o.chunks_exact(4));
    for ((((a, b), c), e), o) in quads {
        for (k, best) in lanes.iter_mut().enumerate() {
            if let (Some(a), Some(b), Some(c), Some(e), Some(o)) =
                (a.get(k), b.get(k), c.get(k), e.get(k), o.get(k))
            {
                *best = smaller(*best, slack(*a, *b, *c, *e, o));
            }
        }
    }
    let whole = n / 4 * 4;
    let tail = (whole..n).filter_map(|j| {
        Some(slack(
            *a.get(j)?,
            *b.get(j)?,
            *c.get(j)?,
            *e.get(j)?,
            o.get(j)?,
        ))
    });
    let smallest = tail.chain(lanes).fold(infinity, smaller);
    if smallest == infinity && !origins.iter().any(|o| o.kind == RowKind::Dynamic) {
        // No contact rows (a flight phase alone): no margin.
        return Some(None);
    }
    let signed_zero = smallest == F::ZERO && margin.to_f64().is_sign_negative();
    (smallest.is_finite() && !signed_zero).then_some(Some(smallest))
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

#[cfg(test)]
mod tests {
    extern crate std;
    use super::super::RowOrigin;
    use super::*;
    use std::vec::Vec;

    /// The in-order pass [`smallest_dynamic_slack`] stands in for.
    fn in_order(
        columns: [&[f64]; 3],
        rhs: &[f64],
        kinds: &[RowKind],
        x: [f64; 3],
        m: f64,
    ) -> Option<f64> {
        (0..rhs.len())
            .filter(|&j| kinds[j] == RowKind::Dynamic)
            .map(|j| {
                rhs[j] + m - (columns[0][j] * x[0] + columns[1][j] * x[1] + columns[2][j] * x[2])
            })
            .reduce(f64::min)
    }

    #[test]
    fn the_four_lane_smallest_slack_is_the_in_order_one_whenever_it_answers() {
        // A fixed pseudo-random sequence (no dependency in the kernel).
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let (mut answered, mut zeros, cases) = (0, 0, 4000);
        for case in 0..cases {
            let n = case % 14;
            let mut value = |special: bool| match (special, (unit() * 8.0) as u32) {
                (true, 0) => f64::NAN,
                (true, 1) => 0.0,
                (true, 2) => f64::INFINITY,
                (true, 3) => -0.0,
                _ => unit() * 2.0 - 1.0,
            };
            let special = case % 5 == 0;
            let col =
                |v: &mut dyn FnMut(bool) -> f64| (0..n).map(|_| v(special)).collect::<Vec<_>>();
            let (mut a, mut b, mut c, mut e) = (
                col(&mut value),
                col(&mut value),
                col(&mut value),
                col(&mut value),
            );
            // Now and then a row of zeros (its slack is the margin; zero,
            // of either sign, with a zero margin).
            if case % 4 == 1 && n > 0 {
                let j = (unit() * n as f64) as usize % n;
                let e_j = if case % 8 == 1 { -0.0 } else { 0.0 };
                (a[j], b[j], c[j], e[j]) = (0.0, 0.0, 0.0, e_j);
            }
            let kinds: Vec<RowKind> = (0..n)
                .map(|_| {
                    if unit() < 0.7 {
                        RowKind::Dynamic
                    } else {
                        RowKind::Kinematic
                    }
                })
                .collect();
            let origins: Vec<RowOrigin> = kinds
                .iter()
                .map(|&kind| RowOrigin {
                    kind,
                    ..RowOrigin::default()
                })
                .collect();
            let x = [unit(), unit(), unit()];
            let margin = match case % 7 {
                0 => -0.0,
                1..=3 => 0.0,
                _ => unit() * 0.01,
            };
            let fast = smallest_dynamic_slack([&a, &b, &c], &e, &origins, x, margin);
            let slow = in_order([&a, &b, &c], &e, &kinds, x, margin);
            if let Some(v) = fast {
                answered += 1;
                zeros += usize::from(v == Some(0.0));
                assert_eq!(slow.map(f64::to_bits), v.map(f64::to_bits), "case {case}");
            }
        }
        // It answers every case with a finite slack and a margin other than -0.0.
        assert!(answered > cases / 2, "answered {answered} of {cases}");
        assert!(zeros > 0, "no case had a smallest slack of zero");
    }
}
