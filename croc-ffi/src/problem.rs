//! A problem as C writes it: contacts, phases, states and the problem's
//! choices as checked integer codes, turned into the kernel's `Problem`.

use croc_kernel::problem::{
    Cost, Formulation, Phase, Problem, ProblemKind, Region, Settings, State,
};
use croc_kernel::Real;

use crate::built::VariantId;
use crate::error::{info, CrocError, CrocErrorInfo};
use crate::library::croc_default_max_iterations;
use crate::limits::CROC_MAX_ITERATIONS;

/// `CrocProblem*.kind`: start in the first phase, goal in the last.
pub const CROC_KIND_TRANSITION: u32 = 0;

/// `CrocProblem*.kind`: one phase, end at rest at a free point.
pub const CROC_KIND_ZERO_STEP: u32 = 1;

/// `CrocProblem*.kind`: two phases, end at rest at a free point.
pub const CROC_KIND_ONE_STEP: u32 = 2;

/// `CrocProblem*.formulation`: every control point (feasible for all t).
pub const CROC_FORMULATION_CONTINUOUS: u32 = 0;

/// `CrocProblem*.formulation`: `points_per_phase` samples per phase.
pub const CROC_FORMULATION_POINTS_PER_PHASE: u32 = 1;

/// `CrocProblem*.formulation`: a sample every `time_step` seconds.
pub const CROC_FORMULATION_TIME_STEP: u32 = 2;

/// `CrocProblem*.formulation`: continuous on `subdivisions` sub-pieces per
/// phase (1 to 64; `k` times the rows, less conservative as `k` grows).
pub const CROC_FORMULATION_SUBDIVIDED: u32 = 3;

/// `CrocProblem*.formulation`: continuous, refined where it binds until
/// proved feasible or infeasible, at most `max_rows` rows (0: the
/// workspace's) and `max_rounds` rounds (status 4 when they run out).
pub const CROC_FORMULATION_ADAPTIVE: u32 = 4;

/// `CrocProblem*.formulation`: continuous, the wrench pieces elevated by
/// `elevation` degrees (1 to 16).
pub const CROC_FORMULATION_ELEVATED: u32 = 5;

/// `CrocProblem*.cost`: feasibility only.
pub const CROC_COST_NONE: u32 = 0;

/// `CrocProblem*.cost`: the integral of the squared acceleration (with
/// angular momentum, plus that of `|dL/dt / m|^2`).
pub const CROC_COST_ACCELERATION: u32 = 1;

/// `CrocProblem*.cost`: distance of the free point to its reference.
pub const CROC_COST_DISTANCE: u32 = 2;

/// `CrocProblem*.cost`: distance of the end point to `end_target`.
pub const CROC_COST_END_TARGET: u32 = 3;

/// `CrocProblem*.cost`: the largest robust margin (three unknowns only).
pub const CROC_COST_MARGIN: u32 = 4;

/// `CrocProblem*.cost`: with angular momentum, the integral of
/// `|ddc|^2 + angular_weight |dL/dt / m|^2`; without, as
/// `CROC_COST_ACCELERATION`.
pub const CROC_COST_EFFORT: u32 = 5;

/// `CrocProblem*.cost`: distance of the end velocity to `end_velocity`
/// (constraints without `end_vel`).
pub const CROC_COST_END_VELOCITY: u32 = 6;

/// `CrocProblem*.cost`: distance of the free point to `free_point` (any
/// constraints): the feasible free point nearest it.
pub const CROC_COST_FREE_POINT: u32 = 7;

/// `CrocPhase*.support`: the phase's contacts (its cone is computed).
pub const CROC_SUPPORT_CONTACTS: u32 = 0;

/// `CrocPhase*.support`: the rows `H w <= h` of its cone, as given.
pub const CROC_SUPPORT_CONE_ROWS: u32 = 1;

/// `CrocPhase*.support`: no contact at all (a ballistic CoM).
pub const CROC_SUPPORT_FLIGHT: u32 = 2;

/// `CrocContact*.kind`: a point (`position`, `normal`, `mu`).
pub const CROC_CONTACT_POINT: u32 = 0;

/// `CrocContact*.kind`: a rectangle (`position` its centre, `normal`,
/// `length`, `width`, `mu`), its length along the world x axis on flat
/// ground.
pub const CROC_CONTACT_RECTANGLE: u32 = 1;

