//! A problem's cost as the QP's objective `x^T G x / 2 + a^T x + c`, on
//! the free point `y` and, with angular momentum, on `z`.

use super::{Cost, Problem};
use crate::curve::{BoundaryConditions, ControlPoints};
use crate::real::Real;
use crate::variant::Variant;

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
pub(super) fn objective<F: Real, V: Variant, const N: usize>(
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
        Cost::FreePoint(point) => distance(point, F::ONE),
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

/// `[f(a0, b0), f(a1, b1), f(a2, b2)]`.
fn combine<F: Copy>(a: [F; 3], b: [F; 3], f: impl Fn(F, F) -> F) -> [F; 3] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
}
