//! An independent check of a returned CoM curve: `croc verify`, and the
//! function every test runs on every feasible answer.
//!
//! Nothing here uses the kernel's assembled rows or its cones. The curve is
//! evaluated from its control points; the dynamics are checked against the
//! *contacts*: the total contact wrench `m (ddc - g)`, `m c x (ddc - g) +
//! dL/dt` (`L` the angular momentum about the CoM, when the answer has one)
//! must be a non-negative combination of the friction-pyramid generators (docs/MATH.md
//! section 3, written here again from the definition on purpose: a check
//! must not share code with what it checks), decided by non-negative least
//! squares ([`nnls`]). Phases given as rows `H w <= h` are checked
//! on those rows, flight phases on `ddc = g`. Kinematics, the region, the
//! velocity and acceleration bounds and the boundary conditions are checked
//! at the same times.

use std::fmt;

use croc_kernel::cone::Orientation;
use croc_kernel::problem::{Formulation, ProblemKind, Region, State};
use croc_kernel::{Constraint, ConstraintSet};
use nalgebra::{DMatrix, DVector};

use crate::scenario::{ContactSpec, Scenario, SupportSpec};

/// What holds the robot up in a phase, as the verifier sees it.
#[derive(Debug, Clone)]
pub enum Support {
    /// Wrench generators `[u; p x u]` (about the origin) and the point the
    /// torques are best measured about (the contacts' centroid).
    Generators {
        /// The generators.
        columns: Vec<[f64; 6]>,
        /// Where torques are taken for the least-squares fit.
        centre: [f64; 3],
    },
    /// Rows `H w_full <= h` given as input.
    Rows {
        /// `H`.
        h: Vec<[f64; 6]>,
        /// `h`.
        rhs: Vec<f64>,
    },
    /// No contact: the contact wrench is zero.
    Flight,
}

/// One phase to check.
#[derive(Debug, Clone)]
pub struct PhaseCheck {
    /// Its support.
    pub support: Support,
    /// `A c <= b`.
    pub kinematics: Option<(Vec<[f64; 3]>, Vec<f64>)>,
    /// Its duration.
    pub duration: f64,
}

/// Everything a curve must satisfy.
#[derive(Debug, Clone)]
pub struct Requirements {
    /// Robot mass.
    pub mass: f64,
    /// Gravity.
    pub gravity: [f64; 3],
    /// The phases in order.
    pub phases: Vec<PhaseCheck>,
    /// The boundary constraints (capturability: `end_vel`, `end_acc` at rest).
    pub constraints: ConstraintSet,
    /// Start state.
    pub start: State<f64>,
    /// Goal state (the parts `constraints` name).
    pub goal: State<f64>,
    /// `|dc_k| <= max_velocity`.
    pub max_velocity: Option<f64>,
    /// `|ddc_k| <= max_acceleration`.
    pub max_acceleration: Option<f64>,
    /// `|L_k| <= max_angular_momentum` (with angular momentum).
    pub max_angular_momentum: Option<f64>,
    /// `|dL_k/dt| <= max_angular_rate` (with angular momentum).
    pub max_angular_rate: Option<f64>,
    /// The CoM box.
    pub region: Option<Region<f64>>,
}

/// The worst value of one measure and where it was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// The measure (0 when satisfied; see [`Report`] for units).
    pub value: f64,
    /// Phase index.
    pub phase: usize,
    /// Time.
    pub t: f64,
}

impl Worst {
    fn none() -> Worst {
        Worst {
            value: 0.0,
            phase: 0,
            t: 0.0,
        }
    }

    fn update(&mut self, value: f64, phase: usize, t: f64) {
        // NaN is the worst of all: once seen, it stays.
        if !self.value.is_nan() && (value.is_nan() || value > self.value) {
            *self = Worst { value, phase, t };
        }
    }
}

/// The worst violations found.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Contact phases: the least-squares residual of the contact wrench by
    /// the generators, relative to the wrench or the robot's weight,
    /// whichever is larger (for given rows, the largest relative row
    /// violation); flight: `|m (ddc - g)| / (m |g|)`.
    pub dynamics: Worst,
    /// `A c - b` over `|A|` (metres).
    pub kinematics: Worst,
    /// Distance outside the region (metres).
    pub region: Worst,
    /// `|dc_k| - max_velocity` (m/s).
    pub velocity: Worst,
    /// `|ddc_k| - max_acceleration` (m/s^2).
    pub acceleration: Worst,
    /// `|L_k| - max_angular_momentum` (kg m^2/s).
    pub angular_momentum: Worst,
    /// `|dL_k/dt| - max_angular_rate` (kg m^2/s^2).
    pub angular_rate: Worst,
    /// Largest error of a boundary condition (in its unit).
    pub boundary: f64,
    /// Times checked in each phase.
    pub samples: usize,
}

/// What counts as satisfied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative residual of the wrench.
    pub dynamics: f64,
    /// Metres, m/s, m/s^2, kg m^2/s, kg m^2/s^2 (kinematics, region,
    /// bounds, boundary conditions).
    pub absolute: f64,
}

