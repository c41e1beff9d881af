//! The answer to a problem: the status, the curve, the cost, the margin
//! and, when infeasible, the certificate with its rows' origins.

use super::{Status, MAX_PHASES};
use crate::curve::ControlPoints;
use crate::real::Real;
use crate::MAX_CURVE_POINTS;

/// How an adaptive solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Refinement {
    /// Rounds solved (each: control points, then samples if needed).
    pub rounds: usize,
    /// Pieces of the last round, over all phases.
    pub pieces: usize,
    /// Rows of the last round's control-point (sufficient) formulation.
    pub sufficient_rows: usize,
    /// Rows of its sampled (necessary) formulation; 0 when the control
    /// points already proved feasibility.
    pub necessary_rows: usize,
}

/// What a row of `E y <= e` came from: enough to rebuild it from the curve
/// and the phase's constraints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RowOrigin {
    /// Phase index.
    pub phase: u8,
    /// Which constraint family.
    pub kind: RowKind,
    /// Where on the curve: the control point of the phase's piece
    /// (continuous) or the sample (discretized), from 0.
    pub point: u16,
    /// Which row of the family: the cone row, the kinematic row, or for
    /// componentwise bounds `2 axis` (upper) and `2 axis + 1` (lower).
    pub row: u16,
}

impl RowOrigin {
    /// The default origin, as a constant.
    pub const NONE: RowOrigin = RowOrigin {
        phase: 0,
        kind: RowKind::Dynamic,
        point: 0,
        row: 0,
    };
}

/// The rows active at an answer (at most six: one per unknown; for
/// [`Cost::RobustMargin`](super::Cost::RobustMargin), the feasibility QP's
/// before the margin moved the point), each by its origin and its index
/// in that solve's rows ([`Workspace::active`](super::Workspace::active)):
/// what a warm start ([`Settings::warm_start`](super::Settings::warm_start))
/// hands to the next solve, which finds each by its index when the rows
/// are laid out alike, else by its origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActiveRows {
    len: usize,
    origins: [RowOrigin; MAX_ACTIVE],
    indices: [usize; MAX_ACTIVE],
}

/// The most rows an answer can have active: one per unknown.
pub const MAX_ACTIVE: usize = 6;

impl ActiveRows {
    /// None: a cold start.
    pub const EMPTY: Self = ActiveRows {
        len: 0,
        origins: [RowOrigin::NONE; MAX_ACTIVE],
        indices: [0; MAX_ACTIVE],
    };

    /// Records the rows at `indices` of a solve whose rows came from
    /// `origins` (indices past them, or past [`MAX_ACTIVE`], are left out).
    pub(crate) fn record(&mut self, indices: &[usize], origins: &[RowOrigin]) {
        self.len = 0;
        for &j in indices {
            if let (Some(&origin), Some(o), Some(i)) = (
                origins.get(j),
                self.origins.get_mut(self.len),
                self.indices.get_mut(self.len),
            ) {
                (*o, *i) = (origin, j);
                self.len += 1;
            }
        }
    }

