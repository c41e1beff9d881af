//! The measurements behind `tests/results`: long runs that print or
//! rewrite what the results files record. Not part of the test suite (each
//! takes minutes in a release build); the suite runs the same checks on
//! fewer cases.
//!
//! ```text
//! cargo run --release -p croc-tests --bin measure -- conservativeness   # rewrites CONSERVATIVENESS.md (about 3 min)
//! cargo run --release -p croc-tests --bin measure -- f32-verdicts       # 10^4 cases, counts for f32_verdicts.md
//! cargo run --release -p croc-tests --bin measure -- cross-check        # 10^5 cases, counts for cross_check.md (about 10 min)
//! cargo run --release -p croc-tests --bin measure -- ground-truth-cases OUT.jsonl [CASES]   # the NLP's cases (tests/measure/nlp)
//! cargo run --release -p croc-tests --bin measure -- durations [CASES]       # rewrites DURATIONS.md (about 10 min)
//! cargo run --release -p croc-tests --bin measure -- durations-cases DIR [CASES]   # its steps as scenario files
//! ```

mod conservativeness;
mod durations;
mod ground_truth;

use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: measure conservativeness | f32-verdicts | cross-check | ground-truth-cases OUT.jsonl [CASES] | durations [CASES] | durations-cases DIR [CASES]";

/// A positive whole number of cases, or the usage.
fn count(text: &str) -> Option<usize> {
    match text.parse::<usize>() {
        Ok(n) if n > 0 => Some(n),
        _ => {
            eprintln!("CASES must be a positive whole number, not {text:?}\n{USAGE}");
            None
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let started = Instant::now();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["conservativeness"] => conservativeness::run(),
        ["f32-verdicts"] => croc_tests::precision::check(3233, 10_000),
        ["cross-check"] => {
            let counts = croc_tests::crosscheck::run(2026, 100_000, 100);
            println!("100000 cases: {counts:?}");
            assert!(counts.inconclusive + counts.borderline < 1000, "{counts:?}");
        }
        ["ground-truth-cases", out] => {
            ground_truth::run(std::path::Path::new(out), ground_truth::CASES)
        }
        ["ground-truth-cases", out, cases] => match count(cases) {
            Some(n) => ground_truth::run(std::path::Path::new(out), n),
            None => return ExitCode::from(2),
        },
        ["durations"] => durations::run(durations::CASES),
        ["durations", cases] => match count(cases) {
            Some(n) => durations::run(n),
            None => return ExitCode::from(2),
        },
        ["durations-cases", dir] => {
            durations::write_cases(std::path::Path::new(dir), durations::CASES)
        }
        ["durations-cases", dir, cases] => match count(cases) {
            Some(n) => durations::write_cases(std::path::Path::new(dir), n),
            None => return ExitCode::from(2),
        },
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    }
    eprintln!("done in {:.0} s", started.elapsed().as_secs_f64());
    ExitCode::SUCCESS
}
