//! Sizing: how many rows a problem assembles at most, from its shape
//! alone (a `const fn`, so that a workspace's capacity can be written at
//! compile time): the sum of each row family's count (`super::family`).

use super::family::{angular, kinematics, motion, region, wrench};
use super::layout::samples_in_phase;
use super::shape::{PhasePoints, PhaseShape, Sampling, Shape};
use super::{Formulation, Problem, Support, MAX_PHASES};
use crate::real::Real;
use crate::variant::Variant;

/// An upper bound on the rows a problem of this shape assembles, as a
/// `const fn`: `Workspace<F, { rows_for(&SHAPE) }>` fits the problem by
/// construction. [`rows_needed`] is this function on a problem's shape.
pub const fn rows_for(shape: &Shape<'_>) -> usize {
    let mut total: usize = 0;
    let mut rest = shape.phases;
    while let [phase, tail @ ..] = rest {
        rest = tail;
        let points = PhasePoints::of(&shape.variant, phase);
        // Each family's rows of the phase; the sum saturates, in any order.
        total = total
            .saturating_add(wrench::rows(phase, &points))
            .saturating_add(kinematics::rows(phase, &points))
            .saturating_add(region::rows(shape, &points))
            .saturating_add(motion::rows(shape, &points));
    }
    // Once for the whole motion.
    total.saturating_add(angular::rows(shape))
}

/// An upper bound on the rows `problem` assembles, known before assembling
/// (for [`Formulation::Adaptive`](super::Formulation::Adaptive): its first round).
pub fn rows_needed<F: Real, V: Variant>(problem: &Problem<'_, F, V>, durations: &[F]) -> usize {
    rows_with(problem, |i| match problem.formulation {
        Formulation::Continuous => Sampling::Continuous,
        Formulation::Subdivided(k) => Sampling::Subdivided(k),
        Formulation::Elevated(r) => Sampling::Elevated(r),
        _ => Sampling::Samples(samples_in_phase(problem, durations, i)),
    })
}

/// [`rows_for`](super::rows_for) on the problem's shape, phase `i` sampled as `sampling(i)`.
pub(super) fn rows_with<F: Real, V: Variant>(
    problem: &Problem<'_, F, V>,
    sampling: impl Fn(usize) -> Sampling,
) -> usize {
    let mut phases = [PhaseShape {
        cone_rows: None,
        kinematic_rows: 0,
        sampling: Sampling::Continuous,
    }; MAX_PHASES];
    let count = problem.phases.len().min(MAX_PHASES);
    for (i, (slot, ph)) in phases.iter_mut().zip(problem.phases).enumerate() {
        *slot = PhaseShape {
            cone_rows: match ph.support {
                Support::Contact(cone) => Some(cone.h_rows.len()),
                Support::Flight => None,
            },
            kinematic_rows: ph.kinematics.map_or(0, |k| k.rows.len()),
            sampling: sampling(i),
        };
    }
    rows_for(&Shape {
        variant: problem.variant.info(),
        phases: phases.get(..count).unwrap_or(&[]),
        region: problem.region.is_some(),
        max_velocity: problem.max_velocity.is_some(),
        max_acceleration: problem.max_acceleration.is_some(),
        max_angular_momentum: problem.max_angular_momentum.is_some(),
        max_angular_rate: problem.max_angular_rate.is_some(),
    })
}
