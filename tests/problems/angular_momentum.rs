//! Angular momentum about the CoM (docs/MATH.md section 9): six unknowns,
//! `y` and the middle point `z` of `L(t)`.
//!
//! - the generated `dL/dt` points, added to the wrench points, give the
//!   dynamics `[ddc; c x ddc + g x c + dL/dt / m]` sampled on curves built
//!   here from their definitions;
//! - zero-step and transition problems (every formulation) agree with
//!   clarabel on the same six-column rows, verdict and optimum, every
//!   feasible answer passes the independent verifier (which adds `dL/dt`
//!   to the torque at 1000 times per phase) and every infeasible one
//!   carries a certificate that holds on the rows;
//! - angular momentum only adds freedom: what is capturable without it is
//!   capturable with `L(0) = 0`, and some motions are only with it;
//! - workspaces and variants must agree on the unknowns.

// The 6x6 objective is written by its indices, as the math reads.
#![allow(clippy::needless_range_loop)]

use clarabel::solver::SolverStatus;
use croc_kernel::limits::InputValue;
use croc_kernel::problem::{
    solve, AngularWorkspace, Cost, Field, Formulation, Phase, Problem, ProblemError, ProblemKind,
    Solution, StatePart, Status, Workspace,
};
use croc_kernel::{BoundaryConditions, Real, VariantId};
use croc_tests::*;
use rand::Rng;

const ZERO_STEP: &str = "c0_dc0_dc1_ddc1_l0_l1";
const TRANSITION: &str = "c0_dc0_dc1_c1_l0_l1";

fn angular_variants() -> Vec<VariantId> {
    VariantId::ALL
        .into_iter()
        .filter(|v| v.info().angular_momentum())
        .collect()
}

#[test]
fn the_wrench_gains_the_rate_of_the_angular_momentum() {
    let mut rng = rng(9);
    let variants = angular_variants();
    assert!(variants.len() >= 4, "{variants:?}");
    let g = GRAVITY;
    for v in variants {
        for case in 0..100 {
            let bc = random_boundary(&mut rng);
            let (y, z) = (
                random_vec(&mut rng, -1.0, 1.0),
                random_vec(&mut rng, -5.0, 5.0),
            );
            let mass = rng.gen_range(5.0..100.0);
            let t = bc.duration;
            let com = curve_points(&v.control_points(&bc), &y);
            let ddc = derivative(&derivative(&com, t), t);
            // L from its definition: the Bezier curve l0, z, l1.
            let l = [bc.l0, z, bc.l1];
            let dl = derivative(&l, t);
            let generated_l = curve_points(&v.angular_points(&bc), &z);
            assert_close(&generated_l.concat(), &l.concat(), 1e-12, 1.0, "L points");
            let w = v.wrench_points(&bc, &g);
            let rates = v.angular_rate_points(&bc);
            assert_eq!(rates.len(), w.len(), "{}", v.name());
            let wy: Vec<[f64; 6]> = w.iter().map(|p| p.at(&y)).collect();
            let rz: Vec<[f64; 3]> = rates.iter().map(|p| p.at(&z)).collect();
            for k in 0..=20 {
                let s = k as f64 / 20.0;
                let (c, a, rate) = (bezier(&com, s), bezier(&ddc, s), bezier(&dl, s));
                let mut expected = wrench(c, a, g);
                for i in 0..3 {
                    expected[3 + i] += rate[i] / mass;
                }
                let mut got = bezier(&wy, s);
                let r = bezier(&rz, s);
                for i in 0..3 {
                    got[3 + i] += r[i] / mass;
                }
                let what = format!("{} case {case} s = {s}", v.name());
                assert_close(&got, &expected, 1e-9, 1.0 + max_abs(expected), &what);
            }
            // The cost: integral of |dL/dt|^2 by Gauss-Legendre on dL/dt.
            let cost = v.angular_cost(&bc);
            let exact: f64 = gauss_legendre(4)
                .iter()
                .map(|(s, weight)| {
                    let r = bezier(&dl, *s);
                    weight * t * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
                })
                .sum();
            let got = cost.at(&z);
            assert!(
                (got - exact).abs() <= 1e-9 * (1.0 + exact),
                "{}: {got} vs {exact}",
                v.name()
            );
        }
    }
}

