//! Warm starts (`Settings::warm_start`): a solve that starts from the rows
//! active at a neighbouring problem's answer gives the cold solve's
//! verdict and free point, to rounding, on random physical problems of
//! every kind, variant and formulation (the cross-check's generator);
//! each warm answer is checked on its own too (the verifier on a feasible
//! curve, the certificate on rebuilt rows), and searches over durations
//! pick the same winner.

use croc_kernel::problem::{
    solve, solve_best, solve_first_feasible, ActiveRows, Problem, Settings, Solution, Status,
    Workspace,
};
use croc_tests::crosscheck::random_case;
use croc_tests::{certificate_holds, kernel_phases, rng, verify_answer, TestPhase};

type Ws = Box<Workspace<f64, 16384>>;

/// `p` with warm starts on.
fn with_warm_start<'a>(p: &Problem<'a, f64>) -> Problem<'a, f64> {
    Problem {
        settings: Settings {
            warm_start: true,
            ..p.settings
        },
        ..*p
    }
}

/// The warm answer agrees with the cold one: the same status, `y` within
/// rounding of the problem's scale, and checked on its own.
fn agrees(
    what: &str,
    p: &Problem<'_, f64>,
    phases: &[TestPhase],
    durations: &[f64],
    cold: &Solution<f64>,
    warm: &Solution<f64>,
) {
    assert_eq!(cold.status, warm.status, "{what}: the verdict");
    match warm.status {
        Status::Feasible => {
            let close =
                (0..3).all(|k| (cold.y[k] - warm.y[k]).abs() <= 1e-7 * (1.0 + cold.y[k].abs()));
            assert!(close, "{what}: y {:?} warm, {:?} cold", warm.y, cold.y);
            if let Err(e) = verify_answer(p, phases, durations, warm, 50) {
                panic!("{what}: {e}");
            }
        }
        Status::Infeasible => {
            if let Err(e) = certificate_holds(p, durations, warm) {
                panic!("{what}: {e}");
            }
        }
        other => panic!("{what}: {other:?}"),
    }
}

#[test]
fn a_warm_start_gives_the_cold_answer() {
    let mut rng = rng(34);
    let (mut cold_ws, mut warm_ws): (Ws, Ws) = (Box::default(), Box::default());
    let (mut with_rows, mut feasible, mut infeasible) = (0, 0, 0);
    for index in 0..600 {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let warm_p = with_warm_start(&p);
        let d = &case.durations;
        let what = format!(
            "case {index} ({:?} {} {:?})",
            case.kind,
            case.variant.name(),
            case.formulation
        );
        let cold = *solve(&p, d, &mut cold_ws).unwrap();
        // From the last case's answer (an unrelated problem: its rows
        // found by origin, or not at all), from the same problem's (found
        // by index), and from a neighbour's: every duration 8% longer (by
        // origin when the sampled formulations lay their rows out
        // otherwise).
        let unrelated = *solve(&warm_p, d, &mut warm_ws).unwrap();
        agrees(
            &format!("{what}, from another problem"),
            &p,
            &case.phases,
            d,
            &cold,
            &unrelated,
        );
        solve(&p, d, &mut warm_ws).unwrap();
        let again = *solve(&warm_p, d, &mut warm_ws).unwrap();
        agrees(
            &format!("{what}, again"),
            &p,
            &case.phases,
            d,
            &cold,
            &again,
        );
        let longer: Vec<f64> = d.iter().map(|v| v * 1.08).collect();
        solve(&p, &longer, &mut warm_ws).unwrap();
        let from_neighbour = *solve(&warm_p, d, &mut warm_ws).unwrap();
        agrees(
            &format!("{what}, from a neighbour"),
            &p,
            &case.phases,
            d,
            &cold,
            &from_neighbour,
        );
        if !cold_ws.active().is_empty() {
            with_rows += 1;
        }
        match cold.status {
            Status::Feasible => feasible += 1,
            _ => infeasible += 1,
        }
    }
    assert!(
        feasible > 100 && infeasible > 100,
        "{feasible} feasible, {infeasible} infeasible"
    );
    assert!(
        with_rows > 100,
        "the warm starts had rows to start from: {with_rows}"
    );
}

#[test]
fn a_warm_start_from_another_workspace_or_none_is_the_same_answer() {
    let mut rng = rng(35);
    let (mut a, mut b): (Ws, Ws) = (Box::default(), Box::default());
    for index in 0..100 {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let d = &case.durations;
        let cold = *solve(&p, d, &mut a).unwrap();
        let active = *a.active();
        assert!(active.len() <= 3, "one active row per unknown at most");
        b.warm_start(active);
        let moved = *solve(&with_warm_start(&p), d, &mut b).unwrap();
        agrees(
            &format!("case {index}, moved"),
            &p,
            &case.phases,
            d,
            &cold,
            &moved,
        );
        // An empty warm start is a cold start, bit for bit.
        b.warm_start(ActiveRows::EMPTY);
        let none = *solve(&with_warm_start(&p), d, &mut b).unwrap();
        assert_eq!(none.y, cold.y, "case {index}");
        assert_eq!(none.iterations, cold.iterations, "case {index}");
    }
}

#[test]
fn searches_over_durations_pick_the_same_winner_warm() {
    let mut rng = rng(36);
    let (mut cold_ws, mut warm_ws): (Ws, Ws) = (Box::default(), Box::default());
    for index in 0..150 {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let warm_p = with_warm_start(&p);
        // The paper's five candidates: the durations scaled.
        let sets: Vec<Vec<f64>> = [0.6, 0.8, 1.0, 1.25, 1.5]
            .iter()
            .map(|k| case.durations.iter().map(|v| v * k).collect())
            .collect();
        let candidates: Vec<&[f64]> = sets.iter().map(Vec::as_slice).collect();
        let (cold, cold_won) = solve_best(&p, &candidates, &mut cold_ws).unwrap();
        let cold = *cold;
        let (warm, warm_won) = solve_best(&warm_p, &candidates, &mut warm_ws).unwrap();
        let warm = *warm;
        assert_eq!(cold_won, warm_won, "case {index}: the best");
        if let Some(i) = cold_won {
            agrees(
                &format!("case {index}, best"),
                &p,
                &case.phases,
                &sets[i],
                &cold,
                &warm,
            );
        }
        let (_, cold_first) = solve_first_feasible(&p, &candidates, &mut cold_ws).unwrap();
        let (_, warm_first) = solve_first_feasible(&warm_p, &candidates, &mut warm_ws).unwrap();
        assert_eq!(cold_first, warm_first, "case {index}: the first feasible");
    }
}
