//! Input checks: every bad input is a typed [`ProblemError`] naming it.

use super::{Cost, Formulation, Problem, ProblemError, ProblemKind, Support, MAX_PHASES};
use crate::limits::{self, Range};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Constraint;
use crate::variant::Variant;

fn check_finite<F: Real>(values: &[F], what: &'static str) -> Result<(), ProblemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ProblemError::NonFinite(what))
    }
}

/// Finite and within `range` ([`crate::limits`]). Compared in `F`: the
/// limits are constants, converted at compile time once this is inlined,
/// so an f32 problem is checked without double-precision work.
#[inline(always)]
fn check_range<F: Real>(
    values: &[F],
    range: Range,
    what: &'static str,
) -> Result<(), ProblemError> {
    check_finite(values, what)?;
    let (min, max) = (F::from_f64(range.min), F::from_f64(range.max));
    let inside = |v: F| {
        if range.signed {
            v.abs() <= max
        } else {
            v >= min && v <= max
        }
    };
    if values.iter().copied().all(inside) {
        Ok(())
    } else {
        Err(ProblemError::OutOfRange {
            what,
            min: range.min,
            max: range.max,
        })
    }
}

/// An optional positive bound within `range`.
#[inline(always)]
fn check_bound<F: Real>(
    bound: Option<F>,
    range: Range,
    what: &'static str,
) -> Result<(), ProblemError> {
    let Some(b) = bound else { return Ok(()) };
    check_finite(&[b], what)?;
    if !greater(b, F::ZERO) {
        return Err(ProblemError::NonPositiveBound(what));
    }
    check_range(&[b], range, what)
}

#[inline(always)]
fn check_rows<F: Real, const N: usize>(
    rows: &[[F; N]],
    rhs: &[F],
    what: (&'static str, &'static str),
) -> Result<(), ProblemError> {
    let range = Range::magnitude(limits::COEFFICIENT);
    for row in rows {
        check_range(row, range, what.0)?;
    }
    check_range(rhs, range, what.1)
}

pub(super) fn validate<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
) -> Result<(), ProblemError> {
    check_finite(&[p.mass], "mass")?;
    if !greater(p.mass, F::ZERO) {
        return Err(ProblemError::NonPositiveMass);
    }
    let (mass_min, mass_max) = limits::MASS;
    check_range(&[p.mass], Range::positive(mass_min, mass_max), "mass")?;
    let acceleration = Range::magnitude(limits::ACCELERATION);
    let length = Range::magnitude(limits::LENGTH);
    let speed = Range::magnitude(limits::SPEED);
    let jerk = Range::magnitude(limits::JERK);
    check_range(&p.gravity, acceleration, "gravity")?;
    check_range(&[p.margin], length, "margin")?;
    let (tolerance_min, tolerance_max) = limits::TOLERANCE;
    check_range(
        &[p.settings.tolerance],
        Range::positive(tolerance_min, tolerance_max),
        "settings.tolerance",
    )?;
    if p.margin < F::ZERO {
        return Err(ProblemError::OutOfRange {
            what: "margin",
            min: 0.0,
            max: limits::LENGTH,
        });
    }
    // One call per range (not a loop over them), so each range is a
    // constant where `check_range` is inlined.
    check_range(&p.start.c, length, "start.c")?;
    check_range(&p.start.dc, speed, "start.dc")?;
    check_range(&p.start.ddc, acceleration, "start.ddc")?;
    check_range(&p.start.dddc, jerk, "start.dddc")?;
    check_range(&p.goal.c, length, "goal.c")?;
    check_range(&p.goal.dc, speed, "goal.dc")?;
    check_range(&p.goal.ddc, acceleration, "goal.ddc")?;
    check_range(&p.goal.dddc, jerk, "goal.dddc")?;
    let angular = Range::magnitude(limits::ANGULAR_MOMENTUM);
    check_range(&p.start.l, angular, "start.l")?;
    check_range(&p.goal.l, angular, "goal.l")?;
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
    let (d_min, d_max) = limits::DURATION;
    check_range(durations, Range::positive(d_min, d_max), "durations")?;
    for (i, ph) in p.phases.iter().enumerate() {
        if let Support::Contact(cone) = &ph.support {
            if cone.h_rows.len() != cone.h_rhs.len() {
                return Err(ProblemError::RowLengthMismatch(i));
            }
            check_rows(cone.h_rows, cone.h_rhs, ("cone.H", "cone.h"))?;
        }
        if let Some(k) = ph.kinematics {
            if k.rows.len() != k.rhs.len() {
                return Err(ProblemError::RowLengthMismatch(i));
            }
            check_rows(k.rows, k.rhs, ("kinematics.A", "kinematics.b"))?;
        }
    }
    check_variant(p)?;
    check_bound(p.max_velocity, speed, "max_velocity")?;
    check_bound(p.max_acceleration, acceleration, "max_acceleration")?;
    // One call per bound, each with its constant range: in a loop over
    // them the f64 limit would be converted at run time (a soft-float call
    // on an f32-only FPU).
    let momentum = Range::magnitude(limits::ANGULAR_MOMENTUM);
    let rate = Range::magnitude(limits::ANGULAR_RATE);
    check_bound(p.max_angular_momentum, momentum, "max_angular_momentum")?;
    check_bound(p.max_angular_rate, rate, "max_angular_rate")?;
    if !p.variant.info().angular_momentum() {
        if p.max_angular_momentum.is_some() {
            return Err(ProblemError::BoundNeedsAngularMomentum(
                "max_angular_momentum",
            ));
        }
        if p.max_angular_rate.is_some() {
            return Err(ProblemError::BoundNeedsAngularMomentum("max_angular_rate"));
        }
    }
    if let Cost::Effort { angular_weight } = p.cost {
        let (min, max) = limits::WEIGHT;
        check_range(
            &[angular_weight],
            Range::positive(min, max),
            "cost.angular_weight",
        )?;
    }
    if p.cost == Cost::RobustMargin && !p.phases.iter().any(has_contact_rows) {
        return Err(ProblemError::MarginWithoutContactRows);
    }
    if let Cost::EndTarget(t) = p.cost {
        check_range(&t, length, "cost.end_target")?;
        if !p.variant.info().free_end() {
            return Err(ProblemError::CostNeedsFreeEnd);
        }
    }
    if let Cost::EndVelocity(v) = p.cost {
        check_range(&v, speed, "cost.end_velocity")?;
        if p.variant.info().constraints.contains(Constraint::EndVel) {
            return Err(ProblemError::CostNeedsFreeEndVelocity);
        }
    }
    if let Some(region) = p.region {
        check_range(&region.min, length, "region.min")?;
        check_range(&region.max, length, "region.max")?;
        let empty = region
            .min
            .iter()
            .zip(&region.max)
            .position(|(lo, hi)| greater(*lo, *hi));
        if let Some(axis) = empty {
            return Err(ProblemError::EmptyRegion(axis));
        }
    }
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
            check_range(&[dt], Range::positive(d_min, d_max), "time_step")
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
        return Err(ProblemError::PhaseCount { expected, found: n });
    }
    Ok(())
}
