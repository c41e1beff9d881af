//! The kinematics family: each phase's reachable set `K c <= k` of the
//! centre of mass at the position's points; its validation, row count and
//! rows.

use crate::curve::AffinePoint;
use crate::problem::check::check_rows;
use crate::problem::rows::{widen, Assembler, PointScale, Scale};
use crate::problem::shape::{PhasePoints, PhaseShape};
use crate::problem::{Field, Kinematics, Phase, ProblemError, RowOrigin};
use crate::real::{largest_abs, Real};

/// Phase `i`'s kinematic rows: one right-hand side a row, every number in
/// range.
#[inline(always)]
pub(crate) fn validate_phase<F: Real>(i: usize, phase: &Phase<'_, F>) -> Result<(), ProblemError> {
    if let Some(k) = phase.kinematics {
        let row = |row| Field::KinematicRows { phase: i, row };
        check_rows(k.rows, k.rhs, row, Field::KinematicRhs(i))?;
    }
    Ok(())
}

/// The rows of one phase: its kinematic rows at each point of the position.
pub(crate) const fn rows(phase: &PhaseShape, points: &PhasePoints) -> usize {
    points.c.saturating_mul(phase.kinematic_rows)
}

impl<F: Real, const ROWS: usize, const N: usize> Assembler<'_, F, ROWS, N> {
    /// `K c <= k` at one affine point `c = alpha y + b`.
    pub(crate) fn position(
        &mut self,
        k: &Kinematics<'_, F>,
        c: &AffinePoint<F>,
        scale: &PointScale<F>,
        at: RowOrigin,
    ) {
        let start = self.rows.len;
        for (j, (row, rhs)) in k.rows.iter().zip(k.rhs).enumerate() {
            let kb = row[0] * c.b[0] + row[1] * c.b[1] + row[2] * c.b[2];
            // As for cone rows: every entry known to within its largest.
            let weight = F::from_f64(3.0) * largest_abs(*row);
            self.push(
                widen(row.map(|v| v * c.alpha)),
                *rhs - kb,
                at.numbered(j),
                Scale {
                    coef: weight * scale.alpha,
                    rhs: rhs.abs() + weight * scale.b,
                },
            );
        }
        self.normalise(start, false);
    }
}
