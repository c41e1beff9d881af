//! Transition problems: start state in the first phase, goal in the last,
//! on a walking step whose cones the kernel computes from the feet. Every
//! feasible answer passes the independent verifier; every certificate holds
//! on rows rebuilt independently of the kernel.

use croc_kernel::problem::{
    solve, solve_first_feasible, Cost, Formulation, Phase, Problem, ProblemKind, RowKind, Status,
    Workspace,
};
use croc_kernel::Constraint;
use croc_tests::*;

/// The flat-ground step of `croc-cli/scenarios/walking_step.toml`: both
/// feet, the left foot alone while the right one swings 0.3 m forward, both
/// feet again; the CoM moves 0.15 m forward at 0.8 m, kept 0.6-0.9 m high.
fn step() -> Vec<TestPhase> {
    let (left, right, ahead) = ([0.0, 0.1, 0.0], [0.0, -0.1, 0.0], [0.3, -0.1, 0.0]);
    let lo = [-0.7, -0.4, 0.6];
    let hi = [0.7, 0.4, 0.9];
    vec![
        TestPhase::contacts(vec![foot(left), foot(right)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left), foot(ahead)]).with_box(lo, hi),
    ]
}

fn problem<'a>(
    phases: &'a [Phase<'a, f64>],
    variant: &str,
    formulation: Formulation<f64>,
) -> Problem<'a, f64> {
    let mut p = croc_tests::problem(phases, ProblemKind::Transition, variant);
    p.goal.c = [0.15, 0.0, 0.8];
    p.formulation = formulation;
    p
}

const DURATIONS: [f64; 3] = [0.6, 0.6, 0.6];
const FULL: &str = "c0_dc0_ddc0_ddc1_dc1_c1";
const TRANSITION_VARIANTS: [&str; 4] = [
    "c0_dc0_c1",
    "c0_dc0_dc1_c1",
    "c0_dc0_ddc0_dc1_c1",
    "c0_dc0_ddc0_ddc1_dc1_c1",
];
const FORMULATIONS: [Formulation<f64>; 3] = [
    Formulation::Continuous,
    Formulation::PointsPerPhase(5),
    Formulation::TimeStep(0.05),
];

#[test]
fn a_walking_step_is_feasible_for_every_variant_and_formulation() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    for variant in TRANSITION_VARIANTS {
        for formulation in FORMULATIONS {
            for cost in [Cost::None, Cost::Acceleration, Cost::Distance] {
                let mut p = problem(&phases, variant, formulation);
                p.cost = cost;
                let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
                assert_eq!(
                    s.status,
                    Status::Feasible,
                    "{variant} {formulation:?} {cost:?}"
                );
                assert!(s.max_violation <= s.tolerance);
                // Boundary states, contacts, kinematics: checked independently.
                assert_verified(&p, &step, &DURATIONS, &s, 1000);
                match cost {
                    Cost::None => assert_eq!(s.cost, None),
                    _ => assert!(s.cost.unwrap().is_finite()),
                }
            }
        }
    }
}

#[test]
fn pieces_split_the_curve_at_phase_boundaries() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let p = problem(&phases, FULL, Formulation::Continuous);
    let s = *solve(&p, &[0.5, 0.7, 0.6], &mut ws).unwrap();
    assert_eq!(s.status, Status::Feasible);
    assert_eq!(s.phase_count, 3);
    let total = 1.8;
    let whole = s.curve.control_points();
    for (i, (t0, t1)) in [(0.0, 0.5), (0.5, 1.2), (1.2, 1.8)].into_iter().enumerate() {
        let piece = &s.piece(i).unwrap();
        assert!((piece.t_min - t0).abs() < 1e-12 && (piece.t_max - t1).abs() < 1e-12);
        for j in 0..=10 {
            let u = j as f64 / 10.0;
            let on_piece = bezier(piece.control_points(), u);
            let on_curve = bezier(whole, (t0 + (t1 - t0) * u) / total);
            assert_close(&on_piece, &on_curve, 1e-12, 1.0, "piece vs curve");
        }
    }
    assert_eq!(s.pieces().count(), 3);
    assert!(s.piece(3).is_none());
}

