//! The wrench family: each contact phase's wrench cone `A w <= a` at the
//! wrench curve's points (docs/MATH.md section 2), a flight phase's
//! `ddc = g`; the cone's validation and row count; the rows of one cone
//! row at every wrench point formed by the structured product; and rows
//! on demand (the wrench rows a point violates, formed after the others).

use crate::curve::{
    AffinePoint, AffineWrench, WrenchForm, WrenchForms, WrenchPoints, MAX_WRENCH_POINTS,
};
use crate::problem::check::check_rows;
use crate::problem::layout::{phase_spans, Cut, Cuts, Layout};
use crate::problem::rows::{first_three, squared_norm, widen, Assembler, PointScale, Scale};
use crate::problem::shape::{PhasePoints, PhaseShape};
use crate::problem::workspace::CurveScratch;
use crate::problem::{
    Field, Phase, Problem, ProblemError, RowKind, RowOrigin, Support, WrenchCone,
};
use crate::real::{largest_abs, Real};
use crate::solver::dense::{dot, greater};
use crate::variant::Variant;

/// Phase `i`'s cone: one right-hand side a row, every number in range.
#[inline(always)]
pub(crate) fn validate_phase<F: Real>(i: usize, phase: &Phase<'_, F>) -> Result<(), ProblemError> {
    if let Support::Contact(cone) = &phase.support {
        let row = |row| Field::ConeRows { phase: i, row };
        check_rows(cone.h_rows, cone.h_rhs, row, Field::ConeRhs(i))?;
    }
    Ok(())
}

/// The rows of one phase: its cone's at each wrench point, or six a point
/// of the acceleration in flight.
pub(crate) const fn rows(phase: &PhaseShape, points: &PhasePoints) -> usize {
    match phase.cone_rows {
        Some(rows) => points.w.saturating_mul(rows),
        None => points.ddc.saturating_mul(6),
    }
}

/// The rows of phase `i` at the wrench points `w` (a contact phase), or
/// at the acceleration's points `ddc` (flight: no contact wrench, so
/// `m (w - [g; 0]) = 0`, i.e. `ddc = g`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn phase_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    phase: &Phase<'_, F>,
    w: Wrenches<'_, F>,
    ddc: &[AffinePoint<F>],
    w_scale: &WrenchScale<F>,
    ddc_scale: &PointScale<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    match &phase.support {
        Support::Contact(cone) => {
            let origin = RowOrigin::at(i, RowKind::Dynamic, 0);
            asm.wrench(p, cone, w, w_scale, origin);
        }
        Support::Flight => {
            for (j, ai) in ddc.iter().enumerate() {
                let origin = RowOrigin::at(i, RowKind::Flight, j);
                let flight = PointScale {
                    alpha: ddc_scale.alpha,
                    b: ddc_scale.b + largest_abs(p.gravity),
                };
                asm.interval(p.gravity, p.gravity, ai, &flight, origin);
            }
        }
    }
}

/// Which contact-wrench rows an assembly forms ([`Settings::rows_on_demand`](crate::solver::Settings::rows_on_demand)).
#[derive(Clone, Copy, Debug)]
pub(crate) enum WrenchRows {
    /// Every one, with every other family's rows: the full assembly.
    All,
    /// None (the other families' rows only): the first pass of rows on
    /// demand; [`violated_rows`] forms those a point
    /// needs. Rows of a general (unstructured) wrench curve, which cannot
    /// be checked through its forms, are formed all the same.
    Deferred,
}

impl WrenchRows {
    /// Whether the wrench rows of structured points are left out.
    pub(crate) fn deferred(self) -> bool {
        matches!(self, WrenchRows::Deferred)
    }
}