impl Default for Tolerances {
    /// The wrench within 1e-5 of the robot's weight: the kernel's cones
    /// treat generators within `Real::DEGENERACY` (6e-6) of a facet as on
    /// it, so on near-degenerate stances their rows cut a unit generator
    /// by up to 1.4 times that (measured against exact arithmetic; 4 times
    /// it at most, checked) and may admit wrenches outside the contacts'
    /// cone by more (docs/MATH.md section 3, "Near degeneracy"; 1.3e-6 of
    /// the weight was seen in 10^5 random problems). Everything else
    /// within a micrometre.
    fn default() -> Self {
        Tolerances {
            dynamics: 1e-5,
            absolute: 1e-6,
        }
    }
}

impl Report {
    /// Whether every measure is within `tol`.
    pub fn passes(&self, tol: &Tolerances) -> bool {
        let within = |w: &Worst, t: f64| w.value <= t;
        within(&self.dynamics, tol.dynamics)
            && within(&self.kinematics, tol.absolute)
            && within(&self.region, tol.absolute)
            && within(&self.velocity, tol.absolute)
            && within(&self.acceleration, tol.absolute)
            && within(&self.angular_momentum, tol.absolute)
            && within(&self.angular_rate, tol.absolute)
            && self.boundary <= tol.absolute
    }

    /// The largest measure, whatever its kind (for a one-number summary).
    pub fn worst(&self) -> f64 {
        [
            self.dynamics.value,
            self.kinematics.value,
            self.region.value,
            self.velocity.value,
            self.acceleration.value,
            self.angular_momentum.value,
            self.angular_rate.value,
            self.boundary,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let line = |f: &mut fmt::Formatter<'_>, name: &str, w: &Worst, unit: &str| {
            writeln!(
                f,
                "{name:<13}{:.3e} {unit} (phase {}, t = {:.4} s)",
                w.value, w.phase, w.t
            )
        };
        line(f, "dynamics", &self.dynamics, "relative")?;
        line(f, "kinematics", &self.kinematics, "m")?;
        line(f, "region", &self.region, "m")?;
        line(f, "velocity", &self.velocity, "m/s")?;
        line(f, "acceleration", &self.acceleration, "m/s^2")?;
        line(f, "ang_momentum", &self.angular_momentum, "kg m^2/s")?;
        line(f, "ang_rate", &self.angular_rate, "kg m^2/s^2")?;
        writeln!(f, "{:<13}{:.3e}", "boundary", self.boundary)
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn normalised(a: [f64; 3]) -> [f64; 3] {
    let n = norm(&a);
    a.map(|v| v / n)
}

/// The friction tangents of docs/MATH.md section 3 for a unit normal.
fn tangents(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let mut t1 = cross(n, [0.0, 1.0, 0.0]);
    if norm(&t1) < 1e-5 {
        t1 = cross(n, [1.0, 0.0, 0.0]);
    }
    let t1 = normalised(t1);
    (t1, normalised(cross(n, t1)))
}

/// The contact points `(position, unit normal, mu)` of a stance.
fn contact_points(contacts: &[ContactSpec]) -> Vec<([f64; 3], [f64; 3], f64)> {
    let mut out = Vec::new();
    for c in contacts {
        match c {
            ContactSpec::Points { points, normal, mu } => {
                let n = normalised(*normal);
                out.extend(points.iter().map(|p| (*p, n, *mu)));
            }
            ContactSpec::Rectangle {
                center,
                orientation,
                length,
                width,
                mu,
            } => {
                // Length along the first axis, width along the second.
                let (x, y, n) = match orientation {
                    Orientation::Normal(n) => {
                        let n = normalised(*n);
                        let (t1, t2) = tangents(n);
                        (t1, t2, n)
                    }
                    Orientation::Rotation(r) => (
                        [r[0][0], r[1][0], r[2][0]],
                        [r[0][1], r[1][1], r[2][1]],
                        [r[0][2], r[1][2], r[2][2]],
                    ),
                };
                for (a, b) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
                    let corner: [f64; 3] = std::array::from_fn(|k| {
                        center[k] + a * 0.5 * length * x[k] + b * 0.5 * width * y[k]
                    });
                    out.push((corner, n, *mu));
                }
            }
        }
    }
    out
}

/// The wrench generators `[u; p x u]` of a stance's inscribed pyramids.
pub fn generators(contacts: &[ContactSpec]) -> Support {
    let points = contact_points(contacts);
    let count = points.len().max(1) as f64;
    let centre: [f64; 3] =
        std::array::from_fn(|k| points.iter().map(|(p, _, _)| p[k]).sum::<f64>() / count);
    let mut columns = Vec::new();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    for (p, n, mu) in points {
        let (t1, t2) = tangents(n);
        for (sin, cos) in [(s, s), (s, -s), (-s, -s), (-s, s)] {
            let u = normalised(std::array::from_fn(|k| {
                n[k] + mu * (sin * t1[k] + cos * t2[k])
            }));
            let m = cross(p, u);
            columns.push([u[0], u[1], u[2], m[0], m[1], m[2]]);
        }
    }
    Support::Generators { columns, centre }
}

/// A Bezier curve on `[0, duration]` and its derivatives.
struct Curve {
    c: Vec<[f64; 3]>,
    dc: Vec<[f64; 3]>,
    ddc: Vec<[f64; 3]>,
    dddc: Vec<[f64; 3]>,
    duration: f64,
}

/// Control points of the time derivative of a Bezier curve of duration
/// `duration` (a single zero point for a constant curve).
pub fn derivative(points: &[[f64; 3]], duration: f64) -> Vec<[f64; 3]> {
    if points.len() < 2 {
        return vec![[0.0; 3]];
    }
    let n = (points.len() - 1) as f64;
    points
        .windows(2)
        .map(|w| std::array::from_fn(|k| n / duration * (w[1][k] - w[0][k])))
        .collect()
}

/// The point at `s` in `[0, 1]` of a Bezier curve (de Casteljau).
pub fn casteljau(points: &[[f64; 3]], s: f64) -> [f64; 3] {
    let mut work = points.to_vec();
    for level in (1..work.len()).rev() {
        for i in 0..level {
            let next = work[i + 1];
            for (a, b) in work[i].iter_mut().zip(next) {
                *a = (1.0 - s) * *a + s * b;
            }
        }
    }
    work.first().copied().unwrap_or([0.0; 3])
}

impl Curve {
    fn new(points: &[[f64; 3]], duration: f64) -> Curve {
        let dc = derivative(points, duration);
        let ddc = derivative(&dc, duration);
        let dddc = derivative(&ddc, duration);
        Curve {
            c: points.to_vec(),
            dc,
            ddc,
            dddc,
            duration,
        }
    }

