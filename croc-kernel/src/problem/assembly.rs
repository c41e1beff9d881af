//! Assembly: the rows `E y <= e` of a problem, laid out by formulation
//! (the control points of each phase's pieces, their elevation, or
//! samples: `super::layout`), from the generated curve forms; each row
//! family's rows formed by its module (`super::family`), each row stored
//! by [`super::rows`].

use super::family::{angular, motion, region, wrench, WrenchScale, Wrenches};
use super::layout::{phase_spans, Cut, Cuts, Layout};
use super::rows::{Assembler, PointScale};
use super::workspace::CurveScratch;
use super::{Problem, ProblemKind, RowKind, RowOrigin, Support};
use crate::curve::{AffinePoint, BoundaryConditions, ControlPoints, Points, WrenchForm};
use crate::real::{largest_abs, Real};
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

/// The rows of phase `i` at one cut of it, family by family: the wrench
/// (or flight), then at each position point its kinematics and region,
/// then the speed and acceleration bounds.
fn phase_rows<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    i: usize,
    at: &PointConstraints<'_, F>,
    scales: &Scales<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) {
    let Some(ph) = p.phases.get(i) else { return };
    wrench::phase_rows(p, i, ph, at.w, at.ddc, &scales.w, &scales.ddc, asm);
    for (j, ci) in at.c.iter().enumerate() {
        if let Some(k) = &ph.kinematics {
            asm.position(k, ci, &scales.c, RowOrigin::at(i, RowKind::Kinematic, j));
        }
        region::point_rows(p, i, j, ci, &scales.c, asm);
    }
    motion::phase_rows(p, i, at.dc, at.ddc, &scales.dc, &scales.ddc, asm);
}

/// A typical magnitude of `y`: the largest fixed part of a control point.
pub(super) fn y_scale<F: Real>(points: &ControlPoints<F>) -> F {
    largest_abs(points.iter().flat_map(|p| p.b))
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

/// The rows of `layout` into `asm`, in named steps: the curve forms every
/// cut is taken from ([`curve_forms`]), with angular momentum the rate's
/// part of each wrench form ([`add_angular_rates`]), each cut's rows,
/// family by family ([`phase_rows`]), then the rows once for the whole
/// motion (the angular-momentum bounds). The wrench curve's magnitudes, or `None` when
/// a point lacks the form the assembly needs.
pub(super) fn assemble<F: Real, V: Variant, const ROWS: usize, const N: usize>(
    p: &Problem<'_, F, V>,
    durations: &[F],
    bc: &BoundaryConditions<F>,
    layout: Layout<'_>,
    scratch: &mut CurveScratch<F>,
    asm: &mut Assembler<'_, F, ROWS, N>,
) -> Option<WrenchScale<F>> {
    let spans = phase_spans(durations, bc.duration);
    let mut forms = curve_forms(p, bc, scratch);
    // With angular momentum the torque gains dL/dt / m at each point
    // (docs/MATH.md section 9). The generated variants' points always have
    // the form that carries it.
    if p.variant.info().angular_momentum() {
        if !forms.structured {
            return None;
        }
        let (mu_max, nu_max) = add_angular_rates(p, bc, scratch)?;
        forms.scales.w.add_rates(mu_max, nu_max);
    }
    // One call site for each kind of cut (pieces, samples): each inlined
    // once, so the formulations' frames do not add up.
    for (i, cut) in Cuts::new(p, durations, layout, &spans) {
        match cut {
            Cut::Piece { span, ordinal } => piece_rows(p, i, span, ordinal, &forms, scratch, asm),
            Cut::Elevated { span, r } => elevated_rows(p, i, span, r, &forms, scratch, asm),
            Cut::Sample { at, index } => sample_rows(p, i, at, index, &forms, scratch, asm),
        }
    }
    angular::whole_motion_rows(p, bc, asm);
    Some(forms.scales.w)
}

/// The Bezier forms of w (into `scratch`), c, dc and ddc, and their
/// scales. They serve every formulation: the continuous one constrains
/// their control points piece by piece, the discretized one their values
/// at the samples, by de Casteljau. (The power basis, evaluated by Horner,
/// loses the digits of its large alternating coefficients: at degree 9 in
/// f32, enough to call a clearly infeasible step feasible.)
#[inline(always)]
fn curve_forms<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    scratch: &mut CurveScratch<F>,
) -> Forms<F> {
    let v = p.variant;
    let total = bc.duration;
    let degree = F::from_usize(v.info().degree);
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
    let scales = Scales {
        w: WrenchScale::of(&scratch.w, &p.gravity),
        c: PointScale::of(&c),
        dc: PointScale::of(&dc),
        ddc: PointScale::of(&ddc),
    };
    let structured = structured_forms(scratch);
    Forms {
        c,
        dc,
        ddc,
        scales,
        structured,
    }
}

/// The wrench points in the form the fast row product reads, into
/// `scratch.forms`, if they all have it (a piece or a sample of them then
/// has it too): whether they do.
#[inline(always)]
fn structured_forms<F: Real>(scratch: &mut CurveScratch<F>) -> bool {
    scratch.forms.clear();
    scratch
        .w
        .iter()
        .all(|w| WrenchForm::of(w).is_some_and(|form| scratch.forms.push(form)))
}

/// Adds to each wrench form the torque's `dL/dt / m`: its `z` part `mu`
/// and its constant part. The largest `|mu|` and `|nu / m|`, for the
/// wrench's scale; `None` when the rates do not match the forms.
#[inline(always)]
fn add_angular_rates<F: Real, V: Variant>(
    p: &Problem<'_, F, V>,
    bc: &BoundaryConditions<F>,
    scratch: &mut CurveScratch<F>,
) -> Option<(F, F)> {
    p.variant.angular_rate_points_into(bc, &mut scratch.rates);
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
    Some((mu_max, nu_max))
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
