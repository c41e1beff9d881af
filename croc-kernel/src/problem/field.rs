//! Which input of a [`Problem`](super::Problem) a [`ProblemError`](super::ProblemError)
//! is about, as a typed path. The kernel owns the rules; the edges (the
//! command's scenario files, Python, C) only translate a [`Field`] into
//! their own names for the same input, with an exhaustive `match` that the
//! compiler keeps complete.

use core::fmt;

use crate::limits::{self, Range};

/// A part of a boundary [`State`](super::State).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StatePart {
    /// `c`, the position.
    Position,
    /// `dc`, the velocity.
    Velocity,
    /// `ddc`, the acceleration.
    Acceleration,
    /// `dddc`, the jerk.
    Jerk,
    /// `l`, the angular momentum about the CoM.
    AngularMomentum,
}

impl StatePart {
    /// The field's name in [`State`](super::State) (`c`, `dc`, `ddc`,
    /// `dddc`, `l`).
    pub const fn name(self) -> &'static str {
        match self {
            StatePart::Position => "c",
            StatePart::Velocity => "dc",
            StatePart::Acceleration => "ddc",
            StatePart::Jerk => "dddc",
            StatePart::AngularMomentum => "l",
        }
    }

    /// The SI unit of its numbers.
    pub const fn unit(self) -> &'static str {
        match self {
            StatePart::Position => "m",
            StatePart::Velocity => "m/s",
            StatePart::Acceleration => "m/s^2",
            StatePart::Jerk => "m/s^3",
            StatePart::AngularMomentum => "kg m^2/s",
        }
    }
}

/// An input of a [`Problem`](super::Problem): what a [`ProblemError`](super::ProblemError)
/// names. Displayed as its path in `Problem` (`phases[2].cone.h_rows[0]`,
/// `start.dc`, `durations[1]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Field {
    /// `mass`.
    Mass,
    /// `gravity`.
    Gravity,
    /// `margin`, the robust margin kept from every row.
    Margin,
    /// `settings.tolerance`.
    Tolerance,
    /// A part of `start`.
    Start(StatePart),
    /// A part of `goal`.
    Goal(StatePart),
    /// `phases`, the list (its length).
    Phases,
    /// `durations`, the list (its length, or no combination to try).
    Durations,
    /// `durations[i]`: one phase's duration.
    Duration(usize),
    /// A row of `phases[i].cone.h_rows`.
    ConeRows {
        /// The phase.
        phase: usize,
        /// The row.
        row: usize,
    },
    /// `phases[i].cone.h_rhs`.
    ConeRhs(usize),
    /// A row of `phases[i].kinematics.rows`.
    KinematicRows {
        /// The phase.
        phase: usize,
        /// The row.
        row: usize,
    },
    /// `phases[i].kinematics.rhs`.
    KinematicRhs(usize),
    /// `variant`: its constraints.
    Variant,
    /// `max_velocity`.
    MaxVelocity,
    /// `max_acceleration`.
    MaxAcceleration,
    /// `max_angular_momentum`.
    MaxAngularMomentum,
    /// `max_angular_rate`.
    MaxAngularRate,
    /// `cost`, the choice of cost.
    Cost,
    /// The target point of [`Cost::EndTarget`](super::Cost::EndTarget).
    EndTarget,
    /// The target velocity of [`Cost::EndVelocity`](super::Cost::EndVelocity).
    EndVelocity,
    /// The point of [`Cost::FreePoint`](super::Cost::FreePoint).
    FreePoint,
    /// The `angular_weight` of [`Cost::Effort`](super::Cost::Effort).
    AngularWeight,
    /// `region`, both corners.
    Region,
    /// `region.min`.
    RegionMin,
    /// `region.max`.
    RegionMax,
    /// `formulation`: its sampling parameter (points per phase, time step,
    /// subdivisions, elevation or rounds).
    Formulation,
    /// The time step of [`Formulation::TimeStep`](super::Formulation::TimeStep).
    TimeStep,
    /// The `max_rows` budget of [`Formulation::Adaptive`](super::Formulation::Adaptive).
    MaxRows,
    /// The workspace the problem is solved in (its rows or its columns).
    Workspace,
}

