//! Adaptive refinement (`Formulation::Adaptive`) on random physical
//! problems of every kind, the same 300 as `subdivisions.rs`: its first
//! round is the continuous formulation, so whatever that accepts it
//! accepts with the same answer; every feasible answer holds at dense
//! samples of the contacts' own generators; every infeasible one carries a
//! certificate that holds on rows rebuilt here, independently, at the
//! samples the plan names; it never contradicts eight uniform sub-pieces
//! (proved feasible there means feasible, which the samples cannot refute);
//! and it decides the cases the continuous formulation cannot, at fewer
//! rows than uniform subdivision.

use croc_kernel::problem::{rows_needed, solve, Formulation, Plan, Status, Workspace};
use croc_tests::crosscheck::random_case;
use croc_tests::rows::certificate_holds_at;
use croc_tests::{kernel_phases, rng, verify_answer};

const CASES: usize = 300;
const ROWS: usize = 32768;

/// The sample times (fractions of the whole curve) of each phase's rows
/// in an adaptive solve's last sampled round: every piece's Greville
/// abscissae `a + (b - a) j / d`, recomputed from the plan's dyadic spans.
fn plan_samples(plan: &Plan, durations: &[f64], d: usize) -> Vec<Vec<f64>> {
    let total: f64 = durations.iter().sum();
    (0..durations.len())
        .map(|phase| {
            let from = durations[..phase].iter().sum::<f64>() / total;
            let to = durations[..=phase].iter().sum::<f64>() / total;
            let mut times = Vec::new();
            for piece in plan.in_phase(phase) {
                let parts = (1u32 << piece.level) as f64;
                let a = from + (to - from) * piece.index as f64 / parts;
                let b = from + (to - from) * (piece.index as f64 + 1.0) / parts;
                times.extend((0..=d).map(|j| a + (b - a) * j as f64 / d as f64));
            }
            times
        })
        .collect()
}

#[test]
fn adaptive_refinement_decides_with_a_proof_either_way() {
    let mut rng = rng(0x5b2);
    let mut ws: Box<Workspace<f64, ROWS>> = Box::default();
    let adaptive = Formulation::Adaptive {
        max_rows: ROWS,
        max_rounds: 16,
    };
    let (mut continuous_feasible, mut eight_feasible) = (0, 0);
    let (mut feasible, mut infeasible, mut undecided, mut skipped) = (0, 0, 0, 0);
    let (mut gained, mut adaptive_rows, mut eight_rows) = (0, 0, 0);
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        p.formulation = Formulation::Subdivided(8);
        if rows_needed(&p, &case.durations) > ROWS {
            skipped += 1;
            continue;
        }
        let eight = *solve(&p, &case.durations, &mut ws).unwrap();
        p.formulation = Formulation::Continuous;
        let continuous = *solve(&p, &case.durations, &mut ws).unwrap();
        p.formulation = adaptive;
        let s = *solve(&p, &case.durations, &mut ws).unwrap();
        let r = s
            .refinement
            .unwrap_or_else(|| panic!("case {index}: no refinement report"));
        let what = format!("case {index} ({r:?})");
        continuous_feasible += usize::from(continuous.status == Status::Feasible);
        eight_feasible += usize::from(eight.status == Status::Feasible);
        match s.status {
            Status::Feasible => {
                feasible += 1;
                verify_answer(&p, &case.phases, &case.durations, &s, 400)
                    .unwrap_or_else(|e| panic!("{what}: {e}"));
                if continuous.status == Status::Feasible {
                    // Round one is the continuous formulation, row for row.
                    assert_eq!(r.rounds, 1, "{what}");
                    assert_eq!(s.y, continuous.y, "{what}");
                    assert_eq!(s.rows, continuous.rows, "{what}");
                } else {
                    gained += 1;
                    adaptive_rows += r.sufficient_rows;
                    if eight.status == Status::Feasible {
                        eight_rows += eight.rows;
                    }
                }
            }
            Status::Infeasible => {
                infeasible += 1;
                let d = p.variant.info().wrench_degree.max(1);
                let samples = plan_samples(ws.plan(), &case.durations, d);
                certificate_holds_at(&p, &case.durations, &s, Some(&samples))
                    .unwrap_or_else(|e| panic!("{what}: {e}"));
                assert_ne!(
                    eight.status,
                    Status::Feasible,
                    "{what}: refuted what eight sub-pieces proved"
                );
            }
            Status::Undecided => {
                undecided += 1;
                assert!(s.certificate.is_none(), "{what}");
                assert!(
                    s.max_violation <= s.tolerance,
                    "{what}: not feasible at the samples"
                );
            }
            other => panic!("{what}: {other:?}"),
        }
        if continuous.status == Status::Feasible {
            assert_eq!(s.status, Status::Feasible, "{what}");
        }
    }
    println!(
        "of {} cases: adaptive {feasible} feasible, {infeasible} infeasible, {undecided} \
         undecided; continuous {continuous_feasible} feasible, eight sub-pieces {eight_feasible}; \
         {gained} gained over continuous with {adaptive_rows} rows in all (eight sub-pieces: \
         {eight_rows} on those it also accepts); skipped {skipped}",
        CASES - skipped
    );
    assert!(skipped < CASES / 4, "{skipped} cases skipped");
    // It decides more than the continuous formulation accepts, and at
    // least what eight uniform sub-pieces accept.
    assert!(gained > 0, "nothing gained over the continuous formulation");
    assert!(feasible >= eight_feasible, "{feasible} < {eight_feasible}");
    assert!(undecided * 20 <= CASES - skipped, "{undecided} undecided");
}

