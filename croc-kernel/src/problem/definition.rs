//! What a problem is: its phases (contact cones or flight, kinematics),
//! boundary states, kind, formulation, cost and bounds.

use super::Settings;
use crate::real::Real;
use crate::variants::VariantId;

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

impl<F: Copy> State<F> {
    /// The same state with each number converted by `to`, e.g. to f32.
    pub fn map<G>(self, to: impl Fn(F) -> G + Copy) -> State<G> {
        State {
            c: self.c.map(to),
            dc: self.dc.map(to),
            ddc: self.ddc.map(to),
            dddc: self.dddc.map(to),
            l: self.l.map(to),
        }
    }
}

/// Rows `H w_full <= h` of a phase's contact wrench cone (`w_full` the total
/// contact wrench about the origin; `h = 0` for point contacts).
///
/// No rows means every wrench is allowed: contacts that can push in every
/// direction (two facing walls squeezed) give that cone. A phase without
/// any contact is [`Support::Flight`], not an empty cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchCone<'a, F> {
    /// `H`, one 6-vector per row.
    pub h_rows: &'a [[F; 6]],
    /// `h`, one entry per row.
    pub h_rhs: &'a [F],
}

/// Rows `K c <= k` on the CoM position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics<'a, F> {
    /// `K`, one 3-vector per row.
    pub rows: &'a [[F; 3]],
    /// `k`.
    pub rhs: &'a [F],
}

/// What holds the robot up during a phase.
#[derive(Clone, Copy, Debug, PartialEq)]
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
#[derive(Clone, Copy, Debug, PartialEq)]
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
/// [`Cost::RobustMargin`](super::Cost::RobustMargin), whose maximum may otherwise lie at infinity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region<F> {
    /// Lower corner.
    pub min: [F; 3],
    /// Upper corner.
    pub max: [F; 3],
}

impl<F: Copy> Region<F> {
    /// The same box with each number converted by `to`, e.g. to f32.
    pub fn map<G>(self, to: impl Fn(F) -> G + Copy) -> Region<G> {
        Region {
            min: self.min.map(to),
            max: self.max.map(to),
        }
    }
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
///
/// `#[non_exhaustive]`: a formulation is added without a major version, so
/// a `match` outside this crate needs a `_` arm (the kernel's own matches
/// stay exhaustive, and name every formulation).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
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
    /// from one piece per phase; ends [`super::Status::Undecided`] when
    /// `max_rounds` rounds, `max_rows` rows (or the workspace's),
    /// [`MAX_PIECES`](super::MAX_PIECES) pieces or [`MAX_LEVEL`](super::MAX_LEVEL) halvings run out first.
    /// [`Solution::refinement`](super::Solution::refinement) says how it went.
    Adaptive {
        /// Most rows a refined round may assemble, counted as assembled
        /// (without the rows independent of the unknowns): its control
        /// points and, when it needs them, its samples. A round past it
        /// does not run, and the last one that did answers. The first
        /// round, one piece per phase, must fit ([`ProblemError::AdaptiveBudget`](super::ProblemError::AdaptiveBudget));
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

/// Most sub-pieces per phase [`Formulation::Subdivided`](super::Formulation::Subdivided) takes.
pub const MAX_SUBDIVISIONS: usize = 64;

/// Most degrees [`Formulation::Elevated`](super::Formulation::Elevated) adds.
pub const MAX_ELEVATION: usize = 16;

/// What to minimise among feasible curves.
///
/// `#[non_exhaustive]`: a cost is added without a major version, so a
/// `match` outside this crate needs a `_` arm (the kernel's own matches
/// stay exhaustive, and name every cost).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Cost<F> {
    /// Feasibility only (the answer is the feasible `y` nearest a reference).
    None,
    /// The exact `integral_0^T |ddc|^2 dt` (with angular momentum, plus
    /// `integral_0^T |dL/dt / m|^2 dt`: [`Cost::Effort`](super::Cost::Effort) with weight 1).
    Acceleration,
    /// With angular momentum: `integral_0^T (|ddc|^2 + angular_weight
    /// |dL/dt / m|^2) dt`, the CoM's acceleration weighed against the rate
    /// of the angular momentum (the torque per unit mass it asks of the
    /// contacts). A larger weight keeps `L` quieter at the price of a
    /// harder-working CoM. Without angular momentum: [`Cost::Acceleration`](super::Cost::Acceleration).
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
    /// `|y - point|^2`, m^2: the feasible free control point nearest
    /// `point` (any variant). [`Cost::Distance`](super::Cost::Distance)
    /// with a centre of the caller's choosing, for a planner whose own
    /// cost is isotropic in `y` (the reference implementation's sums of
    /// `|ddc|^2` over samples are, with a centre of their own).
    FreePoint([F; 3]),
    /// Robust feasibility: maximise the smallest slack of the normalised
    /// dynamic rows (paper Sec. V-A), reported as [`Solution::margin`](super::Solution::margin).
    RobustMargin,
}

impl<F> Formulation<F> {
    /// The formulation's name: `"continuous"`, `"subdivided"`,
    /// `"elevated"`, `"adaptive"`, `"points_per_phase"` or `"time_step"`.
    pub const fn name(&self) -> &'static str {
        match self {
            Formulation::Continuous => "continuous",
            Formulation::Subdivided(_) => "subdivided",
            Formulation::Elevated(_) => "elevated",
            Formulation::Adaptive { .. } => "adaptive",
            Formulation::PointsPerPhase(_) => "points_per_phase",
            Formulation::TimeStep(_) => "time_step",
        }
    }

