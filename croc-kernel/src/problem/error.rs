//! [`ProblemError`](super::ProblemError): what was wrong with the input, each a typed value
//! naming it. Infeasibility is a status, not an error.

use super::{Field, ProblemKind, MAX_PHASES};
use crate::limits::{InputValue, Range};
use crate::variant::Constraint;

/// What went wrong with the input. Infeasibility is not an error: see
/// [`Status`](super::Status).
///
/// `#[non_exhaustive]`: each new input brings its errors, added without a
/// major version, so a `match` outside this crate needs a `_` arm (one
/// that prints the error's `Display` loses nothing). The kernel's own
/// matches stay exhaustive.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ProblemError {
    /// A NaN or infinite number in the field.
    NonFinite(Field),
    /// A finite number outside the range the kernel accepts for the
    /// field ([`Field::accepted`]): the field, and the first value outside.
    OutOfRange {
        /// Which input.
        field: Field,
        /// The first value outside the range.
        value: InputValue,
    },
    /// A number that must be positive is not (the mass, a duration, a
    /// bound).
    NonPositive {
        /// Which input.
        field: Field,
        /// The value given.
        value: InputValue,
    },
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
        /// The problem kind.
        kind: ProblemKind,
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
    /// A row list and its right-hand side differ in length (the
    /// right-hand side named: [`Field::ConeRhs`] or [`Field::KinematicRhs`]).
    RowLengthMismatch(Field),
    /// `points_per_phase < 2`, `time_step <= 0`, or subdivisions outside
    /// `1..=MAX_SUBDIVISIONS`.
    BadSampling,
    /// An empty list of duration combinations.
    NoDurations,
    /// `EndTarget` on a problem whose end point is fixed.
    CostNeedsFreeEnd,
    /// `EndVelocity` on a problem whose end velocity is fixed (`end_vel`).
    CostNeedsFreeEndVelocity,
    /// A bound on the angular momentum or its rate (which one) with a
    /// variant that has no angular momentum.
    BoundNeedsAngularMomentum(Field),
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

impl ProblemError {
    /// The input the error is about. The command, Python and C print it
    /// in their own names for the same input, beside [`Self::reason`].
    pub const fn field(&self) -> Field {
        match *self {
            ProblemError::NonFinite(field)
            | ProblemError::OutOfRange { field, .. }
            | ProblemError::NonPositive { field, .. }
            | ProblemError::RowLengthMismatch(field)
            | ProblemError::BoundNeedsAngularMomentum(field) => field,
            ProblemError::NoPhase
            | ProblemError::TooManyPhases(_)
            | ProblemError::PhaseCount { .. } => Field::Phases,
            ProblemError::DurationCount { .. } | ProblemError::NoDurations => Field::Durations,
            ProblemError::VariantMismatch { .. } => Field::Variant,
            ProblemError::BadSampling => Field::Formulation,
            ProblemError::CostNeedsFreeEnd => Field::EndTarget,
            ProblemError::CostNeedsFreeEndVelocity => Field::EndVelocity,
            ProblemError::EmptyRegion(_) => Field::Region,
            ProblemError::Capacity { .. } | ProblemError::Unknowns { .. } => Field::Workspace,
            ProblemError::MarginNeedsThreeUnknowns | ProblemError::MarginWithoutContactRows => {
                Field::Cost
            }
            ProblemError::AdaptiveBudget { .. } => Field::MaxRows,
        }
    }

    /// What is wrong with [`Self::field`], without naming it: an edge
    /// prints its own name for the field, then this.
    pub const fn reason(&self) -> Reason<'_> {
        Reason(self)
    }
}

/// [`ProblemError::reason`]: the message without the field.
#[derive(Clone, Copy, Debug)]
pub struct Reason<'a>(&'a ProblemError);

/// " `unit`", or nothing for a number without unit.
struct Unit(&'static str);

impl core::fmt::Display for Unit {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.0.is_empty() {
            Ok(())
        } else {
            write!(f, " {}", self.0)
        }
    }
}

impl core::fmt::Display for Reason<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self.0 {
            ProblemError::NonFinite(_) => f.write_str("not a finite number"),
            ProblemError::OutOfRange { field, value } => {
                let unit = Unit(field.unit());
                let accepted = field.accepted().unwrap_or(Range::magnitude(0.0));
                let (min, max) = (accepted.min, accepted.max);
                if accepted.signed {
                    write!(
                        f,
                        "{value:e} is out of range (accepted: magnitude at most {max:e}{unit})"
                    )
                } else {
                    write!(
                        f,
                        "{value:e} is out of range (accepted: {min:e} to {max:e}{unit})"
                    )
                }
            }
            ProblemError::NonPositive { value, .. } => {
                write!(f, "must be positive, found {value}")
            }
            ProblemError::NoPhase => f.write_str("no phase"),
            ProblemError::TooManyPhases(n) => write!(f, "{n} phases, at most {MAX_PHASES}"),
            ProblemError::DurationCount { phases, durations } => {
                write!(f, "{durations} durations for {phases} phases")
            }
            ProblemError::PhaseCount {
                kind,
                expected,
                found,
            } => write!(
                f,
                "{found} phase(s) for a {} problem, needs {expected}",
                kind.name()
            ),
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
            ProblemError::RowLengthMismatch(_) => {
                f.write_str("rows and right-hand side differ in length")
            }
            ProblemError::BadSampling => f.write_str(
                "sampling needs >= 2 points per phase, a positive time step, \
                     or 1 to 64 subdivisions per phase",
            ),
            ProblemError::NoDurations => f.write_str("no duration combination to try"),
            ProblemError::CostNeedsFreeEnd => f.write_str(
                "the end point is fixed by end_pos: an end target needs constraints without end_pos",
            ),
            ProblemError::CostNeedsFreeEndVelocity => f.write_str(
                "the end velocity is fixed by end_vel: an end-velocity target needs constraints without end_vel",
            ),
            ProblemError::BoundNeedsAngularMomentum(_) => f.write_str(
                "bounds the angular momentum, which these constraints do not have \
                 (init_am, end_am)",
            ),
            ProblemError::EmptyRegion(axis) => {
                write!(f, "min exceeds max on axis {axis}")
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

/// `field: reason`, the field by its path in [`Problem`](super::Problem).
impl core::fmt::Display for ProblemError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}: {}", self.field(), self.reason())
    }
}

impl core::error::Error for ProblemError {}
