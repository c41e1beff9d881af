//! Whole problems against clarabel: 10,000 random transitions (random
//! wrench-cone rows, random states, random durations, 1-3 phases, every
//! transition variant of degree >= 3, continuous and discretized), solved
//! with the acceleration cost (a strictly convex QP).
//!
//! - Discretized: clarabel solves rows assembled *independently* here, from
//!   the numeric curve (`w(s, y)` evaluated at y = 0 and the unit vectors,
//!   which gives `W(s)` and `s(s)` exactly since `w` is affine in `y`).
//! - Continuous: clarabel solves the kernel's own rows, and every feasible
//!   answer is sampled against the original cones.
//!
//! Same status, `|y - y_clarabel| <= 1e-6`, certificates verified;
//! disagreements only where clarabel is inconclusive, and counted.

use clarabel::solver::SolverStatus;
use croc_kernel::problem::{
    solve, Cost, Formulation, Phase, Problem, ProblemKind, State, Status, Workspace, WrenchCone,
};
use croc_kernel::{BoundaryConditions, VariantId};
use croc_tests::*;
use rand::Rng;

const G: [f64; 3] = [0.0, 0.0, -9.81];
const MASS: f64 = 50.0;

struct Random {
    cones: Vec<(Vec<[f64; 6]>, Vec<f64>)>,
    durations: Vec<f64>,
    start: State<f64>,
    goal: State<f64>,
    variant: VariantId,
    formulation: Formulation<f64>,
}

fn small(rng: &mut rand_chacha::ChaCha8Rng, r: f64) -> [f64; 3] {
    random_vec(rng, -r, r)
}

fn random_problem(rng: &mut rand_chacha::ChaCha8Rng, case: usize) -> Random {
    let variants: Vec<VariantId> = VariantId::ALL
        .into_iter()
        .filter(|v| !v.info().free_end() && v.info().degree >= 3)
        .collect();
    let variant = variants[rng.gen_range(0..variants.len())];
    let c0 = [
        rng.gen_range(-0.1..0.1),
        rng.gen_range(-0.1..0.1),
        rng.gen_range(0.75..0.85),
    ];
    let start = State {
        c: c0,
        dc: small(rng, 0.3),
        ddc: small(rng, 0.3),
    };
    let mut c1 = c0;
    c1[0] += rng.gen_range(-0.2..0.2);
    c1[1] += rng.gen_range(-0.1..0.1);
    let goal = State {
        c: c1,
        dc: small(rng, 0.3),
        ddc: small(rng, 0.3),
    };
    let phases = rng.gen_range(1..=3);
    // Static contact wrench at c0 (about the origin): f = -m g, tau = c0 x f.
    let f = [0.0, 0.0, MASS * 9.81];
    let tau = cross(c0, f);
    let stat = [f[0], f[1], f[2], tau[0], tau[1], tau[2]];
    let cones = (0..phases)
        .map(|_| {
            let rows = rng.gen_range(6..=16);
            let mut h = Vec::with_capacity(rows);
            let mut rhs = Vec::with_capacity(rows);
            for _ in 0..rows {
                let mut n: [f64; 6] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
                let norm = n.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-3);
                n.iter_mut().for_each(|v| *v /= norm);
                let slack = MASS * rng.gen_range(-0.3..6.0);
                rhs.push(n.iter().zip(&stat).map(|(a, b)| a * b).sum::<f64>() + slack);
                h.push(n);
            }
            (h, rhs)
        })
        .collect();
    let durations = (0..phases).map(|_| rng.gen_range(0.3..1.0)).collect();
    let formulation = match case % 3 {
        0 => Formulation::Continuous,
        1 => Formulation::PointsPerPhase(rng.gen_range(2..8)),
        _ => Formulation::TimeStep(rng.gen_range(0.05..0.3)),
    };
    Random {
        cones,
        durations,
        start,
        goal,
        variant,
        formulation,
    }
}

/// Sample fractions `s` of each phase, as the kernel places them.
fn samples(r: &Random) -> Vec<(usize, f64)> {
    let total: f64 = r.durations.iter().sum();
    let mut out = Vec::new();
    let mut t0 = 0.0;
    for (i, d) in r.durations.iter().enumerate() {
        let count = match r.formulation {
            Formulation::PointsPerPhase(k) => k,
            Formulation::TimeStep(dt) => (d / dt) as usize + 2,
            Formulation::Continuous => unreachable!(),
        };
        let (from, to) = (
            t0 / total,
            if i + 1 == r.durations.len() {
                1.0
            } else {
                (t0 + d) / total
            },
        );
        for j in 0..count {
            out.push((i, from + (to - from) * j as f64 / (count - 1) as f64));
        }
        t0 += d;
    }
    out
}

