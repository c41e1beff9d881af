//! Input checks: every bad input is a typed [`ProblemError`] naming it.
//! The problem's own inputs here, each row family's in its module
//! (`super::family`), called in the order the errors are reported.

use super::check::{check_positive, check_range};
use super::family::{angular, kinematics, motion, region, wrench};
use super::{
    Cost, Field, Formulation, Problem, ProblemError, ProblemKind, StatePart, Support, MAX_PHASES,
};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Constraint;
use crate::variant::Variant;

impl<F: Real, V: Variant> Problem<'_, F, V> {
    /// Checks the problem for `durations` as every solve does first,
    /// without solving: each bad input is a [`ProblemError`] naming its
    /// [`Field`]. A front end calls it when it reads a problem, to report
    /// bad input before any work; a phase whose cone is still to be
    /// computed can stand in with one row `0 <= 1`.
    pub fn validate(&self, durations: &[F]) -> Result<(), ProblemError> {
        validate(self, durations)
    }
}

pub(super) fn validate<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
) -> Result<(), ProblemError> {
    check_positive(p.mass, Field::Mass)?;
    check_range(&p.gravity, Field::Gravity)?;
    check_range(&[p.margin], Field::Margin)?;
    check_range(&[p.settings.tolerance], Field::Tolerance)?;
    // One call per range (not a loop over them), so each range is a
    // constant where `check_range` is inlined.
    use StatePart::{Acceleration, AngularMomentum, Jerk, Position, Velocity};
    check_range(&p.start.c, Field::Start(Position))?;
    check_range(&p.start.dc, Field::Start(Velocity))?;
    check_range(&p.start.ddc, Field::Start(Acceleration))?;
    check_range(&p.start.dddc, Field::Start(Jerk))?;
    check_range(&p.goal.c, Field::Goal(Position))?;
    check_range(&p.goal.dc, Field::Goal(Velocity))?;
    check_range(&p.goal.ddc, Field::Goal(Acceleration))?;
    check_range(&p.goal.dddc, Field::Goal(Jerk))?;
    check_range(&p.start.l, Field::Start(AngularMomentum))?;
    check_range(&p.goal.l, Field::Goal(AngularMomentum))?;
    let n = p.phases.len();
    if n == 0 {
        return Err(ProblemError::NoPhase);
    }
    if n > MAX_PHASES {
        return Err(ProblemError::TooManyPhases(n));
    }
    check_variant(p)?;
    if durations.len() != n {
        return Err(ProblemError::DurationCount {
            phases: n,
            durations: durations.len(),
        });
    }
    for (i, d) in durations.iter().enumerate() {
        check_positive(*d, Field::Duration(i))?;
    }
    for (i, ph) in p.phases.iter().enumerate() {
        wrench::validate_phase(i, ph)?;
        kinematics::validate_phase(i, ph)?;
    }
    motion::validate(p)?;
    angular::validate(p)?;
    if let Cost::Effort { angular_weight } = p.cost {
        check_positive(angular_weight, Field::AngularWeight)?;
    }
    if p.cost == Cost::RobustMargin && p.variant.info().angular_momentum() {
        return Err(ProblemError::MarginNeedsThreeUnknowns);
    }
    if p.cost == Cost::RobustMargin && !p.phases.iter().any(has_contact_rows) {
        return Err(ProblemError::MarginWithoutContactRows);
    }
    if let Cost::EndTarget(t) = p.cost {
        check_range(&t, Field::EndTarget)?;
        if !p.variant.info().free_end() {
            return Err(ProblemError::CostNeedsFreeEnd);
        }
    }
    if let Cost::EndVelocity(v) = p.cost {
        check_range(&v, Field::EndVelocity)?;
        if p.variant.info().constraints.contains(Constraint::EndVel) {
            return Err(ProblemError::CostNeedsFreeEndVelocity);
        }
    }
    if let Cost::FreePoint(point) = p.cost {
        check_range(&point, Field::FreePoint)?;
    }
    region::validate(p)?;
    match p.formulation {
        Formulation::Continuous => Ok(()),
        Formulation::Subdivided(k) if (1..=super::MAX_SUBDIVISIONS).contains(&k) => Ok(()),
        Formulation::Elevated(r) if (1..=super::MAX_ELEVATION).contains(&r) => Ok(()),
        Formulation::Adaptive {
            max_rows,
            max_rounds,
        } if max_rows > 0 && max_rounds > 0 => Ok(()),
        Formulation::PointsPerPhase(k) if k >= 2 => Ok(()),
        Formulation::TimeStep(dt) if greater(dt, F::ZERO) && dt.is_finite() => {
            check_range(&[dt], Field::TimeStep)
        }
        _ => Err(ProblemError::BadSampling),
    }
}

/// Whether a phase's cone has rows (the dynamic rows a margin is kept from).
fn has_contact_rows<F>(phase: &super::Phase<'_, F>) -> bool {
    matches!(&phase.support, Support::Contact(cone) if !cone.h_rows.is_empty())
}

/// Capturability ends at rest at a free point: its variant needs `end_vel`
/// and has no `end_pos`. A transition takes any variant: without `end_pos`
/// its end point is the free point.
fn check_variant<F: Real, V: Variant>(p: &Problem<'_, F, V>) -> Result<(), ProblemError> {
    let n = p.phases.len();
    let constraints = p.variant.info().constraints;
    let mismatch = |constraint, missing| ProblemError::VariantMismatch {
        kind: p.kind,
        constraint,
        missing,
    };
    let expected = match p.kind {
        ProblemKind::Transition => return Ok(()),
        ProblemKind::ZeroStep => 1,
        ProblemKind::OneStep => 2,
    };
    if constraints.contains(Constraint::EndPos) {
        return Err(mismatch(Constraint::EndPos, false));
    }
    if !constraints.contains(Constraint::EndVel) {
        return Err(mismatch(Constraint::EndVel, true));
    }
    if n != expected {
        return Err(ProblemError::PhaseCount {
            kind: p.kind,
            expected,
            found: n,
        });
    }
    Ok(())
}
