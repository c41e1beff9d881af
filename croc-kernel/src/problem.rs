//! The CROC problems: transition, 0-step and 1-step capturability, in the
//! continuous (conservative) or discretized formulation, assembled into
//! `E y <= e` and solved by the dual active-set QP.
//!
//! Everything lives in a caller-provided [`Workspace`] whose row capacity is
//! a const generic: no heap, and running out of rows is an error value.

use crate::curve::{AffinePoint, AffineWrench, BoundaryConditions, ControlPoints, WrenchPoints};
use crate::real::Real;
use crate::solver::dense::{greater, solve_square};
use crate::solver::{solve_qp, DenseRows, QpSettings, QpSolution, QpStatus, RowSet};
use crate::variant::Constraint;
use crate::variants::VariantId;
use crate::MAX_CURVE_POINTS;

/// Most contact phases a problem may have.
pub const MAX_PHASES: usize = 8;

/// A CoM state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State<F> {
    /// Position.
    pub c: [F; 3],
    /// Velocity.
    pub dc: [F; 3],
    /// Acceleration.
    pub ddc: [F; 3],
}

/// Rows `H w_full <= h` of a phase's contact wrench cone (`w_full` the total
/// contact wrench about the origin; `h = 0` for point contacts).
#[derive(Clone, Copy, Debug)]
pub struct WrenchCone<'a, F> {
    /// `H`, one 6-vector per row.
    pub h_rows: &'a [[F; 6]],
    /// `h`, one entry per row.
    pub h_rhs: &'a [F],
}

/// Rows `K c <= k` on the CoM position.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<'a, F> {
    /// `K`, one 3-vector per row.
    pub rows: &'a [[F; 3]],
    /// `k`.
    pub rhs: &'a [F],
}

/// One contact phase.
#[derive(Clone, Copy, Debug)]
pub struct Phase<'a, F> {
    /// Its contact wrench cone.
    pub cone: WrenchCone<'a, F>,
    /// Optional kinematic constraints.
    pub kinematics: Option<Kinematics<'a, F>>,
}

/// Which question is asked (MATH.md section 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemKind {
    /// Start in the first phase, goal in the last.
    Transition,
    /// One phase, end at rest, end point free.
    ZeroStep,
    /// Two phases, end at rest, end point free.
    OneStep,
}

/// How the continuous-time constraints become rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Formulation<F> {
    /// Every control point of every per-phase piece of `w`, `c` and `ddc`:
    /// feasible means feasible for all `t` (convex hull property).
    Continuous,
    /// This many samples per phase, both ends included (at least 2).
    PointsPerPhase(usize),
    /// Samples every `dt` seconds in each phase, plus the phase's end.
    TimeStep(F),
}

/// What to minimise among feasible curves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cost<F> {
    /// Feasibility only (the answer is the feasible `y` nearest a reference).
    None,
    /// The exact `integral_0^T |ddc|^2 dt`.
    Acceleration,
    /// `|y - (c0 + c1) / 2|^2` (`c0` for capturability, whose end is free).
    Distance,
    /// `|c(T) - target|^2` (free-end problems only).
    EndTarget([F; 3]),
    /// Robust feasibility: maximise the smallest slack of the normalised
    /// dynamic rows (paper Sec. V-A), reported as [`Solution::margin`].
    RobustMargin,
}

/// A whole problem; durations are given separately (see [`solve`]).
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a, F> {
    /// Robot mass, > 0.
    pub mass: F,
    /// Gravity, usually `[0, 0, -9.81]`.
    pub gravity: [F; 3],
    /// The question.
    pub kind: ProblemKind,
    /// The curve's boundary constraints.
    pub variant: VariantId,
    /// Contact phases in order.
    pub phases: &'a [Phase<'a, F>],
    /// Start state (in the first phase).
    pub start: State<F>,
    /// Goal state (transition only; the variant says which parts are used).
    pub goal: State<F>,
    /// Continuous or discretized.
    pub formulation: Formulation<F>,
    /// What to minimise.
    pub cost: Cost<F>,
    /// Optional componentwise bound `|dc| <= max_velocity`.
    pub max_velocity: Option<F>,
    /// Optional componentwise bound `|ddc| <= max_acceleration`.
    pub max_acceleration: Option<F>,
    /// Subtracted from every normalised dynamic row (robustness margin).
    pub margin: F,
}