/// Rows `E y <= e` of the discretized problem, from the numeric curve.
fn independent_rows(r: &Random, bc: &BoundaryConditions<f64>) -> (Vec<Vec<f64>>, Vec<f64>) {
    let wrench_at = |y: [f64; 3], s: f64| {
        let p = curve_points(&r.variant.control_points(bc), &y);
        let ddp = derivative(&derivative(&p, bc.duration), bc.duration);
        wrench(bezier(&p, s), bezier(&ddp, s), G)
    };
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for (phase, s) in samples(r) {
        let w0 = wrench_at([0.0; 3], s);
        let cols: Vec<[f64; 6]> = (0..3)
            .map(|k| {
                let mut e = [0.0; 3];
                e[k] = 1.0;
                let wk = wrench_at(e, s);
                std::array::from_fn(|i| wk[i] - w0[i])
            })
            .collect();
        let (h, hr) = &r.cones[phase];
        for (row, b) in h.iter().zip(hr) {
            // m H (W y + s - [g; 0]) <= h
            let e: Vec<f64> = (0..3)
                .map(|k| MASS * (0..6).map(|i| row[i] * cols[k][i]).sum::<f64>())
                .collect();
            let shift: f64 = (0..6)
                .map(|i| row[i] * (w0[i] - if i < 3 { G[i] } else { 0.0 }))
                .sum();
            rows.push(e);
            rhs.push(b - MASS * shift);
        }
    }
    (rows, rhs)
}

#[test]
fn random_problems_agree_with_clarabel() {
    let mut rng = rng(6);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let (mut feasible, mut infeasible, mut inconclusive) = (0, 0, 0);
    for case in 0..10_000 {
        let r = random_problem(&mut rng, case);
        let phases: Vec<Phase<'_, f64>> = r
            .cones
            .iter()
            .map(|(h, hr)| Phase {
                cone: WrenchCone {
                    h_rows: h,
                    h_rhs: hr,
                },
                kinematics: None,
            })
            .collect();
        let p = Problem {
            mass: MASS,
            gravity: G,
            kind: ProblemKind::Transition,
            variant: r.variant,
            phases: &phases,
            start: r.start,
            goal: r.goal,
            formulation: r.formulation,
            cost: Cost::Acceleration,
            max_velocity: None,
            max_acceleration: None,
            margin: 0.0,
        };
        let s = solve(&p, &r.durations, &mut ws).unwrap();
        let bc = BoundaryConditions {
            c0: r.start.c,
            dc0: r.start.dc,
            ddc0: r.start.ddc,
            c1: r.goal.c,
            dc1: r.goal.dc,
            ddc1: r.goal.ddc,
            duration: r.durations.iter().sum(),
        };
        let (rows, rhs) = match r.formulation {
            Formulation::Continuous => (
                ws.rows().iter().map(|r| r.to_vec()).collect(),
                ws.rhs().to_vec(),
            ),
            _ => independent_rows(&r, &bc),
        };
        let q = r.variant.acceleration_cost(&bc);
        let hessian: Vec<Vec<f64>> = q
            .q_matrix
            .iter()
            .map(|row| row.iter().map(|v| 2.0 * v).collect())
            .collect();
        let (status, x) = clarabel_qp(&hessian, &q.q_vector, &rows, &rhs);
        let what = format!(
            "case {case} ({} {:?}, {} phases)",
            r.variant.name(),
            r.formulation,
            r.durations.len()
        );
        match (status, s.status) {
            (SolverStatus::Solved, Status::Feasible) => {
                feasible += 1;
                for k in 0..3 {
                    assert!(
                        (s.y[k] - x[k]).abs() <= 1e-6,
                        "{what}: y {:?} vs clarabel {x:?}",
                        s.y
                    );
                }
                if r.formulation == Formulation::Continuous {
                    let worst = sampled_violation(&s, &phases, MASS, G, 200);
                    assert!(worst <= 1e-9, "{what}: sampled violation {worst}");
                }
            }
            (SolverStatus::PrimalInfeasible, Status::Infeasible) => {
                infeasible += 1;
                let cert = s.certificate.unwrap();
                assert!(
                    cert.residual <= 1e-9 && cert.gap < -1e-9,
                    "{what}: {cert:?}"
                );
            }
            (SolverStatus::Solved | SolverStatus::PrimalInfeasible, ours) => {
                panic!("{what}: clarabel {status:?}, kernel {ours:?}");
            }
            _ => inconclusive += 1,
        }
    }
    eprintln!("feasible {feasible}, infeasible {infeasible}, clarabel inconclusive {inconclusive}");
    assert!(
        feasible > 1000 && infeasible > 1000,
        "the generator must exercise both outcomes"
    );
    assert!(inconclusive < 200);
}
