//! The checks every input is put through: finite, within its field's
//! range ([`Field::accepted`]), positive, rows of one length. What
//! `validate` and each row family's own validation share.

use super::{Field, ProblemError};
use crate::limits::InputValue;
use crate::real::Real;
use crate::solver::dense::greater;

pub(super) fn check_finite<F: Real>(values: &[F], field: Field) -> Result<(), ProblemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ProblemError::NonFinite(field))
    }
}

/// Finite and within the field's range ([`Field::accepted`]). Compared in
/// `F`: the range is a constant once this is inlined (the field is), so an
/// f32 problem is checked without double-precision work. One pass: a NaN
/// or an infinity is outside every range, and only a failure looks again
/// to tell the two errors apart.
#[inline(always)]
pub(super) fn check_range<F: Real>(values: &[F], field: Field) -> Result<(), ProblemError> {
    let Some(range) = field.accepted() else {
        return check_finite(values, field);
    };
    let (min, max) = (F::from_f64(range.min), F::from_f64(range.max));
    let inside = |v: &F| {
        if range.signed {
            v.abs() <= max
        } else {
            *v >= min && *v <= max
        }
    };
    match values.iter().find(|v| !inside(v)) {
        None => Ok(()),
        Some(v) => {
            check_finite(values, field)?;
            Err(ProblemError::OutOfRange {
                field,
                value: InputValue::of(*v),
            })
        }
    }
}

/// Finite, above 0 and within the field's range.
#[inline(always)]
pub(super) fn check_positive<F: Real>(value: F, field: Field) -> Result<(), ProblemError> {
    check_finite(&[value], field)?;
    if !greater(value, F::ZERO) {
        return Err(ProblemError::NonPositive {
            field,
            value: InputValue::of(value),
        });
    }
    check_range(&[value], field)
}

/// An optional positive bound within the field's range.
#[inline(always)]
pub(super) fn check_bound<F: Real>(bound: Option<F>, field: Field) -> Result<(), ProblemError> {
    match bound {
        Some(b) => check_positive(b, field),
        None => Ok(()),
    }
}

/// Rows and their right-hand side: one entry each, every number within
/// [`crate::limits::COEFFICIENT`]. `row_field` names row `r`.
#[inline(always)]
pub(super) fn check_rows<F: Real, const N: usize>(
    rows: &[[F; N]],
    rhs: &[F],
    row_field: impl Fn(usize) -> Field,
    rhs_field: Field,
) -> Result<(), ProblemError> {
    if rows.len() != rhs.len() {
        return Err(ProblemError::RowLengthMismatch(rhs_field));
    }
    for (r, row) in rows.iter().enumerate() {
        check_range(row, row_field(r))?;
    }
    check_range(rhs, rhs_field)
}