    /// Their origins, in the order the answer's active set held them.
    pub fn origins(&self) -> &[RowOrigin] {
        self.origins.get(..self.len).unwrap_or(&[])
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Where each of them is among the rows from `origins` (another
    /// solve's), into `out`: at the index it had if the origin there is
    /// the same, else the first row of that origin; a row not found is
    /// left out. Returns how many were found.
    pub(crate) fn find_in(&self, origins: &[RowOrigin], out: &mut [usize; MAX_ACTIVE]) -> usize {
        let mut found = 0;
        for (origin, index) in self.origins().iter().zip(&self.indices) {
            let at = if origins.get(*index) == Some(origin) {
                Some(*index)
            } else {
                origins.iter().position(|o| o == origin)
            };
            if let (Some(at), Some(slot)) = (at, out.get_mut(found)) {
                *slot = at;
                found += 1;
            }
        }
        found
    }
}

/// Constraint families.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RowKind {
    /// Contact wrench cone (centroidal dynamics) at a point of `w`.
    #[default]
    Dynamic,
    /// `K c <= k` at a point of `c`.
    Kinematic,
    /// `|dc| <= max_velocity` at a point of `dc`.
    Velocity,
    /// `|ddc| <= max_acceleration` at a point of `ddc`.
    Acceleration,
    /// Flight: `ddc = g` at a point of `ddc` (two rows per axis).
    Flight,
    /// The problem's [`Region`](super::Region) at a point of `c`.
    Region,
    /// `|L(t)| <= max_angular_momentum`, once for the whole motion (phase
    /// 0): rows `2 k` (upper) and `2 k + 1` (lower) on axis `k` bound `z`
    /// (point 0), the same at `l0` (point 1) and `l1` (point 2) are rows
    /// independent of the unknowns, stored only when violated.
    AngularMomentum,
    /// `|dL/dt| <= max_angular_rate`, once for the whole motion (phase 0),
    /// at the start (point 0) and the end (point 1) of the segment `dL/dt`.
    AngularRate,
}

impl RowKind {
    /// Whether the rows of this kind hold for the whole motion at once
    /// (they belong to no phase's piece, and refining cannot change them).
    pub const fn whole_motion(self) -> bool {
        matches!(self, RowKind::AngularMomentum | RowKind::AngularRate)
    }
}

/// How far an infeasibility proof must reach, in metres: an answer is
/// [`Status::Infeasible`](super::Status::Infeasible) only when its certificate excludes every free
/// point `y` within this distance of the cost's unconstrained optimum (the
/// reference point, for a feasibility problem), coordinate by coordinate
/// (and every angular-momentum point within this distance times the mass
/// at 1 m/s of its own optimum). Ten metres is far beyond where the centre
/// of mass of a robot in contact can be: the curve passes within a third
/// of `y`'s distance, and its legs are a metre long. A criterion in metres
/// means the same in f32 and f64, wherever the robot stands.
///
/// It replaces a tolerance on the residual `|sum u_j E_j|_inf`, which
/// refused the proofs of nearly antiparallel rows (their residual is their
/// angle, although they meet only hundreds of metres away: f64 lost such
/// verdicts, f32 more), and accepted proofs that reach less than a metre
/// (a gap just below the tolerance) or, far from the origin, nothing.
pub const CERTIFICATE_REACH: f64 = 10.0;

/// Most rows a certificate combines: one more than the unknowns (six with
/// angular momentum).
pub const MAX_CERTIFICATE_ROWS: usize = 7;

/// A Farkas certificate on the assembled rows (indices into
/// [`Workspace::rows`](super::Workspace::rows)), with where each row came from: at most `N + 1`
/// rows for `N` unknowns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Infeasibility<F> {
    /// How many terms.
    pub len: usize,
    /// Row indices.
    pub rows: [usize; MAX_CERTIFICATE_ROWS],
    /// Non-negative weights, summing to 1.
    pub weights: [F; MAX_CERTIFICATE_ROWS],
    /// Origins of the rows.
    pub origins: [RowOrigin; MAX_CERTIFICATE_ROWS],
    /// `|sum u_j E_j|_inf`, recomputed.
    pub residual: F,
    /// `sum u_j e_j`, recomputed (negative: no `y` exists).
    pub gap: F,
    /// What the certificate proves, in metres: no free point within this
    /// distance of the cost's unconstrained optimum satisfies its rows to
    /// the tolerance (see [`CERTIFICATE_REACH`], [`crate::solver::reach`];
    /// infinite for a row without coefficients that cannot hold, as `0 y
    /// <= -1`; rows that only cancel, however exactly, reach a finite
    /// distance, since their sum is known only to rounding). An answer
    /// is infeasible only when this is at least [`CERTIFICATE_REACH`].
    pub reach: F,
    /// The centre [`Self::reach`] is measured from: the cost's
    /// unconstrained optimum, `y` then (with angular momentum) `z`; zero
    /// past the unknowns.
    pub centre: [F; MAX_CERTIFICATE_ROWS - 1],
    /// Layout only: see [`Present`].
    pub(crate) present: Present,
}