#[test]
fn an_acceleration_bound_too_small_makes_the_step_infeasible_with_a_certificate() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, FULL, formulation);
        // Moving 0.15 m in 1.8 s needs |ddc| >= 4 * 0.15 / 1.8^2 ~ 0.19 m/s^2 somewhere.
        p.max_acceleration = Some(0.05);
        let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{formulation:?}");
        let cert = s.certificate.unwrap();
        assert!(cert.len >= 1 && cert.len <= 4);
        assert_certificate(&p, &DURATIONS, &s);
        assert!(cert.origins[..cert.len]
            .iter()
            .any(|o| o.kind == RowKind::Acceleration));
        // A generous bound makes it feasible again.
        p.max_acceleration = Some(10.0);
        let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible);
        assert_verified(&p, &step, &DURATIONS, &s, 1000);
    }
}

#[test]
fn a_goal_outside_the_kinematic_box_is_infeasible() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, "c0_dc0_dc1_c1", formulation);
        p.goal.c = [0.15, 0.0, 0.95]; // z <= 0.9 in every phase
        let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible);
        assert_certificate(&p, &DURATIONS, &s);
        let cert = s.certificate.unwrap();
        assert!(cert.origins[..cert.len]
            .iter()
            .all(|o| o.kind == RowKind::Kinematic));
    }
}

#[test]
fn the_continuous_formulation_is_conservative_with_respect_to_sampling() {
    // Whatever continuous accepts, sampling accepts; here a fast step only sampling accepts.
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let mut found_gap = false;
    for t in (0..=40).map(|k| 0.15 + 0.005 * k as f64) {
        let continuous = solve(
            &problem(&phases, FULL, Formulation::Continuous),
            &[t; 3],
            &mut ws,
        )
        .unwrap()
        .status;
        let sampled = solve(
            &problem(&phases, FULL, Formulation::PointsPerPhase(5)),
            &[t; 3],
            &mut ws,
        )
        .unwrap()
        .status;
        if continuous == Status::Feasible {
            assert_eq!(sampled, Status::Feasible, "T = {t}");
        }
        found_gap |= continuous == Status::Infeasible && sampled == Status::Feasible;
    }
    assert!(
        found_gap,
        "expected a duration where only the sampled formulation is feasible"
    );
}

#[test]
fn duration_search_returns_the_first_feasible_combination() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let mut p = problem(&phases, FULL, Formulation::Continuous);
    p.max_acceleration = Some(1.0);
    let candidates: [&[f64]; 3] = [&[0.1, 0.1, 0.1], &[0.6, 0.6, 0.6], &[0.8, 0.8, 0.8]];
    let (s, winner) = solve_first_feasible(&p, &candidates, &mut ws).unwrap();
    assert_eq!(winner, Some(1));
    assert_eq!(s.status, Status::Feasible);
    assert!((s.curve.t_max - 1.8).abs() < 1e-12);
    let none: [&[f64]; 1] = [&[0.1, 0.1, 0.1]];
    let (s, winner) = solve_first_feasible(&p, &none, &mut ws).unwrap();
    assert_eq!((s.status, winner), (Status::Infeasible, None));
}

#[test]
fn the_robust_margin_is_the_largest_margin_that_stays_feasible() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, FULL, formulation);
        let plain = *solve(&p, &DURATIONS, &mut ws).unwrap();
        p.cost = Cost::RobustMargin;
        let robust = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(robust.status, Status::Feasible);
        assert_eq!(robust.cost, None);
        // The kinematic box bounds the free point: the maximum exists.
        assert_eq!(robust.unbounded_margin, None);
        assert_verified(&p, &step, &DURATIONS, &robust, 1000);
        let best = robust.margin.unwrap();
        assert!(
            best > 0.0 && best >= plain.margin.unwrap() - 1e-12,
            "{best} vs {:?}",
            plain.margin
        );
        // The same LP on rows rebuilt independently, by clarabel.
        let lp = clarabel_margin(&p, &DURATIONS).unwrap().expect("bounded");
        assert!(
            (lp - best).abs() <= 1e-6,
            "{formulation:?}: kernel {best}, clarabel {lp}"
        );
        // Subtracting a margin just below the best keeps it feasible; just above does not.
        p.cost = Cost::None;
        p.margin = best * 0.999;
        assert_eq!(
            solve(&p, &DURATIONS, &mut ws).unwrap().status,
            Status::Feasible
        );
        p.margin = best * 1.001;
        let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible);
        assert_certificate(&p, &DURATIONS, &s);
    }
}

