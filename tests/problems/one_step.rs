//! 1-step capturability: the current contacts, then one contact created
//! ahead; the robot must come to rest anywhere in the second phase.

use croc_kernel::problem::{
    solve, Cost, Formulation, Phase, Problem, ProblemKind, Status, Workspace,
};
use croc_tests::*;

/// Standing on one foot, then on both after stepping 0.4 m ahead; the
/// cones computed by the kernel from the feet.
fn stances() -> Vec<TestPhase> {
    vec![
        TestPhase::contacts(vec![foot([0.0, 0.0, 0.0])]),
        TestPhase::contacts(vec![foot([0.0, 0.0, 0.0]), foot([0.4, 0.0, 0.0])]),
    ]
}

fn problem<'a>(phases: &'a [Phase<'a, f64>], kind: ProblemKind, speed: f64) -> Problem<'a, f64> {
    let mut p = croc_tests::problem(phases, kind, "c0_dc0_dc1_ddc1");
    p.start.dc = [speed, 0.0, 0.0];
    p.cost = Cost::Acceleration;
    p
}

#[test]
fn a_step_captures_what_standing_cannot() {
    let stances = stances();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let speed = 0.5;
    // Standing on the first foot only: not capturable for any of these durations.
    for t in [0.5, 1.0, 1.5, 2.0] {
        let zero = solve(
            &problem(&phases[..1], ProblemKind::ZeroStep, speed),
            &[t],
            &mut ws,
        )
        .unwrap();
        assert_eq!(zero.status, Status::Infeasible, "0-step, T = {t}");
    }
    // With the step: capturable.
    let s = solve(
        &problem(&phases, ProblemKind::OneStep, speed),
        &[0.2, 1.0],
        &mut ws,
    )
    .unwrap();
    assert_eq!(s.status, Status::Feasible);
    assert!(s.cost.unwrap() > 0.0);
    let p = problem(&phases, ProblemKind::OneStep, speed);
    assert_verified(&p, &stances, &[0.2, 1.0], s, 1000);
    // It comes to rest beyond the first foot, over the new support.
    assert!(s.y[0] > 0.11 && s.y[0] < 0.51, "{:?}", s.y);
    let pts = s.curve.control_points();
    assert_close(&pts[pts.len() - 2], &s.y, 1e-12, 1.0, "end velocity zero");
}

#[test]
fn too_fast_even_for_one_step() {
    let stances = stances();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    for durations in [[0.3, 1.2], [0.5, 1.0], [0.2, 2.0]] {
        let p = problem(&phases, ProblemKind::OneStep, 4.0);
        let s = *solve(&p, &durations, &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{durations:?}");
        assert_certificate(&p, &durations, &s);
    }
}

#[test]
fn every_at_rest_variant_gives_a_checked_answer() {
    let stances = stances();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let mut feasible = 0;
    for v in variants_without_angular_momentum().filter(|v| {
        v.info().free_end()
            && v.info()
                .constraints
                .contains(croc_kernel::Constraint::EndVel)
    }) {
        for formulation in [Formulation::Continuous, Formulation::PointsPerPhase(6)] {
            let mut p = problem(&phases, ProblemKind::OneStep, 0.5);
            p.variant = v;
            p.formulation = formulation;
            let s = *solve(&p, &[0.2, 1.0], &mut ws).unwrap();
            match s.status {
                Status::Feasible => {
                    feasible += 1;
                    assert_verified(&p, &stances, &[0.2, 1.0], &s, 1000);
                }
                Status::Infeasible => assert_certificate(&p, &[0.2, 1.0], &s),
                other => panic!("{}: {other:?}", v.name()),
            }
        }
    }
    assert!(feasible >= 6, "{feasible} of 12");
}
