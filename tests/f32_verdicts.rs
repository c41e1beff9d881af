//! f32 as a first-class path: the same random problems (walking-like
//! stances, every kind, variant and formulation, a third with the robust
//! margin), contacts rounded to f32 and cones computed in f32, give the
//! f64 verdict wherever the f64 answer is farther than
//! `croc_tests::precision::BAND` from the boundary. The long run:
//! `cargo test --release -p croc-tests --test f32_verdicts -- --ignored --nocapture`
//! (its counts are in `tests/results/f32_verdicts.md`).

use croc_tests::precision::run;

fn check(seed: u64, cases: usize) {
    let (counts, disagreements, no_verdict) = run(&mut croc_tests::rng(seed), cases);
    println!("{counts:?}");
    for line in &no_verdict {
        println!("no f32 verdict: {line}");
    }
    // f32 never gives the opposite verdict outside the band.
    assert!(
        disagreements.is_empty(),
        "{} wrong f32 verdicts:\n{}",
        disagreements.len(),
        disagreements.join("\n")
    );
    // It may give none, rarely (see tests/results/f32_verdicts.md).
    assert!(counts.no_verdict * 100 <= 2 * counts.cases, "{counts:?}");
    // The band is a band, not the whole run.
    assert!(counts.near * 100 < 15 * counts.cases, "{counts:?}");
    assert!(counts.feasible > counts.cases / 5 && counts.infeasible > counts.cases / 5);
}

#[test]
fn f32_gives_the_f64_verdict_outside_the_band() {
    check(3232, 600);
}

#[test]
#[ignore = "long run: 10^4 cases, several minutes in release"]
fn f32_gives_the_f64_verdict_outside_the_band_long_run() {
    check(3233, 10_000);
}