/// One flat foot under the CoM.
fn one_foot() -> Vec<TestPhase> {
    vec![TestPhase::contacts(vec![foot([0.0, 0.0, 0.0])])]
}

/// The walking step of `transition.rs`: both feet, the left alone, both.
fn step() -> Vec<TestPhase> {
    let (left, right, ahead) = ([0.0, 0.1, 0.0], [0.0, -0.1, 0.0], [0.3, -0.1, 0.0]);
    let (lo, hi) = ([-0.7, -0.4, 0.6], [0.7, 0.4, 0.9]);
    vec![
        TestPhase::contacts(vec![foot(left), foot(right)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left), foot(ahead)]).with_box(lo, hi),
    ]
}

/// The QP the kernel should solve, written here from the generated costs
/// (each checked against sympy): `x^T P x / 2 + q^T x` on `x = (y, z)`.
fn objective(p: &Problem<'_, f64>, bc: &BoundaryConditions<f64>) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut hessian = vec![vec![0.0; 6]; 6];
    let mut linear = vec![0.0; 6];
    // y: the acceleration integral, or the distance to the reference.
    match p.cost {
        Cost::Acceleration | Cost::Effort { .. } => {
            let q = p.variant.acceleration_cost(bc);
            for i in 0..3 {
                for j in 0..3 {
                    hessian[i][j] = 2.0 * q.q_matrix[i][j];
                }
                linear[i] = q.q_vector[i];
            }
        }
        _ => {
            let r = if p.variant.info().free_end() {
                p.start.c
            } else {
                std::array::from_fn(|k| (p.start.c[k] + p.goal.c[k]) / 2.0)
            };
            for i in 0..3 {
                hessian[i][i] = 2.0;
                linear[i] = -2.0 * r[i];
            }
        }
    }
    // z: the integral of |dL/dt / m|^2, weighed.
    let q = p.variant.angular_cost(bc);
    let weight = match p.cost {
        Cost::Effort { angular_weight } => angular_weight,
        _ => 1.0,
    };
    let w = weight / (p.mass * p.mass);
    for i in 0..3 {
        for j in 0..3 {
            hessian[3 + i][3 + j] = 2.0 * w * q.q_matrix[i][j];
        }
        linear[3 + i] = w * q.q_vector[i];
    }
    (hessian, linear)
}

/// `x^T P x / 2 + q^T x`.
fn qp_value(hessian: &[Vec<f64>], linear: &[f64], x: &[f64]) -> f64 {
    let mut v = 0.0;
    for i in 0..x.len() {
        v += linear[i] * x[i];
        for j in 0..x.len() {
            v += 0.5 * x[i] * hessian[i][j] * x[j];
        }
    }
    v
}

/// What a case ended as, for the tallies.
#[derive(Debug, Default)]
struct Tally {
    feasible: usize,
    infeasible: usize,
}

