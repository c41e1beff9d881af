//! Random whole problems on physical stances, each solved by the kernel and
//! by clarabel on rows rebuilt independently ([`crate::rows`]), the kernel's
//! feasible answers checked by the verifier and its certificates on rebuilt
//! rows. Shared by `crosscheck/problems.rs` (a few thousand cases in the
//! suite) and the long run (`measure cross-check`).

use clarabel::solver::SolverStatus;
use croc_cli::scenario::ContactSpec;
use croc_kernel::cone::Orientation;
use croc_kernel::problem::{
    solve, Cost, Formulation, Problem, ProblemKind, RowKind, State, Status, Workspace,
};
use croc_kernel::{Constraint, VariantId};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::{certificate_holds, rebuild_all, verify_answer, TestPhase};

/// A rotation whose third column is the unit normal tilted by `tilt` towards
/// `heading`, with a yaw about it.
fn rotation(tilt: f64, heading: f64, yaw: f64) -> [[f64; 3]; 3] {
    let n = [
        tilt.sin() * heading.cos(),
        tilt.sin() * heading.sin(),
        tilt.cos(),
    ];
    // Any unit vector orthogonal to n, then turned by the yaw.
    let a = [n[2], 0.0, -n[0]];
    let na = (a[0] * a[0] + a[2] * a[2]).sqrt();
    let a = if na > 1e-9 {
        a.map(|v| v / na)
    } else {
        [1.0, 0.0, 0.0]
    };
    let b = crate::cross(n, a);
    let x: [f64; 3] = std::array::from_fn(|k| yaw.cos() * a[k] + yaw.sin() * b[k]);
    let y = crate::cross(n, x);
    [[x[0], y[0], n[0]], [x[1], y[1], n[1]], [x[2], y[2], n[2]]]
}

/// A foot a legged robot could stand on: near `(x, y)`, tilted up to 20
/// degrees, yawed, friction 0.3-1.
fn random_foot(rng: &mut ChaCha8Rng, x: f64, y: f64) -> ContactSpec {
    ContactSpec::Rectangle {
        center: [
            x + rng.gen_range(-0.05..0.05),
            y + rng.gen_range(-0.05..0.05),
            rng.gen_range(-0.05..0.05),
        ],
        orientation: Orientation::Rotation(rotation(
            rng.gen_range(0.0..0.35),
            rng.gen_range(0.0..std::f64::consts::TAU),
            rng.gen_range(-0.4..0.4),
        )),
        length: rng.gen_range(0.15..0.25),
        width: rng.gen_range(0.08..0.15),
        mu: rng.gen_range(0.3..1.0),
    }
}

/// A hand on a wall beside the robot (a point contact with a horizontal
/// normal pointing back at it).
fn random_hand(rng: &mut ChaCha8Rng) -> ContactSpec {
    let side: f64 = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    crate::point(
        [
            rng.gen_range(-0.1..0.3),
            side * rng.gen_range(0.3..0.5),
            rng.gen_range(0.8..1.2),
        ],
        [0.0, -side, rng.gen_range(0.0..0.3)],
        rng.gen_range(0.3..1.0),
    )
}

/// One random case.
pub struct Case {
    /// The phases.
    pub phases: Vec<TestPhase>,
    /// Durations.
    pub durations: Vec<f64>,
    /// The question.
    pub kind: ProblemKind,
    /// The curve variant.
    pub variant: VariantId,
    /// Formulation.
    pub formulation: Formulation<f64>,
    /// Cost (acceleration, or distance for curves without acceleration).
    pub cost: Cost<f64>,
    /// Start and goal.
    pub start: State<f64>,
    /// The goal (transitions).
    pub goal: State<f64>,
}

impl Case {
    /// The kernel's problem of the case, on `phases` (its phases' kernel view).
    pub fn problem<'a>(
        &self,
        phases: &'a [croc_kernel::problem::Phase<'a, f64>],
    ) -> Problem<'a, f64> {
        let mut p = crate::problem(phases, self.kind, self.variant.name());
        p.start = self.start;
        p.goal = self.goal;
        p.formulation = self.formulation;
        p.cost = self.cost;
        p
    }
}