/// A byte that is never zero, in every [`Infeasibility`](super::Infeasibility). Without it the
/// largest niche of `Option<Infeasibility>` would be a [`RowKind`] byte,
/// and `None` would be stored as an invalid kind (6), not as zero; with it
/// (a larger niche, whose nearest free value is 0) `None` is zero bytes,
/// so an empty [`Solution`](super::Solution), and the [`Workspace`](super::Workspace) holding one, is all
/// zeros and a `static` workspace lands in `.bss` (`croc-ffi/qemu`'s
/// budgets check the firmware's `.data` stays empty).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Present {
    Yes = 1,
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
    /// No curve (a constant).
    pub const EMPTY: Self = CurvePiece {
        t_min: F::ZERO,
        t_max: F::ZERO,
        len: 0,
        points: [[F::ZERO; 3]; MAX_CURVE_POINTS],
    };

    /// The piece of Bezier curve with control points `points` on
    /// `[t_min, t_max]`; `None` with more than [`MAX_CURVE_POINTS`].
    pub fn new(t_min: F, t_max: F, points: &[[F; 3]]) -> Option<Self> {
        let mut out = CurvePiece {
            t_min,
            t_max,
            ..Self::EMPTY
        };
        if points.len() > out.points.len() {
            return None;
        }
        for (slot, p) in out.points.iter_mut().zip(points) {
            *slot = *p;
        }
        out.len = points.len();
        Some(out)
    }

    /// The control points in use.
    pub fn control_points(&self) -> &[[F; 3]] {
        self.points.get(..self.len).unwrap_or(&[])
    }

    /// The derivative with respect to time, on the same span: the
    /// differences of consecutive control points times `degree / span`
    /// (one degree lower; a constant's derivative is the zero point).
    pub fn derivative(&self) -> Self {
        let mut out = CurvePiece {
            t_min: self.t_min,
            t_max: self.t_max,
            ..Self::EMPTY
        };
        let points = self.control_points();
        if points.len() < 2 {
            out.len = 1;
            return out;
        }
        let factor = F::from_usize(points.len() - 1) / (self.t_max - self.t_min);
        for ((slot, a), b) in out.points.iter_mut().zip(points).zip(points.iter().skip(1)) {
            *slot = *b;
            for (d, a) in slot.iter_mut().zip(a) {
                *d = factor * (*d - *a);
            }
            out.len += 1;
        }
        out
    }

    /// The position at time `t`, clamped to `[t_min, t_max]` (the origin
    /// for [`Self::EMPTY`]), by the de Casteljau steps the kernel samples
    /// its constraints with.
    pub fn position(&self, t: F) -> [F; 3] {
        let span = self.t_max - self.t_min;
        let s = if crate::solver::dense::greater(span, F::ZERO) {
            ((t - self.t_min) / span).max(F::ZERO).min(F::ONE)
        } else {
            F::ZERO
        };
        let mut points = crate::curve::ControlPoints::EMPTY;
        for p in self.control_points() {
            points.push(crate::curve::AffinePoint {
                alpha: F::ZERO,
                b: *p,
            });
        }
        points.bezier_at(s).b
    }
}

