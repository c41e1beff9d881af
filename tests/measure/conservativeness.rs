//! How conservative the continuous formulation is, measured: on a fixed,
//! seeded set of random physical problems of every kind
//! (`tests/support/crosscheck.rs`), the truth is bracketed between the
//! curve's values at 1,000 samples per phase (necessary: what they reject
//! is infeasible) and its control points (sufficient: what they accept is
//! feasible at every time), and every formulation is measured against that
//! bracket: the paper's continuous formulation, `k` sub-pieces per phase,
//! the wrench elevated by `r` degrees, and adaptive refinement. Each
//! feasible answer is checked by the independent verifier at dense
//! samples, so the table counts proofs, not claims.
//!
//! Writes `tests/results/CONSERVATIVENESS.md` (committed; docs/RUST.md
//! summarises it):
//!
//!     cargo run --release -p croc-tests --bin measure -- conservativeness

use std::fmt::Write as _;
use std::time::Instant;

use croc_kernel::problem::{rows_needed, solve, Formulation, ProblemKind, Status, Workspace};
use croc_tests::crosscheck::random_case;
use croc_tests::{kernel_phases, rng, verify_answer};

const CASES: usize = 3000;
const SAMPLES: usize = 1000;
const ROWS: usize = 1 << 20;

/// The formulations measured, with the name the table gives them.
fn formulations() -> Vec<(String, Formulation<f64>)> {
    let mut out = vec![(
        "continuous (the paper)".to_string(),
        Formulation::Continuous,
    )];
    for k in [2, 4, 8] {
        out.push((
            format!("{k} sub-pieces per phase"),
            Formulation::Subdivided(k),
        ));
    }
    for r in [1, 2, 4] {
        out.push((format!("wrench elevated by {r}"), Formulation::Elevated(r)));
    }
    out.push((
        "adaptive (16 rounds)".to_string(),
        Formulation::Adaptive {
            max_rows: 32_768,
            max_rounds: 16,
        },
    ));
    out
}

#[derive(Default, Clone)]
struct Tally {
    /// Proved feasible, per kind (transition, zero step, one step).
    feasible: [usize; 3],
    /// Proved infeasible (adaptive only: a certificate on sampled rows).
    infeasible: usize,
    undecided: usize,
    rows: usize,
    seconds: f64,
    solves: usize,
}

fn kind_slot(kind: ProblemKind) -> usize {
    match kind {
        ProblemKind::Transition => 0,
        ProblemKind::ZeroStep => 1,
        ProblemKind::OneStep => 2,
    }
}

/// Runs the measurement and rewrites the results file.
pub fn run() {
    // The workspace for a thousand samples per phase is built on the stack
    // before it is boxed: tens of megabytes, past a thread's usual stack.
    std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(measure)
        .expect("a thread for the measurement")
        .join()
        .expect("the measurement finished");
}

