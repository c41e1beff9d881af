//! Assembly: the rows `E y <= e` of a problem, laid out by formulation
//! (the control points of each phase's pieces, their elevation, or
//! samples), from the generated curve forms, the phases' cones and
//! kinematics, and the bounds; each row stored by [`super::rows`].

use super::plan::Plan;
use super::rows::{Assembler, PointScale, WrenchScale, Wrenches};
use super::workspace::CurveScratch;
use super::{Formulation, Problem, ProblemKind, Region, RowKind, RowOrigin, Support, MAX_PHASES};
use crate::curve::{AffinePoint, BoundaryConditions, ControlPoints, Points, WrenchForm};
use crate::real::{largest_abs, Real};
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
                    b: scales.ddc.b + largest_abs(p.gravity),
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
    largest_abs(points.iter().flat_map(|p| p.b))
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
) -> Option<WrenchScale<F>> {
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
            return None;
        }
        v.angular_rate_points_into(bc, &mut scratch.rates);
        if scratch.rates.len() != scratch.forms.len() {
            return None;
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
    for (i, cut) in Cuts::new(p, durations, layout, &spans) {
        match cut {
            Cut::Piece { span, ordinal } => piece_rows(p, i, span, ordinal, &forms, scratch, asm),
            Cut::Elevated { span, r } => elevated_rows(p, i, span, r, &forms, scratch, asm),
            Cut::Sample { at, index } => sample_rows(p, i, at, index, &forms, scratch, asm),
        }
    }
    angular_rows(p, bc, asm);
    Some(forms.scales.w)
}

/// Where a phase's rows are taken: a cut of its span, as [`Layout`] says.
#[derive(Clone, Copy)]
enum Cut<F> {
    /// The control points of the piece on `span` (fractions of the whole
    /// curve), the phase's `ordinal`-th piece.
    Piece { span: (F, F), ordinal: usize },
    /// The control points of the piece on `span` elevated by `r` degrees.
    Elevated { span: (F, F), r: usize },
    /// The curve's value at `at` (a fraction of the whole curve), the
    /// phase's `index`-th sample.
    Sample { at: F, index: usize },
}

/// Every cut of every phase of a layout, in the order their rows are laid
/// out: `(phase, cut)`. An iterator, not a visitor taking a closure, so
/// that what each cut assembles is compiled into its caller's frame (a
/// closure of that size is not inlined, and its frame adds to the solve's);
/// inlined throughout, so that a formulation known at compile time (a
/// firmware's) keeps only its own cuts' code.
struct Cuts<'a, 'p, F, V> {
    p: &'a Problem<'p, F, V>,
    durations: &'a [F],
    layout: Layout<'a>,
    spans: &'a [(F, F); MAX_PHASES],
    /// The phase, and the next cut in it of `count`.
    phase: usize,
    next: usize,
    count: usize,
}

impl<'a, 'p, F: Real, V: Variant> Cuts<'a, 'p, F, V> {
    #[inline(always)]
    fn new(
        p: &'a Problem<'p, F, V>,
        durations: &'a [F],
        layout: Layout<'a>,
        spans: &'a [(F, F); MAX_PHASES],
    ) -> Self {
        let mut cuts = Cuts {
            p,
            durations,
            layout,
            spans,
            phase: 0,
            next: 0,
            count: 0,
        };
        cuts.count = cuts.count_in(0);
        cuts
    }

    /// The wrench's degree (at least 1).
    #[inline(always)]
    fn wrench_degree(&self) -> usize {
        self.p.variant.info().wrench_degree.max(1)
    }

    /// Whether phase `i` is cut into samples (else pieces, or one
    /// elevated piece).
    #[inline(always)]
    fn sampled(&self) -> bool {
        matches!(
            (self.layout, self.p.formulation),
            (Layout::Samples(_), _)
                | (
                    Layout::Formulation,
                    Formulation::PointsPerPhase(_) | Formulation::TimeStep(_)
                )
        )
    }

    /// The cuts of phase `i`.
    #[inline(always)]
    fn count_in(&self, i: usize) -> usize {
        let d = self.wrench_degree();
        match (self.layout, self.p.formulation) {
            (Layout::Formulation, Formulation::Elevated(_)) => 1,
            (Layout::Samples(plan), _) => plan.count_in_phase(i).saturating_mul(d + 1),
            _ if self.sampled() => samples_in_phase(self.p, self.durations, i),
            (Layout::Pieces(plan), _) => plan.count_in_phase(i),
            _ => subdivisions(self.p.formulation),
        }
    }

    /// Cut `j` of phase `i`, spanning `[from, to]`.
    #[inline(always)]
    fn cut(&self, i: usize, j: usize, (from, to): (F, F)) -> Cut<F> {
        let count = self.count;
        match (self.layout, self.p.formulation) {
            (Layout::Formulation, Formulation::Elevated(r)) => Cut::Elevated {
                span: (from, to),
                r,
            },
            _ if self.sampled() => {
                let fraction = match self.layout {
                    // Sample `j % (d + 1)` of the plan's piece `j / (d + 1)`:
                    // its Greville abscissae `a + (b - a) k / d`.
                    Layout::Samples(plan) => {
                        let d = self.wrench_degree();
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
                    _ => sample_fraction(self.p, self.durations, i, j, count),
                };
                Cut::Sample {
                    at: from + (to - from) * fraction,
                    index: j,
                }
            }
            (Layout::Pieces(plan), _) => Cut::Piece {
                span: plan
                    .in_phase(i)
                    .nth(j)
                    .map_or((from, to), |piece| piece.span(from, to)),
                ordinal: j,
            },
            _ => Cut::Piece {
                span: sub_span(from, to, j, count),
                ordinal: j,
            },
        }
    }
}

impl<F: Real, V: Variant> Iterator for Cuts<'_, '_, F, V> {
    type Item = (usize, Cut<F>);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        while self.phase < self.p.phases.len() {
            let (i, j) = (self.phase, self.next);
            if j < self.count {
                self.next += 1;
                let span = self.spans.get(i).copied().unwrap_or((F::ZERO, F::ONE));
                return Some((i, self.cut(i, j, span)));
            }
            self.phase += 1;
            self.next = 0;
            self.count = self.count_in(self.phase);
        }
        None
    }
}

/// Rows on demand: every wrench row of `layout` checked at `x` and those
/// `x` violates formed into `asm` ([`Assembler::violated_wrench_rows`]),
/// numbered as the full assembly numbers them. Reads the wrench curve a
/// full pass of the same solve left in `scratch`, and its `scale`. A curve
/// without the structured form has had every wrench row formed: nothing
/// to check.
#[allow(clippy::too_many_arguments)]
pub(super) fn violated_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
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
                scratch.form_piece = scratch.forms;
                scratch.form_piece.restrict(a, b);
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
    let w = if forms.structured && asm.defers_wrench_rows() {
        // Left out, not cut: the whole curve's points, as many as the
        // piece's, only counted.
        Wrenches::Forms(&scratch.forms)
    } else if forms.structured {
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
    if forms.structured && asm.defers_wrench_rows() {
        // Left out, only counted.
        let points = scratch.forms.len().saturating_add(r);
        return asm.defer(cone.h_rows.len().saturating_mul(points));
    }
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
    let w = if forms.structured && asm.defers_wrench_rows() {
        // Left out, not evaluated: one point, only counted.
        Wrenches::Forms(scratch.forms.get(..1).unwrap_or(&[]))
    } else if forms.structured {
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