/// What went wrong with the input. Infeasibility is not an error: see
/// [`Status`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemError {
    /// A NaN or infinite number in the named input.
    NonFinite(&'static str),
    /// `mass <= 0`.
    NonPositiveMass,
    /// A phase duration `<= 0` (index given).
    NonPositiveDuration(usize),
    /// No phase.
    NoPhase,
    /// More than [`MAX_PHASES`].
    TooManyPhases(usize),
    /// The durations list does not have one entry per phase.
    DurationCount {
        /// Phases in the problem.
        phases: usize,
        /// Durations given.
        durations: usize,
    },
    /// The problem kind needs another number of phases.
    PhaseCount {
        /// What the kind needs.
        expected: usize,
        /// What was given.
        found: usize,
    },
    /// The variant does not fit the problem kind (capturability needs a free
    /// end and `end_vel`, at rest; transitions need `end_pos`).
    VariantMismatch,
    /// A row list and its right-hand side differ in length (phase index).
    RowLengthMismatch(usize),
    /// `points_per_phase < 2` or `time_step <= 0`.
    BadSampling,
    /// A velocity or acceleration bound `<= 0` (which one).
    NonPositiveBound(&'static str),
    /// An empty list of duration combinations.
    NoDurations,
    /// `EndTarget` on a problem whose end point is fixed.
    CostNeedsFreeEnd,
    /// The rows do not fit the workspace.
    Capacity {
        /// Rows the problem needs (at least).
        needed: usize,
        /// Rows the workspace holds.
        capacity: usize,
    },
}

impl core::fmt::Display for ProblemError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ProblemError::NonFinite(what) => write!(f, "{what}: not a finite number"),
            ProblemError::NonPositiveMass => f.write_str("mass must be positive"),
            ProblemError::NonPositiveDuration(i) => {
                write!(f, "phase {i}: duration must be positive")
            }
            ProblemError::NoPhase => f.write_str("no contact phase"),
            ProblemError::TooManyPhases(n) => write!(f, "{n} phases, at most {MAX_PHASES}"),
            ProblemError::DurationCount { phases, durations } => {
                write!(f, "{durations} durations for {phases} phases")
            }
            ProblemError::PhaseCount { expected, found } => {
                write!(f, "this problem needs {expected} phase(s), found {found}")
            }
            ProblemError::VariantMismatch => {
                f.write_str("the variant does not fit the problem kind")
            }
            ProblemError::RowLengthMismatch(i) => {
                write!(f, "phase {i}: rows and right-hand side differ in length")
            }
            ProblemError::BadSampling => {
                f.write_str("sampling needs >= 2 points per phase or a positive time step")
            }
            ProblemError::NonPositiveBound(what) => write!(f, "{what} must be positive"),
            ProblemError::NoDurations => f.write_str("no duration combination to try"),
            ProblemError::CostNeedsFreeEnd => f.write_str("end_target needs a free end point"),
            ProblemError::Capacity { needed, capacity } => {
                write!(f, "needs more than {capacity} rows (at least {needed})")
            }
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(C)]
pub enum Status {
    /// A curve satisfying every row (optimal for the cost).
    Feasible,
    /// No curve of this variant and these durations satisfies the rows.
    Infeasible,
    /// The iteration cap was reached.
    IterationLimit,
    /// Numerical breakdown.
    NumericalError,
}

/// What a row of `E y <= e` came from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RowOrigin {
    /// Phase index.
    pub phase: u8,
    /// Which constraint family.
    pub kind: RowKind,
}

