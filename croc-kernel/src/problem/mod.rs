//! The CROC problems: transition, 0-step and 1-step capturability, in the
//! continuous (conservative) or discretized formulation, assembled into
//! `E y <= e` and solved by the dual active-set QP.
//!
//! Everything lives in a caller-provided [`Workspace`] whose row capacity is
//! a const generic: no heap, and running out of rows is an error value. A
//! variant with angular momentum (docs/MATH.md section 9) adds the middle
//! point `z` of `L(t)` to the unknowns, `x = (y, z)`, and solves in an
//! [`AngularWorkspace`] (six columns).
//!
//! - this module: the problem and answer types;
//! - `validate`: input checks, each failure a [`ProblemError`];
//! - `plan`: the pieces a continuous formulation constrains;
//! - `assembly`: rows from the curve, the cones and the bounds;
//! - `sizing`: how many rows a problem's shape can assemble (`rows_for`);
//! - `workspace`: the caller's storage for rows, curves and the answer;
//! - `cost`: the cost as the QP's objective;
//! - `margin`: the robust margin, measured and maximised;
//! - `certificate`: certificates of infeasibility, recomputed on the rows;
//! - `round`: one round, rows assembled and solved, the answer written;
//! - `refine`: the adaptive formulation's rounds of refinement;
//! - `solve`: the entry points and the searches over durations;
//! - `stance`: phases from contacts, their cones from a cone cache.
//!
//! Imports go one way, down this list's pipeline: `solve` calls `refine`
//! and `round`, `refine` calls `round`, `round` calls `assembly`, `cost`,
//! `margin` and `certificate`; none calls back.

mod assembly;
mod certificate;
mod cost;
mod margin;
mod plan;
mod refine;
mod round;
mod sizing;
mod solve;
mod stance;
mod validate;
mod workspace;

pub use crate::solver::{Settings, Status};
pub use plan::{Piece, Plan, MAX_LEVEL, MAX_PIECES};
pub use refine::Refinement;
pub use sizing::{rows_for, rows_needed, PhaseShape, Sampling, Shape};
pub use solve::{solve, solve_best, solve_first_feasible};
pub use stance::{CachedPhases, Stance};
pub use workspace::{workspace_bytes, AngularWorkspace, Workspace};

use crate::curve::ControlPoints;
use crate::real::Real;
use crate::variant::Constraint;
use crate::variants::VariantId;
use crate::MAX_CURVE_POINTS;

/// Most contact phases a problem may have.
pub const MAX_PHASES: usize = 8;

/// A CoM state. A variant reads the derivatives its constraints name
/// (`dddc` only with `init_jerk` / `end_jerk`, `l` only with `init_am` /
/// `end_am`); the others are ignored.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State<F> {
    /// Position.
    pub c: [F; 3],
    /// Velocity.
    pub dc: [F; 3],
    /// Acceleration.
    pub ddc: [F; 3],
    /// Jerk.
    pub dddc: [F; 3],
    /// Angular momentum about the CoM, kg m^2/s (docs/MATH.md section 9).
    pub l: [F; 3],
}

/// Rows `H w_full <= h` of a phase's contact wrench cone (`w_full` the total
/// contact wrench about the origin; `h = 0` for point contacts).
///
/// No rows means every wrench is allowed: contacts that can push in every
/// direction (two facing walls squeezed) give that cone. A phase without
/// any contact is [`Support::Flight`], not an empty cone.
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

/// What holds the robot up during a phase.
#[derive(Clone, Copy, Debug)]
pub enum Support<'a, F> {
    /// Contacts: the total contact wrench lies in this cone.
    Contact(WrenchCone<'a, F>),
    /// No contact at all: the contact wrench is zero, so `ddc = g` (a
    /// ballistic CoM; the torque condition then holds by itself). The CoM
    /// curve is one polynomial over every phase, so in the continuous
    /// formulation a flight phase makes the whole curve ballistic.
    Flight,
}