/// Solves `p`, checks the answer against clarabel on the workspace's rows
/// and, when feasible, with the independent verifier; returns the answer.
fn solve_and_check(
    p: &Problem<'_, f64>,
    phases: &[TestPhase],
    durations: &[f64],
    ws: &mut AngularWorkspace<f64, 8192>,
    tally: &mut Tally,
    what: &str,
) -> Solution<f64> {
    let s = *solve(p, durations, ws).unwrap_or_else(|e| panic!("{what}: {e}"));
    let rows: Vec<Vec<f64>> = ws.rows().map(|r| r.to_vec()).collect();
    let rhs = ws.rhs().to_vec();
    assert_eq!(rows.len(), s.rows, "{what}");
    let (hessian, linear) = objective(p, &croc_tests::rows::boundary(p, durations));
    let (status, x) = clarabel_qp(&hessian, &linear, &rows, &rhs);
    match s.status {
        Status::Feasible => {
            tally.feasible += 1;
            assert!(
                matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved),
                "{what}: kernel feasible, clarabel {status:?}"
            );
            let [l0, z, l1] = s.angular.expect("six unknowns: L is in the answer");
            assert_eq!(
                (l0, l1),
                (p.start.l, croc_tests::rows::boundary(p, durations).l1)
            );
            let ours = [s.y, z].concat();
            let value = |x: &[f64]| qp_value(&hessian, &linear, x);
            // The same optimum (a strictly convex QP: the same point).
            let (a, b) = (value(&ours), value(&x));
            assert!(
                a <= b + 1e-6 * (1.0 + b.abs()),
                "{what}: kernel objective {a} above clarabel's {b}"
            );
            assert_close(&ours, &x, 1e-4, 1.0 + max_abs(x.iter().copied()), what);
            assert_verified(p, phases, durations, &s, 1000);
        }
        Status::Infeasible => {
            tally.infeasible += 1;
            assert!(
                !matches!(status, SolverStatus::Solved),
                "{what}: kernel infeasible, clarabel solved at {x:?}"
            );
            // The certificate, recomputed on the rows: sum u_j E_j = 0 and
            // sum u_j e_j < 0, at most seven rows.
            let cert = s
                .certificate
                .expect("an infeasible answer has a certificate");
            assert!(cert.len <= 7, "{what}");
            let mut combo = [0.0; 6];
            let mut gap = 0.0;
            for k in 0..cert.len {
                let (j, u) = (cert.rows[k], cert.weights[k]);
                assert!(u >= 0.0, "{what}");
                for (c, e) in combo.iter_mut().zip(&rows[j]) {
                    *c += u * e;
                }
                gap += u * rhs[j];
            }
            assert!(max_abs(combo) <= s.tolerance, "{what}: residual {combo:?}");
            assert!(gap < -s.tolerance, "{what}: gap {gap}");
        }
        other => panic!("{what}: {other:?}"),
    }
    s
}

const FORMULATIONS: [Formulation<f64>; 5] = [
    Formulation::Continuous,
    Formulation::Subdivided(2),
    Formulation::Elevated(2),
    Formulation::Adaptive {
        max_rows: 8192,
        max_rounds: 8,
    },
    Formulation::PointsPerPhase(8),
];

#[test]
fn capturability_with_angular_momentum_agrees_with_clarabel() {
    let mut rng = rng(12);
    let stance = one_foot();
    let phases = kernel_phases(&stance);
    let mut ws: Box<AngularWorkspace<f64, 8192>> = Box::default();
    let mut tally = Tally::default();
    for case in 0..120 {
        let mut p = croc_tests::problem(&phases, ProblemKind::ZeroStep, ZERO_STEP);
        p.start.dc = [rng.gen_range(0.0..1.2), rng.gen_range(-0.3..0.3), 0.0];
        p.start.l = random_vec(&mut rng, -8.0, 8.0);
        p.formulation = FORMULATIONS[case % FORMULATIONS.len()];
        p.cost = match case % 4 {
            0 => Cost::Acceleration,
            1 => Cost::Effort {
                angular_weight: 10f64.powf(rng.gen_range(-3.0..3.0)),
            },
            _ => Cost::Distance,
        };
        let duration = [0.5, 1.0, 1.5][case % 3];
        let what = format!("zero-step case {case} {:?}", p.formulation);
        solve_and_check(&p, &stance, &[duration], &mut ws, &mut tally, &what);
    }
    // Both answers occur.
    eprintln!("zero-step: {tally:?}");
    assert!(tally.feasible > 10 && tally.infeasible > 10, "{tally:?}");
}