/// Constraint families.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RowKind {
    /// Contact wrench cone (centroidal dynamics).
    #[default]
    Dynamic,
    /// `K c <= k`.
    Kinematic,
    /// `|dc| <= max_velocity`.
    Velocity,
    /// `|ddc| <= max_acceleration`.
    Acceleration,
    /// `|y_k - ref_k| <= FREE_POINT_RANGE`: keeps the QP well scaled; a
    /// certificate using these rows proves there is no solution within it.
    Bound,
}

/// How far (in metres, per axis) the free point may be from the reference
/// point of the problem (the start for capturability, the midpoint of start
/// and goal for transitions). A CoM control point 100 m away is never an
/// answer; the bound keeps rows with tiny coefficients from throwing the
/// solver's iterates to 1e15.
pub const FREE_POINT_RANGE: f64 = 100.0;

/// The assembled rows `E y <= e`, normalised, with their origins.
pub struct Workspace<F, const ROWS: usize> {
    len: usize,
    margin: F,
    rows: [[F; 3]; ROWS],
    rhs: [F; ROWS],
    origin: [RowOrigin; ROWS],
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

/// A Farkas certificate on the assembled rows (indices into
/// [`Workspace::rows`]), with where each row came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Infeasibility<F> {
    /// How many terms.
    pub len: usize,
    /// Row indices.
    pub rows: [usize; 4],
    /// Non-negative weights, summing to 1.
    pub weights: [F; 4],
    /// Origins of the rows.
    pub origins: [RowOrigin; 4],
    /// `|sum u_j E_j|_inf`, recomputed.
    pub residual: F,
    /// `sum u_j e_j`, recomputed (negative: no `y` exists).
    pub gap: F,
}

/// A curve piece on `[t_min, t_max]`, as ndcurves rebuilds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePiece<F> {
    /// Start time.
    pub t_min: F,
    /// End time.
    pub t_max: F,
    /// Number of control points (degree + 1).
    pub len: usize,
    /// Control points.
    pub points: [[F; 3]; MAX_CURVE_POINTS],
}

impl<F: Real> CurvePiece<F> {
    /// The control points in use.
    pub fn control_points(&self) -> &[[F; 3]] {
        self.points.get(..self.len).unwrap_or(&[])
    }
}

/// The answer to one problem with one set of durations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<F> {
    /// How the solve ended.
    pub status: Status,
    /// The free control point (meaningful when feasible).
    pub y: [F; 3],
    /// The whole CoM curve on `[0, T]`.
    pub curve: CurvePiece<F>,
    /// The curve split at the phase boundaries.
    pub pieces: [CurvePiece<F>; MAX_PHASES],
    /// Number of phases (pieces in use).
    pub phase_count: usize,
    /// The cost at `y` (`None` for feasibility and margin problems).
    pub cost: Option<F>,
    /// The smallest slack `e_j - E_j y` over the normalised dynamic rows at
    /// `y` (a distance in `y`-space, metres): how far the answer is from the
    /// edge of the contact wrench cones. Maximised by [`Cost::RobustMargin`].
    pub margin: Option<F>,
    /// Largest `E_j y - e_j` over the rows (normalised, so a distance).
    pub max_violation: F,
    /// The tolerance the answer meets: `max_violation <= tolerance` when
    /// feasible; a certificate has `residual <= tolerance` and `gap < -tolerance`.
    pub tolerance: F,
    /// Active-set iterations.
    pub iterations: usize,
    /// Rows assembled.
    pub rows: usize,
    /// For `Infeasible`: the certificate.
    pub certificate: Option<Infeasibility<F>>,
}

fn check_finite<F: Real>(values: &[F], what: &'static str) -> Result<(), ProblemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ProblemError::NonFinite(what))
    }
}