#[test]
fn every_variant_answers_the_step_with_a_checked_answer() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let mut feasible = 0;
    for v in variants_without_angular_momentum() {
        for formulation in FORMULATIONS {
            let mut p = problem(&phases, v.name(), formulation);
            p.cost = Cost::Acceleration;
            let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
            match s.status {
                Status::Feasible => {
                    assert_verified(&p, &step, &DURATIONS, &s, 500);
                    feasible += 1;
                }
                Status::Infeasible => assert_certificate(&p, &DURATIONS, &s),
                other => panic!("{} {formulation:?}: {other:?}", v.name()),
            }
        }
    }
    // Most constraint sets find the step; those that cannot (a curve forced
    // to end moving, or to do all its motion early) say so with a certificate.
    assert!(feasible >= 36, "only {feasible} of 72 feasible");
}

/// The walking step without an end position: the free point is where the
/// CoM ends. Every constraint set that starts from the initial state is
/// answered with a checked answer; stopping anywhere (the 0-step curve
/// used as a transition) finds the step with every formulation and cost.
#[test]
fn a_free_end_step_ends_at_the_free_point() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let target = [0.15, 0.0, 0.8];
    let free_end = variants_without_angular_momentum().filter(|v| {
        let c = v.info().constraints;
        !c.contains(Constraint::EndPos) && c.contains(Constraint::InitVel)
    });
    let mut feasible = 0;
    for v in free_end {
        for formulation in FORMULATIONS {
            let mut p = problem(&phases, v.name(), formulation);
            p.goal = Default::default(); // nothing of the goal is used
            for cost in [
                Cost::None,
                Cost::Distance,
                Cost::Acceleration,
                Cost::EndTarget(target),
            ] {
                p.cost = cost;
                let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
                let what = format!("{} {formulation:?} {cost:?}", v.name());
                match s.status {
                    Status::Feasible => {
                        assert_verified(&p, &step, &DURATIONS, &s, 500);
                        let end = *s.curve.control_points().last().unwrap();
                        assert_close(&end, &s.y, 1e-12, 1.0, &what);
                        feasible += 1;
                    }
                    Status::Infeasible => assert_certificate(&p, &DURATIONS, &s),
                    other => panic!("{what}: {other:?}"),
                }
                if v.name() == "c0_dc0_dc1_ddc1" {
                    assert_eq!(s.status, Status::Feasible, "{what}");
                }
            }
            if v.name() == "c0_dc0_dc1_ddc1" {
                // The end target pulls the end point towards the target:
                // closer than the feasibility answer, cost = squared distance.
                p.cost = Cost::None;
                let plain = *solve(&p, &DURATIONS, &mut ws).unwrap();
                p.cost = Cost::EndTarget(target);
                let aimed = *solve(&p, &DURATIONS, &mut ws).unwrap();
                let dist = |y: [f64; 3]| squared_distance(y, target);
                assert!(dist(aimed.y) < dist(plain.y));
                assert!((aimed.cost.unwrap() - dist(aimed.y)).abs() <= 1e-9);
            }
        }
    }
    assert!(feasible >= 12, "only {feasible} feasible free-end answers");
}

#[test]
fn a_free_end_velocity_is_met_at_the_end() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, "c0_dc0_dc1_ddc1", formulation);
        p.goal = Default::default();
        p.goal.dc = [0.1, 0.0, 0.0]; // still walking at the end
        p.cost = Cost::Acceleration;
        let s = *solve(&p, &DURATIONS, &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible);
        let report = assert_verified(&p, &step, &DURATIONS, &s, 1000);
        assert!(report.boundary <= 1e-9, "{report}");
    }
}

/// The end velocity of a curve, from its last two control points (`n / T
/// (P_n - P_{n-1})`), not from the kernel's cost.
fn end_velocity(s: &croc_kernel::problem::Solution<f64>) -> [f64; 3] {
    let piece = &s.curve;
    let points = piece.control_points();
    let n = points.len() - 1;
    let factor = n as f64 / (piece.t_max - piece.t_min);
    std::array::from_fn(|k| factor * (points[n][k] - points[n - 1][k]))
}