    /// The same formulation with its number (the time step) converted by
    /// `to`, e.g. to f32. Here, in the defining crate, because the enum is
    /// `#[non_exhaustive]`: only this match has to name every formulation,
    /// and a new one fails to compile until it is converted.
    pub fn map<G>(self, to: impl FnOnce(F) -> G) -> Formulation<G> {
        match self {
            Formulation::Continuous => Formulation::Continuous,
            Formulation::Subdivided(k) => Formulation::Subdivided(k),
            Formulation::Elevated(r) => Formulation::Elevated(r),
            Formulation::Adaptive {
                max_rows,
                max_rounds,
            } => Formulation::Adaptive {
                max_rows,
                max_rounds,
            },
            Formulation::PointsPerPhase(k) => Formulation::PointsPerPhase(k),
            Formulation::TimeStep(dt) => Formulation::TimeStep(to(dt)),
        }
    }
}

impl<F> Cost<F> {
    /// The costs without a parameter, by [`Cost::name`].
    pub const UNPARAMETERISED: [Cost<F>; 4] = [
        Cost::None,
        Cost::Acceleration,
        Cost::Distance,
        Cost::RobustMargin,
    ];

    /// The cost's name: `"none"`, `"acceleration"`, `"effort"`,
    /// `"distance"`, `"end_target"`, `"end_velocity"`, `"free_point"` or
    /// `"margin"`.
    pub const fn name(&self) -> &'static str {
        match self {
            Cost::None => "none",
            Cost::Acceleration => "acceleration",
            Cost::Effort { .. } => "effort",
            Cost::Distance => "distance",
            Cost::EndTarget(_) => "end_target",
            Cost::EndVelocity(_) => "end_velocity",
            Cost::FreePoint(_) => "free_point",
            Cost::RobustMargin => "margin",
        }
    }

    /// The same cost with each of its numbers converted by `to`, e.g. to
    /// f32. Here, in the defining crate, because the enum is
    /// `#[non_exhaustive]`: only this match has to name every cost, and a
    /// new one fails to compile until it is converted.
    pub fn map<G>(self, to: impl Fn(F) -> G) -> Cost<G> {
        match self {
            Cost::None => Cost::None,
            Cost::Acceleration => Cost::Acceleration,
            Cost::Effort { angular_weight } => Cost::Effort {
                angular_weight: to(angular_weight),
            },
            Cost::Distance => Cost::Distance,
            Cost::EndTarget(t) => Cost::EndTarget(t.map(to)),
            Cost::EndVelocity(v) => Cost::EndVelocity(v.map(to)),
            Cost::FreePoint(p) => Cost::FreePoint(p.map(to)),
            Cost::RobustMargin => Cost::RobustMargin,
        }
    }

    /// The cost without a parameter called `name` (`"distance"`).
    pub fn from_name(name: &str) -> Option<Cost<F>> {
        Cost::UNPARAMETERISED.into_iter().find(|c| c.name() == name)
    }

    /// The unit of [`Solution::cost`](super::Solution::cost) under this
    /// cost, with what it integrates (`""` when it has no value: no cost,
    /// or the margin, reported as [`Solution::margin`](super::Solution::margin)).
    pub const fn unit(&self) -> &'static str {
        match self {
            Cost::Acceleration => "m^2/s^3 (integral of |ddc|^2 dt)",
            Cost::Effort { .. } => "m^2/s^3 (integral of |ddc|^2 + w |dL/dt / m|^2 dt)",
            Cost::Distance | Cost::EndTarget(_) | Cost::FreePoint(_) => "m^2",
            Cost::EndVelocity(_) => "m^2/s^2",
            Cost::None | Cost::RobustMargin => "",
        }
    }
}