    fn at(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let s = (t / self.duration).clamp(0.0, 1.0);
        (
            casteljau(&self.c, s),
            casteljau(&self.dc, s),
            casteljau(&self.ddc, s),
        )
    }
}

/// The least-squares residual of `w` (about the origin) by the generators,
/// relative to `weight` or to `w` itself when larger: a wrench that is
/// nearly zero (the robot in free fall during a contact phase) is inside
/// every cone, and its rounding noise must not count as a violation.
fn cone_residual(columns: &[[f64; 6]], centre: [f64; 3], w: [f64; 6], weight: f64) -> f64 {
    // Torques about the centre keep force and torque columns of a size.
    let shift = |v: &[f64; 6]| {
        let f = [v[0], v[1], v[2]];
        let rf = cross(centre, f);
        [v[0], v[1], v[2], v[3] - rf[0], v[4] - rf[1], v[5] - rf[2]]
    };
    let target = shift(&w);
    let scale = norm(&target).max(weight);
    if scale == 0.0 {
        return 0.0;
    }
    if columns.is_empty() {
        return 1.0;
    }
    let a = DMatrix::from_fn(6, columns.len(), |i, j| shift(&columns[j])[i]);
    let b = DVector::from_iterator(6, target.iter().map(|v| v / scale));
    nnls(&a, &b)
}

/// `min |A x - b|` over `x >= 0`, the residual norm, by the active-set
/// method of Lawson and Hanson (1974, ch. 23). Written here because the
/// `nnls` crate (0.5) panics on a round-off path its port leaves out, and
/// a verifier must answer. Each step solves the least-squares problem on
/// the passive columns by SVD (minimum norm, so dependent generators are
/// harmless); a column whose own coefficient would not be positive there
/// (it depends on the passive ones, or rounding says so) is passed over
/// until the point moves, as the original method does. Stopping early only
/// leaves a residual that is too large: the check can then fail a good
/// curve, never pass a bad one.
pub fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> f64 {
    let n = a.ncols();
    let tol = 1e-13 * (1.0 + b.norm()) * (1.0 + a.norm());
    let mut x = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    let mut passed_over = vec![false; n];
    let least_squares = |passive: &[bool]| {
        let cols: Vec<usize> = (0..n).filter(|j| passive[*j]).collect();
        let sub = DMatrix::from_fn(a.nrows(), cols.len(), |i, k| a[(i, cols[k])]);
        sub.svd(true, true).solve(b, 1e-14).ok().map(|z| (cols, z))
    };
    for _ in 0..10 * n + 50 {
        let gradient = a.transpose() * (b - a * &x);
        let entering = (0..n)
            .filter(|j| !passive[*j] && !passed_over[*j])
            .max_by(|i, j| gradient[*i].total_cmp(&gradient[*j]));
        let Some(t) = entering.filter(|t| gradient[*t] > tol) else {
            break;
        };
        passive[t] = true;
        let Some((cols, z)) = least_squares(&passive) else {
            break;
        };
        let own = cols.iter().position(|j| *j == t).map_or(0.0, |k| z[k]);
        if own <= 0.0 {
            passive[t] = false;
            passed_over[t] = true;
            continue;
        }
        let (mut cols, mut z) = (cols, z);
        for _ in 0..n + 1 {
            if z.iter().all(|v| *v > 0.0) {
                for (k, j) in cols.iter().enumerate() {
                    x[*j] = z[k];
                }
                break;
            }
            // Step towards z until the first passive coefficient hits zero.
            let alpha = cols
                .iter()
                .enumerate()
                .filter(|(k, _)| z[*k] <= 0.0)
                .map(|(k, j)| x[*j] / (x[*j] - z[k]))
                .fold(1.0, f64::min);
            for (k, j) in cols.iter().enumerate() {
                x[*j] += alpha * (z[k] - x[*j]);
                if x[*j] <= 0.0 || z[k] <= 0.0 && x[*j] <= tol {
                    x[*j] = 0.0;
                    passive[*j] = false;
                }
            }
            match least_squares(&passive) {
                Some((c, zz)) => (cols, z) = (c, zz),
                None => break,
            }
        }
        passed_over.iter_mut().for_each(|p| *p = false);
    }
    (b - a * &x).norm()
}

/// A returned motion: the CoM curve and, for a variant with angular
/// momentum, the curve of `L` about the CoM, both Bezier curves on `[0,
/// T]`, `T` the sum of the durations.
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// The CoM curve's control points.
    pub com: &'a [[f64; 3]],
    /// `L`'s control points (kg m^2/s); empty without angular momentum.
    pub angular: &'a [[f64; 3]],
}

