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
//!
//! The rows it reads are in [`super::rowset`], its certificates in
//! [`super::certificate`] (both re-exported here).

pub use super::certificate::{reach, Certificate, Combination};
use super::dense::{at, backward, cholesky, cholesky_solve, dot, forward, greater, set};
pub use super::rowset::{DenseRows, RowSet, Scan};
use super::{Settings, Status};
use crate::real::{largest_abs, Real};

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

/// The dual active-set iterations: from the unconstrained minimum, add the
/// next violated row ([`next_row`]), moving along the direction that keeps
/// the active rows tight ([`direction`]) until it is tight, each active row
/// whose multiplier reaches zero first dropped ([`first_to_leave`]); stop
/// when none is violated, or with a certificate when the rows are
/// inconsistent. The steps that do not read the rows ([`factor`],
/// [`direction`]) are compiled once per float type and size, not once per
/// row set.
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
    let Factors { l, g_inv } = factor(hessian)?;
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
    let mut hints = hints.iter();

    loop {
        let (p, n_p, b_p) = match next_row(&mut hints, rows, &active, &x, tol)? {
            Next::Add(p, n_p, b_p) => (p, n_p, b_p),
            Next::Done(largest) => {
                out.x = x;
                out.active_len = active.len;
                out.active = active.rows;
                out.max_violation = largest;
                return Some(Status::Feasible);
            }
        };
        let mut u_p = F::ZERO;

        // Move until row p is tight, dropping rows whose multiplier hits zero.
        loop {
            if out.iterations >= settings.max_iterations {
                out.x = x;
                return Some(Status::IterationLimit);
            }
            out.iterations += 1;
            let q = active.len;
            let Ok(d) = direction(&l, &active, &n_p)? else {
                return Some(Status::NumericalError);
            };
            let partial = first_to_leave(&active, &d.r)?;
            let violation = dot(&n_p, &x) - b_p;
            // Numerically dependent on the active rows, but not in exact
            // arithmetic (a nearly antiparallel row): if the combination
            // does not cancel to the tolerance, it proves little, and the
            // step (long, along a direction known to a few digits) may
            // still lead to the rows that prove it.
            let stepping = d.primal_zero
                && q < N
                && partial.is_none()
                && greater(d.descent, F::ZERO)
                && !cancels(&active, &d.r, &n_p, tol);
            let full = if d.primal_zero && !stepping {
                None
            } else {
                Some(violation / d.descent)
            };

            match (full, partial) {
                (None, None) => {
                    // n_p = N r with r <= 0: the rows in the set and p are inconsistent.
                    out.x = x;
                    out.certificate = Some(certificate(&active, &d.r, p)?);
                    return Some(Status::Infeasible);
                }
                (Some(t_full), partial) if partial.is_none_or(|(_, t)| t_full <= t) => {
                    // Full step: p becomes active.
                    advance(&mut x, &d.z, t_full);
                    lower_multipliers(&mut active, &d.r, t_full)?;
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
                        advance(&mut x, &d.z, t);
                    }
                    lower_multipliers(&mut active, &d.r, t)?;
                    u_p += t;
                    active.remove(k);
                }
                (Some(_), None) => return Some(Status::NumericalError),
            }
        }
    }
}

/// `G`'s Cholesky factor and inverse.
struct Factors<F, const N: usize> {
    /// `L`, `G = L L^T`.
    l: [[F; N]; N],
    /// `G^-1`.
    g_inv: [[F; N]; N],
}

/// [`Factors`] of `G` (its inverse column by column), or `None` when `G`
/// is not positive definite to working precision. Out of line: once a
/// solve, the same for every row set.
#[inline(never)]
fn factor<F: Real, const N: usize>(hessian: &[[F; N]; N]) -> Option<Factors<F, N>> {
    let scale = largest_abs(hessian.iter().flatten().copied());
    if !greater(scale, F::ZERO) || !scale.is_finite() {
        return None;
    }
    let l = cholesky(hessian, N, scale * F::EPSILON)?;
    let mut g_inv = [[F::ZERO; N]; N];
    for j in 0..N {
        let mut e = [F::ZERO; N];
        *e.get_mut(j)? = F::ONE;
        let col = cholesky_solve(&l, N, &e)?;
        for (i, v) in col.iter().enumerate() {
            set(&mut g_inv, i, j, *v)?;
        }
    }
    Some(Factors { l, g_inv })
}

