//! A dense dual active-set QP (Goldfarb & Idnani, 1983) for a handful of
//! unknowns and up to thousands of rows:
//!
//! ```text
//! minimise  1/2 x^T G x + a^T x   subject to   n_j^T x <= b_j,  j = 1..m
//! ```
//!
//! with `G` symmetric positive definite. Why this method: it starts from
//! the unconstrained minimum and adds the most violated row at a time, so
//! each iteration costs one pass over the rows plus an `N x N` solve; the
//! active set never holds more than `N` rows; it needs no feasible start
//! (no phase 1); and when the rows are inconsistent it stops with a Farkas
//! combination of at most `N + 1` rows, which is the certificate the kernel
//! returns. The work is bounded by `max_iterations`, each `O(m N + N^3)`.
//!
//! The active-set linear algebra is recomputed from `G^-1` at every step
//! instead of being updated (as the original QR-update scheme does): for
//! `N <= 6` that is at most a few hundred flops, simpler and just as
//! stable.

use super::dense::{at, backward, cholesky, cholesky_solve, dot, forward, greater, set};
use super::{Settings, Status};
use crate::real::{largest_abs, Real};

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

/// A Farkas certificate of infeasibility: weights `u >= 0` (summing to 1)
/// on at most `N + 1` rows with `sum u_j n_j ~ 0` and `sum u_j b_j < 0`.
/// No `x` can satisfy those rows, since it would give `0 <= sum u_j b_j < 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Certificate<F, const K: usize> {
    len: usize,
    rows: [usize; K],
    weights: [F; K],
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

/// The result of a solve. `K` is `N + 1` (certificate size).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QpSolution<F, const N: usize, const K: usize> {
    /// How the solve ended.
    pub status: Status,
    /// The minimiser (or last iterate).
    pub x: [F; N],
    /// The unconstrained minimiser `-G^-1 a`, where the dual method
    /// starts (zeros if `G` could not be factored): the centre of an
    /// infeasibility certificate's [`reach`].
    pub start: [F; N],
    /// `1/2 x^T G x + a^T x` at `x`.
    pub objective: F,
    /// Active-set steps taken.
    pub iterations: usize,
    /// Largest `n_j^T x - b_j` over all rows (<= tolerance when optimal).
    pub max_violation: F,
    /// For `Infeasible`: the combination of rows that proves it.
    pub certificate: Option<Certificate<F, K>>,
    /// Rows active at `x` (first `active_len` entries), for polishing.
    pub active: [usize; N],
    /// How many rows are active.
    pub active_len: usize,
}

/// The active set: at most `N` linearly independent rows and their multipliers.
struct Active<F, const N: usize> {
    len: usize,
    rows: [usize; N],
    normals: [[F; N]; N],
    rhs: [F; N],
    u: [F; N],
}

impl<F: Real, const N: usize> Active<F, N> {
    fn remove(&mut self, k: usize) {
        for i in k..self.len.saturating_sub(1) {
            if let (Some(&r), Some(&n), Some(&b), Some(&u)) = (
                self.rows.get(i + 1),
                self.normals.get(i + 1),
                self.rhs.get(i + 1),
                self.u.get(i + 1),
            ) {
                if let (Some(dr), Some(dn), Some(db), Some(du)) = (
                    self.rows.get_mut(i),
                    self.normals.get_mut(i),
                    self.rhs.get_mut(i),
                    self.u.get_mut(i),
                ) {
                    (*dr, *dn, *db, *du) = (r, n, b, u);
                }
            }
        }
        self.len = self.len.saturating_sub(1);
    }

    fn push(&mut self, row: usize, normal: [F; N], rhs: F, u: F) -> Option<()> {
        let i = self.len;
        *self.rows.get_mut(i)? = row;
        *self.normals.get_mut(i)? = normal;
        *self.rhs.get_mut(i)? = rhs;
        *self.u.get_mut(i)? = u;
        self.len += 1;
        Some(())
    }
}

