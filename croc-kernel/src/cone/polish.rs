//! A ray of the double description to working precision: how far it is
//! from orthogonal to the generators it is tight on, measured, and the
//! polish that makes it so (inverse iteration on their Gram matrix).

use super::halfspaces::unit;
use super::incidence::members;
use crate::real::{largest_abs, Real};
use crate::solver::dense::{dot, greater, Lu};

/// How far `ray` is from orthogonal to the generators in `tight`, measured:
/// the largest product with one of them, plus `rounding` for the rounding
/// of the products themselves. What an error bound of a ray bounds, where
/// the bound has grown past a threshold, is often still far below it.
pub(super) fn measured_error<F: Real>(
    ray: &[F; 6],
    tight: u128,
    coords: &[[F; 6]],
    rounding: F,
) -> F {
    let products = members(tight)
        .map_while(|j| coords.get(j))
        .map(|c| dot(c, ray));
    largest_abs(products) + rounding
}

/// The direction orthogonal to the generators in `tight` (rank `r - 1`),
/// near `ray`, to working precision: two steps of inverse iteration on
/// their Gram matrix from the ray itself (its smallest eigenvalue is ~0,
/// the next ones of order 1); a singular system means the ray is already
/// exact. `None` where the ray stays as it is. Not inlined: its Gram
/// matrix and factors in the frame of `facets` (the final rows' polish)
/// cost every double description 180 bytes of stack and, measured on a
/// Cortex-M4F, 2,300 instructions.
#[inline(never)]
pub(super) fn polish<F: Real>(
    ray: &[F; 6],
    tight: u128,
    coords: &[[F; 6]],
    r: usize,
    inserted: u128,
) -> Option<[F; 6]> {
    // The whole matrix, in fixed loops the compiler unrolls (the
    // coordinates beyond the span are zero, and so are their entries).
    let mut gram = [[F::ZERO; 6]; 6];
    for i in members(tight) {
        let Some(c) = coords.get(i) else { break };
        for (row, ci) in gram.iter_mut().zip(c) {
            for (g, cj) in row.iter_mut().zip(c) {
                *g += *ci * *cj;
            }
        }
    }
    // Unused coordinates (beyond the span) stay exactly zero.
    for (k, row) in gram.iter_mut().enumerate().skip(r) {
        if let Some(d) = row.get_mut(k) {
            *d = F::ONE;
        }
    }
    let lu = Lu::new(&gram, F::EPSILON * F::EPSILON)?;
    let mut x = *ray;
    for _ in 0..2 {
        x = lu.solve(&x).and_then(unit)?;
    }
    // Same orientation as the ray, and no inserted generator further
    // outside: where the set does not pin the direction down (nearly
    // dependent in f32), the step may wander, and the ray stays as it was.
    // Only the inserted generators count: the others are outside many rays
    // by far more, and a maximum over them all once hid a polished ray
    // cutting an inserted generator by 1.3% (two tilted feet, 32
    // generators; the cone then failed its final check).
    let sign = if greater(F::ZERO, dot(&x, ray)) {
        -F::ONE
    } else {
        F::ONE
    };
    let x = x.map(|v| v * sign);
    let (mut worst_x, mut worst_ray) = (F::ZERO, F::ZERO);
    for c in members(inserted).map_while(|j| coords.get(j)) {
        worst_x = worst_x.max(dot(c, &x));
        worst_ray = worst_ray.max(dot(c, ray));
    }
    (worst_x <= worst_ray).then_some(x)
}
