//! The cases behind `tests/results/GROUND_TRUTH.md`, for the full
//! centroidal NLP of `tests/measure/nlp/` to judge: the random baseline of
//! `CONSERVATIVENESS.md` (the same seed and stream of
//! `tests/support/crosscheck.rs`), each written as a scenario in the
//! command's schema (docs/COMMAND.md) with croc's answers in the paper's
//! continuous formulation and in adaptive refinement, as `croc solve
//! --json` prints them (curves included, which the NLP takes as a warm
//! start).
//!
//! The scenario is what the NLP reads, so it must be the problem croc was
//! measured on: each one is read back by the command's own parser and
//! solved through it, and its verdict and free point must be those of the
//! kernel on the test-support problem, or the export stops.
//!
//!     cargo run --release -p croc-tests --bin measure -- ground-truth-cases OUT.jsonl [CASES]

use std::io::Write as _;
use std::path::Path;

use croc_cli::run::Runner;
use croc_cli::scenario::{self, ContactSpec};
use croc_kernel::cone::Orientation;
use croc_kernel::problem::{solve, Cost, Formulation, ProblemKind, State, Status, Workspace};
use croc_kernel::Constraint;
use croc_tests::crosscheck::{random_case, Case};
use croc_tests::{kernel_phases, rng, TestSupport};
use serde_json::{json, Value};

/// The seed and count of `CONSERVATIVENESS.md`'s baseline.
const SEED: u64 = 0xc0175;
/// Its cases.
pub const CASES: usize = 3000;

/// Adaptive refinement as `CONSERVATIVENESS.md` measures it.
const ADAPTIVE: Formulation<f64> = Formulation::Adaptive {
    max_rows: 32_768,
    max_rounds: 16,
};

/// One contact in the schema's words.
fn contact_value(c: &ContactSpec) -> Value {
    match c {
        ContactSpec::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => {
            let mut r = json!({ "center": center, "length": length, "width": width });
            match orientation {
                Orientation::Normal(n) => r["normal"] = json!(n),
                // By its rows: its columns are the length, width and normal axes.
                Orientation::Rotation(m) => r["rotation"] = json!(m),
            }
            json!({ "rectangle": r, "mu": mu })
        }
        ContactSpec::Points { points, normal, mu } => {
            json!({ "points": points, "normal": normal, "mu": mu })
        }
    }
}

/// The parts of a state the curve's constraints use, keyed as in the
/// schema (a part no constraint uses is refused by the parser).
fn state_value(s: &State<f64>, parts: &[(Constraint, &str)], constraints: &[Constraint]) -> Value {
    let mut out = serde_json::Map::new();
    for (c, key) in parts {
        if constraints.contains(c) {
            let v = match *key {
                "c" => s.c,
                "dc" => s.dc,
                "ddc" => s.ddc,
                _ => s.dddc,
            };
            out.insert((*key).to_string(), json!(v));
        }
    }
    Value::Object(out)
}

/// The case as a scenario file's contents (JSON).
pub fn scenario_value(case: &Case) -> Value {
    let constraints: Vec<Constraint> = case.variant.info().constraints.iter().collect();
    let names: Vec<&str> = constraints.iter().map(|c| c.name()).collect();
    // The schema's capture kinds imply `end_vel` and `end_acc` and nothing
    // more at the end; the kernel's take any variant with `end_vel` and
    // stop it at rest (docs/MATH.md section 6: every end derivative the
    // variant names is zero). A capture case of another variant is written
    // as what it is, a transition to rest at a free end point.
    let end: Vec<Constraint> = constraints
        .iter()
        .copied()
        .filter(|c| c.name().starts_with("end_"))
        .collect();
    let capture_form = end == [Constraint::EndVel, Constraint::EndAcc];
    let kind = match case.kind {
        ProblemKind::ZeroStep if capture_form => "zero_step",
        ProblemKind::OneStep if capture_form => "one_step",
        _ => "transition",
    };
    let goal = if case.kind == ProblemKind::Transition {
        case.goal
    } else {
        State {
            c: case.goal.c,
            ..State::default()
        }
    };
    let cost = match case.cost {
        Cost::Acceleration => "acceleration",
        Cost::Distance => "distance",
        other => panic!("the random cases use no {other:?} cost"),
    };
    let phases: Vec<Value> = case
        .phases
        .iter()
        .map(|p| match &p.support {
            TestSupport::Contacts { contacts, .. } => {
                json!({ "contacts": contacts.iter().map(contact_value).collect::<Vec<_>>() })
            }
            other => panic!("the random cases stand on contacts, not {other:?}"),
        })
        .collect();
    let init = state_value(
        &case.start,
        &[
            (Constraint::InitPos, "c"),
            (Constraint::InitVel, "dc"),
            (Constraint::InitAcc, "ddc"),
            (Constraint::InitJerk, "dddc"),
        ],
        &constraints,
    );
    let mut value = json!({
        "schema": 1,
        "robot": { "mass": croc_tests::MASS, "gravity": croc_tests::GRAVITY },
        "problem": {
            "kind": kind,
            "constraints": names,
            "formulation": "continuous",
            "cost": cost,
            "durations": [case.durations],
        },
        "init": init,
        "phase": phases,
    });
    if kind == "transition" {
        value["goal"] = state_value(
            &goal,
            &[
                (Constraint::EndPos, "c"),
                (Constraint::EndVel, "dc"),
                (Constraint::EndAcc, "ddc"),
                (Constraint::EndJerk, "dddc"),
            ],
            &constraints,
        );
    }
    value
}