fn mat_vec<F: Real, const N: usize>(m: &[[F; N]; N], v: &[F; N]) -> [F; N] {
    let mut out = [F::ZERO; N];
    for (o, row) in out.iter_mut().zip(m) {
        *o = dot(row, v);
    }
    out
}

/// Solves the QP over `rows`. `K` must be `N + 1` (the certificate size).
pub fn solve_qp<F: Real, const N: usize, const K: usize>(
    hessian: &[[F; N]; N],
    linear: &[F; N],
    rows: &impl RowSet<F, N>,
    settings: &Settings<F>,
) -> QpSolution<F, N, K> {
    solve_qp_from(hessian, linear, rows, settings, &[], F::ZERO)
}

/// [`solve_qp`], warm-started: the rows of `hints` (indices into `rows`,
/// typically those active at a neighbouring problem's answer) are taken
/// first, each one that is violated when its turn comes, before any pass
/// over every row for the most violated. The dual method may add any
/// violated row (it stays dual feasible and the objective grows), so the
/// answer is the cold one's to rounding: only the passes saved differ.
/// Out-of-range indices are skipped.
///
/// With `relax > 0` the rows are solved relaxed, every right-hand side
/// raised by `relax` (`n_j x <= b_j + relax`): the same rows and indices,
/// so a certificate names them as they are (its weights sum to 1, so its
/// gap on them is `relax` lower). A parameter, not a wrapping row set, so
/// that the solver is compiled once for the rows (a second copy of it was
/// 3.4 KB of a firmware's flash).
pub fn solve_qp_from<F: Real, const N: usize, const K: usize>(
    hessian: &[[F; N]; N],
    linear: &[F; N],
    rows: &impl RowSet<F, N>,
    settings: &Settings<F>,
    hints: &[usize],
    relax: F,
) -> QpSolution<F, N, K> {
    let mut out = QpSolution {
        status: Status::NumericalError,
        x: [F::ZERO; N],
        start: [F::ZERO; N],
        objective: F::ZERO,
        iterations: 0,
        max_violation: F::ZERO,
        certificate: None,
        active: [0; N],
        active_len: 0,
    };
    let relaxed = Relaxed { rows, relax };
    match run(hessian, linear, &relaxed, settings, hints, &mut out) {
        Some(status) => out.status = status,
        None => out.status = Status::NumericalError,
    }
    out.objective = F::from_f64(0.5) * dot(&out.x, &mat_vec(hessian, &out.x)) + dot(linear, &out.x);
    if out.status != Status::Feasible {
        // (A feasible exit measured it in its last scan, at the same x.)
        out.max_violation = (0..rows.count())
            .filter_map(|j| rows.row(j))
            .fold(F::ZERO, |m, (n, b)| m.max(dot(&n, &out.x) - b));
    }
    if !out.x.iter().all(|v| v.is_finite()) || !out.objective.is_finite() {
        out.status = Status::NumericalError;
    }
    out
}

