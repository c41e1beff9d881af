//! Tiny dense linear algebra on `N x N` arrays (N <= 6 in practice), as the
//! QP needs it: Cholesky factorisation of a leading `q x q` block and the
//! triangular solves. Hand-written because the sizes are fixed and tiny and
//! the kernel must not panic: every access goes through `get`, and any
//! failure (not positive definite, index out of range) is `None`.

use crate::real::Real;

/// `a > b`, false when either is NaN (so `!greater(a, b)` catches NaN too).
#[inline(always)]
pub(crate) fn greater<F: PartialOrd>(a: F, b: F) -> bool {
    a.partial_cmp(&b) == Some(core::cmp::Ordering::Greater)
}

/// `a[i][j]`, or `None` out of range.
#[inline(always)]
pub(crate) fn at<F: Copy, const N: usize>(a: &[[F; N]; N], i: usize, j: usize) -> Option<F> {
    a.get(i).and_then(|row| row.get(j)).copied()
}

/// Sets `a[i][j]`; `None` out of range.
#[inline(always)]
pub(crate) fn set<F, const N: usize>(a: &mut [[F; N]; N], i: usize, j: usize, v: F) -> Option<()> {
    *a.get_mut(i)?.get_mut(j)? = v;
    Some(())
}

/// `u . v`
#[inline(always)]
pub(crate) fn dot<F: Real, const N: usize>(u: &[F; N], v: &[F; N]) -> F {
    u.iter().zip(v).fold(F::ZERO, |acc, (a, b)| acc + *a * *b)
}

/// Lower-triangular `L` with `L L^T = A` on the leading `q x q` block, or
/// `None` when that block is not positive definite (pivot below `tiny`).
pub(crate) fn cholesky<F: Real, const N: usize>(
    a: &[[F; N]; N],
    q: usize,
    tiny: F,
) -> Option<[[F; N]; N]> {
    let mut l = [[F::ZERO; N]; N];
    for i in 0..q {
        for j in 0..=i {
            let mut sum = at(a, i, j)?;
            for k in 0..j {
                sum -= at(&l, i, k)? * at(&l, j, k)?;
            }
            if i == j {
                if !greater(sum, tiny) {
                    return None;
                }
                set(&mut l, i, i, sum.sqrt())?;
            } else {
                let pivot = at(&l, j, j)?;
                set(&mut l, i, j, sum / pivot)?;
            }
        }
    }
    Some(l)
}

/// `L^-1 b` on the leading `q` entries, `L` lower triangular.
pub(crate) fn forward<F: Real, const N: usize>(
    l: &[[F; N]; N],
    q: usize,
    b: &[F; N],
) -> Option<[F; N]> {
    let mut y = [F::ZERO; N];
    for i in 0..q {
        let mut sum = *b.get(i)?;
        for k in 0..i {
            sum -= at(l, i, k)? * *y.get(k)?;
        }
        *y.get_mut(i)? = sum / at(l, i, i)?;
    }
    Some(y)
}

/// `L^-T b` on the leading `q` entries, `L` lower triangular.
pub(crate) fn backward<F: Real, const N: usize>(
    l: &[[F; N]; N],
    q: usize,
    b: &[F; N],
) -> Option<[F; N]> {
    let mut x = [F::ZERO; N];
    for i in (0..q).rev() {
        let mut sum = *b.get(i)?;
        for k in i + 1..q {
            sum -= at(l, k, i)? * *x.get(k)?;
        }
        *x.get_mut(i)? = sum / at(l, i, i)?;
    }
    Some(x)
}

/// Solves `L L^T x = b` on the leading `q` entries (the rest are zero).
pub(crate) fn cholesky_solve<F: Real, const N: usize>(
    l: &[[F; N]; N],
    q: usize,
    b: &[F; N],
) -> Option<[F; N]> {
    backward(l, q, &forward(l, q, b)?)
}

/// `s.swap(i, j)` for `i <= j`, `None` out of bounds: no panic path, which
/// `<[T]>::swap` keeps wherever the optimiser cannot bound the indices.
fn swap<T>(s: &mut [T], i: usize, j: usize) -> Option<()> {
    if i == j {
        return s.get(i).map(|_| ());
    }
    let (head, tail) = s.split_at_mut_checked(j)?;
    core::mem::swap(head.get_mut(i)?, tail.first_mut()?);
    Some(())
}