/// A walking-like sequence of 1-3 stances, the CoM near the support.
pub fn random_case(rng: &mut ChaCha8Rng, index: usize) -> Case {
    let count = rng.gen_range(1..=3);
    let mut phases = Vec::new();
    let mut x = 0.0;
    for i in 0..count {
        let mut contacts = vec![random_foot(rng, x, 0.1)];
        if i != 1 || rng.gen_bool(0.3) {
            let ahead = x + rng.gen_range(-0.1..0.3);
            contacts.push(random_foot(rng, ahead, -0.1));
        }
        if rng.gen_bool(0.15) {
            contacts.push(random_hand(rng));
        }
        phases.push(TestPhase::contacts(contacts));
        x += rng.gen_range(0.0..0.1);
    }
    let near = |rng: &mut ChaCha8Rng, x: f64| State {
        c: [
            x + rng.gen_range(-0.05..0.1),
            rng.gen_range(-0.08..0.08),
            rng.gen_range(0.7..0.9),
        ],
        dc: std::array::from_fn(|_| rng.gen_range(-0.3..0.3)),
        ddc: std::array::from_fn(|_| rng.gen_range(-0.5..0.5)),
        dddc: std::array::from_fn(|_| rng.gen_range(-2.0..2.0)),
        l: [0.0; 3],
    };
    let start = near(rng, 0.0);
    let goal = near(rng, x);
    let kind = match (count, rng.gen_range(0..4)) {
        (1, 0) => ProblemKind::ZeroStep,
        (2, 0) => ProblemKind::OneStep,
        _ => ProblemKind::Transition,
    };
    let fitting: Vec<VariantId> = VariantId::ALL
        .into_iter()
        // Three unknowns: the rebuilt rows and the oracle are written for
        // `y` (angular momentum has its own tests, `angular_momentum.rs`).
        // The list, and so the stream of cases, is that of earlier runs.
        .filter(|v| !v.info().angular_momentum())
        .filter(|v| {
            let c = v.info().constraints;
            kind == ProblemKind::Transition
                || (!c.contains(Constraint::EndPos) && c.contains(Constraint::EndVel))
        })
        .collect();
    let variant = fitting[rng.gen_range(0..fitting.len())];
    let formulation = match index % 3 {
        // Every other continuous case (3, 9, 15, ...) on two sub-pieces per phase (chosen
        // by the index, not the generator, so the cases stay those of
        // earlier runs but for their formulation).
        0 if index % 6 == 3 => Formulation::Subdivided(2),
        // And every other remaining one (6, 18, 30, ...) with its wrench
        // elevated by two degrees.
        0 if index % 12 == 6 => Formulation::Elevated(2),
        0 => Formulation::Continuous,
        1 => Formulation::PointsPerPhase(rng.gen_range(2..8)),
        _ => Formulation::TimeStep(rng.gen_range(0.05..0.3)),
    };
    let cost = if variant.info().degree >= 2 {
        Cost::Acceleration
    } else {
        Cost::Distance
    };
    Case {
        phases,
        durations: (0..count).map(|_| rng.gen_range(0.3..1.0)).collect(),
        kind,
        variant,
        formulation,
        cost,
        start,
        goal,
    }
}

/// How the cases ended.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Both feasible, `y` equal.
    pub feasible: usize,
    /// Both infeasible (the kernel's certificate holds on rebuilt rows).
    pub infeasible: usize,
    /// clarabel inconclusive (neither solved nor infeasible).
    pub inconclusive: usize,
    /// Within the tolerances of the feasibility boundary: the two solvers
    /// may differ, and each answer is checked on its own (the kernel's
    /// feasible curve by the verifier, its certificate on rebuilt rows).
    pub borderline: usize,
}

/// The objective `y^T G y / 2 + a^T y` the kernel minimises for `case`.
fn objective(p: &Problem<'_, f64>, durations: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let bc = crate::rows::boundary(p, durations);
    let q = p.variant.acceleration_cost(&bc);
    // A constant acceleration cost (ddc fixed by the constraints): the
    // kernel takes the point nearest the reference, as for Distance.
    let flat = q.q_matrix.iter().flatten().all(|v| *v == 0.0);
    match p.cost {
        Cost::Acceleration if !flat => (
            q.q_matrix
                .iter()
                .map(|r| r.iter().map(|v| 2.0 * v).collect())
                .collect(),
            q.q_vector.to_vec(),
        ),
        _ => {
            // |y - r|^2, r the start (free end) or the midpoint.
            let r: [f64; 3] = if p.variant.info().free_end() {
                p.start.c
            } else {
                std::array::from_fn(|k| 0.5 * (p.start.c[k] + p.goal.c[k]))
            };
            (
                (0..3)
                    .map(|i| (0..3).map(|j| if i == j { 2.0 } else { 0.0 }).collect())
                    .collect(),
                r.iter().map(|v| -2.0 * v).collect(),
            )
        }
    }
}

