//! Assembly: the rows `E y <= e` of a problem, from the generated curve
//! forms, the phases' cones and kinematics, and the bounds; normalised, with
//! their origins, in a fixed-capacity [`Workspace`].

use super::{
    Formulation, Kinematics, Problem, ProblemKind, RowKind, RowOrigin, WrenchCone,
    FREE_POINT_RANGE, MAX_PHASES,
};
use crate::curve::{AffinePoint, AffineWrench, BoundaryConditions, ControlPoints, WrenchPoints};
use crate::real::Real;
use crate::solver::dense::greater;

/// The assembled rows `E y <= e`, normalised, with their origins.
pub struct Workspace<F, const ROWS: usize> {
    pub(super) len: usize,
    pub(super) margin: F,
    pub(super) rows: [[F; 3]; ROWS],
    pub(super) rhs: [F; ROWS],
    pub(super) origin: [RowOrigin; ROWS],
}

impl<F: Real, const ROWS: usize> Workspace<F, ROWS> {
    /// Bytes this workspace occupies (put it in a static or on the heap for
    /// thousands of rows).
    pub const BYTES: usize = core::mem::size_of::<Self>();

    /// An empty workspace.
    pub fn new() -> Self {
        Workspace {
            len: 0,
            margin: F::ZERO,
            rows: [[F::ZERO; 3]; ROWS],
            rhs: [F::ZERO; ROWS],
            origin: [RowOrigin::default(); ROWS],
        }
    }

    /// The rows assembled by the last solve.
    pub fn rows(&self) -> &[[F; 3]] {
        self.rows.get(..self.len).unwrap_or(&[])
    }

    /// Their right-hand sides.
    pub fn rhs(&self) -> &[F] {
        self.rhs.get(..self.len).unwrap_or(&[])
    }

    /// Their origins.
    pub fn origins(&self) -> &[RowOrigin] {
        self.origin.get(..self.len).unwrap_or(&[])
    }
}

impl<F: Real, const ROWS: usize> Default for Workspace<F, ROWS> {
    fn default() -> Self {
        Self::new()
    }
}

/// Boundary conditions of the curve. Capturability ends at rest, so its end
/// velocity and acceleration are zero whatever `goal` says.
pub(super) fn boundary<F: Real>(p: &Problem<'_, F>, total: F) -> BoundaryConditions<F> {
    let rest = !matches!(p.kind, ProblemKind::Transition);
    BoundaryConditions {
        c0: p.start.c,
        dc0: p.start.dc,
        ddc0: p.start.ddc,
        c1: p.goal.c,
        dc1: if rest { [F::ZERO; 3] } else { p.goal.dc },
        ddc1: if rest { [F::ZERO; 3] } else { p.goal.ddc },
        duration: total,
    }
}

/// Appends rows, normalising each; a near-zero row with a violated
/// right-hand side is kept (scaled to `e = -1`) as the row that proves
/// infeasibility on its own.
pub(super) struct Assembler<'w, F, const ROWS: usize> {
    pub(super) ws: &'w mut Workspace<F, ROWS>,
    pub(super) needed: usize,
    pub(super) contradiction: Option<usize>,
}