/// The answer to one problem with one set of durations. It lives in the
/// [`Workspace`](super::Workspace) that solved it ([`solve`](super::solve) returns a reference; copy it to
/// keep it past the next solve).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<F> {
    /// How the solve ended.
    pub status: Status,
    /// The free control point (meaningful when feasible).
    pub y: [F; 3],
    /// With angular momentum: the control points `l0, z, l1` of `L(t)`
    /// on `[0, T]`, `z` the second free point (kg m^2/s).
    pub angular: Option<[[F; 3]; 3]>,
    /// The whole CoM curve on `[0, T]`.
    pub curve: CurvePiece<F>,
    /// Number of phases ([`Solution::piece`](super::Solution::piece) splits the curve at their
    /// boundaries).
    pub phase_count: usize,
    /// The cost at `y` (`None` for feasibility and margin problems).
    pub cost: Option<F>,
    /// The smallest slack `e_j - E_j y` over the normalised dynamic rows at
    /// `y` (a distance in `y`-space, metres): how far the answer is from the
    /// edge of the contact wrench cones. Maximised by [`Cost::RobustMargin`](super::Cost::RobustMargin).
    /// `None` without dynamic rows (flight, or cones without rows).
    pub margin: Option<F>,
    /// For [`Cost::RobustMargin`](super::Cost::RobustMargin) when the margin has no maximum: a unit
    /// direction `d` along which every dynamic slack grows without limit
    /// while every other row stays satisfied (`y` is then the feasible
    /// point nearest the reference). Bound the search with kinematics or a
    /// [`Region`](super::Region) to get a finite maximum.
    pub unbounded_margin: Option<[F; 3]>,
    /// Largest `E_j y - e_j` over the rows (normalised, so a distance).
    pub max_violation: F,
    /// The tolerance the answer meets: `max_violation <= tolerance` when
    /// feasible; when infeasible, no free point within
    /// [`CERTIFICATE_REACH`] satisfies the certificate's rows to it.
    pub tolerance: F,
    /// Active-set iterations.
    pub iterations: usize,
    /// Rows assembled: those in the workspace.
    pub rows: usize,
    /// With [`Settings::rows_on_demand`](super::Settings::rows_on_demand):
    /// the wrench rows checked at the answer's point and never formed (not
    /// in the workspace; each satisfied there to the tolerance). `rows +
    /// deferred_rows` is the formulation's rows before those independent
    /// of the unknowns are dropped. 0 when every row was formed.
    pub deferred_rows: usize,
    /// For `Infeasible`: the certificate.
    pub certificate: Option<Infeasibility<F>>,
    /// For [`Formulation::Adaptive`](super::Formulation::Adaptive): the rounds, pieces and rows it used
    /// (the pieces are [`Workspace::plan`](super::Workspace::plan)).
    pub refinement: Option<Refinement>,
    /// The curve's control points, affine in `y` (pieces are cut from them).
    pub(crate) points: ControlPoints<F>,
    /// Each phase's span as fractions of the whole duration.
    pub(crate) spans: [(F, F); MAX_PHASES],
}

impl<F: Real> Solution<F> {
    /// No answer (before the first solve, or after an input error): status
    /// `NumericalError`, no curve.
    pub const EMPTY: Self = Solution {
        status: Status::NumericalError,
        y: [F::ZERO; 3],
        angular: None,
        curve: CurvePiece::EMPTY,
        phase_count: 0,
        cost: None,
        margin: None,
        unbounded_margin: None,
        max_violation: F::ZERO,
        tolerance: F::ZERO,
        iterations: 0,
        rows: 0,
        deferred_rows: 0,
        certificate: None,
        refinement: None,
        points: ControlPoints::EMPTY,
        spans: [(F::ZERO, F::ZERO); MAX_PHASES],
    };

    /// The piece of the curve in phase `phase` (control points on the
    /// phase's own time span), computed on demand.
    pub fn piece(&self, phase: usize) -> Option<CurvePiece<F>> {
        if phase >= self.phase_count {
            return None;
        }
        let (from, to) = *self.spans.get(phase)?;
        let total = self.curve.t_max;
        Some(curve_piece(
            &self.points.segment(from, to),
            &self.y,
            from * total,
            to * total,
        ))
    }

    /// Every phase's piece, in order.
    pub fn pieces(&self) -> impl Iterator<Item = CurvePiece<F>> + '_ {
        (0..self.phase_count).filter_map(|i| self.piece(i))
    }
}

/// The control points `points` evaluated at `y`, on `[t_min, t_max]`.
pub(crate) fn curve_piece<F: Real>(
    points: &ControlPoints<F>,
    y: &[F; 3],
    t_min: F,
    t_max: F,
) -> CurvePiece<F> {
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