fn validate<F: Real>(p: &Problem<'_, F>, durations: &[F]) -> Result<(), ProblemError> {
    check_finite(&[p.mass], "mass")?;
    check_finite(&p.gravity, "gravity")?;
    check_finite(&[p.margin], "margin")?;
    for (v, what) in [
        (&p.start.c, "start.c"),
        (&p.start.dc, "start.dc"),
        (&p.start.ddc, "start.ddc"),
        (&p.goal.c, "goal.c"),
        (&p.goal.dc, "goal.dc"),
        (&p.goal.ddc, "goal.ddc"),
    ] {
        check_finite(v, what)?;
    }
    if !greater(p.mass, F::ZERO) {
        return Err(ProblemError::NonPositiveMass);
    }
    let n = p.phases.len();
    if n == 0 {
        return Err(ProblemError::NoPhase);
    }
    if n > MAX_PHASES {
        return Err(ProblemError::TooManyPhases(n));
    }
    if durations.len() != n {
        return Err(ProblemError::DurationCount {
            phases: n,
            durations: durations.len(),
        });
    }
    check_finite(durations, "durations")?;
    if let Some(i) = durations.iter().position(|d| !greater(*d, F::ZERO)) {
        return Err(ProblemError::NonPositiveDuration(i));
    }
    for (i, ph) in p.phases.iter().enumerate() {
        if ph.cone.h_rows.len() != ph.cone.h_rhs.len() {
            return Err(ProblemError::RowLengthMismatch(i));
        }
        check_finite(ph.cone.h_rhs, "cone.h")?;
        if !ph
            .cone
            .h_rows
            .iter()
            .all(|r| r.iter().all(|v| v.is_finite()))
        {
            return Err(ProblemError::NonFinite("cone.H"));
        }
        if let Some(k) = ph.kinematics {
            if k.rows.len() != k.rhs.len() {
                return Err(ProblemError::RowLengthMismatch(i));
            }
            check_finite(k.rhs, "kinematics.b")?;
            if !k.rows.iter().all(|r| r.iter().all(|v| v.is_finite())) {
                return Err(ProblemError::NonFinite("kinematics.A"));
            }
        }
    }
    let info = p.variant.info();
    let free_end = info.free_end();
    // Capturability stops: a free end point with (zero) end velocity.
    let stops = free_end && info.constraints.contains(Constraint::EndVel);
    match p.kind {
        ProblemKind::Transition if free_end => return Err(ProblemError::VariantMismatch),
        ProblemKind::ZeroStep | ProblemKind::OneStep if !stops => {
            return Err(ProblemError::VariantMismatch)
        }
        ProblemKind::ZeroStep if n != 1 => {
            return Err(ProblemError::PhaseCount {
                expected: 1,
                found: n,
            })
        }
        ProblemKind::OneStep if n != 2 => {
            return Err(ProblemError::PhaseCount {
                expected: 2,
                found: n,
            })
        }
        _ => {}
    }
    for (bound, what) in [
        (p.max_velocity, "max_velocity"),
        (p.max_acceleration, "max_acceleration"),
    ] {
        if let Some(b) = bound {
            check_finite(&[b], what)?;
            if !greater(b, F::ZERO) {
                return Err(ProblemError::NonPositiveBound(what));
            }
        }
    }
    if let Cost::EndTarget(t) = p.cost {
        check_finite(&t, "cost.end_target")?;
        if !free_end {
            return Err(ProblemError::CostNeedsFreeEnd);
        }
    }
    match p.formulation {
        Formulation::Continuous => Ok(()),
        Formulation::PointsPerPhase(k) if k >= 2 => Ok(()),
        Formulation::TimeStep(dt) if greater(dt, F::ZERO) && dt.is_finite() => Ok(()),
        _ => Err(ProblemError::BadSampling),
    }
}

/// Boundary conditions of the curve. Capturability ends at rest, so its end
/// velocity and acceleration are zero whatever `goal` says.
fn boundary<F: Real>(p: &Problem<'_, F>, total: F) -> BoundaryConditions<F> {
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
struct Assembler<'w, F, const ROWS: usize> {
    ws: &'w mut Workspace<F, ROWS>,
    needed: usize,
    contradiction: Option<usize>,
    margin: F,
}