impl<F: Real, const ROWS: usize> Assembler<'_, F, ROWS> {
    pub(super) fn push(&mut self, row: [F; 3], rhs: F, origin: RowOrigin) {
        let norm = (row[0] * row[0] + row[1] * row[1] + row[2] * row[2]).sqrt();
        let size = norm.max(rhs.abs());
        if !greater(norm, F::from_f64(1e-9) * size) {
            // Independent of y: either always true (dropped) or never. (The
            // margin, defined on rows normalised by |E_j|, does not apply.)
            if greater(-rhs, F::from_f64(1e-9) * size.max(F::ONE)) {
                let scale = -rhs;
                let stored = self.store(row.map(|v| v / scale), -F::ONE, origin);
                if self.contradiction.is_none() {
                    self.contradiction = stored;
                }
            }
            return;
        }
        let mut rhs = rhs / norm;
        if origin.kind == RowKind::Dynamic {
            rhs -= self.ws.margin;
        }
        self.store(row.map(|v| v / norm), rhs, origin);
    }

    /// Appends a row; past the capacity only counts it. Returns its index.
    fn store(&mut self, row: [F; 3], rhs: F, origin: RowOrigin) -> Option<usize> {
        self.needed += 1;
        let i = self.ws.len;
        let (r, e, o) = (
            self.ws.rows.get_mut(i)?,
            self.ws.rhs.get_mut(i)?,
            self.ws.origin.get_mut(i)?,
        );
        (*r, *e, *o) = (row, rhs, origin);
        self.ws.len += 1;
        Some(i)
    }

    /// `A w <= a` at one affine wrench `w = W y + s` (MATH.md section 2).
    fn wrench(
        &mut self,
        p: &Problem<'_, F>,
        cone: &WrenchCone<'_, F>,
        w: &AffineWrench<F>,
        phase: u8,
    ) {
        for (h, hr) in cone.h_rows.iter().zip(cone.h_rhs) {
            // a - A s = h + m H [g; 0] - m H s ;  (A W) y with A = m H.
            let mut row = [F::ZERO; 3];
            for (k, r) in row.iter_mut().enumerate() {
                *r = p.mass
                    * h.iter().zip(&w.wy).fold(F::ZERO, |acc, (hi, wrow)| {
                        acc + *hi * wrow.get(k).copied().unwrap_or(F::ZERO)
                    });
            }
            let hg = h[0] * p.gravity[0] + h[1] * p.gravity[1] + h[2] * p.gravity[2];
            let hs = h
                .iter()
                .zip(&w.ws)
                .fold(F::ZERO, |acc, (a, b)| acc + *a * *b);
            let rhs = *hr + p.mass * (hg - hs);
            self.push(
                row,
                rhs,
                RowOrigin {
                    phase,
                    kind: RowKind::Dynamic,
                },
            );
        }
    }

    /// `K c <= k` at one affine point `c = alpha y + b`.
    fn position(&mut self, k: &Kinematics<'_, F>, c: &AffinePoint<F>, phase: u8) {
        for (row, rhs) in k.rows.iter().zip(k.rhs) {
            let kb = row[0] * c.b[0] + row[1] * c.b[1] + row[2] * c.b[2];
            self.push(
                row.map(|v| v * c.alpha),
                *rhs - kb,
                RowOrigin {
                    phase,
                    kind: RowKind::Kinematic,
                },
            );
        }
    }

    /// `-bound <= v_k <= bound` at one affine velocity or acceleration.
    fn bound(&mut self, bound: F, a: &AffinePoint<F>, origin: RowOrigin) {
        for k in 0..3 {
            let mut e = [F::ZERO; 3];
            if let Some(v) = e.get_mut(k) {
                *v = a.alpha;
            }
            let b = a.b.get(k).copied().unwrap_or(F::ZERO);
            self.push(e, bound - b, origin);
            self.push(e.map(|v| -v), bound + b, origin);
        }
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

pub(super) fn assemble<F: Real, const ROWS: usize>(
    p: &Problem<'_, F>,
    durations: &[F],
    bc: &BoundaryConditions<F>,
    asm: &mut Assembler<'_, F, ROWS>,
) {
    let v = p.variant;
    let total = bc.duration;
    let spans = phase_spans(durations, total);
    let degree = F::from_f64(v.info().degree as f64);
    match p.formulation {
        Formulation::Continuous => {
            let w: WrenchPoints<F> = v.wrench_points(bc, &p.gravity);
            let c: ControlPoints<F> = v.control_points(bc);
            let dc = c.differences(degree / total);
            let ddc = dc.differences((degree - F::ONE) / total);
            for (i, (ph, (from, to))) in p.phases.iter().zip(spans).enumerate() {
                let phase = i as u8;
                for wi in w.segment(from, to).iter() {
                    asm.wrench(p, &ph.cone, wi, phase);
                }
                if let Some(k) = &ph.kinematics {
                    for ci in c.segment(from, to).iter() {
                        asm.position(k, ci, phase);
                    }
                }
                if let Some(bound) = p.max_velocity {
                    for vi in dc.segment(from, to).iter() {
                        asm.bound(
                            bound,
                            vi,
                            RowOrigin {
                                phase,
                                kind: RowKind::Velocity,
                            },
                        );
                    }
                }
                if let Some(bound) = p.max_acceleration {
                    for ai in ddc.segment(from, to).iter() {
                        asm.bound(
                            bound,
                            ai,
                            RowOrigin {
                                phase,
                                kind: RowKind::Acceleration,
                            },
                        );
                    }
                }
            }
        }
        Formulation::PointsPerPhase(_) | Formulation::TimeStep(_) => {
            let w = v.wrench_polynomial(bc, &p.gravity);
            let c = v.curve_polynomial(bc);
            for (i, (ph, (from, to))) in p.phases.iter().zip(spans).enumerate() {
                let phase = i as u8;
                let count = samples_in_phase(p, durations, i);
                for j in 0..count {
                    let frac = F::from_f64(j as f64 / (count - 1).max(1) as f64);
                    let sj = from + (to - from) * frac;
                    asm.wrench(p, &ph.cone, &w.polynomial_at(sj), phase);
                    if let Some(k) = &ph.kinematics {
                        asm.position(k, &c.position_at(sj), phase);
                    }
                    if let Some(bound) = p.max_velocity {
                        let origin = RowOrigin {
                            phase,
                            kind: RowKind::Velocity,
                        };
                        asm.bound(bound, &c.velocity_at(sj), origin);
                    }
                    if let Some(bound) = p.max_acceleration {
                        let origin = RowOrigin {
                            phase,
                            kind: RowKind::Acceleration,
                        };
                        asm.bound(bound, &c.acceleration_at(sj), origin);
                    }
                }
            }
        }
    }
}

/// Evaluation points in phase `i`: the control points of a piece
/// (continuous), or the samples, both ends included; with a time step the
/// samples are evenly spaced at most `dt` apart.
fn samples_in_phase<F: Real>(p: &Problem<'_, F>, durations: &[F], i: usize) -> usize {
    match p.formulation {
        Formulation::Continuous => p.variant.info().wrench_degree + 1,
        Formulation::PointsPerPhase(k) => k,
        Formulation::TimeStep(dt) => {
            let span = durations.get(i).copied().unwrap_or(F::ZERO);
            let intervals = (span / dt).to_f64();
            // Saturates: a tiny step is a capacity error, not a long loop.
            let intervals = if intervals < 1.0e9 {
                intervals as usize
            } else {
                1_000_000_000
            };
            intervals.saturating_add(2)
        }
    }
}

/// An upper bound on the rows `problem` assembles, known before assembling.
pub fn rows_needed<F: Real>(problem: &Problem<'_, F>, durations: &[F]) -> usize {
    let per_bound = if problem.formulation == Formulation::Continuous {
        0
    } else {
        1
    };
    let info = problem.variant.info();
    let mut total: usize = 6; // free-point range
    for (i, ph) in problem.phases.iter().enumerate() {
        let samples = samples_in_phase(problem, durations, i);
        let kin = ph.kinematics.map_or(0, |k| k.rows.len());
        // Continuous: c has degree + 1 points, dc degree, ddc degree - 1.
        let (c_points, dc_points, ddc_points) = if per_bound == 0 {
            (info.degree + 1, info.degree, info.degree.saturating_sub(1))
        } else {
            (samples, samples, samples)
        };
        let rows = samples
            .saturating_mul(ph.cone.h_rows.len())
            .saturating_add(c_points.saturating_mul(kin))
            .saturating_add(if problem.max_velocity.is_some() {
                6 * dc_points
            } else {
                0
            })
            .saturating_add(if problem.max_acceleration.is_some() {
                6 * ddc_points
            } else {
                0
            });
        total = total.saturating_add(rows);
    }
    total
}

/// `|y_k - reference_k| <= FREE_POINT_RANGE`, six rows.
pub(super) fn free_point_range<F: Real, const ROWS: usize>(
    asm: &mut Assembler<'_, F, ROWS>,
    reference: [F; 3],
) {
    let range = F::from_f64(FREE_POINT_RANGE);
    let origin = RowOrigin {
        phase: 0,
        kind: RowKind::Bound,
    };
    for (k, r) in reference.iter().enumerate() {
        let mut e = [F::ZERO; 3];
        if let Some(v) = e.get_mut(k) {
            *v = F::ONE;
        }
        asm.push(e, range + *r, origin);
        asm.push(e.map(|v| -v), range - *r, origin);
    }
}
