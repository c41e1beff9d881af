//! The angular-momentum family: the bounds on the angular momentum
//! `|L_k(t)| <= max_angular_momentum` and on its rate
//! `|dL_k/dt| <= max_angular_rate`, rows on the middle point `z` of `L`
//! once for the whole motion; their validation, row count and rows.

use crate::curve::BoundaryConditions;
use crate::problem::check::check_bound;
use crate::problem::rows::{Assembler, Scale};
use crate::problem::shape::Shape;
use crate::problem::{Field, Problem, ProblemError, RowKind, RowOrigin};
use crate::real::Real;
use crate::variant::Variant;

/// Each bound, if given, positive and within its range, and only on a
/// variant with angular momentum (the unknowns `z`).
#[inline(always)]
pub(crate) fn validate<F: Real, V: Variant>(p: &Problem<'_, F, V>) -> Result<(), ProblemError> {
    check_bound(p.max_angular_momentum, Field::MaxAngularMomentum)?;
    check_bound(p.max_angular_rate, Field::MaxAngularRate)?;
    if !p.variant.info().angular_momentum() {
        if p.max_angular_momentum.is_some() {
            return Err(ProblemError::BoundNeedsAngularMomentum(
                Field::MaxAngularMomentum,
            ));
        }
        if p.max_angular_rate.is_some() {
            return Err(ProblemError::BoundNeedsAngularMomentum(
                Field::MaxAngularRate,
            ));
        }
    }
    Ok(())
}

/// The rows for the whole motion: six on `z` and six at each end of the
/// curve, stored only when violated; six at each end of the rate.
pub(crate) const fn rows(shape: &Shape<'_>) -> usize {
    let momentum = if shape.max_angular_momentum { 18 } else { 0 };
    let rate = if shape.max_angular_rate { 12 } else { 0 };
    momentum + rate
}

/// The bounds on the angular momentum `L(t)`, the quadratic Bezier curve
/// `l0, z, l1` over the whole motion, and on its rate, the segment from
/// `2 (z - l0) / T` to `2 (l1 - z) / T` (docs/MATH.md section 9). Both are
/// exact at every `t`, so they are the same rows in every formulation.
///
/// On one axis, with `|l0|, |l1| <= M`: the curve's largest value exceeds
/// its ends only when `z > max(l0, l1)`, and is then
/// `(z^2 - l0 l1) / (2 z - l0 - l1)`; that is at most `M` exactly when
/// `z <= M + sqrt((M - l0) (M - l1))`. The lower bound is the same for `-L`.
pub(crate) fn whole_motion_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let (l0, l1) = (bc.l0, bc.l1);
    if let Some(m) = p.max_angular_momentum {
        let at = |point| RowOrigin::at(0, RowKind::AngularMomentum, point);
        asm.fixed_bound(m, l0, at(1));
        asm.fixed_bound(m, l1, at(2));
        // With an end out of the bound (stored above as a contradiction),
        // the product may be negative: clamped, the rows stay finite.
        let reach = |a: F, b: F| ((m - a) * (m - b)).max(F::ZERO).sqrt();
        let (mut lower, mut upper) = ([F::ZERO; 3], [F::ZERO; 3]);
        for (((lo, hi), a), b) in lower.iter_mut().zip(upper.iter_mut()).zip(l0).zip(l1) {
            *hi = m + reach(a, b);
            *lo = -(m + reach(-a, -b));
        }
        asm.z_interval(lower, upper, at(0));
    }
    if let Some(rate) = p.max_angular_rate {
        let half = rate * bc.duration * F::from_f64(0.5);
        let at = |point| RowOrigin::at(0, RowKind::AngularRate, point);
        // |2 (z - l0) / T| <= rate, then |2 (l1 - z) / T| <= rate.
        asm.z_interval(l0.map(|v| v - half), l0.map(|v| v + half), at(0));
        asm.z_interval(l1.map(|v| v - half), l1.map(|v| v + half), at(1));
    }
}

impl<F: Real, const ROWS: usize, const N: usize> Assembler<'_, F, ROWS, N> {
    /// `lower_k <= z_k <= upper_k` on each axis of the angular momentum's
    /// free point `z` (columns 3 to 5): rows `2 k` (upper) and `2 k + 1`.
    /// Nothing without those columns (validation refuses the bounds).
    pub(crate) fn z_interval(&mut self, lower: [F; 3], upper: [F; 3], at: RowOrigin) {
        if N < 6 {
            return;
        }
        let start = self.rows.len;
        for (k, (lo, hi)) in lower.into_iter().zip(upper).enumerate() {
            for (row, sign, bound) in [(2 * k, F::ONE, hi), (2 * k + 1, -F::ONE, -lo)] {
                let mut e = [F::ZERO; N];
                if let Some(v) = e.get_mut(3 + k) {
                    *v = sign;
                }
                let scale = Scale {
                    coef: F::ONE,
                    rhs: bound.abs(),
                };
                self.push(e, bound, at.numbered(row), scale);
            }
        }
        self.normalise(start, false);
    }

    /// `|v_k| <= bound` for a given value `v` (no unknown): stored only when
    /// violated, as a row independent of the unknowns.
    pub(crate) fn fixed_bound(&mut self, bound: F, v: [F; 3], at: RowOrigin) {
        for (k, v) in v.into_iter().enumerate() {
            for (row, slack) in [(2 * k, bound - v), (2 * k + 1, bound + v)] {
                let scale = Scale {
                    coef: F::ZERO,
                    rhs: bound + v.abs(),
                };
                self.push([F::ZERO; N], slack, at.numbered(row), scale);
            }
        }
    }
}