impl<F: Real, const ROWS: usize> Assembler<'_, F, ROWS> {
    fn push(&mut self, row: [F; 3], rhs: F, origin: RowOrigin) {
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
            rhs -= self.margin;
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
fn phase_spans<F: Real>(durations: &[F], total: F) -> [(F, F); MAX_PHASES] {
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

fn assemble<F: Real, const ROWS: usize>(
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

/// Solves `problem` with one duration per phase.
pub fn solve<F: Real, const ROWS: usize>(
    problem: &Problem<'_, F>,
    durations: &[F],
    workspace: &mut Workspace<F, ROWS>,
) -> Result<Solution<F>, ProblemError> {
    validate(problem, durations)?;
    let needed = rows_needed(problem, durations);
    if needed > ROWS {
        return Err(ProblemError::Capacity {
            needed,
            capacity: ROWS,
        });
    }
    let total = durations.iter().fold(F::ZERO, |a, d| a + *d);
    let bc = boundary(problem, total);
    workspace.len = 0;
    workspace.margin = problem.margin;
    let mut asm = Assembler {
        ws: workspace,
        needed: 0,
        contradiction: None,
        margin: problem.margin,
    };
    assemble(problem, durations, &bc, &mut asm);
    let reference = reference_point(problem);
    let range = F::from_f64(FREE_POINT_RANGE);
    let bound = RowOrigin {
        phase: 0,
        kind: RowKind::Bound,
    };
    for (k, r) in reference.iter().enumerate() {
        let mut e = [F::ZERO; 3];
        if let Some(v) = e.get_mut(k) {
            *v = F::ONE;
        }
        asm.push(e, range + *r, bound);
        asm.push(e.map(|v| -v), range - *r, bound);
    }
    let (needed, contradiction) = (asm.needed, asm.contradiction);
    if needed > ROWS {
        return Err(ProblemError::Capacity {
            needed,
            capacity: ROWS,
        });
    }
    let points = problem.variant.control_points(&bc);

    // The QP: cost y^T G y / 2 + a^T y.
    let (hessian, linear, constant) = objective(problem, &bc, &points);
    let settings = QpSettings::default();
    let dense = DenseRows {
        rows: workspace.rows(),
        rhs: workspace.rhs(),
    };
    let mut qp: QpSolution<F, 3, 4> = if contradiction.is_some() {
        // Infeasible whatever y: report the unconstrained minimiser.
        let none = DenseRows {
            rows: &[],
            rhs: &[],
        };
        QpSolution {
            status: QpStatus::Infeasible,
            ..solve_qp(&hessian, &linear, &none, &settings)
        }
    } else {
        solve_qp(&hessian, &linear, &dense, &settings)
    };
    if problem.cost == Cost::RobustMargin && qp.status == QpStatus::Optimal {
        let (y, iterations) = max_margin(workspace, &hessian, &linear, &settings);
        qp.iterations += iterations;
        if let Some(y) = y {
            qp.x = y;
        }
    }
    let y = qp.x;
    let mut solution = Solution {
        status: match qp.status {
            QpStatus::Optimal => Status::Feasible,
            QpStatus::Infeasible => Status::Infeasible,
            QpStatus::IterationLimit => Status::IterationLimit,
            QpStatus::NumericalError => Status::NumericalError,
        },
        y,
        curve: piece(&points, &y, F::ZERO, total),
        pieces: [piece(&points, &y, F::ZERO, F::ZERO); MAX_PHASES],
        phase_count: problem.phases.len(),
        cost: match problem.cost {
            Cost::None | Cost::RobustMargin => None,
            _ => Some(qp.objective + constant),
        },
        margin: dynamic_margin(workspace, &y),
        max_violation: max_violation(&dense_rows(workspace), &y),
        tolerance: settings.tolerance,
        iterations: qp.iterations,
        rows: workspace.len,
        certificate: None,
    };
    let spans = phase_spans(durations, total);
    for (slot, (from, to)) in solution
        .pieces
        .iter_mut()
        .zip(spans)
        .take(problem.phases.len())
    {
        *slot = piece(&points.segment(from, to), &y, from * total, to * total);
    }
    let within = solution.max_violation <= settings.tolerance;
    if solution.status == Status::Feasible && !within {
        solution.status = Status::NumericalError;
    }
    if let Some(row) = contradiction {
        // One row independent of y that can never hold: E_j ~ 0, e_j = -1.
        let residual = workspace
            .rows()
            .get(row)
            .map_or(F::ZERO, |r| r.iter().fold(F::ZERO, |m, v| m.max(v.abs())));
        solution.certificate = Some(Infeasibility {
            len: 1,
            rows: [row; 4],
            weights: [F::ONE, F::ZERO, F::ZERO, F::ZERO],
            origins: [workspace.origins().get(row).copied().unwrap_or_default(); 4],
            residual,
            gap: -F::ONE,
        });
    } else if let Some(cert) = qp.certificate {
        let mut out = Infeasibility {
            len: 0,
            rows: [0; 4],
            weights: [F::ZERO; 4],
            origins: [RowOrigin::default(); 4],
            residual: F::ZERO,
            gap: F::ZERO,
        };
        for (slot, (j, u)) in cert.terms().enumerate() {
            if let (Some(r), Some(w), Some(o)) = (
                out.rows.get_mut(slot),
                out.weights.get_mut(slot),
                out.origins.get_mut(slot),
            ) {
                *r = j;
                *w = u;
                *o = workspace.origins().get(j).copied().unwrap_or_default();
                out.len += 1;
            }
        }
        if let Some((residual, gap)) = cert.evaluate(&dense_rows(workspace)) {
            out.residual = residual;
            out.gap = gap;
        }
        // An infeasibility claim stands only with a certificate that checks.
        if !(out.residual <= settings.tolerance && out.gap < -settings.tolerance) {
            solution.status = Status::NumericalError;
        }
        solution.certificate = Some(out);
    }
    Ok(solution)
}

/// Where the free point is expected: the start for capturability, the
/// midpoint of start and goal for a transition.
fn reference_point<F: Real>(p: &Problem<'_, F>) -> [F; 3] {
    if p.variant.info().free_end() {
        p.start.c
    } else {
        combine(p.start.c, p.goal.c, |a, b| (a + b) * F::from_f64(0.5))
    }
}

/// `(G, a, constant)` with cost `y^T G y / 2 + a^T y + constant`.
fn objective<F: Real>(
    p: &Problem<'_, F>,
    bc: &BoundaryConditions<F>,
    points: &ControlPoints<F>,
) -> ([[F; 3]; 3], [F; 3], F) {
    let two = F::from_f64(2.0);
    let identity = |k: F| {
        let mut m = [[F::ZERO; 3]; 3];
        for (i, row) in m.iter_mut().enumerate() {
            if let Some(v) = row.get_mut(i) {
                *v = k;
            }
        }
        m
    };
    let reference = reference_point(p);
    // |y - r|^2 = y.y - 2 r.y + r.r
    let distance = |r: [F; 3], weight: F| {
        let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        (
            identity(two * weight),
            r.map(|v| -two * weight * v),
            weight * rr,
        )
    };
    match p.cost {
        Cost::None | Cost::Distance | Cost::RobustMargin => distance(reference, F::ONE),
        Cost::EndTarget(target) => {
            // c(T) = alpha y + b; |alpha y + b - t|^2 = alpha^2 |y - (t - b)/alpha|^2.
            let end = points.as_slice().last().copied().unwrap_or_default();
            let alpha = end.alpha;
            let shifted = combine(target, end.b, |t, b| (t - b) / alpha);
            distance(shifted, alpha * alpha)
        }
        Cost::Acceleration => {
            let q = p.variant.acceleration_cost(bc);
            let mut g = q.q_matrix.map(|row| row.map(|v| two * v));
            // Variants of degree < 2 have no acceleration term: keep G definite.
            let floor = F::EPSILON.sqrt();
            for (i, row) in g.iter_mut().enumerate() {
                if let Some(v) = row.get_mut(i) {
                    *v = (*v).max(floor);
                }
            }
            (g, q.q_vector, q.r)
        }
    }
}

fn dense_rows<F: Real, const ROWS: usize>(ws: &Workspace<F, ROWS>) -> DenseRows<'_, F, 3> {
    DenseRows {
        rows: ws.rows(),
        rhs: ws.rhs(),
    }
}

fn max_violation<F: Real>(rows: &impl RowSet<F, 3>, y: &[F; 3]) -> F {
    (0..rows.count())
        .filter_map(|j| rows.row(j))
        .fold(F::ZERO, |m, (n, e)| {
            m.max(n[0] * y[0] + n[1] * y[1] + n[2] * y[2] - e)
        })
}

/// Smallest slack over the dynamic rows (the margin already subtracted from
/// their right-hand sides is added back, so this is the distance to the cone).
fn dynamic_margin<F: Real, const ROWS: usize>(ws: &Workspace<F, ROWS>, y: &[F; 3]) -> Option<F> {
    ws.rows()
        .iter()
        .zip(ws.rhs())
        .zip(ws.origins())
        .filter(|(_, o)| o.kind == RowKind::Dynamic)
        .map(|((n, e), _)| *e + ws.margin - (n[0] * y[0] + n[1] * y[1] + n[2] * y[2]))
        .reduce(|a, b| a.min(b))
}

/// Largest margin the LP allows (in metres of `y`-space; never binding in practice).
const MARGIN_CAP: f64 = 10.0;

/// The assembled rows with a margin column: dynamic rows read
/// `E_j y + t <= e_j`, the others `E_j y <= e_j`, plus `t <= MARGIN_CAP`.
struct MarginRows<'a, F, const ROWS: usize> {
    ws: &'a Workspace<F, ROWS>,
}

impl<F: Real, const ROWS: usize> RowSet<F, 4> for MarginRows<'_, F, ROWS> {
    fn count(&self) -> usize {
        self.ws.len + 1
    }
    fn row(&self, j: usize) -> Option<([F; 4], F)> {
        if j == self.ws.len {
            return Some(([F::ZERO, F::ZERO, F::ZERO, F::ONE], F::from_f64(MARGIN_CAP)));
        }
        let n = self.ws.rows.get(j)?;
        let dynamic = self.ws.origin.get(j)?.kind == RowKind::Dynamic;
        let t = if dynamic { F::ONE } else { F::ZERO };
        Some(([n[0], n[1], n[2], t], *self.ws.rhs.get(j)?))
    }
}