#[test]
fn a_spent_budget_is_undecided_not_a_verdict() {
    // One round, one piece a phase: whatever the continuous formulation
    // cannot prove and the samples cannot refute stays undecided.
    let mut rng = rng(0x5b2);
    let mut ws: Box<Workspace<f64, ROWS>> = Box::default();
    let mut seen = 0;
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        p.formulation = Formulation::Continuous;
        if rows_needed(&p, &case.durations) > ROWS / 8 {
            continue;
        }
        let continuous = *solve(&p, &case.durations, &mut ws).unwrap();
        p.formulation = Formulation::Adaptive {
            max_rows: ROWS,
            max_rounds: 1,
        };
        let one = *solve(&p, &case.durations, &mut ws).unwrap();
        let r = one.refinement.unwrap();
        assert_eq!((r.rounds, r.pieces), (1, case.phases.len()), "case {index}");
        if continuous.status == Status::Infeasible && one.status == Status::Undecided {
            seen += 1;
            assert!(r.necessary_rows > 0, "case {index}");
            // A row budget below the next round's needs stops it the same way.
            p.formulation = Formulation::Adaptive {
                max_rows: r.necessary_rows,
                max_rounds: 16,
            };
            let tight = *solve(&p, &case.durations, &mut ws).unwrap();
            assert_eq!(tight.status, Status::Undecided, "case {index}");
            assert_eq!(tight.refinement.unwrap().rounds, 1, "case {index}");
        }
    }
    assert!(seen > 0, "no case was undecided after one round");
}

/// The row budget bounds the rows a round assembles, not an upper bound on
/// them (which counts rows the assembly drops, at the curve's fixed ends).
/// With `max_rows` one below the rows of the round that proved feasibility
/// the answer is undecided, never another verdict, and it is the answer of
/// the round before, rows and all, as a round count stopping there gives;
/// with the rows of the whole refinement's largest round, the same answer.
#[test]
fn the_row_budget_is_the_rows_a_round_assembles() {
    let mut rng = rng(0x5b3);
    let mut ws: Box<Workspace<f64, ROWS>> = Box::default();
    let (mut checked, mut exact) = (0, 0);
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        p.formulation = Formulation::Continuous;
        if rows_needed(&p, &case.durations) > ROWS / 8 {
            continue;
        }
        p.formulation = Formulation::Adaptive {
            max_rows: ROWS,
            max_rounds: 16,
        };
        let full = *solve(&p, &case.durations, &mut ws).unwrap();
        let r = full.refinement.unwrap();
        if full.status != Status::Feasible || r.rounds < 2 {
            continue;
        }
        let what = format!("case {index} ({r:?})");
        checked += 1;
        // One row short of the deciding round: the round before stands.
        p.formulation = Formulation::Adaptive {
            max_rows: r.sufficient_rows - 1,
            max_rounds: 16,
        };
        let short = *solve(&p, &case.durations, &mut ws).unwrap();
        let short_rows: Vec<([f64; 3], f64)> = ws.rows().zip(ws.rhs().iter().copied()).collect();
        assert_eq!(short.status, Status::Undecided, "{what}");
        let rounds = short.refinement.unwrap().rounds;
        assert!(rounds < r.rounds, "{what}");
        p.formulation = Formulation::Adaptive {
            max_rows: ROWS,
            max_rounds: rounds,
        };
        let stopped = *solve(&p, &case.durations, &mut ws).unwrap();
        let stopped_rows: Vec<([f64; 3], f64)> = ws.rows().zip(ws.rhs().iter().copied()).collect();
        assert_eq!(short, stopped, "{what}");
        assert_eq!(short_rows, stopped_rows, "{what}");
        // The largest round's rows: found by halving the budget's range,
        // they decide as the whole workspace does, at most the bound.
        let (mut lo, mut hi) = (r.sufficient_rows - 1, ROWS);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            p.formulation = Formulation::Adaptive {
                max_rows: mid,
                max_rounds: 16,
            };
            match solve(&p, &case.durations, &mut ws).unwrap().status {
                Status::Feasible => hi = mid,
                _ => lo = mid,
            }
        }
        p.formulation = Formulation::Adaptive {
            max_rows: hi,
            max_rounds: 16,
        };
        let tight = *solve(&p, &case.durations, &mut ws).unwrap();
        assert_eq!(tight, full, "{what}");
        exact += usize::from(hi == r.sufficient_rows);
    }
    eprintln!("{checked} refined feasible cases, {exact} decided at the rows of their last round");
    assert!(checked >= 8 && exact * 2 >= checked, "{checked} / {exact}");
}
