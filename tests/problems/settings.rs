//! Per-call solver settings: the iteration budget is a hard cap whose
//! exhaustion is a status, the tolerance is the one the answer meets, and
//! a budget that suffices changes nothing.

use croc_kernel::problem::{solve, Cost, ProblemError, Workspace};
use croc_kernel::{Settings, Status};
use croc_tests::crosscheck::random_case;
use croc_tests::rows::certificate_holds;
use croc_tests::stance::verify_answer;

#[test]
fn the_iteration_budget_is_a_hard_cap_and_enough_of_it_changes_nothing() {
    let mut rng = croc_tests::rng(811);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let (mut capped, mut margins) = (0, 0);
    // Enough cases that over 150 end on a first QP with iterations to cut.
    for index in 0..360 {
        let case = random_case(&mut rng, index);
        let phases = croc_tests::kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        if index % 4 == 0 {
            p.cost = Cost::RobustMargin;
        }
        let d = &case.durations;
        let free = *solve(&p, d, &mut ws).unwrap();
        assert!(
            matches!(free.status, Status::Feasible | Status::Infeasible),
            "case {index}: {:?}",
            free.status
        );
        // Each QP of the solve (one, or up to ten for the margin: the
        // recession test and the proximal steps) is capped separately.
        let qps = if p.cost == Cost::RobustMargin { 10 } else { 1 };
        assert!(free.iterations <= qps * Settings::<f64>::new().max_iterations);

        // Exactly the iterations used: the same answer, bit for bit.
        p.settings.max_iterations = free.iterations;
        let same = *solve(&p, d, &mut ws).unwrap();
        assert_eq!(
            same, free,
            "case {index}: a sufficient budget changed the answer"
        );

        // One fewer: no verdict, unless a later QP of the margin had slack.
        if free.iterations > 0 && qps == 1 {
            p.settings.max_iterations = free.iterations - 1;
            let short = *solve(&p, d, &mut ws).unwrap();
            assert_eq!(short.status, Status::IterationLimit, "case {index}");
            assert_eq!(short.iterations, free.iterations - 1, "case {index}");
            assert!(short.certificate.is_none(), "case {index}");
            capped += 1;
        }
        if qps == 10 && free.status == Status::Feasible {
            p.settings.max_iterations = 0;
            let none = *solve(&p, d, &mut ws).unwrap();
            if free.iterations > 0 {
                assert_eq!(none.status, Status::IterationLimit, "case {index}");
            }
            margins += 1;
        }
    }
    assert!(
        capped > 150 && margins > 20,
        "{capped} capped, {margins} margins"
    );
}

#[test]
fn the_answer_meets_the_tolerance_it_was_given() {
    let mut rng = croc_tests::rng(812);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let mut checked = 0;
    for index in 0..200 {
        let case = random_case(&mut rng, index);
        let phases = croc_tests::kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        let d = &case.durations;
        for tolerance in [1e-11, 1e-6, 1e-4] {
            p.settings.tolerance = tolerance;
            let s = *solve(&p, d, &mut ws).unwrap();
            assert_eq!(s.tolerance, tolerance);
            match s.status {
                Status::Feasible => {
                    assert!(s.max_violation <= tolerance, "case {index}");
                    // Checked against the contacts, not the kernel's rows:
                    // with the loosest tolerance the verifier's own bounds
                    // (1e-5 of the weight) still hold for these stances.
                    if tolerance <= 1e-6 {
                        verify_answer(&p, &case.phases, d, &s, 2000)
                            .unwrap_or_else(|e| panic!("case {index}: {e}"));
                    }
                }
                Status::Infeasible => {
                    certificate_holds(&p, d, &s).unwrap_or_else(|e| panic!("case {index}: {e}"));
                }
                other => panic!("case {index} at tolerance {tolerance}: {other:?}"),
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 600);
}

#[test]
fn a_tolerance_outside_its_range_is_bad_input() {
    let phases = [croc_kernel::problem::Phase::flight()];
    let mut p = croc_tests::problem(
        &phases,
        croc_kernel::problem::ProblemKind::Transition,
        "c0_c1",
    );
    let mut ws: Box<Workspace<f64, 64>> = Box::default();
    for bad in [0.0, -1e-9, 1e-13, 0.5] {
        p.settings.tolerance = bad;
        assert!(
            matches!(
                solve(&p, &[1.0], &mut ws),
                Err(ProblemError::OutOfRange {
                    field: croc_kernel::problem::Field::Tolerance,
                    ..
                })
            ),
            "{bad}"
        );
    }
    p.settings.tolerance = f64::NAN;
    assert!(solve(&p, &[1.0], &mut ws).is_err());
}
