//! The rows a QP reads ([`RowSet`]), by index or in one fast pass for the
//! most violated ([`Scan`]); dense rows as one such set.

use super::dense::dot;
use crate::real::Real;

/// The rows `n_j^T x <= b_j` a QP reads, by index. Lets callers present
/// rows without copying them (the margin problem appends a column).
pub trait RowSet<F, const N: usize> {
    /// Number of rows.
    fn count(&self) -> usize;
    /// Row `j` and its right-hand side.
    fn row(&self, j: usize) -> Option<([F; N], F)>;
    /// The most violated row at `x` (beyond `tolerance`, the first of
    /// equals) and the largest `n_j^T x - b_j` (at least 0); `None` if a
    /// violation is not finite. The QP's one pass over the rows per step:
    /// an implementation over contiguous storage overrides it with a loop
    /// the compiler can keep tight.
    fn scan(&self, x: &[F; N], tolerance: F) -> Option<Scan<F>>
    where
        F: Real,
    {
        let mut scan = Scan::new();
        for j in 0..self.count() {
            let (n, b) = self.row(j)?;
            scan.offer(j, dot(&n, x) - b, tolerance)?;
        }
        Some(scan)
    }
}

/// What one pass over the rows found (see [`RowSet::scan`]).
#[derive(Clone, Copy, Debug)]
pub struct Scan<F> {
    /// The most violated row, if any is violated beyond the tolerance (its
    /// violation is `largest`).
    pub most_violated: Option<usize>,
    /// The largest violation over all rows (at least 0).
    pub largest: F,
}

impl<F: Real> Scan<F> {
    /// Nothing seen yet.
    pub fn new() -> Self {
        Scan {
            most_violated: None,
            largest: F::ZERO,
        }
    }

    /// Takes row `j` with violation `v` into account; `None` if `v` is not
    /// finite.
    #[inline(always)]
    pub fn offer(&mut self, j: usize, v: F, tolerance: F) -> Option<()> {
        if !v.is_finite() {
            return None;
        }
        // The most violated row is the one of the largest violation, if
        // that is beyond the tolerance (the first of equals: strict `>`).
        if v > self.largest {
            self.largest = v;
            if v > tolerance {
                self.most_violated = Some(j);
            }
        }
        Some(())
    }
}

/// [`RowSet::scan`] over violations `n_j^T x - b_j` given four rows at a
/// time (`quads`, rows `4 k .. 4 k + 4`) and then the last few (`tail`).
///
/// Each of the four lanes keeps its own largest violation and where it is,
/// so that no comparison waits for the previous row's (one running maximum
/// made every row wait for the last), and a quad is computed in registers
/// (the compiler vectorises it). Finiteness is checked once at the end.
/// The lanes' answers merge to what one pass in order finds: the largest,
/// the first of equals.
pub(crate) fn scan_quads<F: Real>(
    quads: impl Iterator<Item = [F; 4]>,
    tail: impl Iterator<Item = F>,
    tolerance: F,
) -> Option<Scan<F>> {
    let mut best = [F::ZERO; 4];
    let mut at = [0usize; 4];
    let mut finite = true;
    let mut count = 0;
    for (k, quad) in quads.enumerate() {
        for (lane, ((v, b), a)) in quad.iter().zip(&mut best).zip(&mut at).enumerate() {
            finite &= v.is_finite();
            if *v > *b {
                (*b, *a) = (*v, 4 * k + lane);
            }
        }
        count = 4 * k + 4;
    }
    if !finite {
        return None;
    }
    let mut scan = Scan::new();
    let mut first = usize::MAX;
    for (v, j) in best.iter().zip(at) {
        if *v > scan.largest || (*v == scan.largest && *v > F::ZERO && j < first) {
            (scan.largest, first) = (*v, j);
        }
    }
    if scan.largest > tolerance {
        scan.most_violated = Some(first);
    }
    for (j, v) in tail.enumerate() {
        scan.offer(count + j, v, tolerance)?;
    }
    Some(scan)
}

/// A chunk of `chunks_exact(4)` as an array.
#[inline(always)]
fn four<T>(chunk: &[T]) -> Option<&[T; 4]> {
    <&[T; 4]>::try_from(chunk).ok()
}

/// The violations of a quad that could not be read (a chunk of
/// `chunks_exact(4)` always can): not finite, so the scan reports a
/// breakdown instead of skipping rows and misnumbering the rest.
fn unreadable<F: Real>() -> [F; 4] {
    [F::from_f64(f64::NAN); 4]
}

/// `v[start..]`, empty past the end.
fn from<T>(v: &[T], start: usize) -> &[T] {
    v.get(start..).unwrap_or(&[])
}

/// [`scan_quads`] over rows stored column by column.
pub(crate) fn scan_columns<F: Real>(
    [a, b, c]: [&[F]; 3],
    rhs: &[F],
    x: &[F; 3],
    tolerance: F,
) -> Option<Scan<F>> {
    let count = a.len().min(b.len()).min(c.len()).min(rhs.len());
    let whole = count / 4 * 4;
    let (a, b, c, r) = (
        a.get(..count)?,
        b.get(..count)?,
        c.get(..count)?,
        rhs.get(..count)?,
    );
    let quads = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .zip(c.chunks_exact(4))
        .zip(r.chunks_exact(4))
        .map(
            |(((a, b), c), r)| match (four(a), four(b), four(c), four(r)) {
                (Some(a), Some(b), Some(c), Some(r)) => core::array::from_fn(|k| {
                    let at = |v: &[F; 4]| v.get(k).copied().unwrap_or(F::ZERO);
                    at(a) * x[0] + at(b) * x[1] + at(c) * x[2] - at(r)
                }),
                _ => unreadable(),
            },
        );
    let tail = from(a, whole)
        .iter()
        .zip(from(b, whole))
        .zip(from(c, whole))
        .zip(from(r, whole))
        .map(|(((a, b), c), r)| *a * x[0] + *b * x[1] + *c * x[2] - *r);
    scan_quads(quads, tail, tolerance)
}

impl<F: Real> Default for Scan<F> {
    fn default() -> Self {
        Self::new()
    }
}

/// Rows stored as two slices of equal length (the shorter one decides).
#[derive(Clone, Copy, Debug)]
pub struct DenseRows<'a, F, const N: usize> {
    /// `n_j`.
    pub rows: &'a [[F; N]],
    /// `b_j`.
    pub rhs: &'a [F],
}

impl<F: Real, const N: usize> RowSet<F, N> for DenseRows<'_, F, N> {
    fn count(&self) -> usize {
        self.rows.len().min(self.rhs.len())
    }
    fn row(&self, j: usize) -> Option<([F; N], F)> {
        Some((*self.rows.get(j)?, *self.rhs.get(j)?))
    }
    fn scan(&self, x: &[F; N], tolerance: F) -> Option<Scan<F>> {
        let count = self.count();
        let whole = count / 4 * 4;
        let (rows, rhs) = (self.rows.get(..count)?, self.rhs.get(..count)?);
        let quads =
            rows.chunks_exact(4)
                .zip(rhs.chunks_exact(4))
                .map(|(n, b)| match (four(n), four(b)) {
                    (Some(n), Some(b)) => core::array::from_fn(|k| match (n.get(k), b.get(k)) {
                        (Some(n), Some(b)) => dot(n, x) - *b,
                        _ => F::ZERO,
                    }),
                    _ => unreadable(),
                });
        let tail = rows.get(whole..)?.iter().zip(rhs.get(whole..)?);
        scan_quads(quads, tail.map(|(n, b)| dot(n, x) - *b), tolerance)
    }
}