fn measure() {
    let mut rng = rng(0xc0175);
    let mut ws: Box<Workspace<f64, ROWS>> = Box::default();
    let list = formulations();
    let mut tallies = vec![Tally::default(); list.len()];
    // Cases the 1,000 samples accept (the upper bracket), per kind, and all.
    let (mut sampled, mut cases, mut skipped) = ([0usize; 3], [0usize; 3], 0);
    let (mut sampled_rows, mut sampled_seconds) = (0usize, 0.0f64);
    for index in 0..CASES {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let mut p = case.problem(&phases);
        p.formulation = Formulation::PointsPerPhase(SAMPLES);
        if rows_needed(&p, &case.durations) > ROWS {
            skipped += 1;
            continue;
        }
        let slot = kind_slot(case.kind);
        cases[slot] += 1;
        let clock = Instant::now();
        let upper = *solve(&p, &case.durations, &mut ws).unwrap();
        sampled_seconds += clock.elapsed().as_secs_f64();
        sampled_rows += upper.rows;
        let accepted = upper.status == Status::Feasible;
        sampled[slot] += usize::from(accepted);
        for ((name, f), tally) in list.iter().zip(&mut tallies) {
            p.formulation = *f;
            let clock = Instant::now();
            let s = *solve(&p, &case.durations, &mut ws).unwrap();
            tally.seconds += clock.elapsed().as_secs_f64();
            tally.solves += 1;
            tally.rows += s
                .refinement
                .map_or(s.rows, |r| r.sufficient_rows + r.necessary_rows);
            match s.status {
                Status::Feasible => {
                    verify_answer(&p, &case.phases, &case.durations, &s, 400)
                        .unwrap_or_else(|e| panic!("case {index}, {name}: {e}"));
                    assert!(
                        accepted,
                        "case {index}, {name}: feasible, but not at the samples"
                    );
                    tally.feasible[slot] += 1;
                }
                Status::Infeasible if matches!(f, Formulation::Adaptive { .. }) => {
                    tally.infeasible += 1;
                }
                Status::Undecided => tally.undecided += 1,
                Status::Infeasible => {}
                other => panic!("case {index}, {name}: {other:?}"),
            }
        }
    }
    let total: usize = cases.iter().sum();
    let upper: usize = sampled.iter().sum();
    let base: usize = tallies[0].feasible.iter().sum();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Conservativeness of the continuous formulation, measured\n\n\
         Written by `tests/measure/conservativeness.rs` (a release build, not part of the test suite):\n\n    \
         cargo run --release -p croc-tests --bin measure -- conservativeness\n\n\
         {total} random physical problems (seed `0xc0175`, `tests/support/crosscheck.rs`: one to \
         three phases of one or two tilted, yawed feet, sometimes a hand on a wall; every problem \
         kind and curve variant; acceleration cost), {skipped} more skipped for needing over \
         {ROWS} rows at {SAMPLES} samples per phase. The truth lies between two bounds: the curve \
         at {SAMPLES} samples per phase accepts {upper} (what it rejects is infeasible: samples are \
         necessary conditions), and a formulation on control points proves feasible what it \
         accepts (every answer below passed the independent verifier at 400 times per phase). \
         The *gap* is what the samples accept and the paper's continuous formulation does not: \
         {} cases ({:.1}% of those the samples accept).\n",
        upper - base,
        100.0 * (upper - base) as f64 / upper.max(1) as f64
    );
    let _ = writeln!(
        out,
        "| formulation | proved feasible | transition / zero step / one step | gap closed | rows per solve | µs per solve |\n\
         | --- | ---: | --- | ---: | ---: | ---: |"
    );
    let per_solve = |rows: usize, seconds: f64, solves: usize| {
        (
            rows as f64 / solves.max(1) as f64,
            1e6 * seconds / solves.max(1) as f64,
        )
    };
    for ((name, _), t) in list.iter().zip(&tallies) {
        let accepted: usize = t.feasible.iter().sum();
        let closed = if upper > base {
            format!(
                "{:.0}%",
                100.0 * accepted.saturating_sub(base) as f64 / (upper - base) as f64
            )
        } else {
            "-".into()
        };
        let (rows, us) = per_solve(t.rows, t.seconds, t.solves);
        let _ = writeln!(
            out,
            "| {name} | {accepted} | {} / {} / {} | {closed} | {rows:.0} | {us:.0} |",
            t.feasible[0], t.feasible[1], t.feasible[2]
        );
    }
    let (rows, us) = per_solve(sampled_rows, sampled_seconds, total);
    let _ = writeln!(
        out,
        "| {SAMPLES} samples per phase (necessary only) | {upper} accepted | {} / {} / {} | | {rows:.0} | {us:.0} |\n",
        sampled[0], sampled[1], sampled[2]
    );
    let adaptive = tallies.last().expect("adaptive is measured");
    let decided = adaptive.feasible.iter().sum::<usize>() + adaptive.infeasible;
    let _ = writeln!(
        out,
        "Cases per kind: {} transitions, {} zero-step, {} one-step. Rows per solve count every \
         row assembled (for adaptive refinement: the control-point and sample rows of its last \
         round).\n\n\
         Adaptive refinement decides {decided} of {total} ({:.2}%): {} proved feasible, {} proved \
         infeasible by a certificate on sampled rows, {} undecided when its budget ran out.\n",
        cases[0],
        cases[1],
        cases[2],
        100.0 * decided as f64 / total.max(1) as f64,
        adaptive.feasible.iter().sum::<usize>(),
        adaptive.infeasible,
        adaptive.undecided
    );
    print!("{out}");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results/CONSERVATIVENESS.md");
    std::fs::write(&path, out).unwrap();
}