impl<'a> Motion<'a> {
    /// A CoM curve alone.
    pub fn com(points: &'a [[f64; 3]]) -> Self {
        Motion {
            com: points,
            angular: &[],
        }
    }
}

/// Checks `motion` at `samples` evenly spaced times in each phase, ends
/// included.
pub fn check(req: &Requirements, motion: Motion<'_>, samples: usize) -> Report {
    let times = |d: f64| -> Vec<f64> {
        let n = samples.max(2);
        (0..n).map(|j| d * j as f64 / (n - 1) as f64).collect()
    };
    check_at(req, motion, &|_, d| times(d), samples)
}

/// Checks at the times `times(phase, duration)` returns in each phase
/// (relative to the phase's start).
pub fn check_at(
    req: &Requirements,
    motion: Motion<'_>,
    times: &dyn Fn(usize, f64) -> Vec<f64>,
    samples: usize,
) -> Report {
    let total: f64 = req.phases.iter().map(|p| p.duration).sum();
    let curve = Curve::new(motion.com, total);
    let rate = derivative(motion.angular, total);
    let mut report = Report {
        dynamics: Worst::none(),
        kinematics: Worst::none(),
        region: Worst::none(),
        velocity: Worst::none(),
        acceleration: Worst::none(),
        angular_momentum: Worst::none(),
        angular_rate: Worst::none(),
        boundary: boundary_error(req, &curve, motion.angular),
        samples,
    };
    let m = req.mass;
    let g = req.gravity;
    let mut start = 0.0;
    for (i, ph) in req.phases.iter().enumerate() {
        for local in times(i, ph.duration) {
            let t = start + local;
            let (c, dc, ddc) = curve.at(t);
            let f: [f64; 3] = std::array::from_fn(|k| m * (ddc[k] - g[k]));
            let mut tau = cross(c, f);
            if !rate.is_empty() {
                let s = (t / total).clamp(0.0, 1.0);
                let dl = casteljau(&rate, s);
                tau = std::array::from_fn(|k| tau[k] + dl[k]);
                let l = casteljau(motion.angular, s);
                for (bound, value, worst) in [
                    (req.max_angular_momentum, l, &mut report.angular_momentum),
                    (req.max_angular_rate, dl, &mut report.angular_rate),
                ] {
                    if let Some(bound) = bound {
                        for x in value {
                            worst.update(x.abs() - bound, i, t);
                        }
                    }
                }
            }
            let w = [f[0], f[1], f[2], tau[0], tau[1], tau[2]];
            let dynamic = match &ph.support {
                Support::Generators { columns, centre } => {
                    cone_residual(columns, *centre, w, m * norm(&g))
                }
                Support::Rows { h, rhs } => h
                    .iter()
                    .zip(rhs)
                    .map(|(row, b)| {
                        let scale = norm(row) * norm(&w).max(m * norm(&g)) + b.abs();
                        let v = dot(row, &w) - b;
                        if scale > 0.0 {
                            v / scale
                        } else {
                            v
                        }
                    })
                    .fold(0.0, f64::max),
                Support::Flight => norm(&f) / (m * norm(&g).max(1e-300)),
            };
            report.dynamics.update(dynamic, i, t);
            if let Some((a, b)) = &ph.kinematics {
                for (row, bound) in a.iter().zip(b) {
                    let v = (dot(row, &c) - bound) / norm(row).max(1e-300);
                    report.kinematics.update(v, i, t);
                }
            }
            if let Some(r) = &req.region {
                for ((lo, hi), x) in r.min.iter().zip(&r.max).zip(c) {
                    report.region.update((lo - x).max(x - hi), i, t);
                }
            }
            if let Some(v) = req.max_velocity {
                for x in dc {
                    report.velocity.update(x.abs() - v, i, t);
                }
            }
            if let Some(a) = req.max_acceleration {
                for x in ddc {
                    report.acceleration.update(x.abs() - a, i, t);
                }
            }
        }
        start += ph.duration;
    }
    report
}

