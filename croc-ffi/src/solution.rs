//! The answer as C reads it: status, curve, cost, margin and certificate
//! with its rows' origins.

use croc_kernel::problem::{self, RowKind};
use croc_kernel::Real;

use crate::limits::{CROC_MAX_CERTIFICATE_ROWS, CROC_MAX_CURVE_POINTS};
use crate::status::status_code;

/// One row of an infeasibility certificate: where it came from.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct CrocRowOrigin {
    /// Phase index.
    pub phase: u32,
    /// 0 dynamic (cone), 1 kinematic, 2 velocity, 3 acceleration, 4
    /// flight, 5 region, 6 angular momentum, 7 its rate (these two for
    /// the whole motion: phase 0).
    pub kind: u32,
    /// Control point (continuous) or sample (discretized).
    pub point: u32,
    /// Row of the family.
    pub row: u32,
}

/// The answer to one problem.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrocSolution<F> {
    /// 0 feasible, 1 infeasible, 2 iteration limit, 3 numerical error,
    /// 4 undecided (`CROC_FORMULATION_ADAPTIVE` ran out of its budget).
    pub status: u32,
    /// The free control point.
    pub y: [F; 3],
    /// Duration of the whole curve, s.
    pub duration: F,
    /// Control points in use.
    pub point_count: usize,
    /// The CoM curve's Bezier control points on `[0, duration]`.
    pub points: [[F; 3]; CROC_MAX_CURVE_POINTS],
    /// Whether `angular` holds the angular momentum (variants with it).
    pub has_angular: bool,
    /// The control points `l0, z, l1` of the angular momentum about the
    /// CoM on `[0, duration]`, `z` its free point (kg m^2/s).
    pub angular: [[F; 3]; 3],
    /// Whether `cost` holds a value.
    pub has_cost: bool,
    /// The cost at `y`.
    pub cost: F,
    /// Whether `margin` holds a value.
    pub has_margin: bool,
    /// Smallest slack of the dynamic rows at `y`, m.
    pub margin: F,
    /// Whether the margin is unbounded along `unbounded_direction`.
    pub unbounded_margin: bool,
    /// That direction (unit).
    pub unbounded_direction: [F; 3],
    /// Largest row violation at `y`.
    pub max_violation: F,
    /// The tolerance the answer meets.
    pub tolerance: F,
    /// Active-set iterations.
    pub iterations: u32,
    /// Rows assembled (those the solver holds).
    pub rows: u32,
    /// With `rows_on_demand`: the contact-wrench rows checked at `y` and
    /// never formed (each satisfied there to the tolerance); otherwise 0.
    pub deferred_rows: u32,
    /// Rows in the certificate (infeasible: 1 to 4, or to 7 with angular
    /// momentum; otherwise 0).
    pub certificate_len: u32,
    /// Their origins.
    pub certificate_rows: [CrocRowOrigin; CROC_MAX_CERTIFICATE_ROWS],
    /// Their non-negative weights, summing to 1.
    pub certificate_weights: [F; CROC_MAX_CERTIFICATE_ROWS],
    /// `|sum u_j E_j|_inf`.
    pub certificate_residual: F,
    /// `sum u_j e_j` (negative).
    pub certificate_gap: F,
    /// What the certificate proves: no free point within this many metres
    /// of the cost's unconstrained optimum satisfies its rows (at least
    /// `CROC_CERTIFICATE_REACH` for an infeasible answer; infinite for a
    /// row without coefficients that cannot hold, as `0 y <= -1`).
    pub certificate_reach: F,
    /// Rounds of `CROC_FORMULATION_ADAPTIVE` (0 for the others).
    pub rounds: u32,
    /// Pieces of its last round, over all phases.
    pub pieces: u32,
}

/// f32 answer.
pub type CrocSolutionF32 = CrocSolution<f32>;

/// f64 answer.
pub type CrocSolutionF64 = CrocSolution<f64>;

pub(crate) fn write_solution<F: Real>(s: &problem::Solution<F>, out: &mut CrocSolution<F>) {
    out.status = status_code(s.status);
    out.y = s.y;
    out.duration = s.curve.t_max;
    out.point_count = s.curve.len;
    out.points = s.curve.points;
    out.has_angular = s.angular.is_some();
    out.angular = s.angular.unwrap_or([[F::ZERO; 3]; 3]);
    out.has_cost = s.cost.is_some();
    out.cost = s.cost.unwrap_or(F::ZERO);
    out.has_margin = s.margin.is_some();
    out.margin = s.margin.unwrap_or(F::ZERO);
    out.unbounded_margin = s.unbounded_margin.is_some();
    out.unbounded_direction = s.unbounded_margin.unwrap_or([F::ZERO; 3]);
    out.max_violation = s.max_violation;
    out.tolerance = s.tolerance;
    out.iterations = u32::try_from(s.iterations).unwrap_or(u32::MAX);
    out.rows = u32::try_from(s.rows).unwrap_or(u32::MAX);
    out.deferred_rows = u32::try_from(s.deferred_rows).unwrap_or(u32::MAX);
    out.certificate_len = 0;
    out.certificate_rows = [CrocRowOrigin::default(); CROC_MAX_CERTIFICATE_ROWS];
    out.certificate_weights = [F::ZERO; CROC_MAX_CERTIFICATE_ROWS];
    out.certificate_residual = F::ZERO;
    out.certificate_gap = F::ZERO;
    out.certificate_reach = F::ZERO;
    let refinement = s.refinement.unwrap_or_default();
    out.rounds = u32::try_from(refinement.rounds).unwrap_or(u32::MAX);
    out.pieces = u32::try_from(refinement.pieces).unwrap_or(u32::MAX);
    if let Some(c) = &s.certificate {
        out.certificate_len = u32::try_from(c.len).unwrap_or(0);
        for (dst, o) in out.certificate_rows.iter_mut().zip(&c.origins).take(c.len) {
            *dst = CrocRowOrigin {
                phase: u32::from(o.phase),
                kind: match o.kind {
                    RowKind::Dynamic => 0,
                    RowKind::Kinematic => 1,
                    RowKind::Velocity => 2,
                    RowKind::Acceleration => 3,
                    RowKind::Flight => 4,
                    RowKind::Region => 5,
                    RowKind::AngularMomentum => 6,
                    RowKind::AngularRate => 7,
                },
                point: u32::from(o.point),
                row: u32::from(o.row),
            };
        }
        for (dst, w) in out
            .certificate_weights
            .iter_mut()
            .zip(&c.weights)
            .take(c.len)
        {
            *dst = *w;
        }
        out.certificate_residual = c.residual;
        out.certificate_gap = c.gap;
        out.certificate_reach = c.reach;
    }
}