/// One contact phase.
#[derive(Clone, Copy, Debug)]
pub struct Phase<'a, F> {
    /// Its contacts (a wrench cone) or flight.
    pub support: Support<'a, F>,
    /// Optional kinematic constraints.
    pub kinematics: Option<Kinematics<'a, F>>,
}

impl<'a, F> Phase<'a, F> {
    /// A phase in contact, the total contact wrench in `H w_full <= h`.
    pub const fn contact(h_rows: &'a [[F; 6]], h_rhs: &'a [F]) -> Self {
        Phase {
            support: Support::Contact(WrenchCone { h_rows, h_rhs }),
            kinematics: None,
        }
    }

    /// A flight phase: no contact, a ballistic CoM.
    pub const fn flight() -> Self {
        Phase {
            support: Support::Flight,
            kinematics: None,
        }
    }

    /// The same phase with kinematic constraints `K c <= k`.
    pub const fn with_kinematics(self, rows: &'a [[F; 3]], rhs: &'a [F]) -> Self {
        Phase {
            support: self.support,
            kinematics: Some(Kinematics { rows, rhs }),
        }
    }
}

/// An axis-aligned box the CoM stays in during the whole motion (checked
/// like kinematics, in every phase). It also bounds the search of
/// [`Cost::RobustMargin`], whose maximum may otherwise lie at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region<F> {
    /// Lower corner.
    pub min: [F; 3],
    /// Upper corner.
    pub max: [F; 3],
}

/// Which question is asked (docs/MATH.md section 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProblemKind {
    /// Start in the first phase, goal in the last.
    Transition,
    /// One phase, end at rest, end point free.
    ZeroStep,
    /// Two phases, end at rest, end point free.
    OneStep,
}

impl ProblemKind {
    /// Every kind, in the order the documentation lists them.
    pub const ALL: [ProblemKind; 3] = [
        ProblemKind::Transition,
        ProblemKind::ZeroStep,
        ProblemKind::OneStep,
    ];

    /// The kind named `name` (as [`Self::name`] spells it).
    pub fn from_name(name: &str) -> Option<ProblemKind> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The kind's name in scenario files (`transition`, `zero_step`, `one_step`).
    pub const fn name(self) -> &'static str {
        match self {
            ProblemKind::Transition => "transition",
            ProblemKind::ZeroStep => "zero_step",
            ProblemKind::OneStep => "one_step",
        }
    }
}

/// How the continuous-time constraints become rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Formulation<F> {
    /// Every control point of every per-phase piece of `w`, `c` and `ddc`:
    /// feasible means feasible for all `t` (convex hull property).
    Continuous,
    /// The continuous formulation with each phase's piece cut by de
    /// Casteljau into this many equal sub-pieces (1 is [`Self::Continuous`]),
    /// every control point of every sub-piece constrained. Still sufficient
    /// for every `t`, and less conservative as the count grows: a
    /// sub-piece's control points are convex combinations of its parent's,
    /// so whatever `k` accepts, `2 k` accepts too. It costs `k` times the
    /// rows. At most [`MAX_SUBDIVISIONS`].
    Subdivided(usize),
    /// The continuous formulation with each phase's piece of the wrench
    /// curve written at this many degrees more (degree elevation: `d + 1 +
    /// r` control points, convex combinations of the `d + 1`, converging
    /// to the curve as `r` grows). Still sufficient; less conservative
    /// than [`Self::Continuous`], at `r` more wrench points per phase. The
    /// reference implementation elevates its zero-step cubic by one.
    /// Kinematic and bound rows keep their control points. 1 to
    /// [`MAX_ELEVATION`].
    Elevated(usize),
    /// A decision, not a bound: the continuous formulation refined where
    /// it binds. Each round constrains the control points of the current
    /// pieces (feasible: proved at every `t`); if they are infeasible, the
    /// curve's values at each piece's Greville abscissae (infeasible:
    /// proved, samples being necessary); otherwise the pieces whose rows
    /// carry the certificate are halved and the next round runs. Starts
    /// from one piece per phase; ends [`Status::Undecided`] when
    /// `max_rounds` rounds, `max_rows` rows (or the workspace's),
    /// [`MAX_PIECES`] pieces or [`MAX_LEVEL`] halvings run out first.
    /// [`Solution::refinement`] says how it went.
    Adaptive {
        /// Most rows a refined round may assemble, counted as assembled
        /// (without the rows independent of the unknowns): its control
        /// points and, when it needs them, its samples. A round past it
        /// does not run, and the last one that did answers. The first
        /// round, one piece per phase, must fit ([`ProblemError::AdaptiveBudget`]);
        /// the workspace's capacity bounds the budget.
        max_rows: usize,
        /// Most rounds (at least 1).
        max_rounds: usize,
    },
    /// This many samples per phase, both ends included (at least 2).
    PointsPerPhase(usize),
    /// Samples at the phase's start and every `dt` seconds after it, plus
    /// the phase's end (so the last interval may be shorter than `dt`).
    TimeStep(F),
}

