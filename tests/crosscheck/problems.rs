//! Whole problems against clarabel: random physical stances (one to three
//! phases of one or two tilted, yawed feet, sometimes a hand on a wall,
//! cones computed by the kernel from the contacts), random start and goal
//! states near the support, every problem kind and variant, continuous and
//! discretized. clarabel solves the rows rebuilt independently in
//! `support/rows.rs`, never the kernel's: same status, `|y - y_clarabel| <=
//! 1e-6`; every feasible answer passes the independent verifier, every
//! certificate holds on rebuilt rows. The long run (10^5 cases) is
//! `cargo run --release -p croc-tests --bin measure -- cross-check`; its
//! result is recorded in `tests/results/cross_check.md`.

use croc_tests::crosscheck;

#[test]
fn random_problems_agree_with_clarabel() {
    let counts = crosscheck::run(6, 2000, 200);
    eprintln!("{counts:?}");
    assert!(
        counts.feasible > 300 && counts.infeasible > 300,
        "the generator must exercise both outcomes: {counts:?}"
    );
    assert!(counts.inconclusive + counts.borderline < 30, "{counts:?}");
}