fn run<F: Real, const N: usize, const K: usize>(
    hessian: &[[F; N]; N],
    linear: &[F; N],
    rows: &impl RowSet<F, N>,
    settings: &Settings<F>,
    hints: &[usize],
    out: &mut QpSolution<F, N, K>,
) -> Option<Status> {
    if K != N + 1 {
        return None;
    }
    let scale = largest_abs(hessian.iter().flatten().copied());
    if !greater(scale, F::ZERO) || !scale.is_finite() {
        return None;
    }
    let l = cholesky(hessian, N, scale * F::EPSILON)?;
    // G^-1, column by column (symmetric).
    let mut g_inv = [[F::ZERO; N]; N];
    for j in 0..N {
        let mut e = [F::ZERO; N];
        *e.get_mut(j)? = F::ONE;
        let col = cholesky_solve(&l, N, &e)?;
        for (i, v) in col.iter().enumerate() {
            set(&mut g_inv, i, j, *v)?;
        }
    }
    let mut x = mat_vec(&g_inv, linear).map(|v| -v);
    out.start = x;
    let mut active = Active::<F, N> {
        len: 0,
        rows: [0; N],
        normals: [[F::ZERO; N]; N],
        rhs: [F::ZERO; N],
        u: [F::ZERO; N],
    };
    let tol = settings.tolerance;
    let dependent = F::from_f64(100.0) * F::EPSILON;

    let mut hints = hints.iter();

    loop {
        // A hinted row violated at x, if one is left; else the most
        // violated row (one pass over all of them), and the largest
        // violation, which is the answer's when none is violated.
        let hinted = next_hint(&mut hints, rows, &active, &x, tol);
        let (p, (n_p, b_p)) = match hinted {
            Some(hint) => hint,
            None => {
                let scan = rows.scan(&x, tol)?;
                let Some(p) = scan.most_violated else {
                    out.x = x;
                    out.active_len = active.len;
                    out.active = active.rows;
                    out.max_violation = scan.largest;
                    return Some(Status::Feasible);
                };
                (p, rows.row(p)?)
            }
        };
        let mut u_p = F::ZERO;

        // Step 2: move until row p is tight, dropping rows whose multiplier hits zero.
        loop {
            if out.iterations >= settings.max_iterations {
                out.x = x;
                return Some(Status::IterationLimit);
            }
            out.iterations += 1;
            let q = active.len;
            // Work in the metric of G (G = L L^T, v~ = L^-1 v): orthonormalise
            // the active rows there (modified Gram-Schmidt, two passes) so that
            // r = (N^T G^-1 N)^-1 N^T G^-1 n_p comes from a triangular solve
            // on R, whose condition number is that of N~, not its square.
            let tp = forward(&l, N, &n_p)?;
            let mut qm = [[F::ZERO; N]; N];
            let mut rm = [[F::ZERO; N]; N];
            for k in 0..q {
                let mut v = forward(&l, N, active.normals.get(k)?)?;
                for _ in 0..2 {
                    for j in 0..k {
                        let qj = *qm.get(j)?;
                        let c = dot(&qj, &v);
                        let prior = at(&rm, j, k)?;
                        set(&mut rm, j, k, prior + c)?;
                        for (a, b) in v.iter_mut().zip(&qj) {
                            *a -= c * *b;
                        }
                    }
                }
                let norm = dot(&v, &v).sqrt();
                if !greater(norm, F::ZERO) {
                    return Some(Status::NumericalError);
                }
                set(&mut rm, k, k, norm)?;
                *qm.get_mut(k)? = v.map(|a| a / norm);
            }
            let mut residual = tp;
            let mut c = [F::ZERO; N];
            for _ in 0..2 {
                for j in 0..q {
                    let qj = *qm.get(j)?;
                    let cj = dot(&qj, &residual);
                    *c.get_mut(j)? += cj;
                    for (a, b) in residual.iter_mut().zip(&qj) {
                        *a -= cj * *b;
                    }
                }
            }
            let mut r = [F::ZERO; N];
            for k in (0..q).rev() {
                let mut sum = *c.get(k)?;
                for j in k + 1..q {
                    sum -= at(&rm, k, j)? * *r.get(j)?;
                }
                *r.get_mut(k)? = sum / at(&rm, k, k)?;
            }
            // z = -G^-1 (n_p - N r) = -L^-T residual: the primal direction.
            let z = backward(&l, N, &residual)?.map(|v| -v);
            let descent = dot(&residual, &residual); // = -n_p . z >= 0
                                                     // With N independent rows active, n_p lies in their span: z = 0.
            let primal_zero = q >= N || !greater(descent, dependent * dot(&tp, &tp));

            // Partial step: the first active multiplier to reach zero.
            let mut partial: Option<(usize, F)> = None;
            for i in 0..q {
                let ri = *r.get(i)?;
                if ri > F::ZERO {
                    let t = *active.u.get(i)? / ri;
                    if partial.is_none_or(|(_, best)| t < best) {
                        partial = Some((i, t));
                    }
                }
            }
            let violation = dot(&n_p, &x) - b_p;
            // Numerically dependent on the active rows, but not in exact
            // arithmetic (a nearly antiparallel row): if the combination
            // does not cancel to the tolerance, it proves little, and the
            // step (long, along a direction known to a few digits) may
            // still lead to the rows that prove it.
            let stepping = primal_zero
                && q < N
                && partial.is_none()
                && greater(descent, F::ZERO)
                && !cancels(&active, &r, &n_p, tol);
            let full = if primal_zero && !stepping {
                None
            } else {
                Some(violation / descent)
            };

            match (full, partial) {
                (None, None) => {
                    // n_p = N r with r <= 0: the rows in the set and p are inconsistent.
                    out.x = x;
                    out.certificate = Some(certificate(&active, &r, p)?);
                    return Some(Status::Infeasible);
                }
                (Some(t_full), partial) if partial.is_none_or(|(_, t)| t_full <= t) => {
                    // Full step: p becomes active.
                    for (xi, zi) in x.iter_mut().zip(&z) {
                        *xi += t_full * *zi;
                    }
                    for i in 0..q {
                        let ui = active.u.get_mut(i)?;
                        *ui = (*ui - t_full * *r.get(i)?).max(F::ZERO);
                    }
                    u_p += t_full;
                    if active.len >= N {
                        // Cannot happen for independent rows; treat as breakdown.
                        return Some(Status::NumericalError);
                    }
                    active.push(p, n_p, b_p, u_p)?;
                    break;
                }
                (full, Some((k, t))) => {
                    // Partial step: row k leaves the active set.
                    if full.is_some() {
                        for (xi, zi) in x.iter_mut().zip(&z) {
                            *xi += t * *zi;
                        }
                    }
                    for i in 0..q {
                        let ui = active.u.get_mut(i)?;
                        *ui = (*ui - t * *r.get(i)?).max(F::ZERO);
                    }
                    u_p += t;
                    active.remove(k);
                }
                (Some(_), None) => return Some(Status::NumericalError),
            }
        }
    }
}