/// Most sub-pieces per phase [`Formulation::Subdivided`] takes.
pub const MAX_SUBDIVISIONS: usize = 64;

/// Most degrees [`Formulation::Elevated`] adds.
pub const MAX_ELEVATION: usize = 16;

/// What to minimise among feasible curves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cost<F> {
    /// Feasibility only (the answer is the feasible `y` nearest a reference).
    None,
    /// The exact `integral_0^T |ddc|^2 dt` (with angular momentum, plus
    /// `integral_0^T |dL/dt / m|^2 dt`: [`Cost::Effort`] with weight 1).
    Acceleration,
    /// With angular momentum: `integral_0^T (|ddc|^2 + angular_weight
    /// |dL/dt / m|^2) dt`, the CoM's acceleration weighed against the rate
    /// of the angular momentum (the torque per unit mass it asks of the
    /// contacts). A larger weight keeps `L` quieter at the price of a
    /// harder-working CoM. Without angular momentum: [`Cost::Acceleration`].
    Effort {
        /// `> 0` ([`crate::limits::WEIGHT`]).
        angular_weight: F,
    },
    /// `|y - (c0 + c1) / 2|^2`, or `|y - c0|^2` when the end point is free.
    Distance,
    /// `|c(T) - target|^2` (variants without `end_pos` only).
    EndTarget([F; 3]),
    /// `|dc(T) - target|^2`, m^2/s^2 (variants without `end_vel` only):
    /// the reference implementation's `TARGET_END_VELOCITY`, for a planner
    /// that knows the velocity it wants to arrive with but would rather
    /// approach it than impose it.
    EndVelocity([F; 3]),
    /// Robust feasibility: maximise the smallest slack of the normalised
    /// dynamic rows (paper Sec. V-A), reported as [`Solution::margin`].
    RobustMargin,
}

/// A whole problem; durations are given separately (see [`solve`]).
///
/// `V` is the curve variant: [`VariantId`] to choose it at run time (every
/// variant is linked), or a generated type such as
/// [`crate::variants::C0Dc0Dc1C1`] to fix it at compile time (that variant
/// alone is linked, and its code is called directly).
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a, F, V = VariantId> {
    /// Robot mass, > 0.
    pub mass: F,
    /// Gravity, usually `[0, 0, -9.81]`.
    pub gravity: [F; 3],
    /// The question.
    pub kind: ProblemKind,
    /// The curve's boundary constraints.
    pub variant: V,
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
    /// Optional componentwise bound `|L(t)| <= max_angular_momentum` at
    /// every `t` (kg m^2/s; variants with angular momentum only). Exact,
    /// not sampled: `L` is a quadratic Bezier curve `l0, z, l1`, and the
    /// `z` whose curve stays in the bound form an interval per axis
    /// (docs/MATH.md section 9).
    pub max_angular_momentum: Option<F>,
    /// Optional componentwise bound `|dL/dt| <= max_angular_rate` at
    /// every `t` (kg m^2/s^2, the torque about the CoM the contacts must
    /// add; with angular momentum only). Exact: `dL/dt` is a segment.
    pub max_angular_rate: Option<F>,
    /// Subtracted from every normalised dynamic row (robustness margin, a
    /// distance in metres of `y`-space, `>= 0`).
    pub margin: F,
    /// Optional box the CoM stays in (bounds the robust margin's search).
    pub region: Option<Region<F>>,
    /// The solver's iteration budget and tolerance for this problem
    /// (`Settings::default()`: 200 iterations per QP, `sqrt(eps) / 10`).
    pub settings: Settings<F>,
}

