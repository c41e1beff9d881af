//! Rows as they are stored: each appended normalised, with its origin, in
//! the workspace's [`super::workspace::RowStore`], and the rows of one cone
//! row at every wrench point formed by the structured product.
//!
//! Every row is judged against the magnitudes that formed it. A row's
//! coefficients are sums of products (`m H_j W_i`, `K alpha_i`, ...) whose
//! rounding error is a small multiple of machine epsilon times the sum of
//! the magnitudes of the terms, so a row whose coefficients are below
//! `sqrt(eps)` times that scale carries no information about `y`: it is
//! either always satisfied (dropped) or violated whatever `y` (kept as a
//! one-row proof of infeasibility). Comparing a row only with itself, as a
//! plain relative threshold does, would turn cancellation noise into
//! constraints with arbitrary directions.

use super::workspace::RowStore;
use super::{Kinematics, Problem, RowKind, RowOrigin, WrenchCone};
use crate::curve::{
    AffinePoint, AffineWrench, ControlPoints, WrenchForm, WrenchPoints, MAX_WRENCH_POINTS,
};
use crate::real::{largest_abs, Real};
use crate::solver::dense::{dot, greater};
use crate::variant::Variant;

/// The magnitudes a row was formed from: its coefficients' rounding error
/// is a small multiple of `eps * coef`, its right-hand side's of `eps * rhs`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Scale<F> {
    pub(super) coef: F,
    pub(super) rhs: F,
}

/// How small, relative to its [`Scale`], a row's coefficients may be before
/// the row is judged independent of `y`: `eps^(3/4)` (1.8e-12 in f64,
/// 6.4e-6 in f32), well above rounding noise (a few eps) and below the
/// coefficients real constraints produce. (`sqrt(eps)`, 3.5e-4 in f32,
/// dropped real rows there: a step then came out feasible in f32 that
/// f64 proves infeasible.)
fn degenerate<F: Real>() -> F {
    let root = F::EPSILON.sqrt();
    root * root.sqrt()
}

/// Which contact-wrench rows an assembly forms ([`Settings::rows_on_demand`](crate::solver::Settings::rows_on_demand)).
#[derive(Clone, Copy, Debug)]
pub(super) enum WrenchRows {
    /// Every one, with every other family's rows: the full assembly.
    All,
    /// None (the other families' rows only): the first pass of rows on
    /// demand; [`super::assembly::violated_rows`] forms those a point
    /// needs. Rows of a general (unstructured) wrench curve, which cannot
    /// be checked through its forms, are formed all the same.
    Deferred,
}

/// Appends rows, normalising each and dropping those that carry no
/// information about `y` (see the module documentation).
pub(super) struct Assembler<'w, F, const ROWS: usize, const N: usize> {
    pub(super) rows: &'w mut RowStore<F, ROWS, N>,
    pub(super) needed: usize,
    /// Which wrench rows are formed.
    pub(super) wrench_rows: WrenchRows,
    /// The wrench rows left out ([`WrenchRows::Deferred`]), or checked at
    /// a point and not stored ([`Self::violated_wrench_rows`]: satisfied
    /// there to the tolerance, or formed by an earlier pass).
    pub(super) unformed: usize,
    /// For [`Self::violated_wrench_rows`]: the largest violation at the
    /// point of the rows formed to be checked and not stored (at most the
    /// tolerance; 0 if none).
    pub(super) unformed_violation: F,
    /// The first row violated whatever `y` (stored as `0 y <= -1`).
    pub(super) contradiction: Option<usize>,
    /// A typical magnitude of `y` (the curve's fixed control points), to
    /// weigh what a negligible coefficient could still contribute.
    pub(super) y_scale: F,
    /// The solver's tolerance: a smaller relative violation of a row
    /// independent of `y` counts as none.
    pub(super) tolerance: F,
    /// [`degenerate`], computed once.
    tau: F,
}

