//! Certificates of infeasibility: a Farkas combination of at most `N + 1`
//! rows, recomputed and checked on the rows, and how far it reaches.

use super::dense::greater;
use super::rowset::RowSet;
use crate::real::{largest_abs, Real};

/// A Farkas certificate of infeasibility: weights `u >= 0` (summing to 1)
/// on at most `N + 1` rows with `sum u_j n_j ~ 0` and `sum u_j b_j < 0`.
/// No `x` can satisfy those rows, since it would give `0 <= sum u_j b_j < 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Certificate<F, const K: usize> {
    pub(super) len: usize,
    pub(super) rows: [usize; K],
    pub(super) weights: [F; K],
}

impl<F: Real, const K: usize> Certificate<F, K> {
    /// The `(row index, weight)` pairs.
    pub fn terms(&self) -> impl Iterator<Item = (usize, F)> + '_ {
        self.rows
            .iter()
            .copied()
            .zip(self.weights.iter().copied())
            .take(self.len)
    }

    /// `(sum u_j n_j, sum u_j b_j)` recomputed from the rows; `None` if a
    /// weight is negative or not finite, or a row is missing.
    pub fn combination<const N: usize>(&self, rows: &impl RowSet<F, N>) -> Option<([F; N], F)> {
        let c = self.combination_bounded(rows)?;
        Some((c.combo, c.gap))
    }

    /// [`Self::combination`] with the magnitudes that bound its rounding.
    pub fn combination_bounded<const N: usize>(
        &self,
        rows: &impl RowSet<F, N>,
    ) -> Option<Combination<F, N>> {
        let mut out = Combination {
            combo: [F::ZERO; N],
            gap: F::ZERO,
            magnitudes: [F::ZERO; N],
            gap_magnitude: F::ZERO,
            weight: F::ZERO,
        };
        for (j, u) in self.terms() {
            if !(greater(u, F::ZERO) || u == F::ZERO) {
                return None;
            }
            let (row, b) = rows.row(j)?;
            let terms = out.combo.iter_mut().zip(out.magnitudes.iter_mut()).zip(row);
            for ((c, m), n) in terms {
                *c += u * n;
                *m += (u * n).abs();
            }
            out.gap += u * b;
            out.gap_magnitude += (u * b).abs();
            out.weight += u;
        }
        Some(out)
    }

    /// `(|sum u_j n_j|_inf, sum u_j b_j)` recomputed from the rows: a valid
    /// certificate has the first near zero and the second clearly negative.
    pub fn evaluate<const N: usize>(&self, rows: &impl RowSet<F, N>) -> Option<(F, F)> {
        let (combo, gap) = self.combination(rows)?;
        Some((largest_abs(combo), gap))
    }

    /// Whether it proves infeasibility: residual `<= tolerance` and
    /// `sum u_j b_j < -tolerance`.
    pub fn verify<const N: usize>(&self, rows: &impl RowSet<F, N>, tolerance: F) -> bool {
        matches!(self.evaluate(rows), Some((r, g)) if r <= tolerance && g < -tolerance)
    }
}

/// A Farkas combination as computed in `F`, `c = sum u_j n_j` and `g =
/// sum u_j b_j`, with what bounds its rounding: the sums of the terms'
/// magnitudes, and the sum of the weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combination<F, const N: usize> {
    /// `c`.
    pub combo: [F; N],
    /// `g`.
    pub gap: F,
    /// `sum_j |u_j n_jk|`, entry by entry.
    pub magnitudes: [F; N],
    /// `sum_j |u_j b_j|`.
    pub gap_magnitude: F,
    /// `sum_j u_j` (1 up to rounding).
    pub weight: F,
}

impl<F: Real, const N: usize> Combination<F, N> {
    /// One row with weight 1: the sums are the row itself, exact.
    pub fn of_row(row: [F; N], rhs: F) -> Self {
        Combination {
            combo: row,
            gap: rhs,
            magnitudes: row.map(F::abs),
            gap_magnitude: rhs.abs(),
            weight: F::ONE,
        }
    }
}

/// The reach of a Farkas combination around `centre`, in a box whose
/// half-widths are `R widths`: the largest `R` such that no point of the
/// box satisfies the rows to `tolerance` (0 when `centre` itself is not
/// excluded), for the exact combination of the rows, not only the one
/// computed.
///
/// Every `x` satisfying the rows to `tolerance` has `c*^T x <= g* +
/// tolerance sum_j u_j` (`c*`, `g*`: the exact sums), while every `x` in
/// the box has `c*^T x >= c*^T centre - R sum_k |c*_k| widths_k`. So no
/// point of the box satisfies the rows when `g* - c*^T centre + tolerance
/// sum_j u_j + R sum_k |c*_k| widths_k < 0`. The computed sums are within
/// `gamma` times their terms' magnitudes of the exact ones, `gamma` = 16
/// eps (a sum of at most seven products is within 4 eps; the rest is room
/// for the arithmetic of this bound and for a wider re-evaluation): each
/// exact quantity is taken at its worst within that. In f32, where a
/// combination of unit rows is known only to about 1e-6, a gap that clears
/// the tolerance by 1e-5 reaches a few metres, not the hundreds a
/// cancellation to zero in f32 would claim. Rows that are inconsistent by
/// far reach billions of times a problem's size; two nearly antiparallel
/// rows, which meet only far away, reach as far as that.
pub fn reach<F: Real, const N: usize>(
    c: &Combination<F, N>,
    centre: &[F; N],
    widths: &[F; N],
    tolerance: F,
) -> F {
    let gamma = F::from_f64(16.0) * F::EPSILON;
    let entries = c
        .combo
        .iter()
        .zip(&c.magnitudes)
        .zip(centre.iter().zip(widths));
    let (mut at_centre, mut rounding, mut size) = (F::ZERO, gamma * c.gap_magnitude, F::ZERO);
    for ((ck, mk), (xk, wk)) in entries {
        at_centre += *ck * *xk;
        rounding += gamma * (ck.abs() + *mk) * xk.abs();
        size += (ck.abs() + gamma * *mk) * *wk;
    }
    let weight = c.weight * (F::ONE + gamma);
    let slack = c.gap - at_centre + tolerance * weight + rounding;
    let excludes_centre = slack < F::ZERO;
    if !excludes_centre {
        // (Also a NaN.)
        return F::ZERO;
    }
    if size == F::ZERO {
        F::from_f64(f64::INFINITY)
    } else {
        -slack / size * (F::ONE - gamma)
    }
}