/// The reference's `TARGET_END_VELOCITY`: every variant whose end velocity
/// is free, in every formulation. A target the plain answer already meets
/// gives that answer back (the cost's minimiser is unique and feasible);
/// a far one pulls the end velocity towards it, and the cost is the
/// squared distance the curve itself shows.
#[test]
fn an_end_velocity_target_is_approached_where_the_end_velocity_is_free() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let free_velocity = variants_without_angular_momentum().filter(|v| {
        let c = v.info().constraints;
        !c.contains(Constraint::EndVel) && c.contains(Constraint::InitVel)
    });
    let far = [0.6, -0.2, 0.1];
    let (mut met, mut pulled) = (0, 0);
    for v in free_velocity {
        for formulation in FORMULATIONS {
            let mut p = problem(&phases, v.name(), formulation);
            if v.info().free_end() {
                p.goal = Default::default();
            }
            let what = format!("{} {formulation:?}", v.name());
            let plain = *solve(&p, &DURATIONS, &mut ws).unwrap();
            if plain.status != Status::Feasible {
                continue;
            }
            let reached = end_velocity(&plain);
            p.cost = Cost::EndVelocity(reached);
            let again = *solve(&p, &DURATIONS, &mut ws).unwrap();
            assert_eq!(again.status, Status::Feasible, "{what}");
            assert_close(&again.y, &plain.y, 1e-7, 1.0, &what);
            assert!(again.cost.unwrap() <= 1e-12, "{what}: {:?}", again.cost);
            met += 1;

            p.cost = Cost::EndVelocity(far);
            let aimed = *solve(&p, &DURATIONS, &mut ws).unwrap();
            assert_eq!(aimed.status, Status::Feasible, "{what}");
            assert_verified(&p, &step, &DURATIONS, &aimed, 500);
            let arrived = end_velocity(&aimed);
            let cost = aimed.cost.unwrap();
            assert!(
                (cost - squared_distance(arrived, far)).abs() <= 1e-9 * (1.0 + cost),
                "{what}: cost {cost} against {}",
                squared_distance(arrived, far)
            );
            assert!(
                squared_distance(arrived, far) < squared_distance(reached, far),
                "{what}"
            );
            pulled += 1;
        }
    }
    assert!(met >= 6 && pulled >= 6, "only {met} / {pulled} answers");
}

/// `Cost::FreePoint`: the feasible free point nearest the given point, in
/// every constraint set and formulation. A feasible point is its own
/// answer; a point outside is projected onto the feasible set: the same
/// point as clarabel's projection on rows rebuilt apart from the kernel,
/// with the squared distance as the cost.
#[test]
fn a_free_point_cost_answers_the_feasible_point_nearest_it() {
    let step = step();
    let phases = kernel_phases(&step);
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let (mut kept, mut projected) = (0, 0);
    for v in variants_without_angular_momentum() {
        for formulation in FORMULATIONS {
            let mut p = problem(&phases, v.name(), formulation);
            if v.info().free_end() {
                p.goal = Default::default();
            }
            let what = format!("{} {formulation:?}", v.name());
            let plain = *solve(&p, &DURATIONS, &mut ws).unwrap();
            if plain.status != Status::Feasible {
                continue;
            }
            p.cost = Cost::FreePoint(plain.y);
            let again = *solve(&p, &DURATIONS, &mut ws).unwrap();
            assert_eq!(again.status, Status::Feasible, "{what}");
            assert_close(&again.y, &plain.y, 1e-9, 1.0, &what);
            assert!(again.cost.unwrap() <= 1e-12, "{what}: {:?}", again.cost);
            kept += 1;

            // Beyond the kinematic box (z <= 0.9) and far to one side.
            let far = [plain.y[0] + 0.4, plain.y[1] - 0.6, 1.5];
            p.cost = Cost::FreePoint(far);
            let aimed = *solve(&p, &DURATIONS, &mut ws).unwrap();
            assert_eq!(aimed.status, Status::Feasible, "{what}");
            assert_verified(&p, &step, &DURATIONS, &aimed, 500);
            let cost = aimed.cost.unwrap();
            assert!(
                (cost - squared_distance(aimed.y, far)).abs() <= 1e-9 * (1.0 + cost),
                "{what}: cost {cost} against {}",
                squared_distance(aimed.y, far)
            );
            let (mut rows, mut rhs) = (Vec::new(), Vec::new());
            for r in rebuild_all(&p, &DURATIONS) {
                rows.push(r.e.to_vec());
                rhs.push(r.rhs);
            }
            let hessian: Vec<Vec<f64>> = (0..3)
                .map(|i| (0..3).map(|j| if i == j { 2.0 } else { 0.0 }).collect())
                .collect();
            let linear: Vec<f64> = far.iter().map(|v| -2.0 * v).collect();
            let (status, x) = clarabel_qp(&hessian, &linear, &rows, &rhs);
            assert_eq!(status, clarabel::solver::SolverStatus::Solved, "{what}");
            assert_close(&aimed.y, &x, 1e-6, 1.0, &format!("{what} against clarabel"));
            assert!(
                squared_distance(aimed.y, far) < squared_distance(plain.y, far),
                "{what}"
            );
            projected += 1;
        }
    }
    assert!(
        kept >= 12 && projected >= 12,
        "only {kept} / {projected} answers"
    );
}
