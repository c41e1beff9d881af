//! Assembly: the rows `E y <= e` of a problem, from the generated curve
//! forms, the phases' cones and kinematics, and the bounds; normalised, with
//! their origins, in a fixed-capacity [`Workspace`].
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

use super::plan::Plan;
use super::workspace::{CurveScratch, RowStore};
use super::{
    Formulation, Kinematics, Problem, ProblemKind, Region, RowKind, RowOrigin, Support, WrenchCone,
    MAX_PHASES,
};
use crate::curve::{
    AffinePoint, AffineWrench, BoundaryConditions, ControlPoints, Points, WrenchForm, WrenchPoints,
};
use crate::real::Real;
use crate::solver::dense::greater;
use crate::variant::Variant;

/// Boundary conditions of the curve. Capturability ends at rest, so its end
/// velocity, acceleration and jerk are zero whatever `goal` says.
pub(super) fn boundary<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    total: F,
) -> BoundaryConditions<F> {
    let rest = !matches!(p.kind, ProblemKind::Transition);
    BoundaryConditions {
        c0: p.start.c,
        dc0: p.start.dc,
        ddc0: p.start.ddc,
        dddc0: p.start.dddc,
        c1: p.goal.c,
        dc1: if rest { [F::ZERO; 3] } else { p.goal.dc },
        ddc1: if rest { [F::ZERO; 3] } else { p.goal.ddc },
        dddc1: if rest { [F::ZERO; 3] } else { p.goal.dddc },
        l0: p.start.l,
        // At rest, the angular momentum too.
        l1: if rest { [F::ZERO; 3] } else { p.goal.l },
        duration: total,
    }
}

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