/// `P A = L U` by Gaussian elimination with partial pivoting, stored in
/// one matrix (`U` on and above the diagonal, `L`'s multipliers below it)
/// with the row order; factor once, solve with [`Lu::solve`] as often as
/// needed.
pub(crate) struct Lu<F, const N: usize> {
    m: [[F; N]; N],
    order: [usize; N],
}

impl<F: Real, const N: usize> Lu<F, N> {
    /// The factors of `a`, or `None` when a pivot is below `tiny` (singular).
    pub(crate) fn new(a: &[[F; N]; N], tiny: F) -> Option<Self> {
        let mut m = *a;
        let mut order = [0usize; N];
        for (i, o) in order.iter_mut().enumerate() {
            *o = i;
        }
        for col in 0..N {
            let mut pivot = col;
            for row in col + 1..N {
                if at(&m, row, col)?.abs() > at(&m, pivot, col)?.abs() {
                    pivot = row;
                }
            }
            if !greater(at(&m, pivot, col)?.abs(), tiny) {
                return None;
            }
            swap(&mut m, col, pivot)?;
            swap(&mut order, col, pivot)?;
            // Rows below the pivot row, eliminated with it (slices instead
            // of an index check per entry).
            let (done, below) = m.split_at_mut(col + 1);
            let pivot_row = done.last()?;
            let diag = *pivot_row.get(col)?;
            for row in below {
                let factor = *row.get(col)? / diag;
                *row.get_mut(col)? = factor;
                let (Some(rest), Some(pivot_rest)) =
                    (row.get_mut(col + 1..), pivot_row.get(col + 1..))
                else {
                    return None;
                };
                for (v, p) in rest.iter_mut().zip(pivot_rest) {
                    *v -= factor * *p;
                }
            }
        }
        Some(Lu { m, order })
    }

    /// `A^-1 b`.
    pub(crate) fn solve(&self, b: &[F; N]) -> Option<[F; N]> {
        let mut x = [F::ZERO; N];
        for (xi, &o) in x.iter_mut().zip(&self.order) {
            *xi = *b.get(o)?;
        }
        for row in 1..N {
            let mut sum = *x.get(row)?;
            for k in 0..row {
                sum -= at(&self.m, row, k)? * *x.get(k)?;
            }
            *x.get_mut(row)? = sum;
        }
        for row in (0..N).rev() {
            let mut sum = *x.get(row)?;
            for k in row + 1..N {
                sum -= at(&self.m, row, k)? * *x.get(k)?;
            }
            *x.get_mut(row)? = sum / at(&self.m, row, row)?;
        }
        Some(x)
    }
}

/// Solves the square system `A x = b` by Gaussian elimination with partial
/// pivoting; `None` when a pivot is below `tiny` (singular).
pub(crate) fn solve_square<F: Real, const N: usize>(
    a: &[[F; N]; N],
    b: &[F; N],
    tiny: F,
) -> Option<[F; N]> {
    Lu::new(a, tiny)?.solve(b)
}

#[cfg(test)]
mod tests {
    #[test]
    fn gaussian_elimination_with_pivoting() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let x = solve_square(&a, &[3.0, 2.0, 4.0], 1e-12).unwrap();
        for (row, b) in a.iter().zip([3.0, 2.0, 4.0]) {
            assert!((dot(row, &x) - b).abs() < 1e-12);
        }
        assert!(solve_square(&[[1.0, 2.0], [2.0, 4.0]], &[1.0, 1.0], 1e-12).is_none());
    }

    use super::*;

    #[test]
    fn cholesky_solves_a_small_spd_system() {
        let a = [[4.0, 2.0, 0.6], [2.0, 5.0, 1.0], [0.6, 1.0, 3.0]];
        let l = cholesky(&a, 3, 1e-12).unwrap();
        let x = cholesky_solve(&l, 3, &[1.0, 2.0, 3.0]).unwrap();
        for (row, b) in a.iter().zip([1.0, 2.0, 3.0]) {
            assert!((dot(row, &x) - b).abs() < 1e-12);
        }
    }

    #[test]
    fn indefinite_and_leading_blocks() {
        let a = [[1.0, 2.0], [2.0, 1.0]];
        assert!(cholesky(&a, 2, 1e-12).is_none());
        let l = cholesky(&a, 1, 1e-12).unwrap();
        assert_eq!(cholesky_solve(&l, 1, &[3.0, 9.0]).unwrap(), [3.0, 0.0]);
    }
}