/// `CrocContact*.kind`: a rectangle oriented by `rotation` instead of
/// `normal`.
pub const CROC_CONTACT_RECTANGLE_ROTATED: u32 = 2;

/// A contact of a phase.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrocContact<F> {
    /// `CROC_CONTACT_*`.
    pub kind: u32,
    /// The point, or the rectangle's centre.
    pub position: [F; 3],
    /// Normal, into the robot: any non-zero length, normalised by the
    /// library as by the `croc` command (ignored by
    /// `CROC_CONTACT_RECTANGLE_ROTATED`).
    pub normal: [F; 3],
    /// Rotation matrix, row by row; its columns are the rectangle's length
    /// axis, width axis and normal (`CROC_CONTACT_RECTANGLE_ROTATED` only).
    pub rotation: [[F; 3]; 3],
    /// Full size along the length axis (rectangles).
    pub length: F,
    /// Full size along the width axis (rectangles).
    pub width: F,
    /// Friction coefficient, > 0.
    pub mu: F,
}

/// One phase: what holds the robot up, and optional kinematic rows.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrocPhase<F> {
    /// `CROC_SUPPORT_*`.
    pub support: u32,
    /// `CROC_SUPPORT_CONTACTS`: the contacts.
    pub contacts: *const CrocContact<F>,
    /// How many (at most `CROC_MAX_CONTACTS`).
    pub contact_count: usize,
    /// `CROC_SUPPORT_CONE_ROWS`: `H`, six numbers per row.
    pub cone_rows: *const [F; 6],
    /// `h`, one number per row.
    pub cone_rhs: *const F,
    /// How many rows.
    pub cone_count: usize,
    /// Optional kinematic rows `K c <= k` (count 0: none).
    pub kinematic_rows: *const [F; 3],
    /// `k`.
    pub kinematic_rhs: *const F,
    /// How many kinematic rows.
    pub kinematic_count: usize,
}

/// A CoM state.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct CrocState<F> {
    /// Position.
    pub c: [F; 3],
    /// Velocity.
    pub dc: [F; 3],
    /// Acceleration.
    pub ddc: [F; 3],
    /// Jerk (read by variants with `init_jerk` / `end_jerk` only).
    pub dddc: [F; 3],
    /// Angular momentum about the CoM, kg m^2/s (read by variants with
    /// `init_am` / `end_am` only).
    pub l: [F; 3],
}

