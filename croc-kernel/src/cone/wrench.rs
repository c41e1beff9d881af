//! [`wrench_cone`]: the cone of a stance, by the closed form of a lone
//! rectangle where it holds, else by the double description.

use super::contact::{self, Contact};
use super::halfspaces::{self, HalfSpaces};
use super::polar::{self, ConeWorkspace};
use super::rectangle::rectangle_cone;
use super::ConeError;
use crate::real::Real;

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

/// Checks `contacts` as [`wrench_cone`] does first, without computing
/// their cone: each bad input is the [`ConeError`] the cone would return,
/// found by listing the stance's points into the workspace (a small part
/// of a cone's work; a front end calls it to refuse bad input before any
/// cone is computed).
pub fn check_contacts<F: Real, const RAYS: usize, const WORDS: usize>(
    contacts: &[Contact<'_, F>],
    workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
) -> Result<(), ConeError> {
    contact::list_points(contacts, &mut workspace.points)
}

/// The rows `H w_full <= 0` of the contact wrench cone of `contacts`: the
/// closed form for a single lined-up rectangle, or for contacts whose
/// points make one (two feet side by side), the double description
/// otherwise. Both paths accept exactly the stances [`contact_points`](super::contact_points)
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
pub fn wrench_cone<F: Real, const RAYS: usize, const WORDS: usize, const ROWS: usize>(
    contacts: &[Contact<'_, F>],
    workspace: &mut ConeWorkspace<F, RAYS, WORDS>,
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
