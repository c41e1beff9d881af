//! Transition problems: start state in the first phase, goal in the last.

use croc_kernel::problem::{
    solve, solve_first_feasible, Cost, Formulation, Kinematics, Phase, Problem, ProblemKind,
    RowKind, Status, Workspace, WrenchCone,
};
use croc_kernel::VariantId;
use croc_tests::*;

const G: [f64; 3] = [0.0, 0.0, -9.81];
const MASS: f64 = 50.0;
const FOOT: (f64, f64) = (0.2172, 0.138);

/// A flat-ground step: double support (both feet, approximated by the
/// rectangle spanning them), single support on the left foot, double
/// support with the right foot moved 0.15 m ahead.
struct Step {
    cones: Vec<Vec<[f64; 6]>>,
    zeros: Vec<f64>,
    kinematics: (Vec<[f64; 3]>, Vec<f64>),
}

impl Step {
    fn new() -> Step {
        let double_before = flat_foot_cone([0.0, 0.0, 0.0], FOOT.0, 0.2 + FOOT.1, 0.5);
        let left = flat_foot_cone([0.075, 0.1, 0.0], FOOT.0, FOOT.1, 0.5);
        let double_after = flat_foot_cone([0.075, 0.0, 0.0], FOOT.0 + 0.15, 0.2 + FOOT.1, 0.5);
        Step {
            zeros: vec![0.0; 9],
            cones: vec![double_before, left, double_after],
            kinematics: box_rows([-0.7, -0.4, 0.6], [0.7, 0.4, 0.9]),
        }
    }

    fn phases(&self) -> Vec<Phase<'_, f64>> {
        self.cones
            .iter()
            .map(|h| Phase {
                cone: WrenchCone {
                    h_rows: h,
                    h_rhs: &self.zeros[..h.len()],
                },
                kinematics: Some(Kinematics {
                    rows: &self.kinematics.0,
                    rhs: &self.kinematics.1,
                }),
            })
            .collect()
    }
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
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for variant in TRANSITION_VARIANTS {
        for formulation in FORMULATIONS {
            for cost in [Cost::None, Cost::Acceleration, Cost::Distance] {
                let mut p = problem(&phases, variant, formulation);
                p.cost = cost;
                let s = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
                assert_eq!(
                    s.status,
                    Status::Feasible,
                    "{variant} {formulation:?} {cost:?}"
                );
                assert!(
                    s.max_violation <= 1e-9,
                    "{variant}: violation {}",
                    s.max_violation
                );
                // Boundary states hold on the returned curve.
                let pts = s.curve.control_points();
                assert_close(&pts[0], &p.start.c, 1e-12, 1.0, "c(0)");
                assert_close(pts.last().unwrap(), &p.goal.c, 1e-12, 1.0, "c(T)");
                if formulation == Formulation::Continuous {
                    // The conservative guarantee, sampled: every t satisfies every row.
                    let worst = sampled_violation(&s, &phases, MASS, G, 1000);
                    assert!(
                        worst <= 1e-9,
                        "{variant} {cost:?}: sampled violation {worst}"
                    );
                }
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
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let p = problem(&phases, "c0_dc0_ddc0_ddc1_dc1_c1", Formulation::Continuous);
    let s = solve(&p, &[0.5, 0.7, 0.6], &mut ws).unwrap();
    assert_eq!(s.phase_count, 3);
    let total = 1.8;
    let whole = s.curve.control_points();
    for (i, (t0, t1)) in [(0.0, 0.5), (0.5, 1.2), (1.2, 1.8)].into_iter().enumerate() {
        let piece = &s.pieces[i];
        assert!((piece.t_min - t0).abs() < 1e-12 && (piece.t_max - t1).abs() < 1e-12);
        for j in 0..=10 {
            let u = j as f64 / 10.0;
            let on_piece = bezier(piece.control_points(), u);
            let on_curve = bezier(whole, (t0 + (t1 - t0) * u) / total);
            assert_close(&on_piece, &on_curve, 1e-12, 1.0, "piece vs curve");
        }
    }
}

#[test]
fn an_acceleration_bound_too_small_makes_the_step_infeasible_with_a_certificate() {
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, "c0_dc0_ddc0_ddc1_dc1_c1", formulation);
        // Moving 0.15 m in 1.8 s needs |ddc| >= 4 * 0.15 / 1.8^2 ~ 0.19 m/s^2 somewhere.
        p.max_acceleration = Some(0.05);
        let s = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{formulation:?}");
        let cert = s.certificate.unwrap();
        assert!(cert.len >= 1 && cert.len <= 4);
        assert!(cert.residual <= 1e-9 && cert.gap < -1e-9, "{cert:?}");
        // Recheck it on the assembled rows, independently of the kernel's own numbers.
        let mut combo = [0.0; 3];
        let mut gap = 0.0;
        for k in 0..cert.len {
            let (j, u) = (cert.rows[k], cert.weights[k]);
            assert!(u >= 0.0);
            for (c, e) in combo.iter_mut().zip(ws.rows()[j]) {
                *c += u * e;
            }
            gap += u * ws.rhs()[j];
        }
        assert!(max_abs(combo) <= 1e-9 && gap < -1e-9, "{combo:?} {gap}");
        assert!(cert.origins[..cert.len]
            .iter()
            .any(|o| o.kind == RowKind::Acceleration));
        // A generous bound makes it feasible again.
        p.max_acceleration = Some(10.0);
        assert_eq!(
            solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap().status,
            Status::Feasible
        );
    }
}