/// Rows with every right-hand side raised by `relax` (see
/// [`solve_qp_from`]), read through the rows' own fast pass: a violation
/// `v - relax` beyond a tolerance is `v` beyond the tolerance plus `relax`.
struct Relaxed<'r, R, F> {
    rows: &'r R,
    relax: F,
}

impl<F: Real, const N: usize, R: RowSet<F, N>> RowSet<F, N> for Relaxed<'_, R, F> {
    #[inline(always)]
    fn count(&self) -> usize {
        self.rows.count()
    }

    #[inline(always)]
    fn row(&self, j: usize) -> Option<([F; N], F)> {
        let (n, b) = self.rows.row(j)?;
        Some((n, b + self.relax))
    }

    #[inline(always)]
    fn scan(&self, x: &[F; N], tolerance: F) -> Option<Scan<F>> {
        let scan = self.rows.scan(x, tolerance + self.relax)?;
        Some(Scan {
            most_violated: scan.most_violated,
            largest: (scan.largest - self.relax).max(F::ZERO),
        })
    }
}

/// The next of `hints` that is violated at `x` beyond `tolerance` and not
/// active, with its row; `None` once they run out. Each hint is looked at
/// once: one that holds when its turn comes is passed over for good.
fn next_hint<F: Real, const N: usize>(
    hints: &mut core::slice::Iter<'_, usize>,
    rows: &impl RowSet<F, N>,
    active: &Active<F, N>,
    x: &[F; N],
    tolerance: F,
) -> Option<(usize, ([F; N], F))> {
    for &j in hints.by_ref() {
        if active.rows.iter().take(active.len).any(|&a| a == j) {
            continue;
        }
        if let Some((n, b)) = rows.row(j) {
            if greater(dot(&n, x) - b, tolerance) {
                return Some((j, (n, b)));
            }
        }
    }
    None
}

