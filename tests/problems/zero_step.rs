//! 0-step capturability: one phase, the robot must come to rest (dc = ddc
//! = 0) anywhere, using the at-rest curve `c0_dc0_dc1_ddc1`.

use croc_kernel::problem::{
    solve, Cost, Formulation, Phase, Problem, ProblemError, ProblemKind, Status, Workspace,
};
use croc_kernel::{Constraint, VariantId};
use croc_tests::*;

/// One flat foot under the CoM; its cone computed by the kernel.
fn stance() -> Vec<TestPhase> {
    vec![TestPhase::contacts(vec![croc_tests::foot([0.0, 0.0, 0.0])])]
}

fn problem<'a>(
    phases: &'a [Phase<'a, f64>],
    speed: f64,
    formulation: Formulation<f64>,
) -> Problem<'a, f64> {
    let mut p = croc_tests::problem(phases, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
    p.start.dc = [speed, 0.0, 0.0];
    p.formulation = formulation;
    p.cost = Cost::Distance;
    p
}

#[test]
fn a_slow_robot_is_capturable_and_stops_at_rest() {
    let stance = stance();
    let phases = kernel_phases(&stance);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    for formulation in [Formulation::Continuous, Formulation::PointsPerPhase(10)] {
        let mut p = problem(&phases, 0.1, formulation);
        p.cost = Cost::Acceleration;
        let s = *solve(&p, &[1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        let pts = s.curve.control_points();
        let n = pts.len() - 1;
        // At rest at the free end point y: P2 = P3 = P4 = y.
        for point in &pts[2..=n] {
            assert_close(point, &s.y, 1e-12, 1.0, "at-rest end");
        }
        assert_close(&pts[0], &p.start.c, 1e-12, 1.0, "c(0)");
        let dp = derivative(pts, 1.0);
        assert_close(&dp[0], &p.start.dc, 1e-12, 1.0, "dc(0)");
        // The smoothest stop is in front of where it started, over the foot.
        assert!(s.y[0] > 0.0 && s.y[0] < 0.11, "{:?}", s.y);
        assert_verified(&p, &stance, &[1.0], &s, 1000);
    }
}

#[test]
fn a_fast_robot_is_not_capturable() {
    let stance = stance();
    let phases = kernel_phases(&stance);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    for formulation in [
        Formulation::Continuous,
        Formulation::PointsPerPhase(10),
        Formulation::TimeStep(0.05),
    ] {
        for duration in [0.3, 0.6, 1.0, 2.0] {
            let p = problem(&phases, 3.0, formulation);
            let s = *solve(&p, &[duration], &mut ws).unwrap();
            assert_eq!(
                s.status,
                Status::Infeasible,
                "{formulation:?} T = {duration}"
            );
            assert_certificate(&p, &[duration], &s);
        }
    }
}

#[test]
fn capturability_needs_one_phase_and_an_at_rest_variant() {
    let stance = stance();
    let phase = stance[0].phase();
    let two = [phase, phase];
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    assert_eq!(
        solve(
            &problem(&two, 0.1, Formulation::Continuous),
            &[0.5, 0.5],
            &mut ws
        )
        .unwrap_err(),
        ProblemError::PhaseCount {
            kind: ProblemKind::ZeroStep,
            expected: 1,
            found: 2
        }
    );
    let one = [phase];
    // The constraint at fault is named, and whether it is missing or extra.
    for (variant, constraint, missing) in [
        ("c0_dc0_dc1_c1", Constraint::EndPos, false),
        ("c0_dc0", Constraint::EndVel, true),
        ("c0_dc0_ddc1", Constraint::EndVel, true),
    ] {
        let mut p = problem(&one, 0.1, Formulation::Continuous);
        p.variant = VariantId::from_name(variant).unwrap();
        let e = solve(&p, &[1.0], &mut ws).unwrap_err();
        assert_eq!(
            e,
            ProblemError::VariantMismatch {
                kind: ProblemKind::ZeroStep,
                constraint,
                missing
            },
            "{variant}"
        );
        assert!(e.to_string().contains(constraint.name()), "{e}");
    }
}

#[test]
fn the_distance_cost_stops_nearest_the_start() {
    let stance = stance();
    let phases = kernel_phases(&stance);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let p = problem(&phases, 0.1, Formulation::Continuous);
    let s = *solve(&p, &[1.0], &mut ws).unwrap();
    assert_eq!(s.status, Status::Feasible);
    assert_verified(&p, &stance, &[1.0], &s, 1000);
    // Slow enough to come back: the minimiser of |y - c0|^2 is c0 itself.
    assert_close(&s.y, &[0.0, 0.0, 0.8], 1e-12, 1.0, "y");
    assert!(s.cost.unwrap().abs() < 1e-20);
}

#[test]
fn every_at_rest_variant_captures_a_slow_robot() {
    let stance = stance();
    let phases = kernel_phases(&stance);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let stopping: Vec<VariantId> = variants_without_angular_momentum()
        .filter(|v| {
            v.info().free_end()
                && v.info()
                    .constraints
                    .contains(croc_kernel::Constraint::EndVel)
        })
        .collect();
    // Six without jerk constraints, three with one.
    assert_eq!(stopping.len(), 9);
    for v in stopping {
        for formulation in [Formulation::Continuous, Formulation::PointsPerPhase(10)] {
            let mut p = problem(&phases, 0.1, formulation);
            p.variant = v;
            let slow = *solve(&p, &[1.0], &mut ws).unwrap();
            assert_eq!(
                slow.status,
                Status::Feasible,
                "{} {formulation:?}",
                v.name()
            );
            assert_verified(&p, &stance, &[1.0], &slow, 1000);
            p.start.dc = [3.0, 0.0, 0.0];
            let fast = *solve(&p, &[1.0], &mut ws).unwrap();
            // Without init_vel the curve ignores the start velocity: only the others must fail.
            if v.info()
                .constraints
                .contains(croc_kernel::Constraint::InitVel)
            {
                assert_eq!(
                    fast.status,
                    Status::Infeasible,
                    "{} {formulation:?}",
                    v.name()
                );
                assert_certificate(&p, &[1.0], &fast);
            }
        }
    }
}
