//! Rows as they are stored: each appended normalised, with its origin, in
//! the workspace's [`super::workspace::RowStore`]. The row families
//! (`super::family`) form their rows through the [`Assembler`]; what they
//! share lives here: a row pushed and normalised, an interval on an affine
//! point, the magnitudes a row was formed from.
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
use super::{RowKind, RowOrigin};
use crate::curve::{AffinePoint, ControlPoints};
use crate::real::{largest_abs, Real};
use crate::solver::dense::greater;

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
    /// Whether the wrench rows of structured points are left out, only
    /// counted (`family::WrenchRows::Deferred`).
    pub(super) defers_wrench: bool,
    /// The wrench rows left out, or checked at a point and not stored
    /// (`violated_wrench_rows`: satisfied there to the tolerance, or formed
    /// by an earlier pass).
    pub(super) unformed: usize,
    /// For `violated_wrench_rows`: the largest violation at the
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
    pub(super) tau: F,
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

pub(super) fn squared_norm<F: Real, const N: usize>(row: &[F; N]) -> F {
    row.iter().fold(F::ZERO, |a, v| a + *v * *v)
}

impl<'w, F: Real, const ROWS: usize, const N: usize> Assembler<'w, F, ROWS, N> {
    pub(super) fn new(rows: &'w mut RowStore<F, ROWS, N>, y_scale: F, tolerance: F) -> Self {
        Assembler {
            rows,
            needed: 0,
            defers_wrench: false,
            unformed: 0,
            unformed_violation: F::ZERO,
            contradiction: None,
            y_scale,
            tolerance,
            tau: degenerate::<F>(),
        }
    }

    /// Whether the wrench rows of structured points are left out (rows on
    /// demand's first pass): the assembly need not cut them.
    pub(super) fn defers_wrench_rows(&self) -> bool {
        self.defers_wrench
    }

    /// Counts `rows` wrench rows left out (rows on demand's first pass).
    pub(super) fn defer(&mut self, rows: usize) {
        self.unformed = self.unformed.saturating_add(rows);
    }

    /// The squared norm a row of this scale must exceed to depend on `y`
    /// (see the module documentation).
    pub(super) fn dependence_threshold(&self, scale: &Scale<F>) -> F {
        let threshold = self.tau * scale.coef;
        threshold * threshold
    }

    /// The magnitudes a row of this scale was formed from, at a typical `y`.
    pub(super) fn magnitude(&self, scale: &Scale<F>) -> F {
        scale.rhs + scale.coef * self.y_scale
    }

    /// How much a row of this scale is widened: the rounding of the
    /// magnitudes that formed it.
    pub(super) fn rounding(&self, scale: &Scale<F>) -> F {
        F::from_f64(4.0) * F::EPSILON * self.magnitude(scale)
    }

    /// Appends a row, widened but not yet normalised: each method that
    /// pushes rows ends with [`Self::normalise`] over the rows it pushed.
    /// (Two passes: the normalising one is a branch-free loop over the
    /// stored columns, with one square root and one division per row.)
    pub(super) fn push(&mut self, row: [F; N], rhs: F, origin: RowOrigin, scale: Scale<F>) {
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
    pub(super) fn normalise(&mut self, start: usize, dynamic: bool) {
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
    pub(super) fn store(&mut self, row: [F; N], rhs: F, origin: RowOrigin) -> Option<usize> {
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

    pub(super) fn numbered(self, row: usize) -> RowOrigin {
        RowOrigin {
            row: u16::try_from(row).unwrap_or(u16::MAX),
            ..self
        }
    }

    pub(super) fn at_point(self, point: usize) -> RowOrigin {
        RowOrigin {
            point: u16::try_from(point).unwrap_or(u16::MAX),
            ..self
        }
    }
}

/// Magnitudes of an affine curve `alpha y + b` (position, velocity or
/// acceleration), as `family::WrenchScale` for the wrench.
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