impl<'a, F: Real, V> Problem<'a, F, V> {
    /// The problem of `kind` on `phases` for a robot of `mass`, everything
    /// else at its default: Earth's gravity `[0, 0, -9.81]`, start and goal
    /// at rest at the origin (set the parts the variant reads), the
    /// continuous formulation, no cost, no bound, no margin, no region, the
    /// default settings. Change the rest with struct update syntax:
    /// `Problem { start, goal, cost: Cost::Acceleration, ..Problem::new(m, kind, v, &phases) }`.
    pub fn new(mass: F, kind: ProblemKind, variant: V, phases: &'a [Phase<'a, F>]) -> Self {
        Problem {
            mass,
            gravity: [F::ZERO, F::ZERO, F::from_f64(-9.81)],
            kind,
            variant,
            phases,
            start: State::default(),
            goal: State::default(),
            formulation: Formulation::Continuous,
            cost: Cost::None,
            max_velocity: None,
            max_acceleration: None,
            max_angular_momentum: None,
            max_angular_rate: None,
            margin: F::ZERO,
            region: None,
            settings: Settings::new(),
        }
    }
}

impl<'a, F: Copy, V> Problem<'a, F, V> {
    /// The same problem over another variant (e.g. a generated type in
    /// place of the `VariantId` it names, or the other way round).
    pub fn with_variant<W>(&self, variant: W) -> Problem<'a, F, W> {
        Problem {
            mass: self.mass,
            gravity: self.gravity,
            kind: self.kind,
            variant,
            phases: self.phases,
            start: self.start,
            goal: self.goal,
            formulation: self.formulation,
            cost: self.cost,
            max_velocity: self.max_velocity,
            max_acceleration: self.max_acceleration,
            max_angular_momentum: self.max_angular_momentum,
            max_angular_rate: self.max_angular_rate,
            margin: self.margin,
            region: self.region,
            settings: self.settings,
        }
    }
}

