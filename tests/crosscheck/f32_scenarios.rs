//! The shipped scenarios (transitions, 0-step and 1-step captures, flight,
//! a point contact, margins, an acceleration bound) solved entirely in f32:
//! cones computed in f32 from the rounded contacts, every number of the
//! problem rounded once. Each gives the status the f64 `croc` gives (the
//! table of `croc-cli/tests/cli.rs`), and each feasible f32 curve passes
//! the independent verifier on the contacts, at f32's precision.

use croc_cli::scenario::{parse, Search, SupportSpec};
use croc_cli::verify;
use croc_kernel::problem::{
    solve_best, solve_first_feasible, Formulation, Kinematics, Phase, Status, Support, Workspace,
    WrenchCone,
};
use croc_tests::precision::{cone_f32, f32s};

/// The f32 answer's status, its curve widened to f64 checked against the
/// scenario's contacts by the independent verifier when feasible (at f32's
/// precision: the wrench within 1e-3 of the weight, the rest within 0.1
/// mm); the report when that check fails.
fn status_in_f32(file: &str) -> (Status, Option<String>) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../croc-cli/scenarios")
        .join(file);
    let s = parse(&std::fs::read_to_string(&path).unwrap(), false, file).unwrap();
    type Rows = (Vec<[f32; 6]>, Vec<f32>);
    let supports: Vec<Option<Rows>> = s
        .phases
        .iter()
        .map(|ph| match &ph.support {
            SupportSpec::Contacts(list) => {
                let rows = cone_f32(list).expect("an f32 cone");
                let zeros = vec![0.0; rows.len()];
                Some((rows, zeros))
            }
            SupportSpec::Rows { h, rhs } => Some((
                h.iter().map(|r| r.map(|x| x as f32)).collect(),
                rhs.iter().map(|x| *x as f32).collect(),
            )),
            SupportSpec::Flight => None,
        })
        .collect();
    type KRows = (Vec<[f32; 3]>, Vec<f32>);
    let kinematics: Vec<Option<KRows>> = s
        .phases
        .iter()
        .map(|ph| {
            ph.kinematics.as_ref().map(|(a, b)| {
                (
                    a.iter().map(|r| f32s(*r)).collect(),
                    b.iter().map(|x| *x as f32).collect(),
                )
            })
        })
        .collect();
    let phases: Vec<Phase<'_, f32>> = supports
        .iter()
        .zip(&kinematics)
        .map(|(support, k)| Phase {
            support: match support {
                Some((h, rhs)) => Support::Contact(WrenchCone {
                    h_rows: h,
                    h_rhs: rhs,
                }),
                None => Support::Flight,
            },
            kinematics: k.as_ref().map(|(a, b)| Kinematics { rows: a, rhs: b }),
        })
        .collect();
    let problem = s.problem.map(&phases, |v| v as f32);
    let durations: Vec<Vec<f32>> = s
        .durations
        .iter()
        .map(|d| d.iter().map(|x| *x as f32).collect())
        .collect();
    let candidates: Vec<&[f32]> = durations.iter().map(Vec::as_slice).collect();
    let mut ws: Box<Workspace<f32, 16384>> = Box::default();
    let (answer, winner) = match s.search {
        Search::First => solve_first_feasible(&problem, &candidates, &mut ws),
        Search::Best => solve_best(&problem, &candidates, &mut ws),
    }
    .unwrap();
    let Some(i) = winner else {
        return (answer.status, None);
    };
    let points: Vec<[f64; 3]> = answer
        .curve
        .control_points()
        .iter()
        .map(|p| p.map(f64::from))
        .collect();
    let req = verify::requirements(&s, &s.durations[i]);
    let report = match s.problem.formulation {
        Formulation::Continuous => verify::check(&req, verify::Motion::com(&points), 1000),
        f => {
            let times = move |_: usize, d: f64| verify::formulation_times(f, d).unwrap_or_default();
            verify::check_at(&req, verify::Motion::com(&points), &times, 0)
        }
    };
    let f32_precision = verify::Tolerances {
        dynamics: 1e-3,
        absolute: 1e-4,
    };
    let failed = (!report.passes(&f32_precision)).then(|| report.to_string());
    (answer.status, failed)
}

#[test]
fn every_shipped_scenario_has_its_status_in_f32() {
    let expected = [
        ("walking_step.toml", Status::Feasible),
        ("free_end_step.toml", Status::Feasible),
        ("zero_step_capturable.toml", Status::Feasible),
        ("zero_step_too_fast.toml", Status::Infeasible),
        ("standing_on_a_point.toml", Status::Feasible),
        ("one_step.toml", Status::Feasible),
        ("one_step_margin.toml", Status::Feasible),
        ("acceleration_bound_too_small.toml", Status::Infeasible),
        ("inclined_platform.toml", Status::Feasible),
        ("gap_crossing.toml", Status::Feasible),
        ("flight_arc.toml", Status::Feasible),
    ];
    let mut wrong = Vec::new();
    for (file, status) in expected {
        let (got, failed) = status_in_f32(file);
        if got != status {
            wrong.push(format!("{file}: {got:?}, expected {status:?}"));
        }
        if let Some(report) = failed {
            wrong.push(format!(
                "{file}: the f32 curve fails the verifier:\n{report}"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