#[test]
fn a_goal_outside_the_kinematic_box_is_infeasible() {
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let mut p = problem(&phases, "c0_dc0_dc1_c1", Formulation::Continuous);
    p.goal.c = [0.15, 0.0, 0.95]; // z <= 0.9 in every phase
    let s = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
    assert_eq!(s.status, Status::Infeasible);
}

#[test]
fn the_continuous_formulation_is_conservative_with_respect_to_sampling() {
    // Whatever continuous accepts, sampling accepts; here a fast step only sampling accepts.
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let mut found_gap = false;
    for t in (0..=40).map(|k| 0.2 + 0.0025 * k as f64) {
        let continuous = solve(
            &problem(&phases, "c0_dc0_ddc0_ddc1_dc1_c1", Formulation::Continuous),
            &[t; 3],
            &mut ws,
        )
        .unwrap()
        .status;
        let sampled = solve(
            &problem(
                &phases,
                "c0_dc0_ddc0_ddc1_dc1_c1",
                Formulation::PointsPerPhase(5),
            ),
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
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let mut p = problem(&phases, "c0_dc0_ddc0_ddc1_dc1_c1", Formulation::Continuous);
    p.max_acceleration = Some(0.5);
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
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, "c0_dc0_ddc0_ddc1_dc1_c1", formulation);
        let plain = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
        p.cost = Cost::RobustMargin;
        let robust = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
        assert_eq!(robust.status, Status::Feasible);
        assert_eq!(robust.cost, None);
        let best = robust.margin.unwrap();
        assert!(
            best > 0.0 && best >= plain.margin.unwrap() - 1e-12,
            "{best} vs {:?}",
            plain.margin
        );

        // Independent check: the same LP (max t s.t. E y + t d <= e) by clarabel.
        let rows: Vec<Vec<f64>> = ws
            .rows()
            .iter()
            .zip(ws.origins())
            .map(|(r, o)| {
                vec![
                    r[0],
                    r[1],
                    r[2],
                    if o.kind == RowKind::Dynamic { 1.0 } else { 0.0 },
                ]
            })
            .collect();
        let zero = vec![vec![0.0; 4]; 4];
        let (status, x) = clarabel_qp(&zero, &[0.0, 0.0, 0.0, -1.0], &rows, ws.rhs());
        assert_eq!(status, clarabel::solver::SolverStatus::Solved);
        assert!(
            (x[3] - best).abs() <= 1e-6,
            "{formulation:?}: kernel {best}, clarabel {}",
            x[3]
        );

        // Subtracting a margin just below the best keeps it feasible; just above does not.
        p.cost = Cost::None;
        p.margin = best * 0.999;
        assert_eq!(
            solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap().status,
            Status::Feasible
        );
        p.margin = best * 1.001;
        assert_eq!(
            solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap().status,
            Status::Infeasible
        );
    }
}

#[test]
fn every_transition_variant_solves_the_step() {
    let step = Step::new();
    let phases = step.phases();
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let fitting: Vec<VariantId> = VariantId::ALL
        .into_iter()
        .filter(|v| !v.info().free_end())
        .collect();
    assert_eq!(fitting.len(), 12);
    let mut feasible = 0;
    for v in fitting {
        for formulation in FORMULATIONS {
            let mut p = problem(&phases, v.name(), formulation);
            p.cost = Cost::Acceleration;
            let s = solve(&p, &[0.6, 0.6, 0.6], &mut ws).unwrap();
            match s.status {
                Status::Feasible => {
                    if formulation == Formulation::Continuous {
                        let worst = sampled_violation(&s, &phases, MASS, G, 1000);
                        assert!(worst <= 1e-9, "{}: sampled violation {worst}", v.name());
                    }
                }
                Status::Infeasible => {
                    let cert = s.certificate.unwrap();
                    assert!(cert.residual <= s.tolerance && cert.gap < -s.tolerance);
                }
                other => panic!("{}: {other:?}", v.name()),
            }
            feasible += usize::from(s.status == Status::Feasible);
        }
    }
    // Most constraint sets find the step; those that cannot (a curve forced
    // to end moving, or to do all its motion early) say so with a certificate.
    assert!(feasible >= 24, "only {feasible} of 36 feasible");
}