fn boundary_error(req: &Requirements, curve: &Curve, angular: &[[f64; 3]]) -> f64 {
    let (c0, dc0, ddc0) = curve.at(0.0);
    let (c1, dc1, ddc1) = curve.at(curve.duration);
    let (dddc0, dddc1) = (casteljau(&curve.dddc, 0.0), casteljau(&curve.dddc, 1.0));
    let diff = |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
    let mut worst = diff(c0, req.start.c);
    let checks = [
        (Constraint::InitVel, dc0, req.start.dc),
        (Constraint::InitAcc, ddc0, req.start.ddc),
        (Constraint::EndPos, c1, req.goal.c),
        (Constraint::EndVel, dc1, req.goal.dc),
        (Constraint::EndAcc, ddc1, req.goal.ddc),
        (Constraint::InitJerk, dddc0, req.start.dddc),
        (Constraint::EndJerk, dddc1, req.goal.dddc),
    ];
    for (constraint, got, want) in checks {
        if req.constraints.contains(constraint) {
            worst = worst.max(diff(got, want));
        }
    }
    // L(0) and L(T), in kg m^2/s: relative to the robot's mass, so that
    // one tolerance in metres serves both.
    if req.constraints.contains(Constraint::InitAm) {
        let (first, last) = match (angular.first(), angular.last()) {
            (Some(a), Some(b)) => (*a, *b),
            _ => return f64::INFINITY,
        };
        let m = req.mass.max(1e-300);
        worst = worst.max(diff(first, req.start.l) / m);
        worst = worst.max(diff(last, req.goal.l) / m);
    }
    worst
}

/// The requirements a scenario states, for the answer with `durations`.
pub fn requirements(s: &Scenario, durations: &[f64]) -> Requirements {
    let at_rest = s.problem.kind != ProblemKind::Transition;
    Requirements {
        mass: s.problem.mass,
        gravity: s.problem.gravity,
        phases: s
            .phases
            .iter()
            .zip(durations)
            .map(|(ph, d)| PhaseCheck {
                support: match &ph.support {
                    SupportSpec::Contacts(list) => generators(list),
                    SupportSpec::Rows { h, rhs } => Support::Rows {
                        h: h.clone(),
                        rhs: rhs.clone(),
                    },
                    SupportSpec::Flight => Support::Flight,
                },
                kinematics: ph.kinematics.clone(),
                duration: *d,
            })
            .collect(),
        constraints: s.problem.variant.info().constraints,
        start: s.problem.start,
        goal: if at_rest {
            State::default()
        } else {
            s.problem.goal
        },
        max_velocity: s.problem.max_velocity,
        max_acceleration: s.problem.max_acceleration,
        max_angular_momentum: s.problem.max_angular_momentum,
        max_angular_rate: s.problem.max_angular_rate,
        region: s.problem.region,
    }
}

/// The sample times of a discretized formulation in a phase of `duration`
/// (relative to its start), as the scenario defines them.
pub fn formulation_times(f: Formulation<f64>, duration: f64) -> Option<Vec<f64>> {
    match f {
        Formulation::Continuous
        | Formulation::Subdivided(_)
        | Formulation::Elevated(_)
        | Formulation::Adaptive { .. } => None,
        Formulation::PointsPerPhase(k) => Some(
            (0..k)
                .map(|j| duration * j as f64 / (k - 1).max(1) as f64)
                .collect(),
        ),
        Formulation::TimeStep(dt) => {
            let mut t = vec![0.0];
            let mut k = 1.0;
            while k * dt < duration * (1.0 - 1e-9) {
                t.push(k * dt);
                k += 1.0;
            }
            t.push(duration);
            Some(t)
        }
        // `Formulation` is `#[non_exhaustive]`: one the kernel gains before
        // the verifier knows its samples is checked as continuous, at every
        // time, the stricter check (a discretized answer then fails it
        // visibly instead of passing unchecked).
        _ => None,
    }
}

/// The parts of a `croc solve --json` result the verifier reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Answer {
    /// `status`.
    pub status: String,
    /// `durations`.
    pub durations: Vec<f64>,
    /// `free_point`, the free control point `y` (none when not feasible).
    pub free_point: Option<[f64; 3]>,
    /// `curve.control_points` (empty when not feasible).
    pub control_points: Vec<[f64; 3]>,
    /// `curve.t_min` and `curve.t_max`, the span the curve claims (none
    /// when the result has no curve, or does not say).
    pub span: Option<(f64, f64)>,
    /// `phases`: each piece's `t_min`, `t_max` and control points.
    pub pieces: Vec<(f64, f64, Vec<[f64; 3]>)>,
    /// `angular_momentum.control_points` (empty without it).
    pub angular: Vec<[f64; 3]>,
}