/// What went wrong with the input. Infeasibility is not an error: see
/// [`Status`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProblemError {
    /// A NaN or infinite number in the named input.
    NonFinite(&'static str),
    /// A finite number outside the range the kernel accepts
    /// ([`crate::limits`]): the input named, and the range.
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// Smallest accepted magnitude.
        min: f64,
        /// Largest accepted magnitude.
        max: f64,
    },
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
    /// The variant does not fit the problem kind: capturability ends at
    /// rest at a free point, so its variant needs `end_vel` and must not
    /// have `end_pos`.
    VariantMismatch {
        /// The problem kind.
        kind: ProblemKind,
        /// The constraint at fault.
        constraint: Constraint,
        /// Whether it is missing (`true`) or must go (`false`).
        missing: bool,
    },
    /// A row list and its right-hand side differ in length (phase index).
    RowLengthMismatch(usize),
    /// `points_per_phase < 2`, `time_step <= 0`, or subdivisions outside
    /// `1..=MAX_SUBDIVISIONS`.
    BadSampling,
    /// A velocity or acceleration bound `<= 0` (which one).
    NonPositiveBound(&'static str),
    /// An empty list of duration combinations.
    NoDurations,
    /// `EndTarget` on a problem whose end point is fixed.
    CostNeedsFreeEnd,
    /// `EndVelocity` on a problem whose end velocity is fixed (`end_vel`).
    CostNeedsFreeEndVelocity,
    /// A bound on the angular momentum or its rate (which one) with a
    /// variant that has no angular momentum.
    BoundNeedsAngularMomentum(&'static str),
    /// A region whose lower corner exceeds its upper corner (axis index).
    EmptyRegion(usize),
    /// The rows do not fit the workspace.
    Capacity {
        /// Rows the problem needs (at least).
        needed: usize,
        /// Rows the workspace holds.
        capacity: usize,
    },
    /// The variant's unknowns and the workspace's columns differ: a
    /// variant with angular momentum has six (`y` and `z`) and needs an
    /// [`AngularWorkspace`]; the others have three and need a [`Workspace`].
    Unknowns {
        /// The variant's unknowns.
        variant: usize,
        /// The workspace's columns.
        workspace: usize,
    },
    /// [`Cost::RobustMargin`] with angular momentum: its margin LP is
    /// written for the three unknowns of `y`.
    MarginNeedsThreeUnknowns,
    /// [`Cost::RobustMargin`] where no phase has contact rows (every one
    /// is in flight or has a cone without rows): there is no contact
    /// constraint to keep a margin from.
    MarginWithoutContactRows,
    /// [`Formulation::Adaptive`] with a `max_rows` below the rows its
    /// first round assembled (every phase one piece: its control points,
    /// then its samples): the budget could bound nothing.
    AdaptiveBudget {
        /// Rows the first round assembled (its control points', or its
        /// samples').
        needed: usize,
        /// The budget given.
        max_rows: usize,
    },
}

impl core::fmt::Display for ProblemError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ProblemError::NonFinite(what) => write!(f, "{what}: not a finite number"),
            ProblemError::OutOfRange { what, min, max } if *min > 0.0 => {
                write!(f, "{what}: out of range (accepted: {min:e} to {max:e})")
            }
            ProblemError::OutOfRange { what, max, .. } => {
                write!(
                    f,
                    "{what}: out of range (accepted: magnitude at most {max:e})"
                )
            }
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
            ProblemError::VariantMismatch {
                kind,
                constraint,
                missing: true,
            } => write!(
                f,
                "{} ends at rest: its constraints need {}",
                kind.name(),
                constraint.name()
            ),
            ProblemError::VariantMismatch {
                kind,
                constraint,
                missing: false,
            } => write!(
                f,
                "{} ends anywhere (the end point is the free point): remove {}",
                kind.name(),
                constraint.name()
            ),
            ProblemError::RowLengthMismatch(i) => {
                write!(f, "phase {i}: rows and right-hand side differ in length")
            }
            ProblemError::BadSampling => f.write_str(
                "sampling needs >= 2 points per phase, a positive time step, \
                     or 1 to 64 subdivisions per phase",
            ),
            ProblemError::NonPositiveBound(what) => write!(f, "{what} must be positive"),
            ProblemError::NoDurations => f.write_str("no duration combination to try"),
            ProblemError::CostNeedsFreeEnd => {
                f.write_str("end_target needs a free end point (constraints without end_pos)")
            }
            ProblemError::BoundNeedsAngularMomentum(what) => write!(
                f,
                "{what} bounds the angular momentum, which this variant does not have \
                 (constraints init_am, end_am)"
            ),
            ProblemError::CostNeedsFreeEndVelocity => {
                f.write_str("end_velocity needs a free end velocity (constraints without end_vel)")
            }
            ProblemError::EmptyRegion(axis) => {
                write!(f, "region: min exceeds max on axis {axis}")
            }
            ProblemError::Capacity { needed, capacity } => {
                write!(f, "needs more than {capacity} rows (at least {needed})")
            }
            ProblemError::Unknowns { variant, workspace } => write!(
                f,
                "the variant has {variant} unknowns but the workspace {workspace} columns \
                 (angular momentum: 6, an AngularWorkspace; otherwise 3)"
            ),
            ProblemError::MarginNeedsThreeUnknowns => f.write_str(
                "robust_margin is not available with angular momentum (three unknowns only)",
            ),
            ProblemError::AdaptiveBudget { needed, max_rows } => write!(
                f,
                "{max_rows} rows cannot hold the first round of adaptive refinement, \
                 which takes {needed} (one piece per phase)"
            ),
            ProblemError::MarginWithoutContactRows => f.write_str(
                "robust_margin: no phase has contact rows to keep a margin from \
                 (every phase is in flight or its cone allows every wrench)",
            ),
        }
    }
}