#[test]
fn a_step_with_angular_momentum_agrees_with_clarabel() {
    let mut rng = rng(13);
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<AngularWorkspace<f64, 8192>> = Box::default();
    let mut tally = Tally::default();
    for case in 0..100 {
        let mut p = croc_tests::problem(&phases, ProblemKind::Transition, TRANSITION);
        p.goal.c = [rng.gen_range(0.05..0.45), rng.gen_range(-0.05..0.05), 0.8];
        p.start.dc = [rng.gen_range(-0.2..0.5), 0.0, 0.0];
        p.goal.dc = [rng.gen_range(-0.2..0.5), 0.0, 0.0];
        p.start.l = random_vec(&mut rng, -4.0, 4.0);
        p.goal.l = random_vec(&mut rng, -4.0, 4.0);
        p.formulation = FORMULATIONS[case % FORMULATIONS.len()];
        p.cost = match case % 4 {
            0 => Cost::Acceleration,
            1 => Cost::Effort {
                angular_weight: 10f64.powf(rng.gen_range(-3.0..3.0)),
            },
            _ => Cost::None,
        };
        let d = rng.gen_range(0.2..0.8);
        let durations = [d, d, d];
        let what = format!("step case {case} {:?}", p.formulation);
        solve_and_check(&p, &step, &durations, &mut ws, &mut tally, &what);
    }
    eprintln!("step: {tally:?}");
    assert!(tally.feasible > 10 && tally.infeasible > 5, "{tally:?}");
}