/// A whole problem (see croc-kernel's `Problem` for each field's meaning).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrocProblem<F> {
    /// Robot mass, kg.
    pub mass: F,
    /// Gravity, m/s^2.
    pub gravity: [F; 3],
    /// `CROC_KIND_*`.
    pub kind: u32,
    /// Index of the curve variant (`croc_variant_by_name`).
    pub variant: u32,
    /// The phases.
    pub phases: *const CrocPhase<F>,
    /// How many (at most `CROC_MAX_PHASES`).
    pub phase_count: usize,
    /// Start state.
    pub start: CrocState<F>,
    /// Goal state (transitions; the variant says which parts are used).
    pub goal: CrocState<F>,
    /// `CROC_FORMULATION_*`.
    pub formulation: u32,
    /// Samples per phase (`CROC_FORMULATION_POINTS_PER_PHASE`).
    pub points_per_phase: usize,
    /// Seconds between samples (`CROC_FORMULATION_TIME_STEP`).
    pub time_step: F,
    /// Sub-pieces per phase (`CROC_FORMULATION_SUBDIVIDED`).
    pub subdivisions: usize,
    /// Degrees added (`CROC_FORMULATION_ELEVATED`).
    pub elevation: usize,
    /// Most rows of a round (`CROC_FORMULATION_ADAPTIVE`; 0: the workspace's).
    pub max_rows: usize,
    /// Most rounds (`CROC_FORMULATION_ADAPTIVE`).
    pub max_rounds: usize,
    /// `CROC_COST_*`.
    pub cost: u32,
    /// The target of `CROC_COST_END_TARGET`.
    pub end_target: [F; 3],
    /// The target of `CROC_COST_END_VELOCITY`, m/s.
    pub end_velocity: [F; 3],
    /// The point of `CROC_COST_FREE_POINT`, m.
    pub free_point: [F; 3],
    /// The weight of `CROC_COST_EFFORT`, > 0.
    pub angular_weight: F,
    /// Componentwise velocity bound, m/s; 0 for none.
    pub max_velocity: F,
    /// Componentwise acceleration bound, m/s^2; 0 for none.
    pub max_acceleration: F,
    /// Componentwise bound on the angular momentum about the CoM, kg
    /// m^2/s, at every `t` (angular-momentum variants); 0 for none.
    pub max_angular_momentum: F,
    /// Componentwise bound on its rate, kg m^2/s^2; 0 for none.
    pub max_angular_rate: F,
    /// Robustness margin, m (>= 0).
    pub margin: F,
    /// Whether `region_min`/`region_max` bound the CoM.
    pub has_region: bool,
    /// Lower corner of the CoM's box.
    pub region_min: [F; 3],
    /// Upper corner.
    pub region_max: [F; 3],
    /// Iteration budget per QP, 1 to `CROC_MAX_ITERATIONS`; 0 for the
    /// default (`croc_default_max_iterations()`: 200).
    pub max_iterations: u32,
    /// Solver tolerance, m; 0 for the default (1.5e-9 in f64, 3.5e-5 in f32).
    pub tolerance: F,
    /// Start from the rows active at this solver's last answer (a warm
    /// start): in `croc_solve_best_*` / `_first_feasible_*` each candidate
    /// from the one before, and a call from the call before on the same
    /// solver (a planner's run of near-identical problems). The verdict and
    /// the free point are a cold start's to rounding, not to the bit; the
    /// passes over every row are fewer. `false` for a cold start.
    pub warm_start: bool,
    /// Form the contact-wrench rows on demand (docs/MATH.md section 7):
    /// each is checked at the QP's point through the wrench curve and
    /// formed only if violated there, the QP solved again until none is.
    /// The verdict, the free point (to rounding) and the certificates are
    /// the full assembly's; the answer then has no margin (`has_margin`
    /// false) and `deferred_rows` counts the rows never formed. Applies
    /// only when no margin is asked for (`CROC_COST_MARGIN` or a nonzero
    /// `margin` form every row). `false` to form every row.
    pub rows_on_demand: bool,
}

impl<F: Real> Default for CrocProblem<F> {
    /// What `= {0}` gives in C (no phases, every choice its 0, every bound
    /// off), with the default iteration budget: Rust callers then set only
    /// what they use.
    fn default() -> Self {
        CrocProblem {
            mass: F::ZERO,
            gravity: [F::ZERO; 3],
            kind: CROC_KIND_TRANSITION,
            variant: 0,
            phases: core::ptr::null(),
            phase_count: 0,
            start: CrocState::default(),
            goal: CrocState::default(),
            formulation: CROC_FORMULATION_CONTINUOUS,
            points_per_phase: 0,
            time_step: F::ZERO,
            subdivisions: 0,
            elevation: 0,
            max_rows: 0,
            max_rounds: 0,
            cost: CROC_COST_NONE,
            end_target: [F::ZERO; 3],
            end_velocity: [F::ZERO; 3],
            free_point: [F::ZERO; 3],
            angular_weight: F::ZERO,
            max_velocity: F::ZERO,
            max_acceleration: F::ZERO,
            max_angular_momentum: F::ZERO,
            max_angular_rate: F::ZERO,
            margin: F::ZERO,
            has_region: false,
            region_min: [F::ZERO; 3],
            region_max: [F::ZERO; 3],
            max_iterations: croc_default_max_iterations(),
            tolerance: F::ZERO,
            warm_start: false,
            rows_on_demand: false,
        }
    }
}

/// f32 contact.
pub type CrocContactF32 = CrocContact<f32>;

/// f64 contact.
pub type CrocContactF64 = CrocContact<f64>;

/// f32 phase.
pub type CrocPhaseF32 = CrocPhase<f32>;

/// f64 phase.
pub type CrocPhaseF64 = CrocPhase<f64>;

/// f32 state.
pub type CrocStateF32 = CrocState<f32>;

/// f64 state.
pub type CrocStateF64 = CrocState<f64>;

/// f32 problem.
pub type CrocProblemF32 = CrocProblem<f32>;

/// f64 problem.
pub type CrocProblemF64 = CrocProblem<f64>;