/// Appends rows, normalising each and dropping those that carry no
/// information about `y` (see the module documentation).
pub(super) struct Assembler<'w, F, const ROWS: usize, const N: usize> {
    pub(super) rows: &'w mut RowStore<F, ROWS, N>,
    pub(super) needed: usize,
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
            contradiction: None,
            y_scale,
            tolerance,
            tau: degenerate::<F>(),
        }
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
    /// row independent of `y`; not finite: a breakdown) stay so. Without a
    /// branch per row, so that the compiler vectorises the loop.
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

    /// [`Self::normalise`] for three columns, without a branch per row, so
    /// that the compiler vectorises the loop.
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
    fn wrench<V: Variant>(
        &mut self,
        p: &Problem<'_, F, V>,
        cone: &WrenchCone<'_, F>,
        points: Wrenches<'_, F>,
        scale: &WrenchScale<F>,
        at: RowOrigin,
    ) {
        let g = p.gravity;
        for (j, (h, hr)) in cone.h_rows.iter().zip(cone.h_rhs).enumerate() {
            let mh = h.map(|v| p.mass * v);
            let row = ConeRow {
                mh,
                constant: *hr + (mh[0] * g[0] + mh[1] * g[1] + mh[2] * g[2]),
                scale: scale.row(p.mass, h, *hr),
                origin: at.numbered(j),
            };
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
        let margin = self.rows.margin;
        for (i, form) in forms.iter().enumerate() {
            let (e, raw) = row.at_form::<N>(form);
            let squared = squared_norm(&e);
            let origin = row.origin.at_point(i);
            if squared.is_finite() && raw.is_finite() && squared > threshold {
                let inverse = F::ONE / squared.sqrt();
                let e = e.map(|v| v * inverse);
                self.store(e, (raw + rounding) * inverse - margin, origin);
            } else {
                // Stored, if at all, as a row `normalise` leaves as it is.
                self.push(e, raw, origin, row.scale);
            }
        }
    }

    /// `K c <= k` at one affine point `c = alpha y + b`.
    fn position(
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
            let weight = F::from_f64(3.0) * row[0].abs().max(row[1].abs()).max(row[2].abs());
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
    fn interval(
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
    fn bound(&mut self, bound: F, a: &AffinePoint<F>, scale: &PointScale<F>, at: RowOrigin) {
        self.interval([-bound; 3], [bound; 3], a, scale, at);
    }

    /// `lower_k <= z_k <= upper_k` on each axis of the angular momentum's
    /// free point `z` (columns 3 to 5): rows `2 k` (upper) and `2 k + 1`.
    /// Nothing without those columns (validation refuses the bounds).
    fn z_interval(&mut self, lower: [F; 3], upper: [F; 3], at: RowOrigin) {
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
    fn fixed_bound(&mut self, bound: F, v: [F; 3], at: RowOrigin) {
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

/// The bounds on the angular momentum `L(t)`, the quadratic Bezier curve
/// `l0, z, l1` over the whole motion, and on its rate, the segment from
/// `2 (z - l0) / T` to `2 (l1 - z) / T` (docs/MATH.md section 9). Both are
/// exact at every `t`, so they are the same rows in every formulation.
///
/// On one axis, with `|l0|, |l1| <= M`: the curve's largest value exceeds
/// its ends only when `z > max(l0, l1)`, and is then
/// `(z^2 - l0 l1) / (2 z - l0 - l1)`; that is at most `M` exactly when
/// `z <= M + sqrt((M - l0) (M - l1))`. The lower bound is the same for `-L`.
fn angular_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let (l0, l1) = (bc.l0, bc.l1);
    if let Some(m) = p.max_angular_momentum {
        let at = |point| RowOrigin::at(0, RowKind::AngularMomentum, point);
        asm.fixed_bound(m, l0, at(1));
        asm.fixed_bound(m, l1, at(2));
        // With an end out of the bound (stored above as a contradiction),
        // the product may be negative: clamped, the rows stay finite.
        let reach = |a: F, b: F| ((m - a) * (m - b)).max(F::ZERO).sqrt();
        let (mut lower, mut upper) = ([F::ZERO; 3], [F::ZERO; 3]);
        for (((lo, hi), a), b) in lower.iter_mut().zip(upper.iter_mut()).zip(l0).zip(l1) {
            *hi = m + reach(a, b);
            *lo = -(m + reach(-a, -b));
        }
        asm.z_interval(lower, upper, at(0));
    }
    if let Some(rate) = p.max_angular_rate {
        let half = rate * bc.duration * F::from_f64(0.5);
        let at = |point| RowOrigin::at(0, RowKind::AngularRate, point);
        // |2 (z - l0) / T| <= rate, then |2 (l1 - z) / T| <= rate.
        asm.z_interval(l0.map(|v| v - half), l0.map(|v| v + half), at(0));
        asm.z_interval(l1.map(|v| v - half), l1.map(|v| v + half), at(1));
    }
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
    /// `(m H_j W, h_j + m H_j [g; 0] - m H_j s)` at the affine wrench `w`,
    /// by the full product (any `W`).
    fn at(&self, w: &AffineWrench<F>) -> ([F; 3], F) {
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
enum Wrenches<'v, F> {
    Forms(&'v [WrenchForm<F>]),
    General(&'v [AffineWrench<F>]),
}

impl<F> Wrenches<'_, F> {
    fn len(&self) -> usize {
        match self {
            Wrenches::Forms(w) => w.len(),
            Wrenches::General(w) => w.len(),
        }
    }
}

impl RowOrigin {
    fn at(phase: usize, kind: RowKind, point: usize) -> RowOrigin {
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
    fn add_rates(&mut self, mu: F, nu: F) {
        let three = F::from_f64(3.0);
        self.w += three * mu;
        self.s += three * nu;
    }

    pub(super) fn of(points: &WrenchPoints<F>, gravity: &[F; 3]) -> Self {
        let mut w = [F::ZERO; 6];
        let mut s = [F::ZERO; 6];
        for p in points.iter() {
            for (c, (row, sc)) in p.wy.iter().zip(&p.ws).enumerate() {
                let wc = row[0].abs().max(row[1].abs()).max(row[2].abs());
                if let (Some(ow), Some(os)) = (w.get_mut(c), s.get_mut(c)) {
                    (*ow, *os) = ((*ow).max(wc), (*os).max(sc.abs()));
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
        let weight = mass * h.iter().fold(F::ZERO, |m, v| m.max(v.abs()));
        Scale {
            coef: weight * self.w,
            rhs: hr.abs() + weight * self.s,
        }
    }
}

/// Magnitudes of an affine curve `alpha y + b` (position, velocity or
/// acceleration), as [`WrenchScale`] for the wrench.
pub(super) struct PointScale<F> {
    alpha: F,
    b: F,
}

impl<F: Real> PointScale<F> {
    pub(super) fn of(points: &ControlPoints<F>) -> Self {
        let mut out = PointScale {
            alpha: F::ZERO,
            b: F::ZERO,
        };
        for p in points.iter() {
            let b = p.b[0].abs().max(p.b[1].abs()).max(p.b[2].abs());
            out.alpha = out.alpha.max(p.alpha.abs());
            out.b = out.b.max(b);
        }
        out
    }
}

/// Each phase's span `[from, to]` as fractions `s = t / T` of the curve
/// (the last ends at exactly 1).
pub(super) fn phase_spans<F: Real>(durations: &[F], total: F) -> [(F, F); MAX_PHASES] {
    let mut spans = [(F::ZERO, F::ZERO); MAX_PHASES];
    let mut acc = F::ZERO;
    for (i, (span, d)) in spans.iter_mut().zip(durations).enumerate() {
        let from = acc / total;
        acc += *d;
        let to = if i + 1 == durations.len() {
            F::ONE
        } else {
            acc / total
        };
        *span = (from, to);
    }
    spans
}

/// The constraints of one phase at one point of the curve: the wrench (or
/// flight), the position (kinematics, region), velocity and acceleration
/// bounds, each given as an affine value with its scale.
struct PointConstraints<'v, F> {
    w: Wrenches<'v, F>,
    c: &'v [AffinePoint<F>],
    dc: &'v [AffinePoint<F>],
    ddc: &'v [AffinePoint<F>],
}

struct Scales<F> {
    w: WrenchScale<F>,
    c: PointScale<F>,
    dc: PointScale<F>,
    ddc: PointScale<F>,
}

fn phase_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    at: &PointConstraints<'_, F>,
    scales: &Scales<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let Some(ph) = p.phases.get(i) else { return };
    match &ph.support {
        Support::Contact(cone) => {
            let origin = RowOrigin::at(i, RowKind::Dynamic, 0);
            asm.wrench(p, cone, at.w, &scales.w, origin);
        }
        Support::Flight => {
            // No contact wrench: m (w - [g; 0]) = 0, i.e. ddc = g.
            for (j, ai) in at.ddc.iter().enumerate() {
                let origin = RowOrigin::at(i, RowKind::Flight, j);
                let flight = PointScale {
                    alpha: scales.ddc.alpha,
                    b: scales.ddc.b + p.gravity.iter().fold(F::ZERO, |m, g| m.max(g.abs())),
                };
                asm.interval(p.gravity, p.gravity, ai, &flight, origin);
            }
        }
    }
    for (j, ci) in at.c.iter().enumerate() {
        if let Some(k) = &ph.kinematics {
            asm.position(k, ci, &scales.c, RowOrigin::at(i, RowKind::Kinematic, j));
        }
        if let Some(Region { min, max }) = p.region {
            let origin = RowOrigin::at(i, RowKind::Region, j);
            asm.interval(min, max, ci, &scales.c, origin);
        }
    }
    if let Some(bound) = p.max_velocity {
        for (j, vi) in at.dc.iter().enumerate() {
            let origin = RowOrigin::at(i, RowKind::Velocity, j);
            asm.bound(bound, vi, &scales.dc, origin);
        }
    }
    if let Some(bound) = p.max_acceleration {
        for (j, ai) in at.ddc.iter().enumerate() {
            let origin = RowOrigin::at(i, RowKind::Acceleration, j);
            asm.bound(bound, ai, &scales.ddc, origin);
        }
    }
}

/// A typical magnitude of `y`: the largest fixed part of a control point.
pub(super) fn y_scale<F: Real>(points: &ControlPoints<F>) -> F {
    points.iter().fold(F::ZERO, |m, p| {
        m.max(p.b[0].abs()).max(p.b[1].abs()).max(p.b[2].abs())
    })
}

/// Where the rows are taken: as the problem's formulation says, or on the
/// pieces of a refinement [`Plan`] (their control points, or samples at
/// their Greville abscissae).
#[derive(Clone, Copy)]
pub(super) enum Layout<'p> {
    /// [`Problem::formulation`]'s pieces or samples.
    Formulation,
    /// Every control point of every piece of the plan (sufficient).
    Pieces(&'p Plan),
    /// Every family sampled at each piece's `d + 1` Greville abscissae,
    /// `d` the wrench degree (necessary).
    Samples(&'p Plan),
}

/// The curve forms every piece or sample is cut from.
struct Forms<F> {
    c: ControlPoints<F>,
    dc: ControlPoints<F>,
    ddc: ControlPoints<F>,
    scales: Scales<F>,
    /// Whether every wrench point has a [`WrenchForm`] (in `scratch.forms`).
    structured: bool,
}

pub(super) fn assemble<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    bc: &BoundaryConditions<F>,
    layout: Layout<'_>,
    scratch: &mut CurveScratch<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) -> bool {
    let v = p.variant;
    let total = bc.duration;
    let spans = phase_spans(durations, total);
    let degree = F::from_usize(v.info().degree);
    // The Bezier forms of w, c, dc and ddc serve both formulations: the
    // continuous one constrains their control points piece by piece, the
    // discretized one their values at the samples, by de Casteljau. (The
    // power basis, evaluated by Horner, loses the digits of its large
    // alternating coefficients: at degree 9 in f32, enough to call a
    // clearly infeasible step feasible.)
    v.wrench_points_into(bc, &p.gravity, &mut scratch.w);
    let mut c = ControlPoints::EMPTY;
    v.control_points_into(bc, &mut c);
    let dc = c.differences(degree / total);
    let ddc = dc.differences((degree - F::ONE) / total);
    // A straight line (degree 1) has the zero acceleration: one point.
    let ddc = if ddc.is_empty() {
        Points::from_array([AffinePoint::default()])
    } else {
        ddc
    };
    let mut scales = Scales {
        w: WrenchScale::of(&scratch.w, &p.gravity),
        c: PointScale::of(&c),
        dc: PointScale::of(&dc),
        ddc: PointScale::of(&ddc),
    };
    // The wrench points in the form the fast row product reads, if they
    // all have it (a piece or a sample of them then has it too).
    scratch.forms.clear();
    let structured = scratch
        .w
        .iter()
        .all(|w| WrenchForm::of(w).is_some_and(|form| scratch.forms.push(form)));
    // With angular momentum the torque gains dL/dt / m at each point
    // (docs/MATH.md section 9): its `z` part and its constant part. The
    // generated variants' points always have the form that carries it.
    if v.info().angular_momentum() {
        if !structured {
            return false;
        }
        v.angular_rate_points_into(bc, &mut scratch.rates);
        if scratch.rates.len() != scratch.forms.len() {
            return false;
        }
        let inverse_mass = F::ONE / p.mass;
        let (mut mu_max, mut nu_max) = (F::ZERO, F::ZERO);
        for (form, rate) in scratch
            .forms
            .as_mut_slice()
            .iter_mut()
            .zip(scratch.rates.iter())
        {
            form.mu = rate.alpha * inverse_mass;
            for (s, nu) in form.s.iter_mut().skip(3).zip(rate.b) {
                *s += nu * inverse_mass;
                nu_max = nu_max.max((nu * inverse_mass).abs());
            }
            mu_max = mu_max.max(form.mu.abs());
        }
        scales.w.add_rates(mu_max, nu_max);
    }
    let forms = Forms {
        c,
        dc,
        ddc,
        scales,
        structured,
    };
    // One call site for each kind of cut (pieces, samples): each inlined
    // once, so the formulations' frames do not add up.
    let d = v.info().wrench_degree.max(1);
    for (i, (from, to)) in spans.iter().take(p.phases.len()).enumerate() {
        let (from, to) = (*from, *to);
        match (layout, p.formulation) {
            (Layout::Formulation, Formulation::Elevated(r)) => {
                elevated_rows(p, i, (from, to), r, &forms, scratch, asm);
            }
            (Layout::Samples(_), _)
            | (Layout::Formulation, Formulation::PointsPerPhase(_) | Formulation::TimeStep(_)) => {
                let count = match layout {
                    Layout::Samples(plan) => plan.count_in_phase(i).saturating_mul(d + 1),
                    _ => samples_in_phase(p, durations, i),
                };
                for j in 0..count {
                    let fraction = match layout {
                        // Sample `j % (d + 1)` of the plan's piece `j / (d + 1)`:
                        // its Greville abscissae `a + (b - a) k / d`.
                        Layout::Samples(plan) => {
                            // (Checked: no division-by-zero path for the
                            // optimiser to keep, though `d + 1 >= 2`.)
                            let per_piece = d.saturating_add(1);
                            let (a, b) = plan
                                .in_phase(i)
                                .nth(j.checked_div(per_piece).unwrap_or(0))
                                .map_or((F::ZERO, F::ONE), |piece| piece.span(F::ZERO, F::ONE));
                            let k = j.checked_rem(per_piece).unwrap_or(0);
                            a + (b - a) * (F::from_usize(k) / F::from_usize(d))
                        }
                        _ => sample_fraction(p, durations, i, j, count),
                    };
                    let sj = from + (to - from) * fraction;
                    sample_rows(p, i, sj, j, &forms, scratch, asm);
                }
            }
            _ => {
                let count = match layout {
                    Layout::Pieces(plan) => plan.count_in_phase(i),
                    _ => subdivisions(p.formulation),
                };
                for q in 0..count {
                    let span = match layout {
                        Layout::Pieces(plan) => plan
                            .in_phase(i)
                            .nth(q)
                            .map_or((from, to), |piece| piece.span(from, to)),
                        _ => sub_span(from, to, q, count),
                    };
                    piece_rows(p, i, span, q, &forms, scratch, asm);
                }
            }
        }
    }
    angular_rows(p, bc, asm);
    true
}

/// The rows of phase `i` at every control point of its piece on the span
/// `(a, b)` (fractions of the whole curve), the phase's `ordinal`-th piece.
fn piece_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    (a, b): (F, F),
    ordinal: usize,
    forms: &Forms<F>,
    scratch: &mut CurveScratch<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let before = asm.rows.len;
    // The piece is cut in place, in the workspace: a wrench curve is a
    // kilobyte or two, too much to copy on the stack.
    let w = if forms.structured {
        scratch.form_piece = scratch.forms;
        scratch.form_piece.restrict(a, b);
        Wrenches::Forms(&scratch.form_piece)
    } else {
        scratch.piece = scratch.w;
        scratch.piece.restrict(a, b);
        Wrenches::General(&scratch.piece)
    };
    let (cp, dcp, ddcp) = (
        forms.c.segment(a, b),
        forms.dc.segment(a, b),
        forms.ddc.segment(a, b),
    );
    let at = PointConstraints {
        w,
        c: &cp,
        dc: &dcp,
        ddc: &ddcp,
    };
    phase_rows(p, i, &at, &forms.scales, asm);
    if ordinal > 0 {
        // Points are numbered through the phase's pieces: piece `q`'s
        // point `i` of a family of `n` points per piece is `q n + i`.
        let counts = PieceCounts {
            w: at.w.len(),
            c: cp.len(),
            dc: dcp.len(),
            ddc: ddcp.len(),
        };
        renumber(asm, before, |o| {
            usize::from(o.point).saturating_add(counts.of(o.kind).saturating_mul(ordinal))
        });
    }
}

/// The rows of phase `i` on its piece `(a, b)`: the wrench rows at each
/// control point of the piece elevated by `r` degrees, formed one point at
/// a time (no larger buffer), the other rows at the piece's own points.
// Not inlined: its frame (the elevated point, the pieces of c) would add to
// every formulation's.
#[inline(never)]
fn elevated_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    (a, b): (F, F),
    r: usize,
    forms: &Forms<F>,
    scratch: &mut CurveScratch<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let (cp, dcp, ddcp) = (
        forms.c.segment(a, b),
        forms.dc.segment(a, b),
        forms.ddc.segment(a, b),
    );
    let at = PointConstraints {
        w: Wrenches::Forms(&[]),
        c: &cp,
        dc: &dcp,
        ddc: &ddcp,
    };
    phase_rows(p, i, &at, &forms.scales, asm);
    let Some(Support::Contact(cone)) = p.phases.get(i).map(|ph| ph.support) else {
        return;
    };
    let points = if forms.structured {
        scratch.form_piece = scratch.forms;
        scratch.form_piece.restrict(a, b);
        scratch.form_piece.len()
    } else {
        scratch.piece = scratch.w;
        scratch.piece.restrict(a, b);
        scratch.piece.len()
    };
    for k in 0..points.saturating_add(r) {
        let origin = RowOrigin::at(i, RowKind::Dynamic, 0);
        let before = asm.rows.len;
        let (form, general);
        let w = if forms.structured {
            form = scratch.form_piece.elevated_point(r, k);
            Wrenches::Forms(core::slice::from_ref(&form))
        } else {
            general = scratch.piece.elevated_point(r, k);
            Wrenches::General(core::slice::from_ref(&general))
        };
        asm.wrench(p, &cone, w, &forms.scales.w, origin);
        // The rows of this elevated point are numbered by it.
        renumber(asm, before, |_| k);
    }
}

/// The rows of phase `i` at the curve's value at `sj` (a fraction of the
/// whole curve), numbered as sample `index` of the phase.
fn sample_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    sj: F,
    index: usize,
    forms: &Forms<F>,
    scratch: &mut CurveScratch<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let (form, general);
    let w = if forms.structured {
        scratch.form_piece = scratch.forms;
        form = scratch.form_piece.value_in_place(sj);
        Wrenches::Forms(core::slice::from_ref(&form))
    } else {
        scratch.piece = scratch.w;
        general = scratch.piece.value_in_place(sj);
        Wrenches::General(core::slice::from_ref(&general))
    };
    let (cj, dcj, ddcj) = (
        forms.c.bezier_at(sj),
        forms.dc.bezier_at(sj),
        forms.ddc.bezier_at(sj),
    );
    let at = PointConstraints {
        w,
        c: core::slice::from_ref(&cj),
        dc: core::slice::from_ref(&dcj),
        ddc: core::slice::from_ref(&ddcj),
    };
    let before = asm.rows.len;
    phase_rows(p, i, &at, &forms.scales, asm);
    // The rows of this sample are numbered by the sample.
    renumber(asm, before, |_| index);
}

/// Sets the point of every row assembled since `before` to `point(origin)`.
fn renumber<F, const ROWS: usize, const N: usize>(
    asm: &mut Assembler<'_, F, ROWS, N>,
    before: usize,
    point: impl Fn(&RowOrigin) -> usize,
) {
    for o in asm.rows.origin.iter_mut().take(asm.rows.len).skip(before) {
        o.point = u16::try_from(point(o)).unwrap_or(u16::MAX);
    }
}

/// Sub-pieces per phase of a continuous formulation (1 otherwise).
fn subdivisions<F>(f: Formulation<F>) -> usize {
    match f {
        Formulation::Subdivided(k) => k.max(1),
        _ => 1,
    }
}

/// Sub-piece `piece` of `pieces` of the span `[from, to]` (the last ends
/// at exactly `to`).
fn sub_span<F: Real>(from: F, to: F, piece: usize, pieces: usize) -> (F, F) {
    if pieces <= 1 {
        return (from, to);
    }
    let at = |q: usize| from + (to - from) * (F::from_usize(q) / F::from_usize(pieces));
    let end = if piece + 1 >= pieces {
        to
    } else {
        at(piece + 1)
    };
    (at(piece), end)
}

/// Control points per sub-piece of each constraint family.
struct PieceCounts {
    w: usize,
    c: usize,
    dc: usize,
    ddc: usize,
}

impl PieceCounts {
    fn of(&self, kind: RowKind) -> usize {
        match kind {
            RowKind::Dynamic => self.w,
            RowKind::Kinematic | RowKind::Region => self.c,
            RowKind::Velocity => self.dc,
            RowKind::Acceleration | RowKind::Flight => self.ddc,
            // Not per piece: numbered by their own points.
            RowKind::AngularMomentum | RowKind::AngularRate => 0,
        }
    }
}

/// Evaluation points in phase `i`: the samples, both ends included.
/// `PointsPerPhase(k)` takes `k` evenly spaced ones; `TimeStep(dt)` the
/// phase's start, every `dt` after it and the phase's end.
pub(super) fn samples_in_phase<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    i: usize,
) -> usize {
    match p.formulation {
        Formulation::Continuous
        | Formulation::Subdivided(_)
        | Formulation::Elevated(_)
        | Formulation::Adaptive { .. } => p.variant.info().wrench_degree + 1,
        Formulation::PointsPerPhase(k) => k,
        Formulation::TimeStep(dt) => time_steps(durations.get(i).copied(), dt).saturating_add(1),
    }
}

/// Intervals of at most `dt` that cover `span`: `ceil(span / dt)`, where
/// a ratio within rounding of an integer counts as that integer.
fn time_steps<F: Real>(span: Option<F>, dt: F) -> usize {
    let ratio = span.unwrap_or(F::ZERO) / dt;
    // Within rounding of an integer: 1e-9 relative in f64, a few ulps in f32.
    let slack = F::from_f64(1e-9).max(F::from_f64(4.0) * F::EPSILON);
    let exact = ratio - slack * ratio.max(F::ONE);
    // Saturates: a tiny step is a capacity error, not a long loop.
    if !greater(F::from_f64(1.0e9), exact) {
        return 1_000_000_000;
    }
    let mut steps = exact.to_usize();
    if F::from_usize(steps) < exact {
        steps += 1;
    }
    steps.max(1)
}

/// Where sample `j` of `count` lies in its phase, as a fraction of it.
fn sample_fraction<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    i: usize,
    j: usize,
    count: usize,
) -> F {
    let last = count.saturating_sub(1).max(1);
    match p.formulation {
        Formulation::TimeStep(dt) if j < last => {
            let span = durations.get(i).copied().unwrap_or(F::ONE);
            (F::from_usize(j) * dt / span).min(F::ONE)
        }
        Formulation::TimeStep(_) => F::ONE,
        _ => F::from_usize(j) / F::from_usize(last),
    }
}

#[cfg(test)]
mod tests {
    use crate::curve::{BoundaryConditions, WrenchForm, WrenchForms, WrenchPoints};
    use crate::VariantId;

    /// Every variant's wrench points, and the pieces and samples cut from
    /// them, have the exact [`WrenchForm`] the fast row product relies on
    /// (else the assembly falls back to the general product: right, but
    /// slower), with `W y = [a y; v x y]`; and a piece cut from the forms
    /// is exactly the form of the piece cut from the points, so both paths
    /// assemble the same rows.
    #[test]
    fn wrench_points_have_the_form_the_fast_row_product_relies_on() {
        let bc = BoundaryConditions {
            c0: [0.05, -0.02, 0.81],
            dc0: [0.3, 0.1, -0.05],
            ddc0: [0.5, -0.2, 0.1],
            dddc0: [1.5, 0.4, -0.8],
            c1: [0.31, 0.04, 0.78],
            dc1: [0.2, -0.1, 0.02],
            ddc1: [-0.3, 0.1, 0.05],
            dddc1: [-0.7, 1.1, 0.3],
            l0: [2.0, -1.5, 0.5],
            l1: [-0.5, 1.0, 3.0],
            duration: 1.3,
        };
        let (g, y) = ([0.0, 0.0, -9.81], [0.37, -1.3, 0.52]);
        for v in VariantId::ALL {
            let mut w = WrenchPoints::EMPTY;
            v.wrench_points_into(&bc, &g, &mut w);
            let mut forms = WrenchForms::EMPTY;
            for p in w.iter() {
                assert!(forms.push(WrenchForm::of(p).unwrap_or_else(|| panic!("{}", v.name()))));
            }
            for (from, to) in [(0.0, 0.3), (0.2, 0.7), (0.55, 1.0)] {
                let (mut piece, mut form_piece) = (w, forms);
                piece.restrict(from, to);
                form_piece.restrict(from, to);
                assert_eq!(piece.len(), form_piece.len());
                for (p, f) in piece.iter().zip(form_piece.iter()) {
                    assert_eq!(WrenchForm::of(p).as_ref(), Some(f), "{}", v.name());
                }
                let (mut sample, mut form_sample) = (w, forms);
                let (p, f) = (sample.value_in_place(to), form_sample.value_in_place(to));
                assert_eq!(WrenchForm::of(&p), Some(f), "{}", v.name());
            }
            for p in w.iter() {
                let WrenchForm {
                    a, v: [vx, vy, vz], ..
                } = WrenchForm::of(p).unwrap_or_else(|| panic!("{}", v.name()));
                let expected = [
                    a * y[0],
                    a * y[1],
                    a * y[2],
                    vy * y[2] - vz * y[1],
                    vz * y[0] - vx * y[2],
                    vx * y[1] - vy * y[0],
                ];
                for (row, e) in p.wy.iter().zip(expected) {
                    let wy: f64 = row.iter().zip(&y).map(|(r, y)| r * y).sum();
                    assert!((wy - e).abs() <= 1e-12 * (1.0 + e.abs()), "{}", v.name());
                }
            }
        }
    }
}