/// Whether `n_p - sum r_i n_i` over the active rows, divided by the
/// certificate's total weight `1 + sum -r_i`, is within `tolerance`. (Out
/// of line: rarely called, it would only add to the solve's frame.)
#[inline(never)]
fn cancels<F: Real, const N: usize>(
    active: &Active<F, N>,
    r: &[F; N],
    n_p: &[F; N],
    tolerance: F,
) -> bool {
    let mut combo = *n_p;
    let mut total = F::ONE;
    for ((n, ri), _) in active.normals.iter().zip(r).zip(0..active.len) {
        for (c, v) in combo.iter_mut().zip(n) {
            *c -= *ri * *v;
        }
        total += (-*ri).max(F::ZERO);
    }
    !greater(largest_abs(combo), tolerance * total)
}

/// Weights `(-r, 1)` on the active rows and `p`, normalised to sum 1.
fn certificate<F: Real, const N: usize, const K: usize>(
    active: &Active<F, N>,
    r: &[F; N],
    p: usize,
) -> Option<Certificate<F, K>> {
    let mut cert = Certificate {
        len: 0,
        rows: [0; K],
        weights: [F::ZERO; K],
    };
    let mut total = F::ONE;
    for i in 0..active.len {
        let w = (-*r.get(i)?).max(F::ZERO);
        if w > F::ZERO {
            *cert.rows.get_mut(cert.len)? = *active.rows.get(i)?;
            *cert.weights.get_mut(cert.len)? = w;
            cert.len += 1;
            total += w;
        }
    }
    *cert.rows.get_mut(cert.len)? = p;
    *cert.weights.get_mut(cert.len)? = F::ONE;
    cert.len += 1;
    for w in cert.weights.iter_mut().take(cert.len) {
        *w /= total;
    }
    Some(cert)
}

#[cfg(test)]
mod tests {
    use super::*;

    const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    fn solve(rows: &[[f64; 3]], rhs: &[f64], linear: [f64; 3]) -> QpSolution<f64, 3, 4> {
        solve_qp(&I3, &linear, &DenseRows { rows, rhs }, &Settings::default())
    }

    /// One pass in order, testing every violation: what the lanes of
    /// [`scan_columns`] stand in for.
    fn scan_in_order(
        columns: [&[f64]; 3],
        rhs: &[f64],
        x: &[f64; 3],
        tolerance: f64,
    ) -> Option<Scan<f64>> {
        let mut scan = Scan::new();
        for (j, b) in rhs.iter().enumerate() {
            let v = columns[0][j] * x[0] + columns[1][j] * x[1] + columns[2][j] * x[2] - b;
            scan.offer(j, v, tolerance)?;
        }
        Some(scan)
    }

    #[test]
    fn the_four_lane_scan_finds_what_a_pass_in_order_does_breakdowns_included() {
        extern crate std;
        use std::{vec, vec::Vec};
        let big = f64::MAX / 4.0;
        let specials = [f64::NAN, f64::INFINITY, -f64::INFINITY, big, -big, 0.0];
        // Up to six rows a lane (a sum of four of their violations would
        // overflow: finiteness is a property of each).
        for n in 0..23 {
            for (special, value) in specials.iter().enumerate() {
                for at in 0..n {
                    let a: Vec<f64> = (0..n).map(|j| ((j * 7 + 3) % 5) as f64 - 2.0).collect();
                    let b: Vec<f64> = (0..n).map(|j| ((j * 3 + 1) % 4) as f64 - 1.5).collect();
                    let c = vec![0.5; n];
                    // Huge but finite right-hand sides whose violations sum
                    // past the largest float: no breakdown.
                    let mut rhs: Vec<f64> = if special >= 3 {
                        vec![-big; n]
                    } else {
                        vec![0.25; n]
                    };
                    rhs[at] = *value;
                    let x = [0.3, -0.2, 0.1];
                    let fast = scan_columns([&a, &b, &c], &rhs, &x, 1e-9);
                    let slow = scan_in_order([&a, &b, &c], &rhs, &x, 1e-9);
                    let key =
                        |s: Option<Scan<f64>>| s.map(|s| (s.most_violated, s.largest.to_bits()));
                    assert_eq!(key(fast), key(slow), "n {n}, special {special} at {at}");
                }
            }
        }
    }