/// A row (or point) on `y` alone as one on all `N` unknowns (zero on `z`).
pub(super) fn widen<F: Real, const N: usize>(row: [F; 3]) -> [F; N] {
    let mut out = [F::ZERO; N];
    for (o, v) in out.iter_mut().zip(row) {
        *o = v;
    }
    out
}

/// The `y` part of a row (or point) on `N` unknowns: its first three entries.
pub(super) fn first_three<F: Real, const N: usize>(x: &[F; N]) -> [F; 3] {
    [x.first(), x.get(1), x.get(2)].map(|v| v.copied().unwrap_or(F::ZERO))
}

fn squared_norm<F: Real, const N: usize>(row: &[F; N]) -> F {
    row.iter().fold(F::ZERO, |a, v| a + *v * *v)
}

impl<'w, F: Real, const ROWS: usize, const N: usize> Assembler<'w, F, ROWS, N> {
    pub(super) fn new(rows: &'w mut RowStore<F, ROWS, N>, y_scale: F, tolerance: F) -> Self {
        Assembler {
            rows,
            needed: 0,
            wrench_rows: WrenchRows::All,
            unformed: 0,
            unformed_violation: F::ZERO,
            contradiction: None,
            y_scale,
            tolerance,
            tau: degenerate::<F>(),
        }
    }

    /// Whether the wrench rows of structured points are left out
    /// ([`WrenchRows::Deferred`]): the assembly need not cut them.
    pub(super) fn defers_wrench_rows(&self) -> bool {
        matches!(self.wrench_rows, WrenchRows::Deferred)
    }

    /// Counts `rows` wrench rows left out ([`WrenchRows::Deferred`]).
    pub(super) fn defer(&mut self, rows: usize) {
        self.unformed = self.unformed.saturating_add(rows);
    }

    /// The squared norm a row of this scale must exceed to depend on `y`
    /// (see the module documentation).
    fn dependence_threshold(&self, scale: &Scale<F>) -> F {
        let threshold = self.tau * scale.coef;
        threshold * threshold
    }

    /// The magnitudes a row of this scale was formed from, at a typical `y`.
    fn magnitude(&self, scale: &Scale<F>) -> F {
        scale.rhs + scale.coef * self.y_scale
    }

    /// How much a row of this scale is widened: the rounding of the
    /// magnitudes that formed it.
    fn rounding(&self, scale: &Scale<F>) -> F {
        F::from_f64(4.0) * F::EPSILON * self.magnitude(scale)
    }

    /// Appends a row, widened but not yet normalised: each method that
    /// pushes rows ends with [`Self::normalise`] over the rows it pushed.
    /// (Two passes: the normalising one is a branch-free loop over the
    /// stored columns, with one square root and one division per row.)
    fn push(&mut self, row: [F; N], rhs: F, origin: RowOrigin, scale: Scale<F>) {
        let squared = squared_norm(&row);
        if !(squared.is_finite() && rhs.is_finite()) {
            // Kept as it is: the solver reports the breakdown.
            self.store(row, rhs, origin);
            return;
        }
        let tau = self.tau;
        if !greater(squared, self.dependence_threshold(&scale)) {
            // Independent of y: always true (dropped) or never. (The
            // margin, defined on rows normalised by |E_j|, does not apply.)
            // Its violation is measured against the magnitudes it was
            // formed from; one within rounding (or within the solver's
            // tolerance) is no violation. A row that holds (the common
            // case: a point of the curve `y` does not reach) is dropped
            // without that division.
            if !greater(-rhs, F::ZERO) {
                return;
            }
            let magnitude = self.magnitude(&scale);
            let violation = if greater(magnitude, F::ZERO) {
                (-rhs / magnitude).min(F::ONE)
            } else if greater(-rhs, F::ZERO) {
                F::ONE
            } else {
                F::ZERO
            };
            if greater(violation, tau.max(self.tolerance)) {
                // Stored as `0 y <= -violation`: the certificate's gap says
                // by how much (relative, at most 1) the row fails.
                let stored = self.store([F::ZERO; N], -violation, origin);
                if self.contradiction.is_none() {
                    self.contradiction = stored;
                }
            }
            return;
        }
        // A row is known only to within the rounding of the magnitudes that
        // formed it: widened by that much (a few eps of its scale, in the
        // row's normalised units), rows that agree in exact arithmetic (a
        // point contact's equality pairs, at every sample) stay consistent
        // in f32 too. Negligible in f64 (1e-13 m for a 50 kg robot); an
        // infeasibility proved on the widened rows holds for the rows.
        self.store(row, rhs + self.rounding(&scale), origin);
    }

