//! The robust margin (paper Sec. V-A) never depends on an internal
//! constant: it is maximised over what the problem states (kinematics, a
//! region), matches clarabel's LP on rows rebuilt independently, and when
//! nothing bounds it the answer says so, with a direction that is checked.

use croc_kernel::problem::{
    solve, Cost, Formulation, Problem, ProblemKind, Region, RowKind, Status, Workspace,
};
use croc_tests::*;

const FORMULATIONS: [Formulation<f64>; 3] = [
    Formulation::Continuous,
    Formulation::PointsPerPhase(6),
    Formulation::TimeStep(0.1),
];

/// One foot, then both after a step ahead.
fn step() -> Vec<TestPhase> {
    vec![
        TestPhase::contacts(vec![foot([0.0, 0.0, 0.0])]),
        TestPhase::contacts(vec![foot([0.0, 0.0, 0.0]), foot([0.4, 0.0, 0.0])]),
    ]
}

/// Along `d` every rebuilt dynamic row gets slacker and no other row tighter.
fn assert_recession(p: &Problem<'_, f64>, durations: &[f64], d: [f64; 3]) {
    for r in rebuild_all(p, durations) {
        let norm = (r.e[0].powi(2) + r.e[1].powi(2) + r.e[2].powi(2)).sqrt();
        if norm < 1e-9 {
            continue;
        }
        let rate = (r.e[0] * d[0] + r.e[1] * d[1] + r.e[2] * d[2]) / norm;
        if r.origin.kind == RowKind::Dynamic {
            assert!(
                rate < 0.0,
                "{:?}: slack does not grow along {d:?}",
                r.origin
            );
        } else {
            assert!(rate <= 1e-9, "{:?}: tightens along {d:?}", r.origin);
        }
    }
}

#[test]
fn an_unbounded_margin_is_reported_with_its_direction() {
    // A one-step capture without init_vel whose stop point nothing bounds:
    // sinking makes every contact row slacker (such answers once landed
    // 99 m below the ground, on an internal box).
    let stances = step();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, ProblemKind::OneStep, "c0_dc1");
        p.formulation = formulation;
        p.cost = Cost::RobustMargin;
        let s = *solve(&p, &[0.3, 1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        let d = s.unbounded_margin.expect("nothing bounds the margin");
        assert!((d.iter().map(|v| v * v).sum::<f64>().sqrt() - 1.0).abs() < 1e-12);
        assert_recession(&p, &[0.3, 1.0], d);
        // clarabel, boxed to 1 km, finds a margin far beyond the kernel's.
        let boxed = clarabel_margin(&p, &[0.3, 1.0]).unwrap().unwrap();
        assert!(boxed > 10.0 * s.margin.unwrap(), "{boxed}");
        // The answer is the feasible point nearest the start: no constant
        // decided it.
        assert_verified(&p, &stances, &[0.3, 1.0], &s, 1000);
        assert!(
            (0..3).all(|k| (s.y[k] - p.start.c[k]).abs() < 1.0),
            "{:?}",
            s.y
        );
    }
}

#[test]
fn a_region_bounds_the_margin_and_the_maximum_matches_clarabel() {
    let stances = step();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        for region in [
            Region {
                min: [-0.3, -0.3, 0.6],
                max: [0.7, 0.3, 0.9],
            },
            Region {
                min: [-1.0, -1.0, 0.0],
                max: [1.0, 1.0, 1.5],
            },
        ] {
            let mut p = problem(&phases, ProblemKind::OneStep, "c0_dc1");
            p.formulation = formulation;
            p.cost = Cost::RobustMargin;
            p.region = Some(region);
            let s = *solve(&p, &[0.3, 1.0], &mut ws).unwrap();
            assert_eq!(s.status, Status::Feasible, "{formulation:?}");
            assert_eq!(s.unbounded_margin, None);
            let report = assert_verified(&p, &stances, &[0.3, 1.0], &s, 1000);
            assert!(report.region.value <= 1e-9);
            let lp = clarabel_margin(&p, &[0.3, 1.0]).unwrap().expect("bounded");
            let m = s.margin.unwrap();
            assert!(
                (m - lp).abs() <= 1e-6,
                "{formulation:?}: kernel {m}, clarabel {lp}"
            );
        }
    }
}

#[test]
fn kinematics_bound_the_margin_too() {
    let stances: Vec<TestPhase> = step()
        .into_iter()
        .map(|s| s.with_box([-0.7, -0.4, 0.6], [0.7, 0.4, 0.9]))
        .collect();
    let phases = kernel_phases(&stances);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&phases, ProblemKind::OneStep, "c0_dc0_dc1_ddc1");
        p.start.dc = [0.2, 0.0, 0.0];
        p.formulation = formulation;
        p.cost = Cost::RobustMargin;
        let s = *solve(&p, &[0.3, 1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        assert_eq!(s.unbounded_margin, None);
        assert_verified(&p, &stances, &[0.3, 1.0], &s, 1000);
        let lp = clarabel_margin(&p, &[0.3, 1.0]).unwrap().expect("bounded");
        assert!((s.margin.unwrap() - lp).abs() <= 1e-6);
    }
}

#[test]
fn random_margin_problems_are_bounded_by_what_they_state_or_say_so() {
    let mut rng = rng(21);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let (mut bounded, mut unbounded, mut inconclusive) = (0, 0, 0);
    for index in 0..300 {
        let case = crosscheck::random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = problem(&phases, case.kind, case.variant.name());
        p.start = case.start;
        p.goal = case.goal;
        p.formulation = case.formulation;
        p.cost = Cost::RobustMargin;
        if index % 2 == 0 {
            p.region = Some(Region {
                min: [-0.5, -0.5, 0.3],
                max: [0.8, 0.5, 1.2],
            });
        }
        let s = *solve(&p, &case.durations, &mut ws).unwrap();
        match s.status {
            Status::Feasible => {
                assert_verified(&p, &case.phases, &case.durations, &s, 100);
                match s.unbounded_margin {
                    Some(d) => {
                        assert_recession(&p, &case.durations, d);
                        unbounded += 1;
                    }
                    None => {
                        let m = s.margin.unwrap();
                        match clarabel_margin(&p, &case.durations) {
                            Ok(Some(lp)) => {
                                assert!((m - lp).abs() <= 1e-6, "case {index}: {m} vs {lp}")
                            }
                            Ok(None) => panic!("case {index}: clarabel finds it unbounded"),
                            Err(_) => inconclusive += 1,
                        }
                        bounded += 1;
                    }
                }
                // The region holds along the whole curve (the verifier
                // checked it with the rest).
            }
            Status::Infeasible => assert_certificate(&p, &case.durations, &s),
            other => panic!("case {index}: {other:?}"),
        }
    }
    eprintln!("bounded {bounded}, unbounded {unbounded}, clarabel inconclusive {inconclusive}");
    assert!(bounded > 30 && unbounded > 5, "{bounded} {unbounded}");
    assert!(inconclusive * 10 < bounded, "{inconclusive} of {bounded}");
}