/// What the iterations do next.
enum Next<F, const N: usize> {
    /// Add row `p`, `n_p x <= b_p`, violated at `x`.
    Add(usize, [F; N], F),
    /// Stop: no row is violated; the largest violation (at most the tolerance).
    Done(F),
}

/// A hinted row violated at `x`, if one is left; else the most violated
/// row (one pass over all of them), or [`Next::Done`] with the largest
/// violation when none is.
#[inline(always)]
fn next_row<F: Real, const N: usize>(
    hints: &mut core::slice::Iter<'_, usize>,
    rows: &impl RowSet<F, N>,
    active: &Active<F, N>,
    x: &[F; N],
    tolerance: F,
) -> Option<Next<F, N>> {
    if let Some((p, (n_p, b_p))) = next_hint(hints, rows, active, x, tolerance) {
        return Some(Next::Add(p, n_p, b_p));
    }
    let scan = rows.scan(x, tolerance)?;
    match scan.most_violated {
        None => Some(Next::Done(scan.largest)),
        Some(p) => {
            let (n_p, b_p) = rows.row(p)?;
            Some(Next::Add(p, n_p, b_p))
        }
    }
}

/// The step's direction for adding row `p` (normal `n_p`) to the active rows.
struct Direction<F, const N: usize> {
    /// The primal direction `z = -G^-1 (n_p - N r)`.
    z: [F; N],
    /// The active rows' part of `n_p` in the metric of `G`, `r = (N^T G^-1
    /// N)^-1 N^T G^-1 n_p`: how each multiplier falls per unit step.
    r: [F; N],
    /// `-n_p . z >= 0`: how fast row p's violation falls per unit step.
    descent: F,
    /// `n_p` lies in the active rows' span (to `100 eps`): `z = 0`.
    primal_zero: bool,
}

/// [`Direction`] in the metric of `G` (`G = L L^T`, `v~ = L^-1 v`): the
/// active rows orthonormalised there (modified Gram-Schmidt, two passes),
/// so that `r` comes from a triangular solve on `R`, whose condition
/// number is that of `N~`, not its square. `Err(NumericalError)` when an
/// active row is dependent on those before it. Out of line: the same for
/// every row set.
#[inline(never)]
fn direction<F: Real, const N: usize>(
    l: &[[F; N]; N],
    active: &Active<F, N>,
    n_p: &[F; N],
) -> Option<Result<Direction<F, N>, Status>> {
    let q = active.len;
    let tp = forward(l, N, n_p)?;
    let mut qm = [[F::ZERO; N]; N];
    let mut rm = [[F::ZERO; N]; N];
    for k in 0..q {
        let mut v = forward(l, N, active.normals.get(k)?)?;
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
            return Some(Err(Status::NumericalError));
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
    // z = -G^-1 (n_p - N r) = -L^-T residual.
    let z = backward(l, N, &residual)?.map(|v| -v);
    let descent = dot(&residual, &residual);
    // With N independent rows active, n_p lies in their span: z = 0.
    let dependent = F::from_f64(100.0) * F::EPSILON;
    let primal_zero = q >= N || !greater(descent, dependent * dot(&tp, &tp));
    Some(Ok(Direction {
        z,
        r,
        descent,
        primal_zero,
    }))
}

/// The partial step: the first active multiplier to reach zero along `r`
/// (its index and the step length), or `None` when none falls.
#[inline(always)]
fn first_to_leave<F: Real, const N: usize>(
    active: &Active<F, N>,
    r: &[F; N],
) -> Option<Option<(usize, F)>> {
    let mut partial: Option<(usize, F)> = None;
    for i in 0..active.len {
        let ri = *r.get(i)?;
        if ri > F::ZERO {
            let t = *active.u.get(i)? / ri;
            if partial.is_none_or(|(_, best)| t < best) {
                partial = Some((i, t));
            }
        }
    }
    Some(partial)
}

/// `x += t z`.
#[inline(always)]
fn advance<F: Real, const N: usize>(x: &mut [F; N], z: &[F; N], t: F) {
    for (xi, zi) in x.iter_mut().zip(z) {
        *xi += t * *zi;
    }
}

/// The active multipliers after a step `t`: `u_i - t r_i`, kept `>= 0`.
#[inline(always)]
fn lower_multipliers<F: Real, const N: usize>(
    active: &mut Active<F, N>,
    r: &[F; N],
    t: F,
) -> Option<()> {
    for i in 0..active.len {
        let ui = active.u.get_mut(i)?;
        *ui = (*ui - t * *r.get(i)?).max(F::ZERO);
    }
    Some(())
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
    use crate::solver::scan_columns;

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