    /// Normalises the rows from `start` on to `|E_j| = 1`, and subtracts
    /// the margin if they are dynamic rows. Rows kept as they are (zero: a
    /// row independent of `y`; not finite: a breakdown) stay so. Three
    /// columns go through [`Self::normalise_three`].
    fn normalise(&mut self, start: usize, dynamic: bool) {
        if N == 3 {
            return self.normalise_three(start, dynamic);
        }
        let end = self.rows.len;
        let margin = if dynamic { self.rows.margin } else { F::ZERO };
        for j in start..end {
            let (Some(row), Some(b)) = (self.rows.row(j), self.rows.rhs.get_mut(j)) else {
                return;
            };
            let squared = squared_norm(&row);
            let normal = greater(squared, F::ZERO) && squared.is_finite() && b.is_finite();
            if !normal {
                continue;
            }
            let inverse = F::ONE / squared.sqrt();
            *b = *b * inverse - margin;
            for column in self.rows.e.iter_mut() {
                if let Some(v) = column.get_mut(j) {
                    *v *= inverse;
                }
            }
        }
    }

    /// [`Self::normalise`] for three columns, without a branch per row: one
    /// square root and one division a row. (The loop stays scalar: on
    /// x86-64 libm's square root is an inline `sqrtsd` the vectoriser
    /// cannot see through. Through the SSE2 intrinsic it vectorises, and
    /// the solves measured no faster.)
    fn normalise_three(&mut self, start: usize, dynamic: bool) {
        let RowStore {
            len,
            margin,
            e,
            rhs,
            ..
        } = &mut *self.rows;
        let [x, y, z, ..] = e.as_mut_slice() else {
            return;
        };
        let end = *len;
        let margin = if dynamic { *margin } else { F::ZERO };
        let (Some(x), Some(y), Some(z), Some(rhs)) = (
            x.get_mut(start..end),
            y.get_mut(start..end),
            z.get_mut(start..end),
            rhs.get_mut(start..end),
        ) else {
            return;
        };
        let rows = x.iter_mut().zip(y.iter_mut()).zip(z.iter_mut());
        for (((x, y), z), b) in rows.zip(rhs.iter_mut()) {
            let squared = *x * *x + *y * *y + *z * *z;
            let normal = greater(squared, F::ZERO) && squared.is_finite() && b.is_finite();
            // One division per row, not four.
            let inverse = F::ONE / squared.sqrt();
            let (inverse, margin) = if normal {
                (inverse, margin)
            } else {
                (F::ONE, F::ZERO)
            };
            (*x, *y, *z) = (*x * inverse, *y * inverse, *z * inverse);
            *b = *b * inverse - margin;
        }
    }

    /// Appends a row; past the capacity only counts it. Returns its index.
    fn store(&mut self, row: [F; N], rhs: F, origin: RowOrigin) -> Option<usize> {
        self.needed += 1;
        let i = self.rows.len;
        let (e, o) = (self.rows.rhs.get_mut(i)?, self.rows.origin.get_mut(i)?);
        (*e, *o) = (rhs, origin);
        for (column, v) in self.rows.e.iter_mut().zip(row) {
            *column.get_mut(i)? = v;
        }
        self.rows.len += 1;
        Some(i)
    }

