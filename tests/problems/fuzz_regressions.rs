//! The fuzz targets' inputs replayed on stable: every body of
//! `croc_tests::fuzz` over every file of `tests/fuzz/regressions/<target>/`
//! (the minimised inputs that once crashed a target) and of its seeds
//! (`croc-cli/scenarios/`, the CLI fixtures and `tests/fuzz/seeds/<target>/`),
//! plus a few thousand seeded random inputs; and the checks themselves shown
//! to reject wrong answers. How the fuzzing was run: tests/results/fuzz.md.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use croc_kernel::cone::{
    contact_points, generators, wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation,
};
use croc_kernel::problem::{
    solve, Formulation, Phase, ProblemError, ProblemKind, Status, Workspace,
};
use croc_tests::fuzz::{check_cone, check_outcome, check_solution, contacts, scenario_bytes};
use croc_tests::fuzz::{cone_results, scenario_readings, solve_floats, solve_results};
use croc_tests::fuzz::{FuzzReal, Reading};
use rand::{Rng, RngCore};

type Body = fn(&[u8]);
type SolveResults = [Result<Status, ProblemError>; 2];

const TARGETS: [(&str, Body); 3] = [
    ("scenario", scenario_bytes),
    ("cone", contacts),
    ("solve", solve_floats),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// Regular files of `dir` (none when it does not exist), sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    out.sort();
    out
}

/// The stored inputs of a target: its regressions and its seeds.
fn stored(target: &str) -> Vec<PathBuf> {
    let fuzz = root().join("fuzz");
    let mut out = files(&fuzz.join("regressions").join(target));
    out.extend(files(&fuzz.join("seeds").join(target)));
    if target == "scenario" {
        let cli = root().join("../croc-cli");
        out.extend(files(&cli.join("scenarios")));
        out.extend(files(&cli.join("tests/fixtures")));
    }
    out
}

