//! Sizing: how many rows a problem assembles at most, from its shape
//! alone (a `const fn`, so that a workspace's capacity can be written at
//! compile time), and what decides that shape.

use super::assembly::samples_in_phase;
use super::{Formulation, Problem, Support, MAX_PHASES};
use crate::real::Real;
use crate::variant::{Variant, VariantInfo};

/// How one phase is sampled, for [`rows_for`](super::rows_for).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// The continuous formulation: every control point of the phase's pieces.
    Continuous,
    /// The continuous formulation on this many sub-pieces per phase.
    Subdivided(usize),
    /// The continuous formulation, its wrench piece elevated by this many
    /// degrees.
    Elevated(usize),
    /// This many samples in the phase (`PointsPerPhase(k)`: `k`;
    /// `TimeStep(dt)` over a duration `d`: `ceil(d / dt) + 1`).
    Samples(usize),
}

/// What decides the rows of one phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PhaseShape {
    /// Rows of its wrench cone, or `None` for flight.
    pub cone_rows: Option<usize>,
    /// Rows of its kinematic constraints (0 without).
    pub kinematic_rows: usize,
    /// How it is sampled.
    pub sampling: Sampling,
}

/// What decides the rows a problem assembles, without its numbers: enough
/// to size a [`Workspace`](super::Workspace) at compile time with [`rows_for`](super::rows_for).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape<'a> {
    /// The curve variant (`V::INFO` for a generated type).
    pub variant: VariantInfo,
    /// The phases.
    pub phases: &'a [PhaseShape],
    /// Whether the problem has a [`Region`](super::Region).
    pub region: bool,
    /// Whether it bounds the velocity.
    pub max_velocity: bool,
    /// Whether it bounds the acceleration.
    pub max_acceleration: bool,
    /// Whether it bounds the angular momentum.
    pub max_angular_momentum: bool,
    /// Whether it bounds the rate of the angular momentum.
    pub max_angular_rate: bool,
}

/// An upper bound on the rows a problem of this shape assembles, as a
/// `const fn`: `Workspace<F, { rows_for(&SHAPE) }>` fits the problem by
/// construction. [`rows_needed`] is this function on a problem's shape.
pub const fn rows_for(shape: &Shape<'_>) -> usize {
    let n = shape.variant.degree;
    let mut total: usize = 0;
    let mut rest = shape.phases;
    while let [phase, tail @ ..] = rest {
        rest = tail;
        // Continuous: w has wrench_degree + 1 points, c degree + 1, dc
        // degree, ddc degree - 1 (one point, zero, for a line).
        let (w_points, c_points, dc_points, ddc_points) = match phase.sampling {
            Sampling::Continuous | Sampling::Subdivided(_) | Sampling::Elevated(_) => {
                // Per sub-piece, times the sub-pieces.
                let (k, r) = match phase.sampling {
                    Sampling::Subdivided(k) => (k, 0),
                    Sampling::Elevated(r) => (1, r),
                    _ => (1, 0),
                };
                let ddc = if n > 1 { n - 1 } else { 1 };
                (
                    (shape.variant.wrench_degree + 1)
                        .saturating_add(r)
                        .saturating_mul(k),
                    (n + 1).saturating_mul(k),
                    n.saturating_mul(k),
                    ddc.saturating_mul(k),
                )
            }
            Sampling::Samples(k) => (k, k, k, k),
        };
        let support = match phase.cone_rows {
            Some(rows) => w_points.saturating_mul(rows),
            None => ddc_points.saturating_mul(6),
        };
        let region = if shape.region { 6 } else { 0 };
        let per_position = phase.kinematic_rows.saturating_add(region);
        let velocity = if shape.max_velocity {
            dc_points.saturating_mul(6)
        } else {
            0
        };
        let acceleration = if shape.max_acceleration {
            ddc_points.saturating_mul(6)
        } else {
            0
        };
        total = total
            .saturating_add(support)
            .saturating_add(c_points.saturating_mul(per_position))
            .saturating_add(velocity)
            .saturating_add(acceleration);
    }
    // Once for the whole motion: six rows on `z`, and six at each end
    // stored only when violated; six at each end of the rate.
    if shape.max_angular_momentum {
        total = total.saturating_add(18);
    }
    if shape.max_angular_rate {
        total = total.saturating_add(12);
    }
    total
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
