//! Input checks: every bad input is a typed [`ProblemError`] naming it.

use super::{Cost, Formulation, Problem, ProblemError, ProblemKind, MAX_PHASES};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Constraint;

fn check_finite<F: Real>(values: &[F], what: &'static str) -> Result<(), ProblemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ProblemError::NonFinite(what))
    }
}

pub(super) fn validate<F: Real>(p: &Problem<'_, F>, durations: &[F]) -> Result<(), ProblemError> {
    check_finite(&[p.mass], "mass")?;
    check_finite(&p.gravity, "gravity")?;
    check_finite(&[p.margin], "margin")?;
    for (v, what) in [
        (&p.start.c, "start.c"),
        (&p.start.dc, "start.dc"),
        (&p.start.ddc, "start.ddc"),
        (&p.goal.c, "goal.c"),
        (&p.goal.dc, "goal.dc"),
        (&p.goal.ddc, "goal.ddc"),
    ] {
        check_finite(v, what)?;
    }
    if !greater(p.mass, F::ZERO) {
        return Err(ProblemError::NonPositiveMass);
    }
    let n = p.phases.len();
    if n == 0 {
        return Err(ProblemError::NoPhase);
    }
    if n > MAX_PHASES {
        return Err(ProblemError::TooManyPhases(n));
    }
    if durations.len() != n {
        return Err(ProblemError::DurationCount {
            phases: n,
            durations: durations.len(),
        });
    }
    check_finite(durations, "durations")?;
    if let Some(i) = durations.iter().position(|d| !greater(*d, F::ZERO)) {
        return Err(ProblemError::NonPositiveDuration(i));
    }
    for (i, ph) in p.phases.iter().enumerate() {
        if ph.cone.h_rows.len() != ph.cone.h_rhs.len() {
            return Err(ProblemError::RowLengthMismatch(i));
        }
        check_finite(ph.cone.h_rhs, "cone.h")?;
        if !ph
            .cone
            .h_rows
            .iter()
            .all(|r| r.iter().all(|v| v.is_finite()))
        {
            return Err(ProblemError::NonFinite("cone.H"));
        }
        if let Some(k) = ph.kinematics {
            if k.rows.len() != k.rhs.len() {
                return Err(ProblemError::RowLengthMismatch(i));
            }
            check_finite(k.rhs, "kinematics.b")?;
            if !k.rows.iter().all(|r| r.iter().all(|v| v.is_finite())) {
                return Err(ProblemError::NonFinite("kinematics.A"));
            }
        }
    }
    let info = p.variant.info();
    let free_end = info.free_end();
    // Capturability stops: a free end point with (zero) end velocity.
    let stops = free_end && info.constraints.contains(Constraint::EndVel);
    match p.kind {
        ProblemKind::Transition if free_end => return Err(ProblemError::VariantMismatch),
        ProblemKind::ZeroStep | ProblemKind::OneStep if !stops => {
            return Err(ProblemError::VariantMismatch)
        }
        ProblemKind::ZeroStep if n != 1 => {
            return Err(ProblemError::PhaseCount {
                expected: 1,
                found: n,
            })
        }
        ProblemKind::OneStep if n != 2 => {
            return Err(ProblemError::PhaseCount {
                expected: 2,
                found: n,
            })
        }
        _ => {}
    }
    for (bound, what) in [
        (p.max_velocity, "max_velocity"),
        (p.max_acceleration, "max_acceleration"),
    ] {
        if let Some(b) = bound {
            check_finite(&[b], what)?;
            if !greater(b, F::ZERO) {
                return Err(ProblemError::NonPositiveBound(what));
            }
        }
    }
    if let Cost::EndTarget(t) = p.cost {
        check_finite(&t, "cost.end_target")?;
        if !free_end {
            return Err(ProblemError::CostNeedsFreeEnd);
        }
    }
    match p.formulation {
        Formulation::Continuous => Ok(()),
        Formulation::PointsPerPhase(k) if k >= 2 => Ok(()),
        Formulation::TimeStep(dt) if greater(dt, F::ZERO) && dt.is_finite() => Ok(()),
        _ => Err(ProblemError::BadSampling),
    }
}