/// Runs `body` on each input in a thread with a large stack (the runner's
/// workspaces are big), naming every input that panics.
fn replay(body: Body, inputs: Vec<(String, Vec<u8>)>) {
    let failures = big_stack(move || {
        let mut failures = Vec::new();
        for (name, data) in &inputs {
            if let Err(e) = catch_unwind(AssertUnwindSafe(|| body(data))) {
                let message = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                failures.push(format!("{name}: {message}"));
            }
        }
        failures
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn read_all(paths: &[PathBuf]) -> Vec<(String, Vec<u8>)> {
    paths
        .iter()
        .map(|p| (p.display().to_string(), std::fs::read(p).unwrap()))
        .collect()
}

#[test]
fn every_stored_input_passes() {
    for (target, body) in TARGETS {
        let paths = stored(target);
        assert!(!paths.is_empty(), "{target}: no stored input");
        replay(body, read_all(&paths));
    }
}

/// Runs `f` on a thread with a large stack.
fn big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn the_scenario_seeds_reach_the_runner() {
    // The shipped scenarios (TOML) and their JSON copies are valid, and
    // most are within the body's caps, so they are run, not only parsed:
    // feasible and infeasible answers are checked.
    let mut paths = files(&root().join("../croc-cli/scenarios"));
    let toml = paths.len();
    paths.extend(
        files(&root().join("fuzz/seeds/scenario"))
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "json")),
    );
    assert!(toml >= 7 && paths.len() >= 2 * toml, "{paths:?}");
    let readings: Vec<(String, [Reading; 2])> = big_stack(move || {
        paths
            .iter()
            .map(|p| {
                let data = std::fs::read(p).unwrap();
                (p.display().to_string(), scenario_readings(&data))
            })
            .collect()
    });
    let mut statuses = Vec::new();
    for (name, [from_toml, from_json]) in &readings {
        let reading = if name.ends_with(".json") {
            from_json
        } else {
            from_toml
        };
        match reading {
            Reading::Ran(Ok(status)) => statuses.push(*status),
            Reading::Parsed => {} // beyond the caps (the ramp's cone has many rows)
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(statuses.len() >= 10, "{readings:?}");
    // How far the whole stored scenario corpus gets (both readings).
    let all: Vec<[Reading; 2]> = big_stack(|| {
        read_all(&stored("scenario"))
            .iter()
            .map(|(_, d)| scenario_readings(d))
            .collect()
    });
    let tally = |f: &dyn Fn(&Reading) -> bool| all.iter().flatten().filter(|r| f(r)).count();
    eprintln!(
        "{} scenario inputs: readings refused {}, parsed beyond the caps {}, run {} \
         (feasible {}, infeasible {}, runner errors {})",
        all.len(),
        tally(&|r| *r == Reading::Refused),
        tally(&|r| *r == Reading::Parsed),
        tally(&|r| matches!(r, Reading::Ran(_))),
        tally(&|r| *r == Reading::Ran(Ok(Status::Feasible))),
        tally(&|r| *r == Reading::Ran(Ok(Status::Infeasible))),
        tally(&|r| matches!(r, Reading::Ran(Err(_)))),
    );
    assert!(statuses.contains(&Status::Feasible) && statuses.contains(&Status::Infeasible));
}

#[test]
fn the_cone_and_solve_seeds_reach_every_outcome() {
    let (cones, solves) = big_stack(|| {
        let cones: Vec<_> = read_all(&stored("cone"))
            .iter()
            .map(|(_, d)| cone_results(d))
            .collect();
        let solves: Vec<_> = read_all(&stored("solve"))
            .iter()
            .map(|(_, d)| solve_results(d))
            .collect();
        (cones, solves)
    });
    eprintln!("{} cone inputs, {} solve inputs", cones.len(), solves.len());
    for p in files(&root().join("fuzz/regressions/cone")) {
        let data = std::fs::read(&p).unwrap();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        eprintln!(
            "regression {name}: {:?}",
            big_stack(move || cone_results(&data))
        );
    }
    for k in 0..2 {
        let precision = ["f64", "f32"][k];
        let count = |f: &dyn Fn(&SolveResults) -> bool| solves.iter().filter(|r| f(r)).count();
        eprintln!(
            "{precision}: cones {} of {}; solves feasible {}, infeasible {}, other {}, errors {}",
            cones.iter().filter(|r| r[k].is_ok()).count(),
            cones.len(),
            count(&|r| r[k] == Ok(Status::Feasible)),
            count(&|r| r[k] == Ok(Status::Infeasible)),
            count(&|r| matches!(r[k], Ok(Status::IterationLimit | Status::NumericalError))),
            count(&|r| r[k].is_err()),
        );
        let dims: Vec<_> = cones.iter().map(|r| r[k]).collect();
        assert!(
            dims.contains(&Ok(6)),
            "{precision}: no full-dimensional cone"
        );
        assert!(
            dims.iter().any(|d| matches!(d, Ok(d) if *d < 6)),
            "{precision}: no lower-dimensional cone"
        );
        assert!(
            dims.iter().any(Result::is_err),
            "{precision}: no bad stance"
        );
        let statuses: Vec<_> = solves.iter().map(|r| r[k]).collect();
        for wanted in [Status::Feasible, Status::Infeasible] {
            assert!(
                statuses.contains(&Ok(wanted)),
                "{precision}: no {wanted:?} problem"
            );
        }
        assert!(
            statuses.iter().any(Result::is_err),
            "{precision}: no bad problem"
        );
    }
}

#[test]
fn seeded_random_inputs_pass() {
    let mut rng = croc_tests::rng(0xf022);
    for (target, body) in TARGETS {
        let inputs = (0..1500)
            .map(|i| {
                let mut data = vec![0u8; rng.gen_range(0..400)];
                rng.fill_bytes(&mut data);
                (format!("{target} random input {i}: {data:?}"), data)
            })
            .collect();
        replay(body, inputs);
    }
}

fn foot_rows() -> Vec<[f64; 6]> {
    let foot = [Contact::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.3,
        width: 0.3,
        mu: 0.5,
    }];
    let mut ws: Box<ConeWorkspace<f64, 1024>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 64>> = Box::default();
    wrench_cone(&foot, &mut ws, &mut out).unwrap();
    out.rows().to_vec()
}

#[test]
fn the_checks_reject_wrong_answers() {
    // A feasible answer whose y is moved off the rows: its own fields still
    // claim feasibility (check_outcome passes), the recomputation does not.
    let h = foot_rows();
    let z = vec![0.0; h.len()];
    let one = [Phase::contact(&h, &z)];
    let mut p = croc_tests::problem(&one, ProblemKind::Transition, "c0_dc0_dc1_c1");
    p.goal.c = [0.05, 0.0, 0.8];
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    let s = *solve(&p, &[1.0], &mut ws).unwrap();
    assert_eq!(s.status, Status::Feasible);
    check_solution(&s, &ws, &"");
    let mut moved = s;
    moved.y = [10.0, 0.0, -5.0];
    check_outcome(&moved);
    assert!(catch_unwind(|| check_solution(&moved, &ws, &"moved")).is_err());
    let mut nan = s;
    nan.y[1] = f64::NAN;
    assert!(catch_unwind(|| check_outcome(&nan)).is_err());

    // An infeasible answer (too slow a speed bound) with its certificate
    // weakened: the recomputed combination no longer proves anything.
    p.formulation = Formulation::PointsPerPhase(8);
    p.max_velocity = Some(0.02);
    let s = *solve(&p, &[1.0], &mut ws).unwrap();
    assert_eq!(s.status, Status::Infeasible);
    check_solution(&s, &ws, &"");
    let mut weak = s;
    let cert = weak.certificate.as_mut().unwrap();
    cert.weights = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert!(catch_unwind(|| check_solution(&weak, &ws, &"weak")).is_err());
    let mut uncertified = s;
    uncertified.certificate = None;
    assert!(catch_unwind(|| check_outcome(&uncertified)).is_err());

    // A cone and a wrench outside it; a cone missing its equality rows.
    let point = [Contact::Point {
        position: [0.1, 0.2, 0.0],
        normal: [0.0, 0.0, 1.0],
        mu: 0.5,
    }];
    let g = generators(&contact_points(&point).unwrap());
    f64::with_cone_scratch(|ws, out| {
        wrench_cone(&point, ws, out).unwrap();
        check_cone(out, g.as_slice(), 1e-6, &"point");
        let mut outside = g.as_slice().to_vec();
        outside.push(g.as_slice()[0].map(|v| -v));
        assert!(catch_unwind(AssertUnwindSafe(|| check_cone(
            out, &outside, 1e-6, &"point"
        )))
        .is_err());
        let mut claimed = out.clone();
        claimed.dimension = 6;
        assert!(catch_unwind(|| check_cone(&claimed, g.as_slice(), 1e-6, &"point")).is_err());
    });
}
