//! [`ConeError`]: what is wrong with a stance, or why its cone could not
//! be computed.

/// What is wrong with a stance, or why its cone could not be computed.
///
/// Kept small (16 bytes on a 32-bit target): the cone's results carry it
/// by value, and a value field (8 bytes more) costs a rectangle's cone 400
/// bytes of stack on the Cortex-M4F. [`ConeError::OutOfRange`] names the
/// input; the caller has its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConeError {
    /// No contact (or an empty point list).
    NoContact,
    /// A NaN or infinite number in contact `contact`.
    NonFinite {
        /// Index of the contact.
        contact: usize,
    },
    /// A zero normal.
    ZeroNormal {
        /// Index of the contact.
        contact: usize,
    },
    /// `mu <= 0`.
    NonPositiveFriction {
        /// Index of the contact.
        contact: usize,
    },
    /// A rectangle with a length or width `<= 0`.
    NonPositiveSize {
        /// Index of the contact.
        contact: usize,
        /// `"length"` or `"width"`.
        what: &'static str,
    },
    /// A rectangle orientation that is not a rotation matrix.
    NotARotation {
        /// Index of the contact.
        contact: usize,
    },
    /// Two contact points at the same place.
    DuplicatePoint {
        /// Index of the contact holding the second one.
        contact: usize,
    },
    /// More contact points than [`MAX_POINTS`](super::MAX_POINTS).
    TooManyPoints {
        /// The capacity.
        capacity: usize,
    },
    /// More intermediate rays than the workspace holds.
    TooManyRays {
        /// The capacity.
        capacity: usize,
    },
    /// More rows than the output holds.
    TooManyFacets {
        /// The capacity.
        capacity: usize,
        /// The rows the cone has (its facets and the pairs confining its
        /// span), or `capacity + 1` when a closed form ran out before
        /// counting them.
        needed: usize,
    },
    /// The stances of one call do not fit in the cache together.
    CacheFull {
        /// Entries in the cache.
        capacity: usize,
    },
    /// More stances than a problem has phases.
    TooManyStances {
        /// The capacity.
        capacity: usize,
    },
    /// A finite number outside the range the kernel accepts
    /// ([`crate::limits`]): positions, centres and sizes at most
    /// [`crate::limits::LENGTH`], friction at most
    /// [`crate::limits::FRICTION`] (beyond them products such as `p x u` or
    /// `|n + mu t|^2` overflow or lose every digit, in f32 first).
    OutOfRange {
        /// Index of the contact.
        contact: usize,
        /// Which input: `"position"`, `"center"`, `"length"`, `"width"`,
        /// `"normal"` or `"mu"`.
        what: &'static str,
    },
    /// A numerical breakdown (singular start, non-finite ray, or rows that
    /// cut off one of the stance's own generators).
    Numerical,
}

impl ConeError {
    /// The largest magnitude accepted for the input `what` of
    /// [`ConeError::OutOfRange`] (the limits of [`crate::limits`]).
    pub fn accepted_magnitude(what: &str) -> f64 {
        match what {
            "mu" => crate::limits::FRICTION,
            "normal" => crate::limits::COEFFICIENT,
            _ => crate::limits::LENGTH,
        }
    }
}

impl core::fmt::Display for ConeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ConeError::NoContact => f.write_str("no contact point"),
            ConeError::NonFinite { contact } => write!(f, "contact {contact}: not a finite number"),
            ConeError::ZeroNormal { contact } => write!(f, "contact {contact}: zero normal"),
            ConeError::NonPositiveFriction { contact } => {
                write!(f, "contact {contact}: mu must be positive")
            }
            ConeError::NonPositiveSize { contact, what } => {
                write!(f, "contact {contact}: {what} must be positive")
            }
            ConeError::NotARotation { contact } => {
                write!(f, "contact {contact}: orientation is not a rotation")
            }
            ConeError::DuplicatePoint { contact } => {
                write!(f, "contact {contact}: duplicate contact point")
            }
            ConeError::TooManyPoints { capacity } => {
                write!(f, "more than {capacity} contact points")
            }
            ConeError::TooManyRays { capacity } => {
                write!(f, "more than {capacity} intermediate rays")
            }
            ConeError::TooManyFacets { capacity, needed } => {
                write!(
                    f,
                    "{needed} rows, more than the {capacity} the output holds"
                )
            }
            ConeError::CacheFull { capacity } => {
                write!(f, "the stances do not fit in a cache of {capacity}")
            }
            ConeError::TooManyStances { capacity } => write!(f, "more than {capacity} stances"),
            ConeError::OutOfRange { contact, what } => {
                let max = ConeError::accepted_magnitude(what);
                write!(
                    f,
                    "contact {contact}: {what} out of range (accepted: magnitude at most {max:e})"
                )
            }
            ConeError::Numerical => f.write_str("numerical breakdown computing the cone"),
        }
    }
}

impl core::error::Error for ConeError {}