/// Maximises `t` subject to [`MarginRows`]: an LP in `(y, t)`, solved as a
/// slightly regularised QP (`eps/2 |(y, t) - (y_ref, 0)|^2 - t`) by the same
/// active-set method, then polished to the exact LP vertex its active set
/// defines when that vertex is feasible and at least as good. Returns the
/// best `y` found (if any) and the iterations used.
fn max_margin<F: Real, const ROWS: usize>(
    ws: &Workspace<F, ROWS>,
    hessian: &[[F; 3]; 3],
    linear: &[F; 3],
    settings: &QpSettings<F>,
) -> (Option<[F; 3]>, usize) {
    let eps = F::from_f64(1e-6);
    // The feasibility objective is |y - y_ref|^2: recover y_ref = -a / G_00.
    let g0 = hessian[0][0];
    let y_ref = linear.map(|a| -a / g0);
    let mut g4 = [[F::ZERO; 4]; 4];
    for (i, row) in g4.iter_mut().enumerate() {
        if let Some(v) = row.get_mut(i) {
            *v = eps;
        }
    }
    let a4 = [-eps * y_ref[0], -eps * y_ref[1], -eps * y_ref[2], -F::ONE];
    let rows = MarginRows { ws };
    let lp: QpSolution<F, 4, 5> = solve_qp(&g4, &a4, &rows, settings);
    if lp.status != QpStatus::Optimal {
        return (None, lp.iterations);
    }
    let mut best = lp.x;
    if lp.active_len == 4 {
        // The vertex where the four active rows meet.
        let mut a = [[F::ZERO; 4]; 4];
        let mut b = [F::ZERO; 4];
        let mut complete = true;
        for (k, j) in lp.active.iter().enumerate() {
            match (rows.row(*j), a.get_mut(k), b.get_mut(k)) {
                (Some((n, e)), Some(ak), Some(bk)) => {
                    *ak = n;
                    *bk = e;
                }
                _ => complete = false,
            }
        }
        if complete {
            if let Some(vertex) = solve_square(&a, &b, F::EPSILON) {
                let violation =
                    (0..rows.count())
                        .filter_map(|j| rows.row(j))
                        .fold(F::ZERO, |m, (n, e)| {
                            m.max(
                                n[0] * vertex[0]
                                    + n[1] * vertex[1]
                                    + n[2] * vertex[2]
                                    + n[3] * vertex[3]
                                    - e,
                            )
                        });
                if violation <= settings.tolerance && vertex[3] >= best[3] {
                    best = vertex;
                }
            }
        }
    }
    (Some([best[0], best[1], best[2]]), lp.iterations)
}

