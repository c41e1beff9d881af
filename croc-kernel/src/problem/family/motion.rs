//! The motion family: the bounds on speed and acceleration,
//! `|dc_k| <= max_velocity` and `|ddc_k| <= max_acceleration` on each axis
//! at the velocity's and the acceleration's points; their validation, row
//! count and rows.

use crate::curve::AffinePoint;
use crate::problem::check::check_bound;
use crate::problem::rows::{Assembler, PointScale};
use crate::problem::shape::{PhasePoints, Shape};
use crate::problem::{Field, Problem, ProblemError, RowKind, RowOrigin};
use crate::real::Real;
use crate::variant::Variant;

/// Each bound, if given, positive and within its range. (One call per
/// bound, each with its constant range: in a loop over them the f64 limit
/// would be converted at run time, a soft-float call on an f32-only FPU.)
#[inline(always)]
pub(crate) fn validate<F: Real, V: Variant>(p: &Problem<'_, F, V>) -> Result<(), ProblemError> {
    check_bound(p.max_velocity, Field::MaxVelocity)?;
    check_bound(p.max_acceleration, Field::MaxAcceleration)
}

/// The rows of one phase: six (an interval on each axis) at each point of
/// the velocity, six at each point of the acceleration.
pub(crate) const fn rows(shape: &Shape<'_>, points: &PhasePoints) -> usize {
    let velocity = if shape.max_velocity {
        points.dc.saturating_mul(6)
    } else {
        0
    };
    let acceleration = if shape.max_acceleration {
        points.ddc.saturating_mul(6)
    } else {
        0
    };
    velocity.saturating_add(acceleration)
}

/// The bounds' rows of phase `i` at the velocity's points `dc` and the
/// acceleration's points `ddc`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn phase_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    dc: &[AffinePoint<F>],
    ddc: &[AffinePoint<F>],
    dc_scale: &PointScale<F>,
    ddc_scale: &PointScale<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    if let Some(bound) = p.max_velocity {
        for (j, vi) in dc.iter().enumerate() {
            let origin = RowOrigin::at(i, RowKind::Velocity, j);
            asm.bound(bound, vi, dc_scale, origin);
        }
    }
    if let Some(bound) = p.max_acceleration {
        for (j, ai) in ddc.iter().enumerate() {
            let origin = RowOrigin::at(i, RowKind::Acceleration, j);
            asm.bound(bound, ai, ddc_scale, origin);
        }
    }
}

impl<F: Real, const ROWS: usize, const N: usize> Assembler<'_, F, ROWS, N> {
    /// `|v_k| <= bound` on each axis.
    pub(crate) fn bound(
        &mut self,
        bound: F,
        a: &AffinePoint<F>,
        scale: &PointScale<F>,
        at: RowOrigin,
    ) {
        self.interval([-bound; 3], [bound; 3], a, scale, at);
    }
}