/// Reads a result file written by `croc solve --json` (`-`: standard
/// input).
pub fn read_result(path: &std::path::Path) -> Result<Answer, String> {
    let name = path.display().to_string();
    let text = if path == std::path::Path::new("-") {
        std::io::read_to_string(std::io::stdin()).map_err(|e| format!("standard input: {e}"))?
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("{name}: {e}"))?
    };
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("{name}:{}:{}: {e}", e.line(), e.column()))?;
    let field = |key: &str| {
        v.get(key)
            .ok_or_else(|| format!("{name}: `{key}` missing (not a `croc solve --json` result?)"))
    };
    let status = field("status")?
        .as_str()
        .ok_or_else(|| format!("{name}: `status` is not a string"))?
        .to_string();
    let durations: Vec<f64> = serde_json::from_value(field("durations")?.clone())
        .map_err(|e| format!("{name}: durations: {e}"))?;
    // An undecided answer's candidate stands in for the curve (it has
    // no per-phase pieces).
    let (free_key, curve_key, angular_key) = if status == "undecided" {
        (
            "/refinement/candidate",
            "/refinement/candidate_curve",
            "/refinement/candidate_angular_momentum",
        )
    } else {
        field("free_point")?;
        field("curve")?;
        ("/free_point", "/curve", "/angular_momentum/control_points")
    };
    let read = |pointer: &str| v.pointer(pointer).cloned().unwrap_or_default();
    let free_point: Option<[f64; 3]> =
        serde_json::from_value(read(free_key)).map_err(|e| format!("{name}: {free_key}: {e}"))?;
    let curve = read(curve_key);
    let control_points: Vec<[f64; 3]> = match &curve {
        serde_json::Value::Null => Vec::new(),
        c => serde_json::from_value(c["control_points"].clone())
            .map_err(|e| format!("{name}: {curve_key}/control_points: {e}"))?,
    };
    let span = match (curve.get("t_min"), curve.get("t_max")) {
        (None, None) => None,
        (t_min, t_max) => {
            let time = |t: Option<&serde_json::Value>, key: &str| {
                t.and_then(serde_json::Value::as_f64)
                    .ok_or_else(|| format!("{name}: {curve_key}/{key}: not a number"))
            };
            Some((time(t_min, "t_min")?, time(t_max, "t_max")?))
        }
    };
    let angular: Vec<[f64; 3]> = serde_json::from_value::<Option<Vec<[f64; 3]>>>(read(angular_key))
        .map_err(|e| format!("{name}: {angular_key}: {e}"))?
        .unwrap_or_default();
    let mut pieces = Vec::new();
    if let Some(list) = v.get("phases").and_then(|p| p.as_array()) {
        for (i, p) in list.iter().enumerate() {
            let get = |k: &str| {
                p[k].as_f64()
                    .ok_or_else(|| format!("{name}: phases[{i}].{k}: not a number"))
            };
            let points: Vec<[f64; 3]> = serde_json::from_value(p["control_points"].clone())
                .map_err(|e| format!("{name}: phases[{i}].control_points: {e}"))?;
            pieces.push((get("t_min")?, get("t_max")?, points));
        }
    }
    Ok(Answer {
        status,
        durations,
        free_point,
        control_points,
        span,
        pieces,
        angular,
    })
}

/// Largest distance between each piece and the whole curve over its span.
fn piece_deviation(answer: &Answer, total: f64) -> f64 {
    let whole = Curve::new(&answer.control_points, total);
    let mut worst: f64 = 0.0;
    for (t_min, t_max, points) in &answer.pieces {
        let span = t_max - t_min;
        if span <= 0.0 {
            return f64::INFINITY;
        }
        for j in 0..=100 {
            let u = j as f64 / 100.0;
            let a = casteljau(points, u);
            let (b, _, _) = whole.at(t_min + span * u);
            for k in 0..3 {
                worst = worst.max((a[k] - b[k]).abs());
            }
        }
    }
    worst
}

/// How far the result's `free_point` is from the curve's control point it
/// names (the variant's free index: the result must agree with itself);
/// infinite when it is missing or has no such point.
fn free_point_deviation(s: &Scenario, a: &Answer) -> f64 {
    let index = s.problem.variant.info().free_index;
    match (a.free_point, a.control_points.get(index)) {
        (Some(y), Some(p)) => (0..3).fold(0.0, |m: f64, k| m.max((y[k] - p[k]).abs())),
        _ => f64::INFINITY,
    }
}

