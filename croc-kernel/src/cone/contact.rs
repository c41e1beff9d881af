//! Contacts and the wrench generators of their linearised friction cones
//! (docs/MATH.md section 3).

use super::ConeError;
use crate::limits;
use crate::real::Real;
use crate::solver::dense::greater;

/// How a rectangular patch is oriented.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orientation<F> {
    /// Only the normal (any non-zero length: it is normalised); the length axis is then the first friction
    /// tangent `t1 = normalise(n x e_y)` (docs/MATH.md section 3): the world x
    /// axis on flat ground.
    Normal([F; 3]),
    /// A rotation matrix whose columns are the patch's length axis, width
    /// axis and normal, in world coordinates.
    Rotation([[F; 3]; 3]),
}

/// One contact of a stance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact<'a, F> {
    /// A point with a normal and a friction coefficient.
    Point {
        /// Position.
        position: [F; 3],
        /// Normal, pointing out of the surface into the robot: a direction,
        /// normalised here (non-zero, each component at most
        /// [`limits::COEFFICIENT`] in magnitude).
        normal: [F; 3],
        /// Friction coefficient, > 0.
        mu: F,
    },
    /// A rectangular foot: its four corners, each a point contact.
    Rectangle {
        /// Centre of the rectangle.
        center: [F; 3],
        /// Its orientation.
        orientation: Orientation<F>,
        /// Full size along the length axis.
        length: F,
        /// Full size along the width axis.
        width: F,
        /// Friction coefficient, > 0.
        mu: F,
    },
    /// Several points sharing one normal and friction coefficient.
    Points {
        /// The points.
        points: &'a [[F; 3]],
        /// Their normal (normalised here, as for [`Contact::Point`]).
        normal: [F; 3],
        /// Friction coefficient, > 0.
        mu: F,
    },
}

/// Most contact points a stance may have (a generator bit each, four per point).
pub const MAX_POINTS: usize = 32;
/// Generators of a stance: four per point.
pub const MAX_GENERATORS: usize = 4 * MAX_POINTS;

/// The contact points of a stance with their normals and friction.
#[derive(Clone, Debug)]
pub struct ContactPoints<F> {
    pub(crate) points: heapless::Vec<([F; 3], [F; 3], F), MAX_POINTS>,
}

impl<F: Real> ContactPoints<F> {
    /// No point (a `const fn`).
    pub const fn new() -> Self {
        ContactPoints {
            points: heapless::Vec::new(),
        }
    }

    /// `(position, unit normal, mu)` of each point, in contact order.
    pub fn as_slice(&self) -> &[([F; 3], [F; 3], F)] {
        self.points.as_slice()
    }
}

impl<F: Real> Default for ContactPoints<F> {
    fn default() -> Self {
        Self::new()
    }
}

/// The wrench generators `[u_j; p x u_j]` of a stance (6 x 4k).
#[derive(Clone, Debug)]
pub struct Generators<F> {
    pub(crate) columns: heapless::Vec<[F; 6], MAX_GENERATORS>,
}

impl<F: Real> Generators<F> {
    /// No generator (a `const fn`).
    pub const fn new() -> Self {
        Generators {
            columns: heapless::Vec::new(),
        }
    }

    /// The generators, four per contact point.
    pub fn as_slice(&self) -> &[[F; 6]] {
        self.columns.as_slice()
    }
}

impl<F: Real> Default for Generators<F> {
    fn default() -> Self {
        Self::new()
    }
}