    /// `A w <= a` at each affine wrench `w_i = W_i y + s_i` of `points`
    /// (docs/MATH.md section 2), with `A = m H`: row `j` at point `i` is
    /// `(m H_j W_i) y <= h_j + m H_j [g; 0] - m H_j s_i`. Cone row by cone
    /// row, so that what depends on `H_j` alone (`m H_j`, its constant
    /// part, its scale) is computed once for all the points.
    pub(super) fn wrench<V: Variant>(
        &mut self,
        p: &Problem<'_, F, V>,
        cone: &WrenchCone<'_, F>,
        points: Wrenches<'_, F>,
        scale: &WrenchScale<F>,
        at: RowOrigin,
    ) {
        if let (WrenchRows::Deferred, Wrenches::Forms(forms)) = (self.wrench_rows, points) {
            return self.defer(cone.h_rows.len().saturating_mul(forms.len()));
        }
        for (j, (h, hr)) in cone.h_rows.iter().zip(cone.h_rhs).enumerate() {
            let row = ConeRow::new(p, h, *hr, scale, at.numbered(j));
            match points {
                Wrenches::Forms(forms) => self.wrench_rows(&row, forms),
                Wrenches::General(points) => {
                    let start = self.rows.len;
                    for (i, w) in points.iter().enumerate() {
                        let (e, rhs) = row.at(w);
                        self.push(widen(e), rhs, row.origin.at_point(i), row.scale);
                    }
                    self.normalise(start, true);
                }
            }
        }
    }

    /// The rows of one cone row at every point of `forms`, each stored
    /// normalised: the work of [`Self::push`] and [`Self::normalise`], with
    /// the same arithmetic (so the same rows), in one pass. A row `push`
    /// treats specially (independent of `y`, as every row is at a fixed
    /// end of the curve, or not finite) goes through `push`.
    fn wrench_rows(&mut self, row: &ConeRow<F>, forms: &[WrenchForm<F>]) {
        let threshold = self.dependence_threshold(&row.scale);
        let rounding = self.rounding(&row.scale);
        for (i, form) in forms.iter().enumerate() {
            self.wrench_row(row, form, row.origin.at_point(i), threshold, rounding);
        }
    }

    /// The row of one cone row at one form, stored normalised (or through
    /// [`Self::push`] when it is special), given the row's
    /// [`Self::dependence_threshold`] and [`Self::rounding`].
    #[inline(always)]
    fn wrench_row(
        &mut self,
        row: &ConeRow<F>,
        form: &WrenchForm<F>,
        origin: RowOrigin,
        threshold: F,
        rounding: F,
    ) {
        let (e, raw) = row.at_form::<N>(form);
        let squared = squared_norm(&e);
        if squared.is_finite() && raw.is_finite() && squared > threshold {
            let inverse = F::ONE / squared.sqrt();
            let e = e.map(|v| v * inverse);
            let margin = self.rows.margin;
            self.store(e, (raw + rounding) * inverse - margin, origin);
        } else {
            // Stored, if at all, as a row `normalise` leaves as it is.
            self.push(e, raw, origin, row.scale);
        }
    }