/// Whether two times agree to rounding (relative `1e-9`, the JSON's
/// numbers being the solver's to the last digit).
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Binds an answer to its scenario before its curve is checked: its
/// durations one per phase, positive, and (unless `curve_only`) one of the
/// scenario's candidates; the curve's span and each phase's piece those
/// durations'. The text says which candidate; a mismatch is an error
/// naming the field.
fn bind(s: &Scenario, a: &Answer, curve_only: bool) -> Result<String, String> {
    if a.durations.len() != s.phases.len() {
        return Err(format!(
            "durations: the result has {} for the scenario's {} phases",
            a.durations.len(),
            s.phases.len()
        ));
    }
    if let Some((i, d)) = a
        .durations
        .iter()
        .enumerate()
        .find(|(_, d)| !(d.is_finite() && **d > 0.0))
    {
        return Err(format!("durations[{i}]: {d} is not a positive duration"));
    }
    let total: f64 = a.durations.iter().sum();
    let (t_min, t_max) = a
        .span
        .ok_or("curve: no t_min and t_max (not a `croc solve --json` result?)")?;
    if !same_time(t_min, 0.0) {
        return Err(format!("curve.t_min: {t_min} s, but a curve starts at 0"));
    }
    if !same_time(t_max, total) {
        return Err(format!(
            "curve.t_max: {t_max} s, but the durations {:?} sum to {total} s",
            a.durations
        ));
    }
    // An undecided answer has no pieces; a feasible one has one a phase.
    if a.status == "feasible" && a.pieces.len() != s.phases.len() {
        return Err(format!(
            "phases: {} pieces for the scenario's {} phases",
            a.pieces.len(),
            s.phases.len()
        ));
    }
    let mut start = 0.0;
    for (i, ((from, to, _), d)) in a.pieces.iter().zip(&a.durations).enumerate() {
        let end = start + d;
        if !same_time(*from, start) {
            return Err(format!(
                "phases[{i}].t_min: {from} s, but phase {i} starts at {start} s"
            ));
        }
        if !same_time(*to, end) {
            return Err(format!(
                "phases[{i}].t_max: {to} s, but phase {i} ends at {end} s"
            ));
        }
        start = end;
    }
    if curve_only {
        return Ok(format!(
            "{:<13}{:?} s (the curve alone: not matched with problem.durations, --curve-only)\n",
            "durations", a.durations
        ));
    }
    let same_set = |c: &Vec<f64>| {
        c.len() == a.durations.len() && c.iter().zip(&a.durations).all(|(x, y)| same_time(*x, *y))
    };
    match s.durations.iter().position(same_set) {
        Some(k) => Ok(format!(
            "{:<13}{:?} s (problem.durations[{k}])\n",
            "durations", a.durations
        )),
        None => Err(format!(
            "durations: {:?} is none of the scenario's candidates (problem.durations: {:?}); \
             --curve-only checks the curve alone",
            a.durations, s.durations
        )),
    }
}