#[test]
fn angular_momentum_only_adds_freedom() {
    let mut rng = rng(14);
    let stance = one_foot();
    let phases = kernel_phases(&stance);
    let mut three: Box<Workspace<f64, 2048>> = Box::default();
    let mut six: Box<AngularWorkspace<f64, 8192>> = Box::default();
    let (mut both, mut only_with) = (0, 0);
    let mut tally = Tally::default();
    for case in 0..200 {
        let mut p = croc_tests::problem(&phases, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
        p.start.dc = [rng.gen_range(0.0..1.0), rng.gen_range(-0.4..0.4), 0.0];
        p.cost = Cost::Acceleration;
        let duration = rng.gen_range(0.4..1.6);
        let without = solve(&p, &[duration], &mut three).unwrap().status;
        let mut q = p.with_variant(VariantId::from_name(ZERO_STEP).unwrap());
        q.start.l = [0.0; 3];
        let what = format!("case {case}");
        let with = solve_and_check(&q, &stance, &[duration], &mut six, &mut tally, &what);
        match (without, with.status) {
            (Status::Feasible, Status::Feasible) => both += 1,
            (Status::Feasible, other) => panic!("{what}: feasible without L, {other:?} with"),
            (Status::Infeasible, Status::Feasible) => only_with += 1,
            _ => {}
        }
    }
    eprintln!("feasible with and without L: {both}; only with L: {only_with}; {tally:?}");
    assert!(both > 10, "{both}");
    assert!(only_with > 0, "angular momentum never helped");
}

/// A heavier weight on the rate of `L` buys a quieter `L` with a
/// harder-working CoM: along increasing weights the angular integral never
/// grows and the acceleration integral never shrinks (the two terms of a
/// weighted sum of convex costs over one feasible set).
#[test]
fn the_angular_weight_trades_the_rate_of_l_against_the_acceleration() {
    let stance = one_foot();
    let phases = kernel_phases(&stance);
    let mut ws: Box<AngularWorkspace<f64, 1024>> = Box::default();
    let mut p = croc_tests::problem(&phases, ProblemKind::ZeroStep, ZERO_STEP);
    p.start.dc = [0.33, 0.0, 0.0];
    let d = [0.8];
    let bc = croc_tests::rows::boundary(&p, &d);
    let mut last: Option<(f64, f64)> = None;
    for weight in [1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0] {
        p.cost = Cost::Effort {
            angular_weight: weight,
        };
        let s = *solve(&p, &d, &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{weight}");
        let [_, z, _] = s.angular.unwrap();
        let acceleration = p.variant.acceleration_cost(&bc).at(&s.y);
        let angular = p.variant.angular_cost(&bc).at(&z) / (p.mass * p.mass);
        let total = acceleration + weight * angular;
        assert!(
            (s.cost.unwrap() - total).abs() <= 1e-9 * (1.0 + total),
            "{weight}"
        );
        if let Some((a, l)) = last {
            assert!(
                acceleration >= a - 1e-9 * (1.0 + a),
                "{weight}: {acceleration} < {a}"
            );
            assert!(angular <= l + 1e-9 * (1.0 + l), "{weight}: {angular} > {l}");
        }
        last = Some((acceleration, angular));
    }
    // A weight out of range is named.
    p.cost = Cost::Effort {
        angular_weight: 0.0,
    };
    assert_eq!(
        solve(&p, &d, &mut ws).unwrap_err(),
        ProblemError::NonPositive {
            field: Field::AngularWeight,
            value: InputValue::from(0.0)
        }
    );
}

#[test]
fn workspaces_and_variants_agree_on_the_unknowns() {
    let stance = one_foot();
    let phases: Vec<Phase<'_, f64>> = kernel_phases(&stance);
    let with = croc_tests::problem(&phases, ProblemKind::ZeroStep, ZERO_STEP);
    let without = croc_tests::problem(&phases, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
    let mut three: Box<Workspace<f64, 512>> = Box::default();
    let mut six: Box<AngularWorkspace<f64, 512>> = Box::default();
    assert_eq!(
        solve(&with, &[1.0], &mut three).unwrap_err(),
        ProblemError::Unknowns {
            variant: 6,
            workspace: 3
        }
    );
    assert_eq!(
        solve(&without, &[1.0], &mut six).unwrap_err(),
        ProblemError::Unknowns {
            variant: 3,
            workspace: 6
        }
    );
    let mut margin = with;
    margin.cost = Cost::RobustMargin;
    assert_eq!(
        solve(&margin, &[1.0], &mut six).unwrap_err(),
        ProblemError::MarginNeedsThreeUnknowns
    );
    // A value out of range is named.
    let mut spinning = with;
    spinning.start.l = [2.0e6, 0.0, 0.0];
    assert!(matches!(
        solve(&spinning, &[1.0], &mut six).unwrap_err(),
        ProblemError::OutOfRange {
            field: Field::Start(StatePart::AngularMomentum),
            ..
        }
    ));
}

/// f32 and f64 from one code path: the same verdicts on the zero-step.
#[test]
fn f32_gives_the_verdicts_of_f64() {
    fn status<F: Real>(speed: f64, l: [f64; 3]) -> Status {
        let stance = one_foot();
        let rows: Vec<[F; 6]> = match &stance[0].support {
            TestSupport::Contacts { rows, .. } => rows.iter().map(|r| r.map(F::from_f64)).collect(),
            _ => unreachable!(),
        };
        let zeros = vec![F::ZERO; rows.len()];
        let phases = [Phase::contact(&rows, &zeros)];
        let p64 = croc_tests::problem(&[], ProblemKind::ZeroStep, ZERO_STEP);
        let mut p = Problem {
            gravity: p64.gravity.map(F::from_f64),
            cost: Cost::Acceleration,
            margin: F::ZERO,
            ..Problem::new(F::from_f64(p64.mass), p64.kind, p64.variant, &phases)
        };
        p.start.c = [0.0, 0.0, 0.8].map(F::from_f64);
        p.start.dc = [speed, 0.0, 0.0].map(F::from_f64);
        p.start.l = l.map(F::from_f64);
        let mut ws: Box<AngularWorkspace<F, 512>> = Box::default();
        solve(&p, &[F::ONE], &mut ws).unwrap().status
    }
    for (speed, l) in [
        (0.1, [0.0, 0.0, 0.0]),
        (0.1, [0.0, 3.0, 0.0]),
        (0.3, [0.0, -2.0, 1.0]),
        (1.5, [0.0, 0.0, 0.0]),
        (3.0, [0.0, 5.0, 0.0]),
    ] {
        assert_eq!(
            status::<f32>(speed, l),
            status::<f64>(speed, l),
            "{speed} {l:?}"
        );
    }
}

/// Rows that bound `|L_k(s_i)|` and `|dL_k/dt|` at the given normalised
/// times, written here from `L = (1-s)^2 l0 + 2 s (1-s) z + s^2 l1` and its
/// derivative (not the kernel's closed form): six columns, zero on `y`.
fn sampled_bounds(
    l0: [f64; 3],
    l1: [f64; 3],
    total: f64,
    momentum: f64,
    rate: f64,
    samples: usize,
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let (mut rows, mut rhs) = (Vec::new(), Vec::new());
    let mut push = |k: usize, coef: f64, constant: f64, bound: f64| {
        for sign in [1.0, -1.0] {
            let mut row = vec![0.0; 6];
            row[3 + k] = sign * coef;
            rows.push(row);
            rhs.push(bound - sign * constant);
        }
    };
    for i in 0..samples {
        let s = i as f64 / (samples - 1) as f64;
        for k in 0..3 {
            let constant = (1.0 - s).powi(2) * l0[k] + s * s * l1[k];
            push(k, 2.0 * s * (1.0 - s), constant, momentum);
        }
    }
    for k in 0..3 {
        // dL/dt = 2 (z - l0) / T at the start, 2 (l1 - z) / T at the end.
        push(k, 2.0 / total, -2.0 * l0[k] / total, rate);
        push(k, -2.0 / total, 2.0 * l1[k] / total, rate);
    }
    (rows, rhs)
}

/// `|L(t)| <= M` and `|dL/dt| <= D`, componentwise, are exact at every
/// `t` in every formulation: between a relaxation (the bounds sampled at
/// 401 times, clarabel) and a restriction (the same, 1e-4 tighter: the
/// curve cannot rise past the tightened bound between samples) that
/// clarabel solves with the kernel's contact rows. A feasible answer passes
/// the verifier (which samples `L` and `dL/dt` 1000 times per phase) and
/// is no worse than the restriction's optimum, no better than the
/// relaxation's; an infeasible one leaves the restriction infeasible.
#[test]
fn bounds_on_the_angular_momentum_are_exact_at_every_time() {
    let mut rng = rng(31);
    let stance = one_foot();
    let step = step();
    let (stance_phases, step_phases) = (kernel_phases(&stance), kernel_phases(&step));
    let mut ws: Box<AngularWorkspace<f64, 8192>> = Box::default();
    let (mut feasible, mut infeasible, mut binding) = (0, 0, 0);
    for case in 0..160 {
        let zero_step = case % 2 == 0;
        let (phases, test_phases) = if zero_step {
            (&stance_phases, &stance)
        } else {
            (&step_phases, &step)
        };
        let mut p = if zero_step {
            let mut p = croc_tests::problem(phases, ProblemKind::ZeroStep, ZERO_STEP);
            p.start.dc = [rng.gen_range(0.0..1.0), rng.gen_range(-0.3..0.3), 0.0];
            p
        } else {
            let mut p = croc_tests::problem(phases, ProblemKind::Transition, TRANSITION);
            p.goal.c = [rng.gen_range(0.05..0.4), rng.gen_range(-0.05..0.05), 0.8];
            p.goal.l = random_vec(&mut rng, -4.0, 4.0);
            p
        };
        p.start.l = random_vec(&mut rng, -6.0, 6.0);
        p.formulation = [Formulation::Continuous, Formulation::PointsPerPhase(8)][case / 2 % 2];
        p.cost = Cost::Acceleration;
        let durations: Vec<f64> = if zero_step {
            vec![[0.6, 1.0, 1.4][case % 3]]
        } else {
            vec![rng.gen_range(0.3..0.7); 3]
        };
        let total: f64 = durations.iter().sum();
        let what = format!("case {case} {:?}", p.formulation);
        // The free answer: the contact rows (the bounds come after them)
        // and the size of its L, which the bounds then cut into.
        let free = *solve(&p, &durations, &mut ws).unwrap_or_else(|e| panic!("{what}: {e}"));
        if free.status != Status::Feasible {
            continue;
        }
        let contact_rows: Vec<Vec<f64>> = ws.rows().map(|r| r.to_vec()).collect();
        let contact_rhs = ws.rhs().to_vec();
        let [l0, z, l1] = free.angular.unwrap();
        // Mostly above the ends (else infeasible at once), some below.
        let ends = max_abs(l0.into_iter().chain(l1));
        let largest = max_abs(l0.into_iter().chain(z).chain(l1));
        let momentum = (ends + (largest - ends) * rng.gen_range(-0.1..1.2)).max(1e-3);
        let rate = 2.0 / total
            * max_abs(
                (0..3)
                    .map(|k| z[k] - l0[k])
                    .chain((0..3).map(|k| l1[k] - z[k])),
            );
        let rate = (rate * rng.gen_range(0.6..1.6)).max(1e-3);
        p.max_angular_momentum = Some(momentum);
        p.max_angular_rate = Some(rate);
        let s = *solve(&p, &durations, &mut ws).unwrap_or_else(|e| panic!("{what}: {e}"));
        let (hessian, linear) = objective(&p, &croc_tests::rows::boundary(&p, &durations));
        let reference = |m: f64, d: f64, samples: usize| {
            let (mut rows, mut rhs) = (contact_rows.clone(), contact_rhs.clone());
            let (extra, extra_rhs) = sampled_bounds(l0, l1, total, m, d, samples);
            rows.extend(extra);
            rhs.extend(extra_rhs);
            clarabel_qp(&hessian, &linear, &rows, &rhs)
        };
        let value = |x: &[f64]| qp_value(&hessian, &linear, x);
        let (relaxed, x_relaxed) = reference(momentum, rate, 401);
        let (restricted, x_restricted) =
            reference(momentum * (1.0 - 1e-4), rate * (1.0 - 1e-4), 401);
        match s.status {
            Status::Feasible => {
                feasible += 1;
                assert_verified(&p, test_phases, &durations, &s, 1000);
                let ours = [s.y, s.angular.unwrap()[1]].concat();
                assert!(
                    matches!(relaxed, SolverStatus::Solved | SolverStatus::AlmostSolved),
                    "{what}: kernel feasible, the relaxation {relaxed:?}"
                );
                let v = value(&ours);
                let scale = 1e-6 * (1.0 + v.abs());
                assert!(
                    v >= value(&x_relaxed) - scale,
                    "{what}: below the relaxation"
                );
                if matches!(restricted, SolverStatus::Solved) {
                    assert!(
                        v <= value(&x_restricted) + scale,
                        "{what}: above the restriction"
                    );
                }
                if max_abs((0..3).map(|k| s.angular.unwrap()[1][k] - z[k])) > 1e-6 {
                    binding += 1;
                }
            }
            Status::Infeasible => {
                infeasible += 1;
                assert!(
                    !matches!(restricted, SolverStatus::Solved),
                    "{what}: kernel infeasible, the restriction solved at {x_restricted:?}"
                );
                assert!(s.certificate.is_some(), "{what}");
            }
            other => panic!("{what}: {other:?}"),
        }
    }
    eprintln!(
        "bounded: {feasible} feasible ({binding} where a bound binds), {infeasible} infeasible"
    );
    assert!(
        binding >= 20 && infeasible >= 10,
        "{feasible} / {binding} / {infeasible}"
    );
}

/// A start or goal momentum outside the bound is infeasible whatever the
/// contacts, with a one-row certificate naming the bound; the bounds need
/// a variant with angular momentum.
#[test]
fn a_momentum_given_outside_its_bound_is_infeasible() {
    let stance = one_foot();
    let phases = kernel_phases(&stance);
    let mut ws: Box<AngularWorkspace<f64, 8192>> = Box::default();
    let mut p = croc_tests::problem(&phases, ProblemKind::ZeroStep, ZERO_STEP);
    p.start.l = [0.0, 3.0, 0.0];
    p.max_angular_momentum = Some(2.5);
    let s = *solve(&p, &[1.0], &mut ws).unwrap();
    assert_eq!(s.status, Status::Infeasible);
    let cert = s.certificate.unwrap();
    assert_eq!(cert.len, 1);
    assert_eq!(
        cert.origins[0].kind,
        croc_kernel::problem::RowKind::AngularMomentum
    );
    assert_eq!((cert.origins[0].point, cert.origins[0].row), (1, 2));
    p.max_angular_momentum = Some(3.5);
    assert_eq!(solve(&p, &[1.0], &mut ws).unwrap().status, Status::Feasible);

    let mut three: Box<Workspace<f64, 1024>> = Box::default();
    let mut p = croc_tests::problem(&phases, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
    p.max_angular_rate = Some(1.0);
    assert_eq!(
        solve(&p, &[1.0], &mut three).unwrap_err(),
        ProblemError::BoundNeedsAngularMomentum(Field::MaxAngularRate)
    );
}