    /// Rows on demand: each wrench row at each point of `forms` (numbered
    /// from `first_point` on)
    /// checked at `x` through the wrench there, `r = H_j u - h_j` with
    /// `u = m (w(x) - [g; 0])` (the row's `E_j x - e_j` before normalising
    /// and widening):
    /// six multiply-adds a row and point, no norm, over the points at once
    /// (contiguous, so vectorised). A row whose `r` exceeds its widening
    /// (a superset of those violated beyond the tolerance once widened and
    /// normalised) is formed exactly as the full assembly forms it, and
    /// kept only if `x` violates it beyond the tolerance; the point's
    /// violation of the others is recorded. Not inlined: it is the
    /// rows-on-demand pass alone, outside the full assembly's frame.
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn violated_wrench_rows<V: Variant>(
        &mut self,
        p: &Problem<'_, F, V>,
        cone: &WrenchCone<'_, F>,
        forms: &[WrenchForm<F>],
        scale: &WrenchScale<F>,
        at: RowOrigin,
        first_point: usize,
        x: &[F; N],
    ) {
        const { assert!(MAX_WRENCH_POINTS <= 64, "a point's bit in a u64") };
        let n = forms.len().min(MAX_WRENCH_POINTS);
        let live = u64::MAX >> (64 - n.max(1));
        let u = scaled_wrenches(p, forms, x);
        let tolerance = self.tolerance;
        for (j, (h, hr)) in cone.h_rows.iter().zip(cone.h_rhs).enumerate() {
            let mut r = [F::ZERO; MAX_WRENCH_POINTS];
            let [u0, u1, u2, u3, u4, u5] = &u;
            let columns = u0.iter().zip(u1).zip(u2).zip(u3).zip(u4).zip(u5);
            for (r, (((((u0, u1), u2), u3), u4), u5)) in r.iter_mut().zip(columns) {
                *r = h[0] * *u0 + h[1] * *u1 + h[2] * *u2 + h[3] * *u3 + h[4] * *u4 + h[5] * *u5
                    - *hr;
            }
            // Most rows hold at every point, with room: one reduction says
            // so (a comparison that is not a number does not hold), before
            // the row's widening is computed.
            let holds = r.iter().fold(true, |all, r| all & (*r <= F::ZERO));
            if holds {
                self.unformed += n;
                continue;
            }
            let row = ConeRow::new(p, h, *hr, scale, at.numbered(j));
            let widening = self.rounding(&row.scale);
            // A bit a point whose row may be violated (or whose check is
            // not a number: formed, and the solver reports it).
            let mut hits = 0u64;
            for (k, r) in r.iter().enumerate() {
                hits |= u64::from(greater(*r, widening) || !r.is_finite()) << k;
            }
            hits &= live;
            self.unformed += n - hits.count_ones() as usize;
            if hits == 0 {
                continue;
            }
            let threshold = self.dependence_threshold(&row.scale);
            while hits != 0 {
                let i = hits.trailing_zeros() as usize;
                hits &= hits - 1;
                let Some(form) = forms.get(i) else { break };
                let before = self.rows.len;
                let origin = row.origin.at_point(first_point.saturating_add(i));
                self.wrench_row(&row, form, origin, threshold, widening);
                if self.rows.len == before {
                    // Dropped (independent of the unknowns and holding) or
                    // past the capacity (counted: `needed` says so).
                    self.unformed += 1;
                    continue;
                }
                let violation = self
                    .rows
                    .row(before)
                    .zip(self.rows.rhs.get(before))
                    .map_or(F::ZERO, |(n, b)| dot(&n, x) - *b);
                if !greater(violation, tolerance) && self.contradiction != Some(before) {
                    // Satisfied at x: not kept.
                    self.rows.len = before;
                    self.needed -= 1;
                    self.unformed += 1;
                    self.unformed_violation = self.unformed_violation.max(violation);
                }
            }
        }
    }

    /// `K c <= k` at one affine point `c = alpha y + b`.
    pub(super) fn position(
        &mut self,
        k: &Kinematics<'_, F>,
        c: &AffinePoint<F>,
        scale: &PointScale<F>,
        at: RowOrigin,
    ) {
        let start = self.rows.len;
        for (j, (row, rhs)) in k.rows.iter().zip(k.rhs).enumerate() {
            let kb = row[0] * c.b[0] + row[1] * c.b[1] + row[2] * c.b[2];
            // As for cone rows: every entry known to within its largest.
            let weight = F::from_f64(3.0) * largest_abs(*row);
            self.push(
                widen(row.map(|v| v * c.alpha)),
                *rhs - kb,
                at.numbered(j),
                Scale {
                    coef: weight * scale.alpha,
                    rhs: rhs.abs() + weight * scale.b,
                },
            );
        }
        self.normalise(start, false);
    }