/// A whole problem; durations are given separately (see [`solve`](super::solve)).
///
/// `V` is the curve variant: [`VariantId`] to choose it at run time (every
/// variant is linked), or a generated type such as
/// [`crate::variants::C0Dc0Dc1C1`] to fix it at compile time (that variant
/// alone is linked, and its code is called directly).
#[derive(Clone, Copy, Debug, PartialEq)]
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
    /// default settings. Change the rest with the `with_*` setters,
    /// `Problem::new(m, kind, v, &phases).with_start(start).with_cost(Cost::Acceleration)`,
    /// or with struct update syntax.
    ///
    /// ```
    /// use croc_kernel::problem::{Cost, Phase, Problem, ProblemKind, State};
    /// use croc_kernel::VariantId;
    ///
    /// let phases = [Phase::flight()];
    /// let variant = VariantId::from_name("c0_dc0_c1").unwrap();
    /// let problem = Problem::new(50.0, ProblemKind::Transition, variant, &phases)
    ///     .with_start(State { c: [0.0, 0.0, 1.0], dc: [1.0, 0.0, 2.0], ..State::default() })
    ///     .with_goal(State { c: [0.5, 0.0, 1.0], ..State::default() })
    ///     .with_cost(Cost::Acceleration)
    ///     .with_max_velocity(5.0);
    /// assert_eq!(problem.max_velocity, Some(5.0));
    /// assert_eq!(problem.gravity, [0.0, 0.0, -9.81]);
    /// ```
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

    /// The same problem in another float type (f64 to f32: a firmware's
    /// numbers, a test of both), on `phases` already converted (a phase
    /// borrows its rows), each number converted by `to`. The settings keep
    /// their budget and switches but take `G`'s own tolerance
    /// ([`Settings::new`]): a tolerance belongs to its float type, and
    /// f64's rounded to f32 is below what f32 can resolve. The one place
    /// outside `new` that names every field: a new field fails to compile
    /// here until it is converted.
    pub fn map<'b, G: Real>(
        &self,
        phases: &'b [Phase<'b, G>],
        to: impl Fn(F) -> G + Copy,
    ) -> Problem<'b, G, V>
    where
        V: Copy,
    {
        Problem {
            mass: to(self.mass),
            gravity: self.gravity.map(to),
            kind: self.kind,
            variant: self.variant,
            phases,
            start: self.start.map(to),
            goal: self.goal.map(to),
            formulation: self.formulation.map(to),
            cost: self.cost.map(to),
            max_velocity: self.max_velocity.map(to),
            max_acceleration: self.max_acceleration.map(to),
            max_angular_momentum: self.max_angular_momentum.map(to),
            max_angular_rate: self.max_angular_rate.map(to),
            margin: to(self.margin),
            region: self.region.map(|r| r.map(to)),
            settings: Settings {
                max_iterations: self.settings.max_iterations,
                tolerance: G::TOLERANCE,
                warm_start: self.settings.warm_start,
                rows_on_demand: self.settings.rows_on_demand,
            },
        }
    }

    /// The gravity vector (m/s^2).
    #[must_use]
    pub fn with_gravity(self, value: [F; 3]) -> Self {
        Problem {
            gravity: value,
            ..self
        }
    }

    /// The start state (the parts the variant fixes).
    #[must_use]
    pub fn with_start(self, value: State<F>) -> Self {
        Problem {
            start: value,
            ..self
        }
    }

    /// The goal state (the parts the variant fixes).
    #[must_use]
    pub fn with_goal(self, value: State<F>) -> Self {
        Problem {
            goal: value,
            ..self
        }
    }

    /// How the wrench constraints are imposed along the curve.
    #[must_use]
    pub fn with_formulation(self, value: Formulation<F>) -> Self {
        Problem {
            formulation: value,
            ..self
        }
    }

    /// What the answer minimises.
    #[must_use]
    pub fn with_cost(self, value: Cost<F>) -> Self {
        Problem {
            cost: value,
            ..self
        }
    }

    /// A componentwise bound on the CoM velocity at every time (m/s).
    #[must_use]
    pub fn with_max_velocity(self, value: F) -> Self {
        Problem {
            max_velocity: Some(value),
            ..self
        }
    }

    /// A componentwise bound on the CoM acceleration at every time (m/s^2).
    #[must_use]
    pub fn with_max_acceleration(self, value: F) -> Self {
        Problem {
            max_acceleration: Some(value),
            ..self
        }
    }

    /// A componentwise bound on the angular momentum (with angular momentum only).
    #[must_use]
    pub fn with_max_angular_momentum(self, value: F) -> Self {
        Problem {
            max_angular_momentum: Some(value),
            ..self
        }
    }

    /// A componentwise bound on its rate (with angular momentum only).
    #[must_use]
    pub fn with_max_angular_rate(self, value: F) -> Self {
        Problem {
            max_angular_rate: Some(value),
            ..self
        }
    }

    /// The robustness margin subtracted from every normalised dynamic row (m).
    #[must_use]
    pub fn with_margin(self, value: F) -> Self {
        Problem {
            margin: value,
            ..self
        }
    }

    /// A box the CoM stays in.
    #[must_use]
    pub fn with_region(self, value: Region<F>) -> Self {
        Problem {
            region: Some(value),
            ..self
        }
    }

    /// The solver's iteration budget and tolerance.
    #[must_use]
    pub fn with_settings(self, value: Settings<F>) -> Self {
        Problem {
            settings: value,
            ..self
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