/// Writes the cases (one JSON object a line: `index`, `kind`, `variant`,
/// `scenario`, `croc.continuous`, `croc.adaptive`).
pub fn run(out: &Path, cases: usize) {
    let out = out.to_path_buf();
    std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(move || export(&out, cases))
        .expect("a thread for the export")
        .join()
        .expect("the export finished");
}

fn export(out: &Path, cases: usize) {
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(out).unwrap_or_else(|e| panic!("{}: {e}", out.display())),
    );
    let mut rng = rng(SEED);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let mut runner = Runner::complete();
    let mut feasible = [0usize; 2];
    for index in 0..cases {
        // The stream of CONSERVATIVENESS.md: one draw of the generator a case.
        let case = random_case(&mut rng, index);
        let value = scenario_value(&case);
        let mut s = scenario::from_value(&value, &format!("case {index}"))
            .unwrap_or_else(|e| panic!("case {index}: the exported scenario is refused: {e}"));
        let mut answers = Vec::new();
        for (slot, formulation) in [Formulation::Continuous, ADAPTIVE].into_iter().enumerate() {
            s.problem.formulation = formulation;
            let o = runner
                .run(&s)
                .unwrap_or_else(|e| panic!("case {index}: {e}"));
            // The same problem as the one measured: same verdict, same point.
            let phases = kernel_phases(&case.phases);
            let mut p = case.problem(&phases);
            p.formulation = formulation;
            let direct = *solve(&p, &case.durations, &mut ws).unwrap();
            assert_eq!(
                o.solution.status, direct.status,
                "case {index}: the scenario's verdict is not the case's"
            );
            let is_feasible = o.solution.status == Status::Feasible;
            if is_feasible {
                let apart =
                    (0..3).fold(0.0f64, |m, k| m.max((o.solution.y[k] - direct.y[k]).abs()));
                assert!(
                    apart <= 1e-9,
                    "case {index} ({} {:?} {:?}): free points {apart:e} apart: {:?} {:?}",
                    case.variant.name(),
                    case.kind,
                    case.cost,
                    o.solution.y,
                    direct.y
                );
            }
            feasible[slot] += usize::from(is_feasible);
            answers.push(croc_cli::report::json(&s, &o));
        }
        let [continuous, adaptive]: [Value; 2] = answers.try_into().expect("two answers");
        let line = json!({
            "index": index,
            "kind": match case.kind {
                ProblemKind::Transition => "transition",
                ProblemKind::ZeroStep => "zero_step",
                ProblemKind::OneStep => "one_step",
            },
            "variant": case.variant.name(),
            "scenario": value,
            "croc": { "continuous": continuous, "adaptive": adaptive },
        });
        writeln!(file, "{line}").expect("the cases file is written");
    }
    file.flush().expect("the cases file is written");
    eprintln!(
        "{cases} cases to {}: croc feasible {} (continuous), {} (adaptive)",
        out.display(),
        feasible[0],
        feasible[1]
    );
}