    /// `lower_k <= v_k <= upper_k` on each axis at one affine point (a
    /// position, velocity or acceleration): rows `2 k` (upper) and `2 k + 1`.
    pub(super) fn interval(
        &mut self,
        lower: [F; 3],
        upper: [F; 3],
        a: &AffinePoint<F>,
        scale: &PointScale<F>,
        at: RowOrigin,
    ) {
        let start = self.rows.len;
        for k in 0..3 {
            let mut e = [F::ZERO; 3];
            if let Some(v) = e.get_mut(k) {
                *v = a.alpha;
            }
            let b = a.b.get(k).copied().unwrap_or(F::ZERO);
            let lo = lower.get(k).copied().unwrap_or(F::ZERO);
            let hi = upper.get(k).copied().unwrap_or(F::ZERO);
            let rhs = |bound: F| Scale {
                coef: scale.alpha,
                rhs: bound.abs() + scale.b,
            };
            self.push(widen(e), hi - b, at.numbered(2 * k), rhs(hi));
            self.push(
                widen(e.map(|v| -v)),
                b - lo,
                at.numbered(2 * k + 1),
                rhs(lo),
            );
        }
        self.normalise(start, false);
    }

    /// `|v_k| <= bound` on each axis.
    pub(super) fn bound(
        &mut self,
        bound: F,
        a: &AffinePoint<F>,
        scale: &PointScale<F>,
        at: RowOrigin,
    ) {
        self.interval([-bound; 3], [bound; 3], a, scale, at);
    }

    /// `lower_k <= z_k <= upper_k` on each axis of the angular momentum's
    /// free point `z` (columns 3 to 5): rows `2 k` (upper) and `2 k + 1`.
    /// Nothing without those columns (validation refuses the bounds).
    pub(super) fn z_interval(&mut self, lower: [F; 3], upper: [F; 3], at: RowOrigin) {
        if N < 6 {
            return;
        }
        let start = self.rows.len;
        for (k, (lo, hi)) in lower.into_iter().zip(upper).enumerate() {
            for (row, sign, bound) in [(2 * k, F::ONE, hi), (2 * k + 1, -F::ONE, -lo)] {
                let mut e = [F::ZERO; N];
                if let Some(v) = e.get_mut(3 + k) {
                    *v = sign;
                }
                let scale = Scale {
                    coef: F::ONE,
                    rhs: bound.abs(),
                };
                self.push(e, bound, at.numbered(row), scale);
            }
        }
        self.normalise(start, false);
    }

    /// `|v_k| <= bound` for a given value `v` (no unknown): stored only when
    /// violated, as a row independent of the unknowns.
    pub(super) fn fixed_bound(&mut self, bound: F, v: [F; 3], at: RowOrigin) {
        for (k, v) in v.into_iter().enumerate() {
            for (row, slack) in [(2 * k, bound - v), (2 * k + 1, bound + v)] {
                let scale = Scale {
                    coef: F::ZERO,
                    rhs: bound + v.abs(),
                };
                self.push([F::ZERO; N], slack, at.numbered(row), scale);
            }
        }
    }
}

/// `m (w_k(x) - [g; 0])` at each form's point, column by column (zero past
/// the points), `w = [a y + s_f; v x y + mu z + s_t]`: what a cone row's
/// check reads. (Inlined: built in its caller's frame, not copied there.)
#[inline(always)]
fn scaled_wrenches<F: Real, V: Variant, const N: usize>(
    p: &Problem<'_, F, V>,
    forms: &[WrenchForm<F>],
    x: &[F; N],
) -> [[F; MAX_WRENCH_POINTS]; 6] {
    let y = first_three(x);
    let z = [x.get(3), x.get(4), x.get(5)].map(|v| v.copied().unwrap_or(F::ZERO));
    let (m, g) = (p.mass, p.gravity);
    let mut u = [[F::ZERO; MAX_WRENCH_POINTS]; 6];
    for (k, form) in forms.iter().enumerate() {
        let (a, [vx, vy, vz], s, mu) = (form.a, form.v, &form.s, form.mu);
        let values = [
            m * (a * y[0] + s[0] - g[0]),
            m * (a * y[1] + s[1] - g[1]),
            m * (a * y[2] + s[2] - g[2]),
            m * ((vy * y[2] - vz * y[1]) + mu * z[0] + s[3]),
            m * ((vz * y[0] - vx * y[2]) + mu * z[1] + s[4]),
            m * ((vx * y[1] - vy * y[0]) + mu * z[2] + s[5]),
        ];
        for (column, v) in u.iter_mut().zip(values) {
            if let Some(slot) = column.get_mut(k) {
                *slot = v;
            }
        }
    }
    u
}