/// Checks a feasible answer against its scenario: the text `croc verify`
/// prints and whether the curve passes. The continuous formulation
/// promises every constraint at every time, so it is checked at `samples`
/// times per phase; the discretized one only at its samples, which decide
/// (the dense check is printed as well, for information).
///
/// The answer is bound to the scenario first (see [`bind`]): with
/// `curve_only`, its durations need not be one of the scenario's
/// candidates.
pub fn verify_answer(
    s: &Scenario,
    a: &Answer,
    samples: usize,
    curve_only: bool,
) -> Result<(String, bool), String> {
    if samples == 0 {
        return Err("--samples 0 checks no time: give at least 1".into());
    }
    if a.status != "feasible" && a.status != "undecided" {
        return Err(format!(
            "the result is {}: there is no curve to verify",
            a.status
        ));
    }
    if a.control_points.is_empty() {
        return Err("the result has no control points".into());
    }
    let bound = bind(s, a, curve_only)?;
    let req = requirements(s, &a.durations);
    let tol = Tolerances::default();
    let motion = Motion {
        com: &a.control_points,
        angular: &a.angular,
    };
    let dense = check(&req, motion, samples);
    let total: f64 = a.durations.iter().sum();
    let pieces = piece_deviation(a, total);
    let free = free_point_deviation(s, a);
    let mut text = bound;
    if a.status == "undecided" {
        text += "the candidate of an undecided answer (feasible at the adaptive samples, not proved between them)\n";
    }
    let strict = match formulation_times(s.problem.formulation, 1.0) {
        None => {
            text += &format!("checked at {samples} times per phase (continuous formulation: every time counts)\n");
            text += &dense.to_string();
            dense.clone()
        }
        Some(_) => {
            let at =
                |_: usize, d: f64| formulation_times(s.problem.formulation, d).unwrap_or_default();
            let sampled = check_at(&req, motion, &at, 0);
            text += "at the formulation's samples (discretized formulation: these count)\n";
            text += &sampled.to_string();
            text += &format!(
                "between samples, at {samples} times per phase (not promised): worst {:.3e}\n",
                dense.worst()
            );
            sampled
        }
    };
    text += &format!(
        "{:<13}{pieces:.3e} m (per-phase pieces against the whole curve)\n",
        "pieces"
    );
    text += &format!(
        "{:<13}{free:.3e} m (the result's free_point against its curve's control point)\n",
        "free point"
    );
    let passes = strict.passes(&tol) && pieces <= tol.absolute && free <= tol.absolute;
    text += if passes {
        "verdict      the curve satisfies the scenario\n"
    } else {
        "verdict      VIOLATED: the curve does not satisfy the scenario\n"
    };
    Ok((text, passes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nnls_projects_onto_the_orthant_and_handles_dependent_columns() {
        // The non-negative orthant: the residual drops the negative entries.
        let a = DMatrix::<f64>::identity(6, 6);
        let b = DVector::from_vec(vec![1.0, -2.0, 3.0, 0.0, -1.0, 0.5]);
        assert!((nnls(&a, &b) - 5f64.sqrt()).abs() < 1e-12);
        // Repeated and opposite columns: the whole line along e0 is reachable.
        let mut a = DMatrix::<f64>::zeros(6, 4);
        a[(0, 0)] = 1.0;
        a[(0, 1)] = 1.0;
        a[(0, 2)] = -1.0;
        a[(1, 3)] = 1.0;
        let b = DVector::from_vec(vec![-3.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
        assert!((nnls(&a, &b) - 1.0).abs() < 1e-12);
        // Inside a pyramid: zero residual.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let pyramid = DMatrix::from_fn(6, 4, |i, j| match i {
            0 => [s, -s, -s, s][j] * 0.5,
            1 => [s, s, -s, -s][j] * 0.5,
            2 => 1.0,
            _ => 0.0,
        });
        let inside = DVector::from_vec(vec![0.1, 0.05, 1.0, 0.0, 0.0, 0.0]);
        assert!(nnls(&pyramid, &inside) < 1e-12);
        let outside = DVector::from_vec(vec![0.0, 0.0, -1.0, 0.0, 0.0, 0.0]);
        assert!((nnls(&pyramid, &outside) - 1.0).abs() < 1e-12);
    }

    /// Degenerate stances (coplanar feet: many generators on one facet)
    /// once left a residual of 6e-7 on a wrench inside the cone.
    #[test]
    fn nnls_finds_every_combination_of_degenerate_generators() {
        let foot = |x: f64, y: f64| ContactSpec::Rectangle {
            center: [x, y, 0.0],
            orientation: Orientation::Normal([0.0, 0.0, 1.0]),
            length: 0.2172,
            width: 0.138,
            mu: 0.5,
        };
        let mut seed = 12345u64;
        let mut uniform = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for stance in [
            vec![foot(0.0, 0.0)],
            vec![foot(0.0, 0.1), foot(0.0, -0.1)],
            vec![foot(0.0, 0.1), foot(0.3, -0.1)],
        ] {
            let Support::Generators { columns, .. } = generators(&stance) else {
                unreachable!()
            };
            let a = DMatrix::from_fn(6, columns.len(), |i, j| columns[j][i]);
            for _ in 0..500 {
                let lambda = DVector::from_fn(columns.len(), |_, _| {
                    if uniform() < 0.2 {
                        100.0 * uniform()
                    } else {
                        0.0
                    }
                });
                let w = &a * lambda;
                let r = nnls(&a, &w);
                assert!(
                    r <= 1e-10 * (1.0 + w.norm()),
                    "residual {r:e} for |w| {}",
                    w.norm()
                );
            }
        }
        // Two tilted, yawed feet of the long cross-check and a contact
        // wrench on a facet of their cone (case 13271 of seed 2026): an
        // earlier version of this function stopped at a residual of 3e-4 N.
        let feet = [
            ContactSpec::Rectangle {
                center: [
                    0.08056795844891027,
                    0.06524547246228601,
                    -0.0071395995946813146,
                ],
                orientation: Orientation::Rotation([
                    [
                        0.9868054575242862,
                        -0.03127348351469407,
                        0.15886144349445017,
                    ],
                    [
                        -0.008961790415870292,
                        0.9691145077939037,
                        0.2464482848305536,
                    ],
                    [
                        -0.16166222599242608,
                        -0.2446201954300499,
                        0.9560472188521537,
                    ],
                ]),
                length: 0.21083425147445117,
                width: 0.09444178225590402,
                mu: 0.5799104043569152,
            },
            ContactSpec::Rectangle {
                center: [
                    0.09056700210953375,
                    -0.08274882639436554,
                    -0.009409727256107489,
                ],
                orientation: Orientation::Rotation([
                    [
                        0.9994341903017174,
                        0.03334641086799528,
                        0.004395012875218995,
                    ],
                    [
                        -0.03338612158006184,
                        0.9993993047074803,
                        0.00929497907723658,
                    ],
                    [
                        -0.004082418620355337,
                        -0.009436452322127345,
                        0.9999471422159175,
                    ],
                ]),
                length: 0.19423996609543165,
                width: 0.11773866015999765,
                mu: 0.3731652258917947,
            },
        ];
        let Support::Generators { columns, centre } = generators(&feet) else {
            unreachable!()
        };
        let w = [
            -4.8285646367359405,
            -15.156758899892758,
            488.0001966925116,
            32.557156379133986,
            -90.20597181241386,
            -2.479560131998772,
        ];
        assert!(cone_residual(&columns, centre, w, 490.5) < 1e-12);
    }
}