/// `[f(a0, b0), f(a1, b1), f(a2, b2)]`.
fn combine<F: Copy>(a: [F; 3], b: [F; 3], f: impl Fn(F, F) -> F) -> [F; 3] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
}

fn piece<F: Real>(points: &ControlPoints<F>, y: &[F; 3], t_min: F, t_max: F) -> CurvePiece<F> {
    let mut out = CurvePiece {
        t_min,
        t_max,
        len: points.len(),
        points: [[F::ZERO; 3]; MAX_CURVE_POINTS],
    };
    for (dst, p) in out.points.iter_mut().zip(points.iter()) {
        *dst = p.at(y);
    }
    out
}

/// Tries each duration combination in order and returns the first feasible
/// answer, with the index of the combination that won (or the last answer
/// and `None` when none is feasible).
pub fn solve_first_feasible<F: Real, const ROWS: usize>(
    problem: &Problem<'_, F>,
    candidates: &[&[F]],
    workspace: &mut Workspace<F, ROWS>,
) -> Result<(Solution<F>, Option<usize>), ProblemError> {
    let mut last = None;
    for (i, durations) in candidates.iter().enumerate() {
        let s = solve(problem, durations, workspace)?;
        if s.status == Status::Feasible {
            return Ok((s, Some(i)));
        }
        last = Some(s);
    }
    last.map(|s| (s, None)).ok_or(ProblemError::NoDurations)
}

/// Tries every duration combination and returns the feasible answer of
/// lowest cost (for [`Cost::RobustMargin`], of largest margin), with the
/// index of the combination that won; the last answer and `None` when none
/// is feasible.
pub fn solve_best<F: Real, const ROWS: usize>(
    problem: &Problem<'_, F>,
    candidates: &[&[F]],
    workspace: &mut Workspace<F, ROWS>,
) -> Result<(Solution<F>, Option<usize>), ProblemError> {
    let score = |s: &Solution<F>| match problem.cost {
        Cost::RobustMargin => -s.margin.unwrap_or(F::ZERO),
        _ => s.cost.unwrap_or(F::ZERO),
    };
    let mut best: Option<(Solution<F>, usize)> = None;
    let mut last = None;
    for (i, durations) in candidates.iter().enumerate() {
        let s = solve(problem, durations, workspace)?;
        if s.status == Status::Feasible && best.as_ref().is_none_or(|(b, _)| score(&s) < score(b)) {
            best = Some((s, i));
        }
        last = Some(s);
    }
    match best {
        Some((s, i)) => Ok((s, Some(i))),
        None => last.map(|s| (s, None)).ok_or(ProblemError::NoDurations),
    }
}