pub(crate) fn cross<F: Real>(a: [F; 3], b: [F; 3]) -> [F; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot3<F: Real>(a: [F; 3], b: [F; 3]) -> F {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn norm3<F: Real>(a: [F; 3]) -> F {
    dot3(a, a).sqrt()
}

fn scale<F: Real>(a: [F; 3], k: F) -> [F; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn add<F: Real>(a: [F; 3], b: [F; 3]) -> [F; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn finite3<F: Real>(v: [F; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

pub(crate) fn unit_normal<F: Real>(n: [F; 3], contact: usize) -> Result<[F; 3], ConeError> {
    if !finite3(n) {
        return Err(ConeError::NonFinite { contact });
    }
    if n.iter()
        .any(|x| greater(x.abs(), F::from_f64(limits::COEFFICIENT)))
    {
        // Bounded so that its squared length cannot overflow, even in f32.
        return Err(ConeError::OutOfRange {
            contact,
            what: "normal",
        });
    }
    let len = norm3(n);
    if !greater(len, F::from_f64(1e-12)) {
        return Err(ConeError::ZeroNormal { contact });
    }
    // One rule for every front end (the command, C, Python): a normal is a
    // direction, given at any length; people write [0.42, 0, 0.906].
    Ok(scale(n, F::ONE / len))
}

pub(crate) fn friction<F: Real>(mu: F, contact: usize) -> Result<F, ConeError> {
    if !mu.is_finite() {
        return Err(ConeError::NonFinite { contact });
    }
    if !greater(mu, F::ZERO) {
        return Err(ConeError::NonPositiveFriction { contact });
    }
    if greater(mu, F::from_f64(limits::FRICTION)) {
        return Err(ConeError::OutOfRange {
            contact,
            what: "mu",
        });
    }
    Ok(mu)
}

/// Finite, and each component at most [`limits::LENGTH`] in magnitude.
pub(crate) fn length3<F: Real>(
    v: [F; 3],
    contact: usize,
    what: &'static str,
) -> Result<(), ConeError> {
    if !finite3(v) {
        return Err(ConeError::NonFinite { contact });
    }
    if v.iter()
        .any(|x| greater(x.abs(), F::from_f64(limits::LENGTH)))
    {
        return Err(ConeError::OutOfRange { contact, what });
    }
    Ok(())
}

/// A rectangle's centre, length and width: finite, in range, sizes positive.
pub(crate) fn rectangle_extent<F: Real>(
    center: [F; 3],
    length: F,
    width: F,
    contact: usize,
) -> Result<(), ConeError> {
    if !(length.is_finite() && width.is_finite()) {
        return Err(ConeError::NonFinite { contact });
    }
    length3(center, contact, "center")?;
    let max = F::from_f64(limits::LENGTH);
    for (size, what) in [(length, "length"), (width, "width")] {
        if !greater(size, F::ZERO) {
            return Err(ConeError::NonPositiveSize { contact, what });
        }
        if greater(size, max) {
            return Err(ConeError::OutOfRange { contact, what });
        }
    }
    Ok(())
}

/// The two tangents of the field's convention: `t1 = n x e_y` (or `n x e_x`
/// when `n` is along `e_y`), `t2 = n x t1`, both normalised.
pub(crate) fn tangents<F: Real>(n: [F; 3]) -> ([F; 3], [F; 3]) {
    let ey = [F::ZERO, F::ONE, F::ZERO];
    let ex = [F::ONE, F::ZERO, F::ZERO];
    let mut t1 = cross(n, ey);
    if !greater(norm3(t1), F::from_f64(1e-5)) {
        t1 = cross(n, ex);
    }
    let t1 = scale(t1, F::ONE / norm3(t1));
    let t2 = cross(n, t1);
    let t2 = scale(t2, F::ONE / norm3(t2));
    (t1, t2)
}

/// Length and width axes of a rectangle given by its normal: the friction
/// tangents `t1`, `t2` (so the deterministic yaw lines the pyramids up with
/// the foot; on flat ground, length along x and width along y).
fn patch_axes<F: Real>(n: [F; 3]) -> ([F; 3], [F; 3]) {
    tangents(n)
}

/// A patch's length axis, width axis and normal.
pub(crate) type Axes<F> = ([F; 3], [F; 3], [F; 3]);

/// How far from orthonormal a rotation's columns may be and still be
/// accepted.
const ROTATION_TOLERANCE: f64 = 1e-6;

pub(crate) fn rotation_axes<F: Real>(r: [[F; 3]; 3], contact: usize) -> Result<Axes<F>, ConeError> {
    if !r.iter().all(|row| finite3(*row)) {
        return Err(ConeError::NonFinite { contact });
    }
    let [r0, r1, r2] = r;
    let (x, y, n) = (
        [r0[0], r1[0], r2[0]],
        [r0[1], r1[1], r2[1]],
        [r0[2], r1[2], r2[2]],
    );
    let tol = F::from_f64(ROTATION_TOLERANCE);
    let unit = |v: [F; 3]| !greater((norm3(v) - F::ONE).abs(), tol);
    let orthogonal = |a: [F; 3], b: [F; 3]| !greater(dot3(a, b).abs(), tol);
    let right_handed = !greater(norm3(add(cross(x, y), scale(n, -F::ONE))), tol);
    if unit(x)
        && unit(y)
        && unit(n)
        && orthogonal(x, y)
        && orthogonal(y, n)
        && orthogonal(x, n)
        && right_handed
    {
        Ok((x, y, n))
    } else {
        Err(ConeError::NotARotation { contact })
    }
}

/// Contact `i`'s own fields checked: its normal or rotation, friction,
/// size and positions (a rectangle's friction and extent first, a point's
/// normal first), with what they give: the unit normal, the friction and,
/// for a rectangle given by a rotation, its length and width axes (a
/// normal's are [`patch_axes`]'s). What relates contacts to each other (a
/// point given twice, too many points) is [`list_points`]'s. A `Points`
/// contact's positions are all range-checked before any is listed.
fn own_fields<F: Real>(c: &Contact<'_, F>, i: usize) -> Result<Fields<F>, ConeError> {
    match *c {
        Contact::Point {
            position,
            normal,
            mu,
        } => {
            let n = unit_normal(normal, i)?;
            length3(position, i, "position")?;
            let mu = friction(mu, i)?;
            Ok((n, mu, None))
        }
        Contact::Points { points, normal, mu } => {
            let n = unit_normal(normal, i)?;
            let mu = friction(mu, i)?;
            if points.is_empty() {
                return Err(ConeError::NoContact);
            }
            for p in points {
                length3(*p, i, "position")?;
            }
            Ok((n, mu, None))
        }
        Contact::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => {
            let mu = friction(mu, i)?;
            rectangle_extent(center, length, width, i)?;
            match orientation {
                // Its axes follow from the unit normal (`patch_axes`).
                Orientation::Normal(n) => Ok((unit_normal(n, i)?, mu, None)),
                Orientation::Rotation(r) => {
                    let (x, y, n) = rotation_axes(r, i)?;
                    Ok((n, mu, Some((x, y))))
                }
            }
        }
    }
}

/// A contact's unit normal, friction and (a rectangle given by a rotation)
/// length and width axes.
type Fields<F> = ([F; 3], F, Option<([F; 3], [F; 3])>);

/// Checks each contact's own fields (friction, normal or rotation, size,
/// positions) as [`contact_points`] and
/// [`wrench_cone`](super::wrench_cone) do first, without listing their
/// points: a bad field is the [`ConeError`] the cone returns, unless a
/// point given twice comes before it. A few hundred instructions a contact
/// and no workspace, so a front end refuses a bad field before it pays for
/// anything else; what it does not see (a point given twice, too many
/// points) is [`check_contacts`](super::check_contacts)'.
pub fn check_contact_fields<F: Real>(contacts: &[Contact<'_, F>]) -> Result<(), ConeError> {
    if contacts.is_empty() {
        return Err(ConeError::NoContact);
    }
    for (i, c) in contacts.iter().enumerate() {
        own_fields(c, i)?;
    }
    Ok(())
}

/// [`check_contact_fields`] of one contact, its errors naming it as contact
/// `index` (for a front end that reads its contacts one at a time).
pub fn check_contact_field<F: Real>(
    contact: &Contact<'_, F>,
    index: usize,
) -> Result<(), ConeError> {
    own_fields(contact, index).map(|_| ())
}

/// Validates the contacts and lists their points.
pub fn contact_points<F: Real>(contacts: &[Contact<'_, F>]) -> Result<ContactPoints<F>, ConeError> {
    let mut out = ContactPoints::new();
    list_points(contacts, &mut out)?;
    Ok(out)
}

/// [`contact_points`] into `out` (the workspaces' path: no copy on the stack).
pub(crate) fn list_points<F: Real>(
    contacts: &[Contact<'_, F>],
    out: &mut ContactPoints<F>,
) -> Result<(), ConeError> {
    out.points.clear();
    if contacts.is_empty() {
        return Err(ConeError::NoContact);
    }
    let push = |out: &mut ContactPoints<F>, p: [F; 3], n: [F; 3], mu: F, contact: usize| {
        if !finite3(p) {
            return Err(ConeError::NonFinite { contact });
        }
        let scale_of = |q: [F; 3]| norm3(q).max(F::ONE);
        for (q, _, _) in out.as_slice() {
            let d = norm3(add(p, scale(*q, -F::ONE)));
            if !greater(d, F::from_f64(1e-9) * scale_of(p)) {
                return Err(ConeError::DuplicatePoint { contact });
            }
        }
        out.points
            .push((p, n, mu))
            .map_err(|_| ConeError::TooManyPoints {
                capacity: MAX_POINTS,
            })
    };
    for (i, c) in contacts.iter().enumerate() {
        let (n, mu, rotated) = own_fields(c, i)?;
        match *c {
            Contact::Point { position, .. } => push(out, position, n, mu, i)?,
            Contact::Points { points, .. } => {
                for p in points {
                    push(out, *p, n, mu, i)?;
                }
            }
            Contact::Rectangle {
                center,
                length,
                width,
                ..
            } => {
                let (x, y) = rotated.unwrap_or_else(|| patch_axes(n));
                let half = F::from_f64(0.5);
                let (hx, hy) = (scale(x, length * half), scale(y, width * half));
                for (sx, sy) in [
                    (F::ONE, F::ONE),
                    (-F::ONE, F::ONE),
                    (-F::ONE, -F::ONE),
                    (F::ONE, -F::ONE),
                ] {
                    push(
                        out,
                        add(center, add(scale(hx, sx), scale(hy, sy))),
                        n,
                        mu,
                        i,
                    )?;
                }
            }
        }
    }
    Ok(())
}

/// The points that can generate something the others do not: a bit per
/// point, set for those kept. Points of one normal and one friction share
/// their pyramid's directions `u_j`, and `[u; p x u]` is linear in `p`, so
/// a point in the convex hull of others of its kind generates nothing new:
/// among coplanar points of a kind (two flat feet), only the vertices of
/// their hull in the plane are kept. The others (a foot's inner corners on
/// the hull's edge, or inside it) would only add rays for the double
/// description to insert and discard. Points of a kind that are not
/// coplanar are all kept (that would need a hull in three dimensions).
// Not inlined: its arrays' frame is gone before the double description's
// begins, instead of adding to it (the stack budgets of `.ci/run`).
#[inline(never)]
pub(crate) fn hull_vertices<F: Real>(points: &ContactPoints<F>) -> u32 {
    let all = points.as_slice();
    let mut keep = 0u32;
    let mut seen = 0u32;
    for (i, (_, n, mu)) in all.iter().enumerate() {
        if seen & point_bit(i) != 0 {
            continue;
        }
        // The points of i's kind: same normal, same friction, exactly (the
        // normals of one surface are normalised from the same input).
        let mut kind = 0u32;
        for (j, (_, nj, muj)) in all.iter().enumerate().skip(i) {
            if nj == n && muj == mu {
                kind |= point_bit(j);
            }
        }
        seen |= kind;
        keep |= planar_hull(all, kind, *n);
    }
    keep
}

/// The stance as one rectangle lined up with its friction pyramids, when
/// it is one: every point of one normal and friction, the hull of their
/// positions ([`hull_vertices`]) four coplanar points at the corners of a
/// box along the tangents `t1, t2` of the normal. Two feet side by side
/// and a foot given as its corners are such stances; their cone is then
/// the closed form's ([`super::rectangle_cone`]) instead of a double
/// description's (interior points and points on an edge generate nothing
/// new, so the hull's corners give the whole cone).
pub(crate) fn lined_up_rectangle<F: Real>(
    points: &ContactPoints<F>,
    hull: u32,
) -> Option<Contact<'static, F>> {
    let all = points.as_slice();
    let &(_, n, mu) = all.first()?;
    if hull.count_ones() != 4 || all.iter().any(|(_, nj, muj)| *nj != n || *muj != mu) {
        return None;
    }
    let (t1, t2) = tangents(n);
    // The corners in the plane's coordinates (x along t1, y along t2) and
    // their heights along n.
    let mut corners = [[F::ZERO; 3]; 4];
    let mut size = F::ONE;
    let mut k = 0;
    for (i, (p, _, _)) in all.iter().enumerate() {
        if hull & point_bit(i) != 0 {
            *corners.get_mut(k)? = [dot3(*p, t1), dot3(*p, t2), dot3(*p, n)];
            size = size.max(norm3(*p));
            k += 1;
        }
    }
    let [first, ..] = corners;
    let (mut low, mut high) = (first, first);
    for c in &corners {
        for ((l, h), v) in low.iter_mut().zip(high.iter_mut()).zip(c) {
            (*l, *h) = (l.min(*v), h.max(*v));
        }
    }
    // Rounding of coordinates of this size, as the hull judges it.
    let tolerance = F::from_f64(64.0) * F::EPSILON * size;
    let at = |v: F, bound: F| !greater((v - bound).abs(), tolerance);
    let [x0, y0, h0] = low;
    let [x1, y1, h1] = high;
    if greater(h1 - h0, tolerance) {
        return None;
    }
    // Each corner of the box exactly once.
    let mut seen = 0u8;
    for [x, y, _] in corners {
        let bit = match ((at(x, x0), at(x, x1)), (at(y, y0), at(y, y1))) {
            ((true, false), (true, false)) => 1,
            ((true, false), (false, true)) => 2,
            ((false, true), (true, false)) => 4,
            ((false, true), (false, true)) => 8,
            _ => return None,
        };
        seen |= bit;
    }
    if seen != 15 {
        return None;
    }
    let half = F::from_f64(0.5);
    let (x, y, h) = ((x0 + x1) * half, (y0 + y1) * half, (h0 + h1) * half);
    let center = core::array::from_fn(|i| {
        let part = |v: [F; 3]| v.get(i).copied().unwrap_or(F::ZERO);
        x * part(t1) + y * part(t2) + h * part(n)
    });
    Some(Contact::Rectangle {
        center,
        orientation: Orientation::Normal(n),
        length: x1 - x0,
        width: y1 - y0,
        mu,
    })
}

/// Bit `i` of a set of points (none past [`MAX_POINTS`]).
fn point_bit(i: usize) -> u32 {
    u32::try_from(i)
        .ok()
        .and_then(|i| 1u32.checked_shl(i))
        .unwrap_or(0)
}

/// The vertices of the convex hull of the points in `kind` (bits), all of
/// normal `n`, in their plane (Andrew's monotone chain): points on an edge
/// or inside are left out, to within rounding of the stance's size. All of
/// them if they are not coplanar or too few to leave one out.
fn planar_hull<F: Real>(all: &[([F; 3], [F; 3], F)], kind: u32, n: [F; 3]) -> u32 {
    if kind.count_ones() < 3 {
        return kind;
    }
    let (t1, t2) = tangents(n);
    // The kind's points by index (a byte each, their plane coordinates
    // recomputed where needed: the stack budgets are tight).
    let mut at = [0u8; MAX_POINTS];
    let mut len = 0;
    let (mut low, mut high, mut size) = (F::ZERO, F::ZERO, F::ONE);
    for (i, (p, _, _)) in all.iter().enumerate() {
        let (Ok(index), true) = (u8::try_from(i), kind & point_bit(i) != 0) else {
            continue;
        };
        let height = dot3(*p, n);
        (low, high) = if len == 0 {
            (height, height)
        } else {
            (low.min(height), high.max(height))
        };
        size = size.max(norm3(*p));
        if let Some(slot) = at.get_mut(len) {
            *slot = index;
            len += 1;
        }
    }
    // Rounding of coordinates of this size, with room to spare.
    let tolerance = F::from_f64(64.0) * F::EPSILON * size;
    if greater(high - low, tolerance) {
        return kind;
    }
    let Some(at) = at.get_mut(..len) else {
        return kind;
    };
    let xy = |i: u8| {
        all.get(usize::from(i))
            .map(|(p, _, _)| (dot3(*p, t1), dot3(*p, t2)))
    };
    // Insertion sort by (x, y), x equal to within rounding counting as
    // equal: a few dozen points at most. The chain below starts and ends
    // at the first and last point, which must be corners; sorted on exact
    // x, a point inside an edge across x (two feet side by side on a
    // slope, their corners' x a rounding apart) could come first and a
    // true corner be dropped.
    for k in 1..at.len() {
        let mut j = k;
        while j > 0 {
            let (Some(a), Some(b)) = (at.get(j - 1), at.get(j)) else {
                break;
            };
            let (Some(a), Some(b)) = (xy(*a), xy(*b)) else {
                break;
            };
            let same_x = !greater((a.0 - b.0).abs(), tolerance);
            if (!same_x && a.0 < b.0) || (same_x && a.1 <= b.1) {
                break;
            }
            if let Some([a, b]) = at.get_mut(j - 1..=j) {
                core::mem::swap(a, b);
            }
            j -= 1;
        }
    }
    let at: &[u8] = at;
    // `b` turns left of `o -> a` by more than rounding (an area of
    // `tolerance * size`).
    let left = |o: u8, a: u8, b: u8| match (xy(o), xy(a), xy(b)) {
        (Some(o), Some(a), Some(b)) => {
            let cross = (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
            greater(cross, tolerance * size)
        }
        _ => true,
    };
    let mut hull = 0u32;
    // Lower chain left to right, then upper chain right to left.
    for forward in [true, false] {
        let mut chain = [0u8; MAX_POINTS];
        let mut top = 0;
        for k in 0..at.len() {
            let position = if forward { k } else { at.len() - 1 - k };
            let Some(&q) = at.get(position) else { break };
            while top >= 2 {
                match (chain.get(top - 2), chain.get(top - 1)) {
                    (Some(&o), Some(&a)) if !left(o, a, q) => top -= 1,
                    _ => break,
                }
            }
            if let Some(slot) = chain.get_mut(top) {
                *slot = q;
                top += 1;
            }
        }
        for i in chain.iter().take(top) {
            hull |= point_bit(usize::from(*i));
        }
    }
    hull
}

/// Moves the generators of the points in `keep` (four each) to the front,
/// in order, and those of the others behind them: the double description
/// reads the front, the check of its answer all of them. Returns how many
/// are in front.
pub(crate) fn front_generators<F: Real>(generators: &mut Generators<F>, keep: u32) -> usize {
    let columns = generators.columns.as_mut_slice();
    let mut front = 0;
    for point in 0..columns.len() / 4 {
        if keep & point_bit(point) == 0 {
            continue;
        }
        // Rotating the block into place keeps both groups in order.
        match columns.get_mut(front..4 * point + 4) {
            Some(span) if span.len() >= 4 => span.rotate_right(4),
            _ => return front,
        }
        front += 4;
    }
    front
}

/// The generators `[u_j; p x u_j]` of every point's inscribed 4-sided
/// pyramid, `u_j = normalise(n + mu (sin t_j t1 + cos t_j t2))`,
/// `t_j = pi/4 + j pi/2`.
pub fn generators<F: Real>(points: &ContactPoints<F>) -> Generators<F> {
    let mut out = Generators::new();
    list_generators(points, &mut out);
    out
}

/// [`generators`] into `out`.
pub(crate) fn list_generators<F: Real>(points: &ContactPoints<F>, out: &mut Generators<F>) {
    out.columns.clear();
    let s = F::from_f64(core::f64::consts::FRAC_1_SQRT_2);
    // (sin t_j, cos t_j) for t_j = pi/4, 3pi/4, 5pi/4, 7pi/4.
    let angles = [(s, s), (s, -s), (-s, -s), (-s, s)];
    for (p, n, mu) in points.as_slice() {
        let (t1, t2) = tangents(*n);
        for (sin, cos) in angles {
            let u = add(*n, scale(add(scale(t1, sin), scale(t2, cos)), *mu));
            let u = scale(u, F::ONE / norm3(u));
            let m = cross(*p, u);
            // Four per point and at most MAX_POINTS points: always fits.
            let _ = out.columns.push([u[0], u[1], u[2], m[0], m[1], m[2]]);
        }
    }
}

#[cfg(test)]
mod tests;