/// Largest violation of the rebuilt, normalised rows at `y`.
fn rebuilt_violation(rows: &[Vec<f64>], rhs: &[f64], y: &[f64]) -> f64 {
    rows.iter()
        .zip(rhs)
        .map(|(r, b)| r.iter().zip(y).map(|(a, x)| a * x).sum::<f64>() - b)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Runs `cases` random problems from `seed`; panics on any disagreement
/// the independent checks cannot explain.
pub fn run(seed: u64, cases: usize, verifier_samples: usize) -> Counts {
    let mut rng = crate::rng(seed);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let mut counts = Counts::default();
    for index in 0..cases {
        let case = random_case(&mut rng, index);
        let phases = crate::kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let d = &case.durations;
        let s = *solve(&p, d, &mut ws).unwrap();
        let what = format!(
            "case {index} ({:?} {} {:?}, {} phases)",
            case.kind,
            case.variant.name(),
            case.formulation,
            d.len()
        );
        // The same problem for clarabel, on rows it gets from nowhere but
        // here: normalised, y-independent ones decided on the spot.
        let mut rows = Vec::new();
        let mut rhs = Vec::new();
        let mut fixed_violation: f64 = 0.0;
        for r in rebuild_all(&p, d) {
            let norm = (r.e[0].powi(2) + r.e[1].powi(2) + r.e[2].powi(2)).sqrt();
            if norm < 1e-7 * (1.0 + r.rhs.abs()) {
                fixed_violation = fixed_violation.max(-r.rhs);
                continue;
            }
            rows.push(r.e.iter().map(|v| v / norm).collect::<Vec<f64>>());
            let shift = if r.origin.kind == RowKind::Dynamic {
                p.margin
            } else {
                0.0
            };
            rhs.push(r.rhs / norm - shift);
        }
        if rows.is_empty() {
            // clarabel needs a row: one that always holds.
            rows.push(vec![0.0; 3]);
            rhs.push(1.0);
        }
        let (hessian, linear) = objective(&p, d);
        let (status, x) = if fixed_violation > 1e-6 {
            (SolverStatus::PrimalInfeasible, vec![0.0; 3])
        } else {
            crate::clarabel_qp(&hessian, &linear, &rows, &rhs)
        };
        match s.status {
            Status::Feasible => {
                if let Err(e) = verify_answer(&p, &case.phases, d, &s, verifier_samples) {
                    panic!("{what}: {e}");
                }
            }
            Status::Infeasible => {
                if let Err(e) = certificate_holds(&p, d, &s) {
                    panic!("{what}: {e}");
                }
            }
            other => panic!("{what}: {other:?}"),
        };
        match (status, s.status) {
            (SolverStatus::Solved, Status::Feasible) => {
                counts.feasible += 1;
                let close = (0..3).all(|k| (s.y[k] - x[k]).abs() <= 1e-6);
                assert!(close, "{what}: y {:?} vs clarabel {x:?}", s.y);
            }
            (SolverStatus::PrimalInfeasible, Status::Infeasible) => counts.infeasible += 1,
            (SolverStatus::Solved, Status::Infeasible) => {
                // The certificate held on rebuilt rows; clarabel's point
                // must then violate them, if only within its tolerance.
                let v = rebuilt_violation(&rows, &rhs, &x);
                assert!(v > -1e-9 && v < 1e-6, "{what}: clarabel feasible by {v:e}");
                counts.borderline += 1;
            }
            (SolverStatus::PrimalInfeasible, Status::Feasible) => {
                let v = rebuilt_violation(&rows, &rhs, &s.y);
                assert!(
                    v < 1e-7,
                    "{what}: the kernel's y violates rebuilt rows by {v:e}"
                );
                counts.borderline += 1;
            }
            _ => counts.inconclusive += 1,
        }
    }
    counts
}
