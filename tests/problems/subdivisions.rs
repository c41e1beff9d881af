//! The continuous formulation on `k` sub-pieces per phase
//! (`Formulation::Subdivided`) and with its wrench elevated by `r` degrees
//! (`Formulation::Elevated`), on random physical problems of every kind:
//! one sub-piece is the continuous formulation exactly; more accept at
//! least what fewer accept (a sub-piece's control points are convex
//! combinations of its parent's); every feasible answer holds at dense
//! samples of the contacts' own generators (the independent verifier);
//! the rows grow `k`-fold; and the same for elevation (an elevated
//! curve's control points are convex combinations of the original's, so
//! more degrees accept at least what fewer accept). (Against clarabel on independently rebuilt rows,
//! subdivided cases run in `crosscheck/problems.rs` with the others.)

use croc_kernel::problem::{rows_needed, solve, Formulation, Status, Workspace};
use croc_tests::crosscheck::random_case;
use croc_tests::{kernel_phases, rng, verify_answer};

const CASES: usize = 300;

#[test]
fn one_sub_piece_is_the_continuous_formulation_exactly() {
    let mut rng = rng(0x5b1);
    let mut ws: Box<Workspace<f64, 32768>> = Box::default();
    for index in 0..CASES {
        let mut case = random_case(&mut rng, index);
        case.formulation = Formulation::Continuous;
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let continuous = *solve(&p, &case.durations, &mut ws).unwrap();
        let rows: Vec<[f64; 3]> = ws.rows().collect();
        let mut q = p;
        q.formulation = Formulation::Subdivided(1);
        let one = *solve(&q, &case.durations, &mut ws).unwrap();
        assert_eq!(one, continuous, "case {index}");
        assert_eq!(ws.rows().collect::<Vec<_>>(), rows, "case {index}");
    }
}

#[test]
fn more_sub_pieces_accept_at_least_what_fewer_accept_and_every_answer_holds() {
    let mut rng = rng(0x5b2);
    let mut ws: Box<Workspace<f64, 32768>> = Box::default();
    let (mut feasible, mut gained, mut skipped) = ([0usize; 4], 0, 0);
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        p.formulation = Formulation::Subdivided(8);
        if rows_needed(&p, &case.durations) > 32768 {
            // Large cones (an inclined contact: over a hundred facets) at
            // eight sub-pieces: past this test's workspace.
            skipped += 1;
            continue;
        }
        let mut previous: Option<Status> = None;
        for (slot, k) in [1usize, 2, 4, 8].into_iter().enumerate() {
            p.formulation = Formulation::Subdivided(k);
            let needed = rows_needed(&p, &case.durations);
            let mut one = p;
            one.formulation = Formulation::Continuous;
            assert_eq!(
                needed,
                k * rows_needed(&one, &case.durations),
                "case {index}, k = {k}"
            );
            let s = *solve(&p, &case.durations, &mut ws).unwrap();
            if s.status == Status::Feasible {
                feasible[slot] += 1;
                verify_answer(&p, &case.phases, &case.durations, &s, 400)
                    .unwrap_or_else(|e| panic!("case {index}, k = {k}: {e}"));
                if previous == Some(Status::Infeasible) && k == 8 {
                    gained += 1;
                }
            } else if s.status == Status::Infeasible {
                // What fewer sub-pieces accepted, more accept too.
                assert_ne!(
                    previous,
                    Some(Status::Feasible),
                    "case {index}, k = {k}: lost a feasible case"
                );
                assert!(s.certificate.is_some(), "case {index}, k = {k}");
            }
            previous = Some(s.status);
        }
    }
    println!(
        "feasible with 1, 2, 4, 8 sub-pieces per phase: {feasible:?}; \
         first at 8: {gained}; skipped (too many rows): {skipped}"
    );
    assert!(skipped < CASES / 4, "{skipped} cases skipped");
    assert!(feasible.windows(2).all(|w| w[0] <= w[1]), "{feasible:?}");
    // The formulation is less conservative in these cases, not only no more.
    assert!(feasible[3] > feasible[0], "{feasible:?}");
}

#[test]
fn more_degrees_of_elevation_accept_at_least_what_fewer_accept_and_every_answer_holds() {
    let mut rng = rng(0x5b2);
    let mut ws: Box<Workspace<f64, 32768>> = Box::default();
    let mut feasible = [0usize; 4];
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        let mut previous: Option<Status> = None;
        for (slot, r) in [0usize, 1, 2, 4].into_iter().enumerate() {
            p.formulation = if r == 0 {
                Formulation::Continuous
            } else {
                Formulation::Elevated(r)
            };
            let s = *solve(&p, &case.durations, &mut ws).unwrap();
            if s.status == Status::Feasible {
                feasible[slot] += 1;
                verify_answer(&p, &case.phases, &case.durations, &s, 400)
                    .unwrap_or_else(|e| panic!("case {index}, r = {r}: {e}"));
            } else if s.status == Status::Infeasible {
                assert_ne!(
                    previous,
                    Some(Status::Feasible),
                    "case {index}, r = {r}: lost a feasible case"
                );
                assert!(s.certificate.is_some(), "case {index}, r = {r}");
            }
            previous = Some(s.status);
        }
    }
    println!("feasible with the wrench elevated by 0, 1, 2, 4 degrees: {feasible:?}");
    assert!(feasible.windows(2).all(|w| w[0] <= w[1]), "{feasible:?}");
}
