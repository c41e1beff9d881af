//! [`ProblemError`](super::ProblemError): what was wrong with the input, each a typed value
//! naming it. Infeasibility is a status, not an error.

use super::{ProblemKind, MAX_PHASES};
use crate::variant::Constraint;

/// What went wrong with the input. Infeasibility is not an error: see
/// [`Status`](super::Status).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProblemError {
    /// A NaN or infinite number in the named input.
    NonFinite(&'static str),
    /// A finite number outside the range the kernel accepts
    /// ([`crate::limits`]): the input named, and the range.
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// Smallest accepted magnitude.
        min: f64,
        /// Largest accepted magnitude.
        max: f64,
    },
    /// `mass <= 0`.
    NonPositiveMass,
    /// A phase duration `<= 0` (index given).
    NonPositiveDuration(usize),
    /// No phase.
    NoPhase,
    /// More than [`MAX_PHASES`].
    TooManyPhases(usize),
    /// The durations list does not have one entry per phase.
    DurationCount {
        /// Phases in the problem.
        phases: usize,
        /// Durations given.
        durations: usize,
    },
    /// The problem kind needs another number of phases.
    PhaseCount {
        /// What the kind needs.
        expected: usize,
        /// What was given.
        found: usize,
    },
    /// The variant does not fit the problem kind: capturability ends at
    /// rest at a free point, so its variant needs `end_vel` and must not
    /// have `end_pos`.
    VariantMismatch {
        /// The problem kind.
        kind: ProblemKind,
        /// The constraint at fault.
        constraint: Constraint,
        /// Whether it is missing (`true`) or must go (`false`).
        missing: bool,
    },
    /// A row list and its right-hand side differ in length (phase index).
    RowLengthMismatch(usize),
    /// `points_per_phase < 2`, `time_step <= 0`, or subdivisions outside
    /// `1..=MAX_SUBDIVISIONS`.
    BadSampling,
    /// A velocity or acceleration bound `<= 0` (which one).
    NonPositiveBound(&'static str),
    /// An empty list of duration combinations.
    NoDurations,
    /// `EndTarget` on a problem whose end point is fixed.
    CostNeedsFreeEnd,
    /// `EndVelocity` on a problem whose end velocity is fixed (`end_vel`).
    CostNeedsFreeEndVelocity,
    /// A bound on the angular momentum or its rate (which one) with a
    /// variant that has no angular momentum.
    BoundNeedsAngularMomentum(&'static str),
    /// A region whose lower corner exceeds its upper corner (axis index).
    EmptyRegion(usize),
    /// The rows do not fit the workspace.
    Capacity {
        /// Rows the problem needs (at least).
        needed: usize,
        /// Rows the workspace holds.
        capacity: usize,
    },
    /// The variant's unknowns and the workspace's columns differ: a
    /// variant with angular momentum has six (`y` and `z`) and needs an
    /// [`AngularWorkspace`](super::AngularWorkspace); the others have three and need a [`Workspace`](super::Workspace).
    Unknowns {
        /// The variant's unknowns.
        variant: usize,
        /// The workspace's columns.
        workspace: usize,
    },
    /// [`super::Cost::RobustMargin`] with angular momentum: its margin LP is
    /// written for the three unknowns of `y`.
    MarginNeedsThreeUnknowns,
    /// [`super::Cost::RobustMargin`] where no phase has contact rows (every one
    /// is in flight or has a cone without rows): there is no contact
    /// constraint to keep a margin from.
    MarginWithoutContactRows,
    /// [`super::Formulation::Adaptive`] with a `max_rows` below the rows its
    /// first round assembled (every phase one piece: its control points,
    /// then its samples): the budget could bound nothing.
    AdaptiveBudget {
        /// Rows the first round assembled (its control points', or its
        /// samples').
        needed: usize,
        /// The budget given.
        max_rows: usize,
    },
}

impl core::fmt::Display for ProblemError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ProblemError::NonFinite(what) => write!(f, "{what}: not a finite number"),
            ProblemError::OutOfRange { what, min, max } if *min > 0.0 => {
                write!(f, "{what}: out of range (accepted: {min:e} to {max:e})")
            }
            ProblemError::OutOfRange { what, max, .. } => {
                write!(
                    f,
                    "{what}: out of range (accepted: magnitude at most {max:e})"
                )
            }
            ProblemError::NonPositiveMass => f.write_str("mass must be positive"),
            ProblemError::NonPositiveDuration(i) => {
                write!(f, "phase {i}: duration must be positive")
            }
            ProblemError::NoPhase => f.write_str("no contact phase"),
            ProblemError::TooManyPhases(n) => write!(f, "{n} phases, at most {MAX_PHASES}"),
            ProblemError::DurationCount { phases, durations } => {
                write!(f, "{durations} durations for {phases} phases")
            }
            ProblemError::PhaseCount { expected, found } => {
                write!(f, "this problem needs {expected} phase(s), found {found}")
            }
            ProblemError::VariantMismatch {
                kind,
                constraint,
                missing: true,
            } => write!(
                f,
                "{} ends at rest: its constraints need {}",
                kind.name(),
                constraint.name()
            ),
            ProblemError::VariantMismatch {
                kind,
                constraint,
                missing: false,
            } => write!(
                f,
                "{} ends anywhere (the end point is the free point): remove {}",
                kind.name(),
                constraint.name()
            ),
            ProblemError::RowLengthMismatch(i) => {
                write!(f, "phase {i}: rows and right-hand side differ in length")
            }
            ProblemError::BadSampling => f.write_str(
                "sampling needs >= 2 points per phase, a positive time step, \
                     or 1 to 64 subdivisions per phase",
            ),
            ProblemError::NonPositiveBound(what) => write!(f, "{what} must be positive"),
            ProblemError::NoDurations => f.write_str("no duration combination to try"),
            ProblemError::CostNeedsFreeEnd => {
                f.write_str("end_target needs a free end point (constraints without end_pos)")
            }
            ProblemError::BoundNeedsAngularMomentum(what) => write!(
                f,
                "{what} bounds the angular momentum, which this variant does not have \
                 (constraints init_am, end_am)"
            ),
            ProblemError::CostNeedsFreeEndVelocity => {
                f.write_str("end_velocity needs a free end velocity (constraints without end_vel)")
            }
            ProblemError::EmptyRegion(axis) => {
                write!(f, "region: min exceeds max on axis {axis}")
            }
            ProblemError::Capacity { needed, capacity } => {
                write!(f, "needs more than {capacity} rows (at least {needed})")
            }
            ProblemError::Unknowns { variant, workspace } => write!(
                f,
                "the variant has {variant} unknowns but the workspace {workspace} columns \
                 (angular momentum: 6, an AngularWorkspace; otherwise 3)"
            ),
            ProblemError::MarginNeedsThreeUnknowns => f.write_str(
                "robust_margin is not available with angular momentum (three unknowns only)",
            ),
            ProblemError::AdaptiveBudget { needed, max_rows } => write!(
                f,
                "{max_rows} rows cannot hold the first round of adaptive refinement, \
                 which takes {needed} (one piece per phase)"
            ),
            ProblemError::MarginWithoutContactRows => f.write_str(
                "robust_margin: no phase has contact rows to keep a margin from \
                 (every phase is in flight or its cone allows every wrench)",
            ),
        }
    }
}

impl core::error::Error for ProblemError {}