/// What the C problem chooses by number, read and checked: its kind,
/// formulation, cost and settings. Checked apart from building the
/// [`Problem`], so that the problem is built in place: a `Result` of the
/// whole problem was copied out once more (some 300 instructions of a bad
/// input's refusal on a Cortex-M4F).
#[derive(Clone, Copy)]
pub(crate) struct Choices<F> {
    kind: ProblemKind,
    formulation: Formulation<F>,
    cost: Cost<F>,
    settings: Settings<F>,
}

/// `p`'s [`Choices`] for a workspace of `capacity` rows, or the first bad
/// one.
pub(crate) fn choices<F: Real>(
    p: &CrocProblem<F>,
    capacity: usize,
) -> Result<Choices<F>, CrocErrorInfo> {
    let choice = |what| info(CrocError::BadChoice, 0, what);
    let kind = match p.kind {
        CROC_KIND_TRANSITION => ProblemKind::Transition,
        CROC_KIND_ZERO_STEP => ProblemKind::ZeroStep,
        CROC_KIND_ONE_STEP => ProblemKind::OneStep,
        _ => return Err(choice("kind")),
    };
    let formulation = match p.formulation {
        CROC_FORMULATION_CONTINUOUS => Formulation::Continuous,
        CROC_FORMULATION_POINTS_PER_PHASE => Formulation::PointsPerPhase(p.points_per_phase),
        CROC_FORMULATION_TIME_STEP => Formulation::TimeStep(p.time_step),
        CROC_FORMULATION_SUBDIVIDED => Formulation::Subdivided(p.subdivisions),
        CROC_FORMULATION_ELEVATED => Formulation::Elevated(p.elevation),
        CROC_FORMULATION_ADAPTIVE => Formulation::Adaptive {
            max_rows: if p.max_rows == 0 {
                capacity
            } else {
                p.max_rows
            },
            max_rounds: p.max_rounds,
        },
        _ => return Err(choice("formulation")),
    };
    let cost = match p.cost {
        CROC_COST_NONE => Cost::None,
        CROC_COST_ACCELERATION => Cost::Acceleration,
        CROC_COST_DISTANCE => Cost::Distance,
        CROC_COST_END_TARGET => Cost::EndTarget(p.end_target),
        CROC_COST_END_VELOCITY => Cost::EndVelocity(p.end_velocity),
        CROC_COST_FREE_POINT => Cost::FreePoint(p.free_point),
        CROC_COST_MARGIN => Cost::RobustMargin,
        CROC_COST_EFFORT => Cost::Effort {
            angular_weight: p.angular_weight,
        },
        _ => return Err(choice("cost")),
    };
    let mut settings = Settings::new();
    match p.max_iterations {
        0 => {}
        n if n <= CROC_MAX_ITERATIONS => {
            settings.max_iterations = usize::try_from(n).unwrap_or(usize::MAX);
        }
        _ => return Err(info(CrocError::OutOfRange, 0, "max_iterations")),
    }
    if p.tolerance != F::ZERO {
        settings.tolerance = p.tolerance;
    }
    settings.warm_start = p.warm_start;
    settings.rows_on_demand = p.rows_on_demand;
    Ok(Choices {
        kind,
        formulation,
        cost,
        settings,
    })
}

/// The kernel's problem for `p` over `variant` with its checked
/// `choices`, on `phases`.
pub(crate) fn kernel_problem<'a, F: Real>(
    p: &CrocProblem<F>,
    variant: VariantId,
    choices: Choices<F>,
    phases: &'a [Phase<'a, F>],
) -> Problem<'a, F, VariantId> {
    let Choices {
        kind,
        formulation,
        cost,
        settings,
    } = choices;
    let bound = |v: F| (v != F::ZERO).then_some(v);
    let state = |s: &CrocState<F>| State {
        c: s.c,
        dc: s.dc,
        ddc: s.ddc,
        dddc: s.dddc,
        l: s.l,
    };
    Problem {
        mass: p.mass,
        gravity: p.gravity,
        kind,
        variant,
        phases,
        start: state(&p.start),
        goal: state(&p.goal),
        formulation,
        cost,
        max_velocity: bound(p.max_velocity),
        max_acceleration: bound(p.max_acceleration),
        max_angular_momentum: bound(p.max_angular_momentum),
        max_angular_rate: bound(p.max_angular_rate),
        margin: p.margin,
        region: p.has_region.then_some(Region {
            min: p.region_min,
            max: p.region_max,
        }),
        settings,
    }
}
