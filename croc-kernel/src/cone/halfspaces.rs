//! The rows of a cone, `H w <= 0`: their storage, the soundness check
//! against the generators (no row cuts one off), and their canonical
//! order.

use super::ConeError;
use crate::real::{largest_abs, Real};
use crate::solver::dense::{dot, greater};

/// Rows `H w <= 0` of a cone, unit norm, in lexicographic order.
#[derive(Clone, Debug)]
pub struct HalfSpaces<F, const ROWS: usize> {
    pub(super) rows: heapless::Vec<[F; 6], ROWS>,
    /// Dimension of the cone (6 when full-dimensional).
    pub dimension: usize,
    /// How many of the rows are facets; the rest come in pairs `c, -c`
    /// that confine a lower-dimensional cone to its span.
    pub facets: usize,
    /// Most rays the double description held at once (size `RAYS` from it);
    /// 0 for the closed form.
    pub peak_rays: usize,
}

/// Bytes of a [`HalfSpaces`] holding `rows` rows (to within alignment
/// padding), for a row count known only at run time.
pub const fn half_spaces_bytes<F: Real>(rows: usize) -> usize {
    core::mem::size_of::<HalfSpaces<F, 0>>()
        .saturating_add(rows.saturating_mul(core::mem::size_of::<[F; 6]>()))
}

impl<F: Real, const ROWS: usize> HalfSpaces<F, ROWS> {
    /// No rows (a `const fn`: it can be a `static`).
    pub const fn new() -> Self {
        HalfSpaces {
            rows: heapless::Vec::new(),
            dimension: 0,
            facets: 0,
            peak_rays: 0,
        }
    }

    /// The rows.
    pub fn rows(&self) -> &[[F; 6]] {
        self.rows.as_slice()
    }

    /// Empties it (the storage is kept as it is).
    pub(crate) fn clear(&mut self) {
        self.rows.clear();
        self.dimension = 0;
        self.facets = 0;
        self.peak_rays = 0;
    }

    /// Replaces the content with `rows`, all facets of a `dimension`-D cone.
    pub(crate) fn set_facets(
        &mut self,
        rows: &[[F; 6]],
        dimension: usize,
    ) -> Result<(), ConeError> {
        self.clear();
        for row in rows {
            self.push(*row)?;
        }
        self.facets = self.rows.len();
        self.dimension = dimension;
        Ok(())
    }

    pub(super) fn push(&mut self, row: [F; 6]) -> Result<(), ConeError> {
        self.rows.push(row).map_err(|_| ConeError::TooManyFacets {
            capacity: ROWS,
            needed: ROWS + 1,
        })
    }
}

impl<F: Real, const ROWS: usize> Default for HalfSpaces<F, ROWS> {
    fn default() -> Self {
        Self::new()
    }
}

/// `v / |v|`, or `None` for a zero or non-finite `v`. When `|v|^2`
/// overflows or underflows (entries beyond 1e154, or 1e19 in f32, or tiny
/// ones), `v` is scaled by its largest entry first, so that such a vector
/// is a direction like any other; otherwise the plain formula, whose
/// rounding every cone so far was computed with.
pub(crate) fn unit<F: Real>(v: [F; 6]) -> Option<[F; 6]> {
    if !v.iter().all(|x| x.is_finite()) {
        return None;
    }
    let n = dot(&v, &v).sqrt();
    if greater(n, F::EPSILON) && n.is_finite() {
        return Some(v.map(|x| x / n));
    }
    let largest = largest_abs(v);
    if !greater(largest, F::ZERO) {
        return None;
    }
    let w = v.map(|x| x / largest);
    let n = dot(&w, &w).sqrt();
    if greater(n, F::ZERO) && n.is_finite() {
        Some(w.map(|x| x / n))
    } else {
        None
    }
}

/// Every generator (normalised) satisfies every row to four times
/// [`Real::DEGENERACY`] (a generator that close to a facet counts as on it,
/// so a row may cut it by about that much) or `sqrt(eps)`, whichever is
/// larger (2.4e-5 in f64, 3.5e-4 in f32), or [`ConeError::Numerical`]. On
/// nearly degenerate stances (a friction coefficient of 0.003, in f32) the
/// double description can misjudge which generators a ray is tight on and
/// return rows that cut generators off; this check turns such a cone into
/// an error instead of a wrong answer.
pub(crate) fn verify<F: Real>(rows: &[[F; 6]], generators: &[[F; 6]]) -> Result<(), ConeError> {
    let tol = (F::from_f64(4.0) * F::DEGENERACY).max(F::EPSILON.sqrt());
    // Every row against every generator, without a branch per pair (a cone
    // that passes reads them all anyway). Rows and unit generators are
    // finite, so one comparison per pair decides (a NaN fails it too).
    // Four generators at a time, laid out by coordinate, so that each
    // entry of a row multiplies four of them side by side.
    let mut outside = !rows.iter().flatten().all(|x| x.is_finite());
    let mut units = generators.iter().filter_map(|g| unit(*g)).peekable();
    while units.peek().is_some() {
        let mut lanes = [[F::ZERO; 4]; 6];
        for lane in 0..4 {
            let Some(u) = units.next() else { break };
            for (column, x) in lanes.iter_mut().zip(u) {
                if let Some(slot) = column.get_mut(lane) {
                    *slot = x;
                }
            }
        }
        // Unused lanes stay zero: a product of 0, inside every row.
        for row in rows {
            let mut v = [F::ZERO; 4];
            for (x, column) in row.iter().zip(&lanes) {
                for (vk, c) in v.iter_mut().zip(column) {
                    *vk += *x * *c;
                }
            }
            for vk in v {
                // Not `vk > tol`: a NaN must fail too (and this form
                // compiles to one vector comparison).
                #[allow(clippy::neg_cmp_op_on_partial_ord)]
                {
                    outside |= !(vk <= tol);
                }
            }
        }
    }
    if outside {
        Err(ConeError::Numerical)
    } else {
        Ok(())
    }
}