    #[test]
    fn unconstrained_minimum_when_no_row_binds() {
        let s = solve(&[[1.0, 0.0, 0.0]], &[5.0], [-1.0, -2.0, -3.0]);
        assert_eq!(s.status, Status::Feasible);
        assert_eq!(s.x, [1.0, 2.0, 3.0]);
        assert_eq!(s.iterations, 0);
    }

    #[test]
    fn projection_onto_a_corner() {
        // min |x - (1, 1, 1)|^2 s.t. x <= 0, y <= 0: x = (0, 0, 1).
        let s = solve(
            &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[0.0, 0.0],
            [-1.0, -1.0, -1.0],
        );
        assert_eq!(s.status, Status::Feasible);
        for (a, b) in s.x.iter().zip([0.0, 0.0, 1.0]) {
            assert!((a - b).abs() < 1e-12, "{:?}", s.x);
        }
        assert!(s.max_violation <= 1e-12);
    }

    #[test]
    fn inconsistent_rows_give_a_checked_certificate() {
        // x <= -1 and -x <= -1 (x >= 1).
        let rows = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
        let rhs = [-1.0, 3.0, -1.0];
        let s = solve(&rows, &rhs, [0.0; 3]);
        assert_eq!(s.status, Status::Infeasible);
        let cert = s.certificate.unwrap();
        let set = DenseRows {
            rows: &rows,
            rhs: &rhs,
        };
        assert!(cert.verify(&set, 1e-9));
        assert!(cert.terms().count() <= 4);
        let (residual, gap) = cert.evaluate(&set).unwrap();
        assert!(
            residual < 1e-12 && (gap + 1.0).abs() < 1e-12,
            "{residual} {gap}"
        );
    }

    #[test]
    fn dropping_a_constraint_along_the_way() {
        // Classic GI case: adding the second row makes the first inactive.
        let rows = [[-1.0, 0.0, 0.0], [-1.0, -1.0, 0.0]];
        let rhs = [-1.0, -4.0];
        let s = solve(&rows, &rhs, [0.0; 3]);
        assert_eq!(s.status, Status::Feasible);
        for (a, b) in s.x.iter().zip([2.0, 2.0, 0.0]) {
            assert!((a - b).abs() < 1e-12, "{:?}", s.x);
        }
    }

    #[test]
    fn bad_hessian_and_non_finite_data_are_numerical_errors() {
        let zero = [[0.0; 3]; 3];
        let none = DenseRows::<f64, 3> {
            rows: &[],
            rhs: &[],
        };
        let s: QpSolution<f64, 3, 4> = solve_qp(&zero, &[0.0; 3], &none, &Settings::default());
        assert_eq!(s.status, Status::NumericalError);
        let s = solve(&[[f64::NAN, 0.0, 0.0]], &[1.0], [0.0; 3]);
        assert_eq!(s.status, Status::NumericalError);
    }

    #[test]
    fn iteration_cap_is_honoured() {
        let rows = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let settings = Settings {
            max_iterations: 1,
            ..Settings::default()
        };
        let set = DenseRows {
            rows: &rows,
            rhs: &[0.0; 3],
        };
        let s: QpSolution<f64, 3, 4> = solve_qp(&I3, &[-1.0; 3], &set, &settings);
        assert_eq!(s.status, Status::IterationLimit);
        assert_eq!(s.iterations, 1);
    }

    #[test]
    fn f32_path() {
        let rows = [[1.0f32, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let s: QpSolution<f32, 3, 4> = solve_qp(
            &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            &[-1.0; 3],
            &DenseRows {
                rows: &rows,
                rhs: &[0.0; 2],
            },
            &Settings::default(),
        );
        assert_eq!(s.status, Status::Feasible);
        assert!((s.x[2] - 1.0).abs() < 1e-6);
    }
}