/// One cone row `H_j` as the wrench rows need it.
struct ConeRow<F> {
    /// `m H_j`.
    mh: [F; 6],
    /// `h_j + m H_j [g; 0]`.
    constant: F,
    scale: Scale<F>,
    origin: RowOrigin,
}

impl<F: Real> ConeRow<F> {
    /// Cone row `h <= hr` (of a cone of the wrench curve of magnitudes
    /// `scale`) as the rows of problem `p` need it.
    #[inline(always)]
    fn new<V: Variant>(
        p: &Problem<'_, F, V>,
        h: &[F; 6],
        hr: F,
        scale: &WrenchScale<F>,
        origin: RowOrigin,
    ) -> Self {
        let g = p.gravity;
        let mh = h.map(|v| p.mass * v);
        ConeRow {
            mh,
            constant: hr + (mh[0] * g[0] + mh[1] * g[1] + mh[2] * g[2]),
            scale: scale.row(p.mass, h, hr),
            origin,
        }
    }

    /// `(m H_j W, h_j + m H_j [g; 0] - m H_j s)` at the affine wrench `w`,
    /// by the full product (any `W`).
    pub(super) fn at(&self, w: &AffineWrench<F>) -> ([F; 3], F) {
        let [m0, m1, m2, m3, m4, m5] = self.mh;
        let [w0, w1, w2, w3, w4, w5] = &w.wy;
        let column = |k: usize| {
            let entry = |w: &[F; 3]| w.get(k).copied().unwrap_or(F::ZERO);
            m0 * entry(w0)
                + m1 * entry(w1)
                + m2 * entry(w2)
                + m3 * entry(w3)
                + m4 * entry(w4)
                + m5 * entry(w5)
        };
        let s = &w.ws;
        let ms = m0 * s[0] + m1 * s[1] + m2 * s[2] + m3 * s[3] + m4 * s[4] + m5 * s[5];
        ([column(0), column(1), column(2)], self.constant - ms)
    }

    /// The same at a wrench in [`WrenchForm`]: `m H_j W = a m h_f + m h_t
    /// x v`, 15 flops instead of 33; with six unknowns, `mu m h_t` on `z`.
    #[inline(always)]
    fn at_form<const N: usize>(&self, w: &WrenchForm<F>) -> ([F; N], F) {
        let [m0, m1, m2, m3, m4, m5] = self.mh;
        let (a, [vx, vy, vz], s) = (w.a, w.v, &w.s);
        let mut e: [F; N] = widen([
            a * m0 + (m4 * vz - m5 * vy),
            a * m1 + (m5 * vx - m3 * vz),
            a * m2 + (m3 * vy - m4 * vx),
        ]);
        // Compiled out for three columns.
        if let [_, _, _, z0, z1, z2, ..] = e.as_mut_slice() {
            (*z0, *z1, *z2) = (w.mu * m3, w.mu * m4, w.mu * m5);
        }
        let ms = m0 * s[0] + m1 * s[1] + m2 * s[2] + m3 * s[3] + m4 * s[4] + m5 * s[5];
        (e, self.constant - ms)
    }
}