impl core::error::Error for ProblemError {}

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
    /// The problem's [`Region`] at a point of `c`.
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
/// [`Status::Infeasible`] only when its certificate excludes every free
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
/// [`Workspace::rows`]), with where each row came from: at most `N + 1`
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
    /// infinite for rows inconsistent exactly, as `0 y <= -1`). An answer
    /// is infeasible only when this is at least [`CERTIFICATE_REACH`].
    pub reach: F,
    /// The centre [`Self::reach`] is measured from: the cost's
    /// unconstrained optimum, `y` then (with angular momentum) `z`; zero
    /// past the unknowns.
    pub centre: [F; MAX_CERTIFICATE_ROWS - 1],
    /// Layout only: see [`Present`].
    pub(crate) present: Present,
}

/// A byte that is never zero, in every [`Infeasibility`]. Without it the
/// largest niche of `Option<Infeasibility>` would be a [`RowKind`] byte,
/// and `None` would be stored as an invalid kind (6), not as zero; with it
/// (a larger niche, whose nearest free value is 0) `None` is zero bytes,
/// so an empty [`Solution`], and the [`Workspace`] holding one, is all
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
        out.points.get_mut(..points.len())?.copy_from_slice(points);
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
        for (slot, pair) in out.points.iter_mut().zip(points.windows(2)) {
            if let [a, b] = pair {
                *slot = core::array::from_fn(|k| {
                    factor
                        * (b.get(k).copied().unwrap_or(F::ZERO)
                            - a.get(k).copied().unwrap_or(F::ZERO))
                });
                out.len += 1;
            }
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
/// [`Workspace`] that solved it ([`solve`] returns a reference; copy it to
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
    /// Number of phases ([`Solution::piece`] splits the curve at their
    /// boundaries).
    pub phase_count: usize,
    /// The cost at `y` (`None` for feasibility and margin problems).
    pub cost: Option<F>,
    /// The smallest slack `e_j - E_j y` over the normalised dynamic rows at
    /// `y` (a distance in `y`-space, metres): how far the answer is from the
    /// edge of the contact wrench cones. Maximised by [`Cost::RobustMargin`].
    /// `None` without dynamic rows (flight, or cones without rows).
    pub margin: Option<F>,
    /// For [`Cost::RobustMargin`] when the margin has no maximum: a unit
    /// direction `d` along which every dynamic slack grows without limit
    /// while every other row stays satisfied (`y` is then the feasible
    /// point nearest the reference). Bound the search with kinematics or a
    /// [`Region`] to get a finite maximum.
    pub unbounded_margin: Option<[F; 3]>,
    /// Largest `E_j y - e_j` over the rows (normalised, so a distance).
    pub max_violation: F,
    /// The tolerance the answer meets: `max_violation <= tolerance` when
    /// feasible; when infeasible, no free point within
    /// [`CERTIFICATE_REACH`] satisfies the certificate's rows to it.
    pub tolerance: F,
    /// Active-set iterations.
    pub iterations: usize,
    /// Rows assembled.
    pub rows: usize,
    /// For `Infeasible`: the certificate.
    pub certificate: Option<Infeasibility<F>>,
    /// For [`Formulation::Adaptive`]: the rounds, pieces and rows it used
    /// (the pieces are [`Workspace::plan`]).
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
