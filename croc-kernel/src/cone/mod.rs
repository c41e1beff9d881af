//! The contact wrench cone of a stance, computed in the kernel: validated
//! contacts, the generators of their friction pyramids, and the cone's
//! H-representation `H w <= 0` (docs/MATH.md section 3).

pub mod cache;
pub mod contact;
mod halfspaces;
mod incidence;
pub mod polar;
pub mod rectangle;
mod span;

pub use cache::ConeCache;
pub use contact::{
    contact_points, generators, Contact, ContactPoints, Generators, Orientation, MAX_GENERATORS,
    MAX_POINTS,
};
pub use halfspaces::HalfSpaces;
pub use polar::{cone_facets, ConeWorkspace};
pub use rectangle::rectangle_cone;

use crate::real::Real;

/// What is wrong with a stance, or why its cone could not be computed.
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
    /// More contact points than [`MAX_POINTS`].
    TooManyPoints {
        /// The capacity.
        capacity: usize,
    },
    /// More intermediate rays than the workspace holds.
    TooManyRays {
        /// The capacity.
        capacity: usize,
    },
    /// More facets than the output holds.
    TooManyFacets {
        /// The capacity.
        capacity: usize,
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
        /// Which input: `"position"`, `"center"`, `"size"`, `"normal"` or
        /// `"mu"`.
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
            ConeError::NonPositiveSize { contact } => {
                write!(f, "contact {contact}: length and width must be positive")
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
            ConeError::TooManyFacets { capacity } => write!(f, "more than {capacity} facets"),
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

/// The closed-form cone of `rectangle` into `out`, if it is lined up with
/// its pyramids and its rows hold every generator of the stance; false
/// (nothing decided) otherwise. A frame of its own, so that its rows are
/// not on the double description's stack.
#[inline(never)]
fn closed_form<F: Real, const ROWS: usize>(
    rectangle: &Contact<'_, F>,
    generators: &contact::Generators<F>,
    out: &mut HalfSpaces<F, ROWS>,
) -> Result<bool, ConeError> {
    let Ok(Some(rows)) = rectangle_cone(rectangle) else {
        return Ok(false);
    };
    out.set_facets(&rows, 6)?;
    Ok(halfspaces::verify(out.rows(), generators.as_slice()).is_ok())
}

/// The rows `H w_full <= 0` of the contact wrench cone of `contacts`: the
/// closed form for a single lined-up rectangle, or for contacts whose
/// points make one (two feet side by side), the double description
/// otherwise. Both paths accept exactly the stances [`contact_points`]
/// accepts (a rectangle too small for its distance from the origin has
/// coinciding corners, [`ConeError::DuplicatePoint`], either way).
///
/// ```
/// use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};
///
/// let foot = |x: f64, y: f64| Contact::Rectangle {
///     center: [x, y, 0.0],
///     orientation: Orientation::Normal([0.0, 0.0, 1.0]),
///     length: 0.2172,
///     width: 0.138,
///     mu: 0.5,
/// };
/// let mut workspace = Box::new(ConeWorkspace::<f64, 1024>::new());
/// let mut cone = Box::new(HalfSpaces::<f64, 512>::new());
/// wrench_cone(&[foot(0.3, 0.1), foot(0.0, -0.1)], &mut workspace, &mut cone)?;
/// assert_eq!((cone.dimension, cone.facets), (6, 38));
/// // Standing still over the feet: the weight of 50 kg at (0.15, 0, 0.8)
/// // is a wrench the contacts can make.
/// let (m, g, c) = (50.0, 9.81, [0.15, 0.0, 0.8]);
/// let w = [0.0, 0.0, m * g, m * g * c[1], -m * g * c[0], 0.0];
/// assert!(cone.rows().iter().all(|h| h.iter().zip(&w).map(|(a, b)| a * b).sum::<f64>() <= 1e-9));
/// # Ok::<(), croc_kernel::cone::ConeError>(())
/// ```
pub fn wrench_cone<F: Real, const RAYS: usize, const ROWS: usize>(
    contacts: &[Contact<'_, F>],
    workspace: &mut ConeWorkspace<F, RAYS>,
    out: &mut HalfSpaces<F, ROWS>,
) -> Result<(), ConeError> {
    let ConeWorkspace {
        points,
        generators,
        dd,
    } = workspace;
    contact::list_points(contacts, points)?;
    contact::list_generators(points, generators);
    // One rectangle lined up with its pyramids, given as such or made by
    // the points of several contacts (two feet side by side): the closed
    // form, if its rows hold every generator.
    let hull = match contacts {
        [single @ Contact::Rectangle { .. }] => {
            if closed_form(single, generators, out)? {
                return Ok(());
            }
            contact::hull_vertices(points)
        }
        _ => {
            let hull = contact::hull_vertices(points);
            if let Some(rectangle) = contact::lined_up_rectangle(points, hull) {
                if closed_form(&rectangle, generators, out)? {
                    return Ok(());
                }
            }
            hull
        }
    };
    // The double description on the generators of the points that can
    // generate something new, its rows checked against every generator.
    let front = contact::front_generators(generators, hull);
    let all = generators.as_slice();
    polar::facets(all.get(..front).unwrap_or(all), dd, out)?;
    halfspaces::verify(out.rows(), all)
}