impl Field {
    /// The range the field's numbers must lie in ([`crate::limits`]), the
    /// one table of them: the checks read it, and an error shows it.
    /// `None` for a field that is a count or a choice.
    pub const fn accepted(self) -> Option<Range> {
        let length = Range::magnitude(limits::LENGTH);
        let speed = Range::magnitude(limits::SPEED);
        let acceleration = Range::magnitude(limits::ACCELERATION);
        let (duration_min, duration_max) = limits::DURATION;
        let range = match self {
            Field::Mass => Range::positive(limits::MASS.0, limits::MASS.1),
            Field::Gravity | Field::MaxAcceleration => acceleration,
            Field::Margin => Range::positive(0.0, limits::LENGTH),
            Field::Tolerance => Range::positive(limits::TOLERANCE.0, limits::TOLERANCE.1),
            Field::Start(part) | Field::Goal(part) => match part {
                StatePart::Position => length,
                StatePart::Velocity => speed,
                StatePart::Acceleration => acceleration,
                StatePart::Jerk => Range::magnitude(limits::JERK),
                StatePart::AngularMomentum => Range::magnitude(limits::ANGULAR_MOMENTUM),
            },
            Field::Duration(_) | Field::TimeStep => Range::positive(duration_min, duration_max),
            Field::ConeRows { .. }
            | Field::ConeRhs(_)
            | Field::KinematicRows { .. }
            | Field::KinematicRhs(_) => Range::magnitude(limits::COEFFICIENT),
            Field::MaxVelocity | Field::EndVelocity => speed,
            Field::MaxAngularMomentum => Range::magnitude(limits::ANGULAR_MOMENTUM),
            Field::MaxAngularRate => Range::magnitude(limits::ANGULAR_RATE),
            Field::EndTarget | Field::FreePoint | Field::RegionMin | Field::RegionMax => length,
            Field::AngularWeight => Range::positive(limits::WEIGHT.0, limits::WEIGHT.1),
            Field::Phases
            | Field::Durations
            | Field::Variant
            | Field::Cost
            | Field::Region
            | Field::Formulation
            | Field::MaxRows
            | Field::Workspace => return None,
        };
        Some(range)
    }

    /// The SI unit of the field's numbers (`""` for a count, a choice or a
    /// number without unit).
    pub const fn unit(self) -> &'static str {
        match self {
            Field::Mass => "kg",
            Field::Gravity | Field::MaxAcceleration => "m/s^2",
            Field::Margin | Field::Tolerance | Field::EndTarget | Field::FreePoint => "m",
            Field::Region | Field::RegionMin | Field::RegionMax => "m",
            Field::Start(part) | Field::Goal(part) => part.unit(),
            Field::Duration(_) | Field::Durations | Field::TimeStep => "s",
            Field::MaxVelocity | Field::EndVelocity => "m/s",
            Field::MaxAngularMomentum => "kg m^2/s",
            Field::MaxAngularRate => "kg m^2/s^2",
            Field::Phases
            | Field::ConeRows { .. }
            | Field::ConeRhs(_)
            | Field::KinematicRows { .. }
            | Field::KinematicRhs(_)
            | Field::Variant
            | Field::Cost
            | Field::AngularWeight
            | Field::Formulation
            | Field::MaxRows
            | Field::Workspace => "",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match *self {
            Field::Start(part) => return write!(f, "start.{}", part.name()),
            Field::Goal(part) => return write!(f, "goal.{}", part.name()),
            Field::Duration(i) => return write!(f, "durations[{i}]"),
            Field::ConeRows { phase, row } => {
                return write!(f, "phases[{phase}].cone.h_rows[{row}]")
            }
            Field::ConeRhs(i) => return write!(f, "phases[{i}].cone.h_rhs"),
            Field::KinematicRows { phase, row } => {
                return write!(f, "phases[{phase}].kinematics.rows[{row}]")
            }
            Field::KinematicRhs(i) => return write!(f, "phases[{i}].kinematics.rhs"),
            Field::Mass => "mass",
            Field::Gravity => "gravity",
            Field::Margin => "margin",
            Field::Tolerance => "settings.tolerance",
            Field::Phases => "phases",
            Field::Durations => "durations",
            Field::Variant => "variant",
            Field::MaxVelocity => "max_velocity",
            Field::MaxAcceleration => "max_acceleration",
            Field::MaxAngularMomentum => "max_angular_momentum",
            Field::MaxAngularRate => "max_angular_rate",
            Field::Cost => "cost",
            Field::EndTarget => "cost.end_target",
            Field::EndVelocity => "cost.end_velocity",
            Field::FreePoint => "cost.free_point",
            Field::AngularWeight => "cost.angular_weight",
            Field::Region => "region",
            Field::RegionMin => "region.min",
            Field::RegionMax => "region.max",
            Field::Formulation => "formulation",
            Field::TimeStep => "formulation.time_step",
            Field::MaxRows => "formulation.max_rows",
            Field::Workspace => "workspace",
        };
        f.write_str(name)
    }
}
