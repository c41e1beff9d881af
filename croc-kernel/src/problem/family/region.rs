//! The region family: the centre of mass inside an axis-aligned box
//! `min <= c <= max` at the position's points; its validation, row count
//! and rows.

use crate::curve::AffinePoint;
use crate::problem::check::check_range;
use crate::problem::rows::{Assembler, PointScale};
use crate::problem::shape::{PhasePoints, Shape};
use crate::problem::{Field, Problem, ProblemError, Region, RowKind, RowOrigin};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Variant;

/// The region's corners in range, and not empty on any axis.
#[inline(always)]
pub(crate) fn validate<F: Real, V: Variant>(p: &Problem<'_, F, V>) -> Result<(), ProblemError> {
    if let Some(region) = p.region {
        check_range(&region.min, Field::RegionMin)?;
        check_range(&region.max, Field::RegionMax)?;
        let empty = region
            .min
            .iter()
            .zip(&region.max)
            .position(|(lo, hi)| greater(*lo, *hi));
        if let Some(axis) = empty {
            return Err(ProblemError::EmptyRegion(axis));
        }
    }
    Ok(())
}

/// The rows of one phase: six (an interval on each axis) at each point of
/// the position.
pub(crate) const fn rows(shape: &Shape<'_>, points: &PhasePoints) -> usize {
    if shape.region {
        points.c.saturating_mul(6)
    } else {
        0
    }
}

/// The region's rows at the position's point `c`, point `j` of phase `i`.
#[inline(always)]
pub(crate) fn point_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    j: usize,
    c: &AffinePoint<F>,
    scale: &PointScale<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    if let Some(Region { min, max }) = p.region {
        let origin = RowOrigin::at(i, RowKind::Region, j);
        asm.interval(min, max, c, scale, origin);
    }
}