impl<F: Real, const ROWS: usize, const N: usize> Assembler<'_, F, ROWS, N> {
    /// `A w <= a` at each affine wrench `w_i = W_i y + s_i` of `points`
    /// (docs/MATH.md section 2), with `A = m H`: row `j` at point `i` is
    /// `(m H_j W_i) y <= h_j + m H_j [g; 0] - m H_j s_i`. Cone row by cone
    /// row, so that what depends on `H_j` alone (`m H_j`, its constant
    /// part, its scale) is computed once for all the points.
    pub(crate) fn wrench<V: Variant>(
        &mut self,
        p: &Problem<'_, F, V>,
        cone: &WrenchCone<'_, F>,
        points: Wrenches<'_, F>,
        scale: &WrenchScale<F>,
        at: RowOrigin,
    ) {
        if let (true, Wrenches::Forms(forms)) = (self.defers_wrench, points) {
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
    pub(crate) fn violated_wrench_rows<V: Variant>(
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
}

/// Rows on demand: every wrench row of `layout` checked at `x` and those
/// `x` violates formed into `asm` ([`Assembler::violated_wrench_rows`]),
/// numbered as the full assembly numbers them. Reads the wrench curve a
/// full pass of the same solve left in `scratch`, and its `scale`. A curve
/// without the structured form has had every wrench row formed: nothing
/// to check.
#[allow(clippy::too_many_arguments)]
pub(crate) fn violated_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    total: F,
    layout: Layout<'_>,
    scratch: &mut CurveScratch<F>,
    scale: &WrenchScale<F>,
    x: &[F; N],
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    if scratch.forms.len() != scratch.w.len() {
        return;
    }
    let spans = phase_spans(durations, total);
    let mut rest = Remainder {
        forms: None,
        from: F::ZERO,
    };
    for (i, cut) in Cuts::new(p, durations, layout, &spans) {
        let Some(Support::Contact(cone)) = p.phases.get(i).map(|ph| ph.support) else {
            continue;
        };
        let at = RowOrigin::at(i, RowKind::Dynamic, 0);
        match cut {
            Cut::Piece {
                span: (a, b),
                ordinal,
            } => {
                rest.cut(&scratch.forms, (a, b), &mut scratch.form_piece);
                let forms = scratch.form_piece.as_slice();
                let first = ordinal.saturating_mul(forms.len());
                asm.violated_wrench_rows(p, &cone, forms, scale, at, first, x);
            }
            Cut::Sample { at: s, index } => {
                scratch.form_piece = scratch.forms;
                let form = scratch.form_piece.value_in_place(s);
                let form = core::slice::from_ref(&form);
                asm.violated_wrench_rows(p, &cone, form, scale, at, index, x);
            }
            Cut::Elevated { span: (a, b), r } => {
                scratch.form_piece = scratch.forms;
                scratch.form_piece.restrict(a, b);
                for k in 0..scratch.form_piece.len().saturating_add(r) {
                    let form = scratch.form_piece.elevated_point(r, k);
                    let form = core::slice::from_ref(&form);
                    asm.violated_wrench_rows(p, &cone, form, scale, at, k, x);
                }
            }
        }
    }
}

/// What is left of a wrench curve once the pieces before have been cut
/// off it: the forms of the curve on `[from, 1]` (`None`: the whole curve,
/// not copied yet). The pieces come in time order, so each is split off
/// the rest in one de Casteljau pass, where cutting it from the whole
/// curve takes two (a middle piece's ends).
struct Remainder<F> {
    forms: Option<WrenchForms<F>>,
    from: F,
}

impl<F: Real> Remainder<F> {
    /// The forms of the piece on `[a, b]` of the curve `whole` into `out`.
    #[inline(always)]
    fn cut(&mut self, whole: &WrenchForms<F>, (a, b): (F, F), out: &mut WrenchForms<F>) {
        if a < self.from || (self.forms.is_none() && b == F::ONE) {
            // Before the rest (not in time order), or a piece that ends the
            // curve before anything was cut: from the whole curve.
            *out = *whole;
            out.restrict(a, b);
            return;
        }
        let rest = self.forms.get_or_insert(*whole);
        // `from < 1` always, and `a <= b < 1` where `1 - a` divides: no
        // division by zero.
        if a > self.from {
            rest.restrict((a - self.from) / (F::ONE - self.from), F::ONE);
            self.from = a;
        }
        if b < F::ONE {
            rest.split_left_off((b - a) / (F::ONE - a), out);
            self.from = b;
        } else {
            *out = *rest;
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
    /// by the full product (any `W`). (Inlined: each point's row is
    /// formed in the loop over the points.)
    #[inline(always)]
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
pub(crate) enum Wrenches<'v, F> {
    Forms(&'v [WrenchForm<F>]),
    General(&'v [AffineWrench<F>]),
}

impl<F> Wrenches<'_, F> {
    pub(crate) fn len(&self) -> usize {
        match self {
            Wrenches::Forms(w) => w.len(),
            Wrenches::General(w) => w.len(),
        }
    }
}

/// Per-component magnitudes of a wrench curve `W y + s`: the largest entry
/// of each row of `W` and of `s` over its control points (a point of the
/// curve or of a piece, convex combinations of them, is no larger).
pub(crate) struct WrenchScale<F> {
    /// The sum over the six components of the largest `|W|` entry.
    w: F,
    /// The same for `|s|`, plus `|g|`.
    s: F,
}

impl<F: Real> WrenchScale<F> {
    /// Adds the magnitudes of `dL/dt / m`: the largest `|mu_i / m|` (on
    /// each of the three torque components) and `|nu_i / m|`.
    pub(crate) fn add_rates(&mut self, mu: F, nu: F) {
        let three = F::from_f64(3.0);
        self.w += three * mu;
        self.s += three * nu;
    }

    pub(crate) fn of(points: &WrenchPoints<F>, gravity: &[F; 3]) -> Self {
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