/// Sorts rows into [`lexicographic`] order, in place: insertion sort over
/// shrinking gaps (Shell's method, Ciura's gaps), so a few hundred rows
/// take a few thousand comparisons, not tens of thousands. Rows that
/// compare equal are equal in every entry but the sign of zero (and NaN
/// payloads), so the order of equals is of no consequence.
///
/// Written here because `core`'s sorts keep a panic path
/// (`panic_on_ord_violation`, for comparators that are not total orders)
/// that the optimiser cannot remove even when the order is total, and the
/// kernel must link with no reachable panic.
pub(crate) fn sort_rows<F: Real>(rows: &mut [[F; 6]]) {
    const GAPS: [usize; 8] = [701, 301, 132, 57, 23, 10, 4, 1];
    for gap in GAPS {
        for i in gap..rows.len() {
            // Row `i` held aside while the greater ones `gap` apart move up.
            let Some(held) = rows.get(i).copied() else {
                break;
            };
            let mut j = i;
            while j >= gap {
                let Some(before) = rows.get(j - gap).copied() else {
                    break;
                };
                if before_or_equal(&before, &held) {
                    break;
                }
                if let Some(slot) = rows.get_mut(j) {
                    *slot = before;
                }
                j -= gap;
            }
            if let Some(slot) = rows.get_mut(j) {
                *slot = held;
            }
        }
    }
}

/// `a <= b` in [`lexicographic`] order, decided on the first entries where
/// they differ as numbers (nearly always), by the full order otherwise.
#[inline(always)]
fn before_or_equal<F: Real>(a: &[F; 6], b: &[F; 6]) -> bool {
    if a[0] < b[0] {
        true
    } else if a[0] > b[0] {
        false
    } else {
        lexicographic(a, b) != core::cmp::Ordering::Greater
    }
}

/// Lexicographic order on rows, a total order even with NaN entries (they
/// sort after every number, equal to each other). Numbers compare as
/// `partial_cmp` does (`-0 = 0`).
pub(crate) fn lexicographic<F: Real>(a: &[F; 6], b: &[F; 6]) -> core::cmp::Ordering {
    use core::cmp::Ordering;
    for (x, y) in a.iter().zip(b) {
        let order = match (x.partial_cmp(x).is_none(), y.partial_cmp(y).is_none()) {
            (false, false) => x.partial_cmp(y).unwrap_or(Ordering::Equal),
            (true, true) => Ordering::Equal,
            (true, false) => Ordering::Greater,
            (false, true) => Ordering::Less,
        };
        if order != Ordering::Equal {
            return order;
        }
    }
    Ordering::Equal
}

#[cfg(test)]
mod tests {
    use super::{lexicographic, sort_rows, verify};
    use crate::cone::ConeError;
    use core::cmp::Ordering;

    /// A row that cuts a generator off (beyond `verify`'s tolerance) makes
    /// the cone an error; generators on or inside the rows do not.
    #[test]
    fn rows_cutting_a_generator_are_an_error() {
        let rows = [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]];
        let inside = [
            [0.0, 0.0, 2.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ];
        assert_eq!(verify(&rows, &inside), Ok(()));
        let outside = [
            [0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -1e-3, 1.0, 0.0, 0.0],
        ];
        assert_eq!(verify(&rows, &outside), Err(ConeError::Numerical));
        let rows32 = [[0.0f32, 0.0, -1.0, 0.0, 0.0, 0.0]];
        assert_eq!(verify(&rows32, &[[0.0, 0.0, -1e-4, 1.0, 0.0, 0.0]]), Ok(()));
        assert_eq!(
            verify(&rows32, &[[0.0, 0.0, -1e-3, 1.0, 0.0, 0.0]]),
            Err(ConeError::Numerical)
        );
    }

    /// NaN entries give a total order: consistent on every triple, so
    /// sorting never sees a contradiction.
    #[test]
    fn lexicographic_is_total_with_nan() {
        let n = f64::NAN;
        let rows = [
            [n, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [2.0, -1.0, 0.0, 0.0, 0.0, 0.0],
            [n, 3.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, n, 0.0, 0.0, 0.0, 0.0],
            [-0.0, 2.0, n, 0.0, 0.0, 0.0],
            [n, n, n, n, n, n],
        ];
        for a in &rows {
            assert_eq!(lexicographic(a, a), Ordering::Equal);
            for b in &rows {
                assert_eq!(lexicographic(a, b), lexicographic(b, a).reverse());
                for c in &rows {
                    if lexicographic(a, b) != Ordering::Greater
                        && lexicographic(b, c) != Ordering::Greater
                    {
                        assert_ne!(lexicographic(a, c), Ordering::Greater, "{a:?} {b:?} {c:?}");
                    }
                }
            }
        }
        let mut many: [[f64; 6]; 70] = core::array::from_fn(|i| rows[(i * 5) % rows.len()]);
        let mut reference = many;
        sort_rows(&mut many);
        for w in many.windows(2) {
            assert_ne!(lexicographic(&w[0], &w[1]), Ordering::Greater);
        }
        // The same rows as core's sort gives, in an order equal row for row.
        reference.sort_by(lexicographic);
        assert!(many
            .iter()
            .zip(&reference)
            .all(|(a, b)| lexicographic(a, b) == Ordering::Equal));
    }
}