/// The wrench points a phase constrains: in [`WrenchForm`] when all of the
/// curve's points have it (the generated variants' always do), else as
/// they are.
#[derive(Clone, Copy)]
pub(super) enum Wrenches<'v, F> {
    Forms(&'v [WrenchForm<F>]),
    General(&'v [AffineWrench<F>]),
}

impl<F> Wrenches<'_, F> {
    pub(super) fn len(&self) -> usize {
        match self {
            Wrenches::Forms(w) => w.len(),
            Wrenches::General(w) => w.len(),
        }
    }
}

impl RowOrigin {
    pub(super) fn at(phase: usize, kind: RowKind, point: usize) -> RowOrigin {
        RowOrigin {
            phase: u8::try_from(phase).unwrap_or(u8::MAX),
            kind,
            point: u16::try_from(point).unwrap_or(u16::MAX),
            row: 0,
        }
    }

    fn numbered(self, row: usize) -> RowOrigin {
        RowOrigin {
            row: u16::try_from(row).unwrap_or(u16::MAX),
            ..self
        }
    }

    fn at_point(self, point: usize) -> RowOrigin {
        RowOrigin {
            point: u16::try_from(point).unwrap_or(u16::MAX),
            ..self
        }
    }
}

/// Per-component magnitudes of a wrench curve `W y + s`: the largest entry
/// of each row of `W` and of `s` over its control points (a point of the
/// curve or of a piece, convex combinations of them, is no larger).
pub(super) struct WrenchScale<F> {
    /// The sum over the six components of the largest `|W|` entry.
    w: F,
    /// The same for `|s|`, plus `|g|`.
    s: F,
}

impl<F: Real> WrenchScale<F> {
    /// Adds the magnitudes of `dL/dt / m`: the largest `|mu_i / m|` (on
    /// each of the three torque components) and `|nu_i / m|`.
    pub(super) fn add_rates(&mut self, mu: F, nu: F) {
        let three = F::from_f64(3.0);
        self.w += three * mu;
        self.s += three * nu;
    }

    pub(super) fn of(points: &WrenchPoints<F>, gravity: &[F; 3]) -> Self {
        let mut w = [F::ZERO; 6];
        let mut s = [F::ZERO; 6];
        for p in points.iter() {
            for (c, (row, sc)) in p.wy.iter().zip(&p.ws).enumerate() {
                if let (Some(ow), Some(os)) = (w.get_mut(c), s.get_mut(c)) {
                    (*ow, *os) = (
                        largest_abs([*ow, row[0], row[1], row[2]]),
                        largest_abs([*os, *sc]),
                    );
                }
            }
        }
        let g = gravity.iter().fold(F::ZERO, |a, v| a + v.abs());
        WrenchScale {
            w: w.iter().fold(F::ZERO, |a, v| a + *v),
            s: s.iter().fold(g, |a, v| a + *v),
        }
    }

    /// The scale of the row `m H_j (W y + s - [g; 0]) <= h_j`. A cone row
    /// is only known to within rounding of its largest entry in every
    /// entry (a computed cone mixes all six components), so each product
    /// is weighed with `|H_j|_inf`, not with its own entry: an entry that
    /// should be 0 but is 1e-17 still meets wrench components of hundreds.
    fn row(&self, mass: F, h: &[F; 6], hr: F) -> Scale<F> {
        let weight = mass * largest_abs(*h);
        Scale {
            coef: weight * self.w,
            rhs: hr.abs() + weight * self.s,
        }
    }
}

/// Magnitudes of an affine curve `alpha y + b` (position, velocity or
/// acceleration), as [`WrenchScale`] for the wrench.
pub(super) struct PointScale<F> {
    pub(super) alpha: F,
    pub(super) b: F,
}

impl<F: Real> PointScale<F> {
    pub(super) fn of(points: &ControlPoints<F>) -> Self {
        let mut out = PointScale {
            alpha: F::ZERO,
            b: F::ZERO,
        };
        for p in points.iter() {
            out.alpha = largest_abs([out.alpha, p.alpha]);
            out.b = largest_abs([out.b, p.b[0], p.b[1], p.b[2]]);
        }
        out
    }
}
