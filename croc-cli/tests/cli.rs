//! The `croc` binary, run as a user runs it: every shipped scenario with
//! its expected status, malformed files with the field named, JSON output
//! that parses and meets the boundary conditions.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// A guide in docs/, as text.
fn doc(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../docs")
            .join(name),
    )
    .unwrap()
}

fn croc() -> Command {
    Command::cargo_bin("croc").unwrap()
}

fn solve_json(path: &Path) -> (i32, Value) {
    let out = croc()
        .arg("solve")
        .arg(path)
        .arg("--json")
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    let v: Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (code, v)
}

fn points(v: &Value) -> Vec<[f64; 3]> {
    serde_json::from_value(v["curve"]["control_points"].clone()).unwrap()
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

/// `croc verify FILE RESULT` on a result written to a temporary file.
fn verify(file: &Path, result: &Value) -> (i32, String) {
    verify_at(file, result, 2000)
}

/// [`verify`] at `samples` times per phase.
fn verify_at(file: &Path, result: &Value, samples: usize) -> (i32, String) {
    verify_with(file, result, &["--samples", &samples.to_string()])
}

/// `croc verify ARGS FILE RESULT` on a result written to a temporary file.
fn verify_with(file: &Path, result: &Value, args: &[&str]) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("result.json");
    std::fs::write(&path, result.to_string()).unwrap();
    let out = croc()
        .arg("verify")
        .args(args)
        .arg(file)
        .arg(&path)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap() + &String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn shipped_scenarios_have_their_expected_status() {
    let expected = [
        ("walking_step.toml", 0, "feasible"),
        ("quick_step.toml", 0, "feasible"),
        ("free_end_step.toml", 0, "feasible"),
        ("zero_step_capturable.toml", 0, "feasible"),
        ("zero_step_too_fast.toml", 1, "infeasible"),
        ("zero_step_angular_momentum.toml", 0, "feasible"),
        ("standing_on_a_point.toml", 0, "feasible"),
        ("one_step.toml", 0, "feasible"),
        ("one_step_margin.toml", 0, "feasible"),
        ("acceleration_bound_too_small.toml", 1, "infeasible"),
        ("inclined_platform.toml", 0, "feasible"),
        ("gap_crossing.toml", 0, "feasible"),
        ("flight_arc.toml", 0, "feasible"),
    ];
    let shipped = std::fs::read_dir(scenarios()).unwrap().count();
    assert_eq!(
        shipped,
        expected.len(),
        "every shipped scenario has an expected status here"
    );
    for (file, code, status) in expected {
        let path = scenarios().join(file);
        let (c, v) = solve_json(&path);
        assert_eq!((c, v["status"].as_str().unwrap()), (code, status), "{file}");
        if status == "feasible" {
            // Boundary conditions, contacts, kinematics, bounds: checked
            // independently of the solver.
            let (vc, text) = verify(&path, &v);
            assert_eq!(vc, 0, "{file}: {text}");
            assert!(text.contains("the curve satisfies the scenario"), "{text}");
            let pts = points(&v);
            let text = std::fs::read_to_string(&path).unwrap();
            let scenario: toml::Value = toml::from_str(&text).unwrap();
            let constraints = scenario["problem"]["constraints"].as_array().unwrap();
            if !constraints.iter().any(|c| c.as_str() == Some("end_pos")) {
                // A free end: the end point is the free point.
                let y: [f64; 3] = serde_json::from_value(v["free_point"].clone()).unwrap();
                assert!(close(*pts.last().unwrap(), y), "{file}: free end");
            }
            // Pieces tile [0, T].
            let phases = v["phases"].as_array().unwrap();
            assert_eq!(phases[0]["t_min"], 0.0);
            assert_eq!(phases.last().unwrap()["t_max"], v["curve"]["t_max"]);
        } else {
            assert!(v["certificate"]["gap"].as_f64().unwrap() < 0.0, "{file}");
            assert!(v["curve"].is_null());
        }
    }
}

#[test]
fn verify_rejects_a_tampered_curve() {
    let path = scenarios().join("walking_step.toml");
    let (_, mut v) = solve_json(&path);
    // Lift the middle control point 0.3 m: the kinematic box (z <= 0.9) and
    // the contacts no longer hold.
    v["curve"]["control_points"][3][2] = serde_json::json!(1.4);
    let (code, text) = verify(&path, &v);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("VIOLATED"), "{text}");
    // An infeasible result has no curve to check: bad input.
    let (_, v) = solve_json(&scenarios().join("zero_step_too_fast.toml"));
    let (code, text) = verify(&scenarios().join("zero_step_too_fast.toml"), &v);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("no curve to verify"), "{text}");
}

#[test]
fn verify_rejects_a_result_that_disagrees_with_itself_and_zero_samples() {
    for file in ["walking_step.toml", "zero_step_capturable.toml"] {
        let path = scenarios().join(file);
        let (_, mut v) = solve_json(&path);
        assert_eq!(verify(&path, &v).0, 0, "{file}");
        // The curve untouched, its free point moved 1 mm.
        let x = v["free_point"][0].as_f64().unwrap();
        v["free_point"][0] = serde_json::json!(x + 1e-3);
        let (code, text) = verify(&path, &v);
        assert_eq!(code, 1, "{file}: {text}");
        assert!(text.contains("free point   1.000e-3 m"), "{file}: {text}");
        // No time checked is no verdict: bad input.
        let (code, text) = verify_at(&path, &v, 0);
        assert_eq!(code, 2, "{file}: {text}");
        assert!(text.contains("--samples 0"), "{text}");
    }
}

#[test]
fn verify_binds_a_result_to_its_scenario() {
    let path = scenarios().join("zero_step_capturable.toml");
    let (_, good) = solve_json(&path);
    let (code, text) = verify(&path, &good);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("(problem.durations[0])"), "{text}");
    // (what the refusal must name, an edit of the result)
    type Edit = fn(&mut Value);
    let edits: [(&str, Edit); 7] = [
        ("curve.t_max", |v| {
            v["durations"] = serde_json::json!([0.34744])
        }),
        ("curve.t_max", |v| v["durations"] = serde_json::json!([5.0])),
        ("curve.t_max", |v| {
            let t = v["curve"]["t_max"].as_f64().unwrap();
            v["curve"]["t_max"] = serde_json::json!(2.0 * t);
        }),
        ("curve.t_min", |v| {
            v["curve"]["t_min"] = serde_json::json!(0.1)
        }),
        ("phases[0].t_max", |v| {
            v["phases"][0]["t_max"] = serde_json::json!(0.4)
        }),
        ("durations[0]", |v| {
            v["durations"] = serde_json::json!([-0.5])
        }),
        ("durations: the result has 2", |v| {
            v["durations"] = serde_json::json!([0.25, 0.25])
        }),
    ];
    for (what, edit) in edits {
        let mut v = good.clone();
        edit(&mut v);
        let (code, text) = verify(&path, &v);
        assert_eq!(code, 2, "{what}: {text}");
        assert!(text.contains(what), "expected `{what}` in: {text}");
    }
    // A consistent result whose durations the scenario does not list: its
    // own scenario accepts it; one of other candidates refuses it, unless
    // asked to check the curve alone.
    let other = std::fs::read_to_string(&path).unwrap();
    let moved = other.replacen(
        "durations = [[0.5], [1.0], [1.5]]",
        "durations = [[0.6], [0.7]]",
        1,
    );
    assert_ne!(moved, other, "the shipped durations line changed");
    let dir = tempfile::tempdir().unwrap();
    let moved_path = dir.path().join("other_candidates.toml");
    std::fs::write(&moved_path, moved).unwrap();
    let (code, text) = verify(&moved_path, &good);
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains("durations: [0.5] is none of the scenario's candidates"),
        "{text}"
    );
    let (code, text) = verify_with(&moved_path, &good, &["--samples", "200", "--curve-only"]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("the curve alone"), "{text}");
}

#[test]
fn verify_checks_the_candidate_of_an_undecided_answer() {
    // The quick step, refined adaptively for one round only: undecided.
    let text = std::fs::read_to_string(scenarios().join("quick_step.toml")).unwrap();
    let one_round = text.replace(
        "refine = \"adaptive\", max_rows = 4000 }",
        "refine = \"adaptive\", max_rows = 4000, max_rounds = 1 }",
    );
    assert_ne!(one_round, text, "the shipped formulation line changed");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("quick_step_one_round.toml");
    std::fs::write(&path, one_round).unwrap();
    let (code, v) = solve_json(&path);
    assert_eq!(v["status"], "undecided", "{v}");
    assert_eq!(code, 3, "undecided is no verdict");
    assert!(v["curve"].is_null(), "no proof, no curve");
    let candidate = &v["refinement"]["candidate_curve"]["control_points"];
    assert_eq!(candidate[3], v["refinement"]["candidate"]);
    // The candidate is checked between the samples, as a curve is.
    let (code, text) = verify(&path, &v);
    assert!(
        text.contains("the candidate of an undecided answer"),
        "{text}"
    );
    assert!(text.contains("verdict"), "{text}");
    assert_eq!(code, 0, "{text}");
    // And a moved candidate point is caught.
    let mut moved = v.clone();
    moved["refinement"]["candidate_curve"]["control_points"][3][2] = serde_json::json!(1.4);
    assert_eq!(verify(&path, &moved).0, 1);
}

#[test]
fn the_same_input_gives_the_same_json_in_fresh_processes() {
    for entry in std::fs::read_dir(scenarios()).unwrap() {
        let path = entry.unwrap().path();
        let run = || {
            croc()
                .arg("solve")
                .arg(&path)
                .arg("--json")
                .output()
                .unwrap()
                .stdout
        };
        let (a, b) = (run(), run());
        assert!(!a.is_empty());
        assert_eq!(a, b, "{}", path.display());
    }
    // The time is opt-in.
    let out = croc()
        .args(["solve", "--json", "--timing"])
        .arg(scenarios().join("one_step.toml"))
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["time_us"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_gap_is_crossed_dynamically_not_quasi_statically() {
    // The slow (near-static) combination fails; the walking-speed one wins.
    let (code, v) = solve_json(&scenarios().join("gap_crossing.toml"));
    assert_eq!((code, v["winner"].as_u64()), (0, Some(1)));
}

#[test]
fn a_push_only_the_angular_momentum_captures() {
    let path = scenarios().join("zero_step_angular_momentum.toml");
    let (code, v) = solve_json(&path);
    assert_eq!((code, v["status"].as_str()), (0, Some("feasible")));
    assert_eq!(v["variant"], "c0_dc0_dc1_ddc1_l0_l1");
    let l: Vec<[f64; 3]> =
        serde_json::from_value(v["angular_momentum"]["control_points"].clone()).unwrap();
    // From L = 0 out to the free point and back to rest.
    assert_eq!((l.len(), l[0], l[2]), (3, [0.0; 3], [0.0; 3]));
    assert!(l[1].iter().any(|x| x.abs() > 0.1), "{l:?}");
    // The verifier adds dL/dt to the torque; with L = 0 throughout (its
    // boundary values still met) the same CoM curve fails the contacts.
    let (vc, text) = verify(&path, &v);
    assert_eq!(vc, 0, "{text}");
    let mut still = v.clone();
    still["angular_momentum"]["control_points"] =
        serde_json::json!([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
    let (vc, text) = verify(&path, &still);
    assert_eq!(vc, 1, "{text}");
    assert!(text.contains("VIOLATED"), "{text}");
    // The same push without angular momentum: no duration captures it.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace(r#", "init_am"]"#, "]")
        .replace("L = [0.0, 0.0, 0.0]", "");
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.toml");
    std::fs::write(&plain, text).unwrap();
    let (code, v) = solve_json(&plain);
    assert_eq!((code, v["status"].as_str()), (1, Some("infeasible")));
    // The weight of the rate of L against the acceleration: a heavier one
    // keeps L quieter.
    let weighted = |w: f64| {
        let text = std::fs::read_to_string(&path).unwrap().replace(
            r#"cost = "acceleration""#,
            &format!("cost = {{ acceleration = {{ angular_weight = {w} }} }}"),
        );
        std::fs::write(&plain, text).unwrap();
        let (code, v) = solve_json(&plain);
        assert_eq!(code, 0, "{w}");
        let l: Vec<[f64; 3]> =
            serde_json::from_value(v["angular_momentum"]["control_points"].clone()).unwrap();
        l[1][1].abs()
    };
    assert!(weighted(10.0) < weighted(1.0) && weighted(1.0) < weighted(0.1));
    // ... and a mistake without angular momentum, named.
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml"))
        .unwrap()
        .replace(
            r#"cost = "acceleration""#,
            "cost = { acceleration = { angular_weight = 2.0 } }",
        );
    std::fs::write(&plain, text).unwrap();
    let out = croc().arg("solve").arg(&plain).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("problem.cost.acceleration.angular_weight"),
        "{stderr}"
    );
    // L without init_am is a mistake, named.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace(r#", "init_am"]"#, "]");
    std::fs::write(&plain, text).unwrap();
    let out = croc().arg("solve").arg(&plain).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("init.L"));
}

#[test]
fn solve_without_a_file_runs_the_walking_step() {
    let out = croc().arg("solve").output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("status      feasible"), "{text}");
    assert!(text.contains("walking step"), "{text}");
}

#[test]
fn json_scenarios_read_like_toml_ones() {
    let text = std::fs::read_to_string(scenarios().join("one_step.toml")).unwrap();
    let value: toml::Value = toml::from_str(&text).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one_step.json");
    std::fs::write(&path, serde_json::to_string(&value).unwrap()).unwrap();
    let (code, v) = solve_json(&path);
    let (code_toml, v_toml) = solve_json(&scenarios().join("one_step.toml"));
    assert_eq!((code, &v["free_point"]), (code_toml, &v_toml["free_point"]));
}

/// Writes the walking step with `edit` applied and runs `croc solve` on it.
/// Too many rows for the workspace: blamed on what sets their count. In a
/// continuous problem that is a phase's rows, not the durations (whose
/// message once said "use fewer samples" where nothing is sampled).
#[test]
fn too_many_rows_name_the_phase_that_has_them() {
    let rows = vec!["[0.0, 0.0, 1.0]"; 12_000].join(", ");
    let bounds = vec!["2.0"; 12_000].join(", ");
    let heavy = format!("kinematics = {{ A = [{rows}], b = [{bounds}] }}");
    // The first phase's kinematics, the only ones made heavy.
    let light = "kinematics = { A = [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]], b = [0.9, -0.6] }";
    let (code, stdout, stderr) = malformed(|t| t.replacen(light, &heavy, 1), "heavy.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(stderr.contains("phase[0]: the problem needs"), "{stderr}");
    assert!(!stderr.contains("durations"), "{stderr}");
}

fn malformed(edit: impl Fn(String) -> String, name: &str) -> (Option<i32>, String, String) {
    let text = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, edit(text)).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    (
        out.status.code(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn bad_files_exit_2_naming_the_field() {
    // (text to replace, replacement, what the error must say)
    let cases = [
        ("[robot]", "[robot", "bad.toml:7:7: invalid table header"),
        ("mass = 50.0", "mass = \"heavy\"", "robot.mass"),
        ("mass = 50.0\n", "", "robot"),
        (
            "mass = 50.0",
            "mass = nan",
            "robot.mass: not a finite number",
        ),
        ("mass = 50.0", "mass = -5.0", "robot.mass: must be positive"),
        (
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, 0.0]",
            "phase[0].contacts[0].rectangle.normal: zero vector",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { refine = \"uniform\" } }",
            "problem.formulation.continuous.refine: unknown refinement `uniform` (\"adaptive\")",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { refine = \"adaptive\", max_rounds = 0 } }",
            "problem.formulation.continuous.max_rounds: 1 to 256 rounds",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { subdivisions = 2, max_rows = 100 } }",
            "problem.formulation.continuous: max_rows and max_rounds go with refine",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { elevation = 17 } }",
            "problem.formulation.continuous.elevation: 0 to 16 degrees",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { elevation = 2, subdivisions = 2 } }",
            "problem.formulation.continuous: needs one of `subdivisions`, `elevation` or `refine`",
        ),
        (
            "\"end_acc\"]",
            "\"end_snap\"]",
            "problem.constraints[5]: unknown constraint `end_snap` (known: init_pos, init_vel, init_acc, end_pos, end_vel, end_acc, init_jerk, end_jerk, init_am, end_am)",
        ),
        (
            "\"end_acc\"]",
            "\"end_jerk\"]",
            "problem.constraints: no generated curve variant has exactly [init_pos, init_vel, init_acc, end_pos, end_vel, end_jerk]: end_jerk needs end_acc",
        ),
        (
            "c = [0.15, 0.0, 0.8]",
            "c = [0.15, 0.0, 0.8]\ndddc = [1.0, 0.0, 0.0]",
            "goal.dddc: the constraints have no end_jerk, so nothing uses it",
        ),
        (
            "c = [0.0, 0.0, 0.8]",
            "c = [0.0, 0.0, 0.8]\nddc = [0.0, 0.0, 2e4]",
            "init.ddc: 2e4 is out of range (accepted: magnitude at most 1e4 m/s^2)",
        ),
        // One rule at both ends: a part no constraint uses is refused.
        (
            "c = [0.0, 0.0, 0.8]",
            "c = [0.0, 0.0, 0.8]\ndddc = [0.0, 0.0, 1.0]",
            "init.dddc: the constraints have no init_jerk, so nothing uses it",
        ),
        (
            "kind = \"transition\"",
            "kind = \"zero_step\"",
            "problem.constraints[3]",
        ),
        (
            "[[0.3, 0.3, 0.3], [0.6",
            "[[0.3, 0.3], [0.6",
            "problem.durations[0]: 2 durations for 3 phases",
        ),
        (
            "length = 0.2172",
            "lenght = 0.2172",
            "phase[0].contacts[0].rectangle",
        ),
        (
            "durations = [[0.3, 0.3, 0.3]",
            "durations = [[0.0, 0.3, 0.3]",
            "problem.durations[0][0]",
        ),
        // Absurd but finite: bad input, the field named, the range stated.
        (
            "margin = 0.0",
            "margin = 1e308",
            "problem.margin: 1e308 is out of range (accepted: 0e0 to 1e4 m)",
        ),
        (
            "durations = [[0.3, 0.3, 0.3]",
            "durations = [[5e-324, 0.3, 0.3]",
            "problem.durations[0][0]: 5e-324 is out of range (accepted: 1e-3 to 1e3 s)",
        ),
        (
            "center = [0.0, 0.1, 0.0]",
            "center = [1e200, 0.1, 0.0]",
            "phase[0].contacts[0].rectangle.center: out of range (accepted: magnitude at most 1e4 m)",
        ),
        (
            "c = [0.0, 0.0, 0.8]",
            "c = [0.0, 0.0, 1e200]",
            "init.c: 1e200 is out of range",
        ),
        (
            "mass = 50.0",
            "mass = 1e9",
            "robot.mass: 1e9 is out of range (accepted: 1e-3 to 1e6 kg)",
        ),
        // A positive quantity: 0 is not offered as accepted, and a
        // quantity without a unit ends without a space.
        (
            "}, mu = 0.5 }",
            "}, mu = 1e6 }",
            "phase[0].contacts[0].mu: 1e6 is out of range (accepted: above 0, at most 1e3)",
        ),
        (
            "margin = 0.0",
            "margin = 0.0\ntolerance = 0.5",
            "problem.tolerance: 5e-1 is out of range (accepted: 1e-12 to 1e-2 m)",
        ),
        (
            "margin = 0.0",
            "margin = 0.0\nmax_iterations = -3",
            "problem.max_iterations",
        ),
        (
            "margin = 0.0",
            "margin = 0.0\nmax_iterations = 99999999999999999999999",
            "number too large to fit in target type (in `problem.max_iterations`)",
        ),
        (
            "mu = 0.5 }",
            "mu = -0.5 }",
            "phase[0].contacts[0].mu: must be positive, found -0.5",
        ),
        (
            "center = [0.0, 0.1, 0.0]",
            "center = [nan, 0.1, 0.0]",
            "phase[0].contacts[0].rectangle.center: not a finite number",
        ),
        // The goal holds what the constraints use, and only that.
        (
            "\"end_pos\", ",
            "",
            "goal.c: the constraints have no end_pos",
        ),
        (
            "[goal]\nc = [0.15, 0.0, 0.8]",
            "[goal]\ndc = [0.1, 0.0, 0.0]",
            "goal.c: missing: the constraints have end_pos",
        ),
        (
            "[[phase]]   # single support on the left foot\ncontacts",
            "[[phase]]   # single support on the left foot\nflight = false\ncontacts",
            "phase[1]: needs exactly one of `contacts`, `cone` or `flight = true`",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { subdivisions = 0 } }",
            "problem.formulation.continuous.subdivisions: 1 to 64 sub-pieces per phase",
        ),
        (
            "formulation = \"continuous\"",
            "formulation = { continuous = { subdivisions = 2 }, discretized = { points_per_phase = 3 } }",
            "problem.formulation: needs exactly one of `continuous` or `discretized`",
        ),
    ];
    for (from, to, needle) in cases {
        let (code, stdout, stderr) = malformed(|t| t.replacen(from, to, 1), "bad.toml");
        assert_eq!(code, Some(2), "{needle}: {stderr}");
        assert!(stdout.is_empty(), "{needle}: partial output {stdout}");
        assert!(stderr.contains(needle), "expected `{needle}` in: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn the_iteration_budget_comes_from_the_scenario() {
    let edit = |budget: &'static str| {
        move |t: String| t.replacen("margin = 0.0", &format!("margin = 0.0\n{budget}"), 1)
    };
    let (code, stdout, stderr) = malformed(edit("max_iterations = 1"), "budget.toml");
    assert_eq!(code, Some(3), "{stdout}{stderr}");
    assert!(stdout.contains("iteration"), "{stdout}");
    // No iteration at all is no budget: refused, named.
    let (code, _, stderr) = malformed(edit("max_iterations = 0"), "budget.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("problem.max_iterations: 0 allows no iteration"),
        "{stderr}"
    );
    let (code, stdout, stderr) = malformed(edit("max_iterations = 50"), "budget.toml");
    assert_eq!(code, Some(0), "{stdout}{stderr}");
}

#[test]
fn a_warm_start_comes_from_the_scenario_and_keeps_the_answer() {
    let (_, cold, _) = malformed(|t| t, "cold.toml");
    let warm = |t: String| t.replacen("margin = 0.0", "margin = 0.0\nwarm_start = true", 1);
    let (code, stdout, stderr) = malformed(warm, "warm.toml");
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    // The same verdict, durations, free point and cost as printed (the
    // timing on the rows line differs).
    let answer = |out: &str| out.lines().take(5).collect::<Vec<_>>().join("\n");
    assert_eq!(answer(&stdout), answer(&cold));
    let bad = |t: String| t.replacen("margin = 0.0", "margin = 0.0\nwarm_start = 1", 1);
    let (code, _, stderr) = malformed(bad, "bad.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("warm_start"), "{stderr}");
}

/// Writes `text` to `name` in a temporary folder and runs `croc solve` on it.
fn solve_text(text: &str, name: &str) -> (Option<i32>, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    (
        out.status.code(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn a_phase_says_what_holds_the_robot_up() {
    let base = "schema = 1\n[robot]\nmass = 50.0\n[problem]\nkind = \"zero_step\"\n\
                constraints = [\"init_pos\", \"init_vel\"]\ndurations = [[0.5]]\n\
                [init]\nc = [0.1, 0.1, 0.8]\n[[phase]]\n";
    let cases = [
        (
            "contacts = []",
            2,
            "phase[0].contacts: empty list (a phase without contact is written `flight = true`)",
        ),
        (
            "cone = { H = [], h = [] }",
            2,
            "phase[0].cone: no rows: write `cone = \"unconstrained\"`",
        ),
        (
            "cone = \"whatever\"",
            2,
            "phase[0].cone: unknown cone `whatever`",
        ),
        (
            "flight = false",
            2,
            "phase[0].flight: only `flight = true` is meaningful",
        ),
        // Standing still with every wrench allowed: feasible; in flight: not.
        ("cone = \"unconstrained\"", 0, ""),
        ("flight = true", 1, ""),
    ];
    for (phase, code, needle) in cases {
        let (c, _, stderr) = solve_text(&format!("{base}{phase}\n"), "phase.toml");
        assert_eq!(c, Some(code), "{phase}: {stderr}");
        assert!(stderr.contains(needle), "{phase}: {stderr}");
    }
}

#[test]
fn toml_syntax_errors_always_say_something() {
    // toml leaves these messages empty (found by the scenario fuzz target).
    for text in ["\r", "#\0"] {
        let (code, _, stderr) = solve_text(text, "bad.toml");
        assert_eq!(code, Some(2));
        assert!(
            stderr.contains("bad.toml:1:") && stderr.contains("invalid TOML syntax"),
            "{stderr:?}"
        );
    }
}

#[test]
fn json_errors_name_the_place() {
    let text = std::fs::read_to_string(scenarios().join("one_step.toml")).unwrap();
    let value: toml::Value = toml::from_str(&text).unwrap();
    let json = serde_json::to_string_pretty(&value).unwrap();
    // A syntax error: file, line and column.
    let broken = json.replacen("\"mass\": 50.0", "\"mass\": 50.0,,", 1);
    let (code, _, stderr) = solve_text(&broken, "bad.json");
    assert_eq!(code, Some(2));
    assert!(stderr.contains("bad.json:"), "{stderr}");
    let at: Vec<&str> = stderr
        .split("bad.json:")
        .nth(1)
        .unwrap()
        .splitn(3, ':')
        .collect();
    assert!(
        at[0].parse::<usize>().is_ok() && at[1].parse::<usize>().is_ok(),
        "{stderr}"
    );
    assert!(!stderr.contains('?'), "{stderr}");
    // A field of the wrong type: its path.
    let wrong = json.replacen("\"mass\": 50.0", "\"mass\": \"heavy\"", 1);
    let (code, _, stderr) = solve_text(&wrong, "bad.json");
    assert_eq!(code, Some(2));
    assert!(stderr.contains("robot.mass: invalid type"), "{stderr}");
    // A top level that is not an object.
    let (code, _, stderr) = solve_text(&format!("[{json}]"), "bad.json");
    assert_eq!(code, Some(2));
    assert!(
        stderr.contains("the top level must be an object") && stderr.contains("an array"),
        "{stderr}"
    );
}

/// `croc ARGS` into a pipe closed after 10 bytes (as `head -c 10` does)
/// ends quietly: exit 0, nothing on stderr.
fn ends_quietly_on_a_closed_pipe(args: &[&std::ffi::OsStr]) {
    use std::io::Read;
    use std::process::{Command as Process, Stdio};
    let mut child = Process::new(env!("CARGO_BIN_EXE_croc"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    // Dropping the read end closes it.
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{args:?}");
    assert_eq!(String::from_utf8(out.stderr).unwrap(), "", "{args:?}");
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    // ~90 kB of generated Rust, more than a pipe holds: the writer meets
    // the closed pipe while writing.
    ends_quietly_on_a_closed_pipe(&["expand".as_ref(), "c0_dc0_ddc0_ddc1_dc1_c1".as_ref()]);
}

#[test]
fn expand_takes_the_parts_in_any_order_and_lists_the_known_variants() {
    let out = croc().args(["expand", "c1_dc0_c0"]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("impl ::croc_kernel::CurveVariant for C0Dc0C1"));
    let out = croc().args(["expand", "c0_jerk"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("unknown variant `c0_jerk`") && stderr.contains("c0_dc0_ddc0_ddc1_dc1_c1"),
        "{stderr}"
    );
}

#[test]
fn wrong_phase_count_for_capturability() {
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml")).unwrap();
    let two = text.clone() + &text[text.find("[[phase]]").unwrap()..];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.toml");
    std::fs::write(&path, two).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("phase: 2 phase(s) for a zero_step problem, needs 1"),
        "{stderr}"
    );
}

#[test]
fn cone_prints_rows_that_contain_the_generators() {
    let out = croc()
        .args(["cone", "--json", "--phase", "2"])
        .arg(scenarios().join("walking_step.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let h: Vec<[f64; 6]> = serde_json::from_value(v["H"].clone()).unwrap();
    let g: Vec<[f64; 6]> = serde_json::from_value(v["generators"].clone()).unwrap();
    assert_eq!((h.len(), g.len()), (38, 32));
    for row in &h {
        for col in &g {
            assert!(row.iter().zip(col).map(|(a, b)| a * b).sum::<f64>() <= 1e-8);
        }
    }
    // The text prints what it counts: 38 rows, then 32 generators.
    let out = croc()
        .args(["cone", "--phase", "2"])
        .arg(scenarios().join("walking_step.toml"))
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("phase 2: 38 rows H w_full <= h, 32 generators\n"),
        "{text}"
    );
    let (rows, generators) = text.split_once("generators (").unwrap();
    assert_eq!(
        rows.lines().filter(|l| l.ends_with("<= 0")).count(),
        38,
        "{text}"
    );
    assert_eq!(
        generators.lines().filter(|l| l.starts_with("  [")).count(),
        32,
        "{text}"
    );
    let out = croc()
        .args(["cone", "--phase", "7"])
        .arg(scenarios().join("walking_step.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn expand_shows_the_generated_rust() {
    let out = croc().args(["expand", "c0_dc0_c1"]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("impl ::croc_kernel::CurveVariant for C0Dc0C1"));
    // Outside a checkout: the derivation built in, the same code.
    let elsewhere = tempfile::tempdir().unwrap();
    let out = croc()
        .args(["expand", "c0_dc0_c1"])
        .current_dir(elsewhere.path())
        .env_remove("CROC_ROOT")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), text);
    assert_eq!(
        croc()
            .args(["expand", "c9"])
            .output()
            .unwrap()
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn the_schema_example_scenario_is_valid() {
    let readme = doc("COMMAND.md");
    let start = readme
        .find("```toml\n")
        .expect("a toml example in docs/COMMAND.md")
        + 8;
    let end = start + readme[start..].find("```").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("readme.toml");
    std::fs::write(&path, &readme[start..end]).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "the schema example is rejected: {stderr}"
    );
}

#[test]
fn plot_writes_an_svg_of_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("step.svg");
    let out = croc()
        .arg("plot")
        .arg(scenarios().join("walking_step.toml"))
        .arg("-o")
        .arg(&svg)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    for needle in [
        "top view",
        "side view",
        "CoM path",
        "control points",
        "phase 0 contacts",
        "phase 2 contacts",
        "ddc against time",
        "phase 1: t in [0.300, 0.600] s, 1 contact(s)",
        "c0_dc0_ddc0_ddc1_dc1_c1",
    ] {
        assert!(text.contains(needle), "{needle}");
    }
    // Tick labels never read `-0` (a value that rounds to zero is `0`).
    let labels: Vec<&str> = text
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next())
        .map(str::trim)
        .collect();
    assert!(
        !labels.iter().any(|l| l
            .trim_start_matches('-')
            .trim_matches(['0', '.'])
            .is_empty()
            && l.starts_with('-')),
        "a -0 tick: {labels:?}"
    );
    // A hand on a wall (a point contact) shows its normal.
    let walking = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let hand =
        "contacts = [\n  { points = [[0.1, 0.45, 1.0]], normal = [0.0, -1.0, 0.0], mu = 0.6 },";
    let with_hand = walking.replacen("contacts = [", hand, 1);
    assert_ne!(with_hand, walking);
    let hand_toml = dir.path().join("hand.toml");
    std::fs::write(&hand_toml, with_hand).unwrap();
    let hand_svg = dir.path().join("hand.svg");
    let out = croc()
        .arg("plot")
        .arg(&hand_toml)
        .arg("-o")
        .arg(&hand_svg)
        .output()
        .unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let drawn = std::fs::read_to_string(&hand_svg).unwrap();
    assert!(
        drawn.contains("contact normals (points)"),
        "no normal drawn"
    );
    assert!(
        !text.contains("contact normals"),
        "the step has no point contact"
    );
    // An infeasible answer has no curve: the contacts are drawn, the title
    // says so, and the exit code is that of an infeasible answer.
    let none = dir.path().join("none.svg");
    for args in [
        vec![
            "solve".to_string(),
            "--plot".into(),
            none.display().to_string(),
        ],
        vec!["plot".to_string(), "-o".into(), none.display().to_string()],
    ] {
        let out = croc()
            .args(&args)
            .arg(scenarios().join("zero_step_too_fast.toml"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let text = std::fs::read_to_string(&none).unwrap();
        assert!(text.contains("infeasible (no curve)"), "{args:?}");
        std::fs::remove_file(&none).unwrap();
    }
}

#[test]
fn batch_runs_a_folder_and_summarises() {
    let out = croc().arg("batch").arg(scenarios()).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("13 scenarios: 11 feasible, 2 infeasible, 0 other, 0 errors"),
        "{text}"
    );
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "schema = 2").unwrap();
    let out = croc()
        .args(["batch", "--json"])
        .arg(scenarios().join("one_step.toml"))
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["summary"]["feasible"], 1);
    assert_eq!(v["summary"]["errors"], 1);
    assert_eq!(v["scenarios"][1]["status"], "error");
}

#[test]
fn batch_reads_standard_input_keeps_its_columns_and_ends_quietly_on_a_closed_pipe() {
    // `-`: one scenario piped in, beside a file, and a bad file whose row
    // keeps the table's columns (its message below the table).
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "schema = 2").unwrap();
    let text = std::fs::read_to_string(scenarios().join("one_step.toml")).unwrap();
    let out = croc()
        .args(["batch", "-"])
        .arg(&bad)
        .arg(scenarios().join("flight_arc.toml"))
        .write_stdin(text)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let table = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = table.lines().take(4).collect();
    assert!(
        rows[1].starts_with("-") && rows[1].contains("feasible"),
        "{table}"
    );
    let column = |row: &str| row.find("  -  ").or_else(|| row.find(" 0 "));
    let widths: Vec<usize> = rows[1..].iter().map(|r| r.len()).collect();
    assert!(
        widths.windows(2).all(|w| w[0] == w[1]),
        "ragged rows:\n{table}"
    );
    assert!(
        rows[2].contains("error") && column(rows[2]).is_some(),
        "{table}"
    );
    assert!(table.contains("errors:\nbad.toml: "), "{table}");
    let twice = croc().args(["batch", "-", "-"]).output().unwrap();
    assert_eq!(twice.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&twice.stderr).contains("given twice"));
    // The whole folder's answers, curves included (more than a pipe
    // holds), into a closed pipe.
    let folder = scenarios();
    ends_quietly_on_a_closed_pipe(&[
        "batch".as_ref(),
        "--json".as_ref(),
        "--results".as_ref(),
        folder.as_os_str(),
    ]);
}

#[test]
fn derive_outside_a_checkout_names_the_place_and_croc_root() {
    let dir = tempfile::tempdir().unwrap();
    let out = croc()
        .arg("derive")
        .current_dir(dir.path())
        .env_remove("CROC_ROOT")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no derivation/variants.toml in")
            && stderr.contains(&dir.path().display().to_string())
            && stderr.contains("CROC_ROOT"),
        "{stderr}"
    );
}

/// docs/EMBEDDING.md's table of workspace bytes is what `croc solve`
/// prints for each scenario it names (`| \`a\` / \`b\` | rows | f64 | f32 |`,
/// a pair's figures `x / y`, a list's shared).
#[test]
fn the_embedding_guides_workspace_bytes_are_what_solve_prints() {
    let guide = doc("EMBEDDING.md");
    let start = guide
        .find("| scenario | rows | f64 | f32 |")
        .expect("the table");
    let mut checked = 0;
    for line in guide[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
    {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let names: Vec<&str> = cells[0].split('`').skip(1).step_by(2).collect();
        let figures = |cell: &str| -> Vec<String> {
            cell.split('/').map(|v| v.trim().replace(',', "")).collect()
        };
        let (rows, f64s, f32s) = (figures(cells[1]), figures(cells[2]), figures(cells[3]));
        for (k, name) in names.iter().enumerate() {
            let pick = |v: &[String]| v.get(k).or(v.first()).cloned().unwrap();
            let out = croc()
                .arg("solve")
                .arg(scenarios().join(format!("{name}.toml")))
                .output()
                .unwrap();
            let text = String::from_utf8(out.stdout).unwrap();
            let printed = text.lines().find(|l| l.starts_with("workspace")).unwrap();
            let expected_rows = format!("{} rows", pick(&rows));
            let expected = format!("{} bytes in f64, {} in f32", pick(&f64s), pick(&f32s));
            assert!(
                printed.contains(&expected_rows) && printed.contains(&expected),
                "docs/EMBEDDING.md says {name}: {expected_rows}, {expected}; croc solve: {printed}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 13, "every shipped scenario is in the table");
}

#[test]
fn verify_reads_the_result_from_standard_input() {
    let path = scenarios().join("zero_step_capturable.toml");
    let (_, v) = solve_json(&path);
    let out = croc()
        .args(["verify", "--samples", "200"])
        .arg(&path)
        .arg("-")
        .write_stdin(v.to_string())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("the curve satisfies"));
    let out = croc().args(["verify", "-", "-"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot both be `-`"));
}

#[test]
fn batch_answers_are_the_same_on_any_number_of_threads() {
    let answers = |threads: &str| {
        let out = croc()
            .args(["batch", "--json", "--threads", threads])
            .arg(scenarios())
            .arg(scenarios())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{threads} threads");
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        v["scenarios"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["file"].clone(), s["status"].clone(), s["winner"].clone()))
            .collect::<Vec<_>>()
    };
    let one = answers("1");
    assert_eq!(one.len(), 26);
    assert_eq!(one, answers("3"));
    let out = croc()
        .args(["batch", "--threads", "0"])
        .arg(scenarios())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--threads"));
}

#[test]
fn nearly_dependent_sampled_rows_give_a_valid_certificate() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/near_dependent_rows.toml");
    let (code, v) = solve_json(&path);
    assert_eq!((code, v["status"].as_str().unwrap()), (1, "infeasible"));
    assert!(v["certificate"]["residual"].as_f64().unwrap() < 1e-12);
    assert!(v["certificate"]["gap"].as_f64().unwrap() < -1e-3);
}

/// The walking step solved with `formulation` in place of its own (exit 0).
fn walking_step_with(formulation: &str) -> Value {
    let text = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walking.toml");
    std::fs::write(
        &path,
        text.replacen("formulation = \"continuous\"", formulation, 1),
    )
    .unwrap();
    let (code, v) = solve_json(&path);
    assert_eq!(code, 0, "{v}");
    v
}

#[test]
fn sub_pieces_per_phase_are_a_formulation_of_their_own() {
    let solve = walking_step_with;
    let one = solve("formulation = { continuous = { subdivisions = 1 } }");
    let plain = solve("formulation = \"continuous\"");
    // One sub-piece is the continuous formulation, reported as such.
    assert_eq!(one, plain);
    let four = solve("formulation = { continuous = { subdivisions = 4 } }");
    assert_eq!(
        four["formulation"],
        serde_json::json!({ "continuous": { "subdivisions": 4 } })
    );
    assert_eq!(four["status"], "feasible");
    // Four times the rows before degenerate ones are dropped.
    assert_eq!(
        four["workspace_rows"].as_u64(),
        plain["workspace_rows"].as_u64().map(|r| 4 * r)
    );
    // The cheaper curve the larger feasible set allows, never a dearer one.
    assert!(four["cost"].as_f64().unwrap() <= plain["cost"].as_f64().unwrap() * (1.0 + 1e-9));
}

#[test]
fn jerk_constraints_fix_the_third_derivative_at_the_ends() {
    // Capturability from a state with a jerk: the curve starts with it.
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml")).unwrap();
    let text = text
        .replacen(
            r#"constraints = ["init_pos", "init_vel"]"#,
            r#"constraints = ["init_pos", "init_vel", "init_acc", "init_jerk"]"#,
            1,
        )
        .replacen(
            "dc = [0.1, 0.0, 0.0]",
            "dc = [0.1, 0.0, 0.0]\ndddc = [-0.5, 0.2, 0.0]",
            1,
        );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("jerk.toml");
    std::fs::write(&path, text).unwrap();
    let (code, v) = solve_json(&path);
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["variant"], "c0_dc0_ddc0_dddc0_dc1_ddc1");
    assert_eq!(v["status"], "feasible", "{v}");
    let p = points(&v);
    assert_eq!(p.len(), 7);
    let total: f64 = serde_json::from_value::<Vec<f64>>(v["durations"].clone())
        .unwrap()
        .iter()
        .sum();
    // dddc(0) = n (n-1) (n-2) / T^3 (P3 - 3 P2 + 3 P1 - P0), n = 6.
    let jerk: [f64; 3] = std::array::from_fn(|k| {
        120.0 / total.powi(3) * (p[3][k] - 3.0 * p[2][k] + 3.0 * p[1][k] - p[0][k])
    });
    assert!(close(jerk, [-0.5, 0.2, 0.0]), "{jerk:?}");
    // The independent verifier checks the jerk too: moving P3 alone (no
    // other boundary condition reads it) breaks only the jerk.
    let (code, out) = verify(&path, &v);
    assert_eq!(code, 0, "{out}");
    let mut off = v.clone();
    off["curve"]["control_points"][3][1] = serde_json::json!(p[3][1] + 1e-3);
    let (code, out) = verify(&path, &off);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("boundary"), "{out}");
}

#[test]
fn elevation_and_adaptive_refinement_are_formulations_with_their_reports() {
    let solve = walking_step_with;
    let plain = solve("formulation = \"continuous\"");
    assert_eq!(plain["refinement"], Value::Null);
    // No elevation is the continuous formulation.
    assert_eq!(
        solve("formulation = { continuous = { elevation = 0 } }"),
        plain
    );
    let elevated = solve("formulation = { continuous = { elevation = 2 } }");
    assert_eq!(
        elevated["formulation"],
        serde_json::json!({ "continuous": { "elevation": 2 } })
    );
    assert_eq!(elevated["status"], "feasible");
    assert!(elevated["cost"].as_f64().unwrap() <= plain["cost"].as_f64().unwrap() * (1.0 + 1e-9));
    // Adaptive: what the continuous formulation proves in one round, with
    // the same answer; the report says so.
    let adaptive =
        solve("formulation = { continuous = { refine = \"adaptive\", max_rows = 5000 } }");
    assert_eq!(
        adaptive["formulation"],
        serde_json::json!({ "continuous": { "refine": "adaptive", "max_rows": 5000, "max_rounds": 16 } })
    );
    assert_eq!(adaptive["status"], "feasible");
    assert_eq!(adaptive["free_point"], plain["free_point"]);
    assert_eq!(
        adaptive["refinement"],
        serde_json::json!({
            "rounds": 1,
            "pieces": 3,
            "sufficient_rows": plain["rows"],
            "necessary_rows": 0,
            "candidate": null,
            "candidate_curve": null,
            "candidate_angular_momentum": null,
        })
    );
}

#[test]
fn the_gap_is_crossed_dynamically_and_only_fast_enough() {
    let path = scenarios().join("gap_crossing.toml");
    let (code, v) = solve_json(&path);
    assert_eq!(code, 0, "{v}");
    // The slow (near-static) combination was tried first and failed.
    assert_eq!(v["winner"], 1, "{v}");
    let (code, out) = verify(&path, &v);
    assert_eq!(code, 0, "{out}");
    // When the right foot lands, the CoM is past the left toe (x = 0.11):
    // supported by the left foot alone, it was falling forward.
    let first = &v["phases"][0]["control_points"];
    let landing = first[first.as_array().unwrap().len() - 1][0]
        .as_f64()
        .unwrap();
    assert!(landing > 0.2, "{landing}");
    // Below sqrt(g / z) 0.11 m/s the CoM cannot pass the toe: no crossing
    // at any of a grid of durations.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("dc = [0.5, 0.0, 0.0]", "dc = [0.3, 0.0, 0.0]");
    let grid: Vec<String> = [0.2, 0.3, 0.4, 0.6]
        .iter()
        .flat_map(|a| [0.05, 0.1, 0.2].map(move |b| format!("[{a}, {b}, {a}]")))
        .collect();
    let text = text.replacen(
        "durations = [[1.5, 1.0, 1.5], [0.3, 0.1, 0.3]]",
        &format!("durations = [{}]", grid.join(", ")),
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let slow = dir.path().join("slow.toml");
    std::fs::write(&slow, text).unwrap();
    let (code, v) = solve_json(&slow);
    assert_eq!(
        (code, &v["status"]),
        (1, &serde_json::json!("infeasible")),
        "{v}"
    );
}

#[test]
fn adaptive_refinement_proves_what_the_continuous_formulation_cannot() {
    let path = scenarios().join("quick_step.toml");
    let (code, v) = solve_json(&path);
    assert_eq!(code, 0, "{v}");
    let r = &v["refinement"];
    assert_eq!(r["rounds"], 2, "{v}");
    // The workspace it asks for is its row budget.
    assert_eq!(v["workspace_rows"], 4000, "{v}");
    assert!(r["pieces"].as_u64().unwrap() > 3, "{v}");
    // The independent verifier, at dense samples of every phase.
    let (code, out) = verify(&path, &v);
    assert_eq!(code, 0, "{out}");
    // The paper's formulation on the same step: infeasible.
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "formulation = { continuous = { refine = \"adaptive\", max_rows = 4000 } }",
        "formulation = \"continuous\"",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.toml");
    std::fs::write(&plain, text).unwrap();
    let (code, v) = solve_json(&plain);
    assert_eq!(
        (code, &v["status"]),
        (1, &serde_json::json!("infeasible")),
        "{v}"
    );
}

/// Issue 23's lost verdict: a clearly infeasible transition (a sampled LP
/// has slack -31 m for |y| <= 1e4 m) that once ended in `numerical_error`
/// at every duration from 0.175 to 0.325 s, continuous and adaptive: the
/// dual active set stopped on two nearly antiparallel rows whose
/// combination did not cancel to the tolerance. Now infeasible, with a
/// certificate that reaches beyond 10 m.
#[test]
fn the_lost_verdict_of_nearly_antiparallel_rows_is_infeasible() {
    let scenario = r#"{"schema":1,"robot":{"mass":88.771,"gravity":[0.0,0.0,-9.81]},"problem":{"kind":"transition","constraints":["init_pos","init_vel","init_acc","end_pos","end_vel"],"cost":"none","durations":[[DURATION]],"margin":0.0,"formulation":FORMULATION},"goal":{"c":[-0.00234,-0.15165,1.15399],"dc":[0.0224,0.0461,0.0]},"init":{"c":[-0.04379,-0.13389,0.91802],"dc":[0.13377,0.05171,0.01184],"ddc":[-0.1098,-0.002,0.1007]},"phase":[{"contacts":[{"points":[[-0.12578,-0.22108,0.21868],[-0.14311,-0.10193,0.21868],[0.08915,-0.06816,0.21868],[0.10647,-0.18731,0.21868]],"normal":[0.0,0.0,1.0],"mu":0.878}]}]}"#;
    let dir = tempfile::tempdir().unwrap();
    for formulation in [r#""continuous""#, r#"{"continuous":{"refine":"adaptive"}}"#] {
        for duration in ["0.175", "0.2", "0.25", "0.3", "0.325"] {
            let path = dir.path().join("lost.json");
            let text = scenario
                .replace("DURATION", duration)
                .replace("FORMULATION", formulation);
            std::fs::write(&path, text).unwrap();
            let (code, v) = solve_json(&path);
            let what = format!("{formulation} at {duration} s");
            assert_eq!(code, 1, "{what}");
            assert_eq!(v["status"], "infeasible", "{what}: {v}");
            let reach = &v["certificate"]["reach"];
            assert!(
                reach.is_null() || reach.as_f64().unwrap() >= 10.0,
                "{what}: {reach}"
            );
        }
    }
}

/// A margin needs contact rows to be kept from: with every phase
/// unconstrained the answer was feasible with `margin` and
/// `unbounded_margin` both null (issue 23, item 5); now it is bad input
/// that says why.
#[test]
fn a_margin_without_contact_rows_is_refused() {
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml")).unwrap();
    let stance = text.find("contacts = [").unwrap();
    let text = format!(
        "{}cone = \"unconstrained\"\n",
        &text[..stance].replace("cost = \"acceleration\"", "cost = \"margin\"")
    );
    refused(
        &text,
        "problem.cost: robust_margin: no phase has contact rows",
    );
}

/// `text` is bad input (exit 2, nothing on stdout) with `message` on stderr.
fn refused(text: &str, message: &str) {
    let (code, stdout, stderr) = solve_text(text, "refused.toml");
    assert_eq!(code, Some(2), "{stdout}{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(stderr.contains(message), "{stderr}");
}

/// An adaptive budget below the first round's rows bounds nothing: bad
/// input naming it (it once assembled 702 rows at `max_rows = 10`).
#[test]
fn an_adaptive_budget_below_the_first_round_is_refused() {
    let text = std::fs::read_to_string(scenarios().join("quick_step.toml")).unwrap();
    refused(
        &text.replace("max_rows = 4000", "max_rows = 10"),
        "problem.formulation.continuous.max_rows: 10 rows cannot hold",
    );
}

/// A budget is the rows a round assembles: the quick step's refined plan
/// takes 1,418 (its upper bound, 1,500 and more, once left it undecided).
#[test]
fn an_adaptive_budget_counts_the_rows_assembled() {
    let text = std::fs::read_to_string(scenarios().join("quick_step.toml")).unwrap();
    let status = |rows: usize| {
        let (_, stdout, stderr) = solve_text(
            &text.replace("max_rows = 4000", &format!("max_rows = {rows}")),
            "budget.toml",
        );
        let line = stdout.lines().nth(1).unwrap_or_default().to_string();
        (
            line.split_whitespace()
                .last()
                .unwrap_or_default()
                .to_string(),
            stderr,
        )
    };
    assert_eq!(status(1418).0, "feasible", "{:?}", status(1418));
    assert_eq!(status(1417).0, "undecided", "{:?}", status(1417));
}

/// `croc solve -` reads the scenario from standard input, TOML or JSON,
/// and answers as it does for the file.
#[test]
fn solve_reads_standard_input() {
    let path = scenarios().join("walking_step.toml");
    let (_, from_file) = solve_json(&path);
    let toml = std::fs::read_to_string(&path).unwrap();
    let json = serde_json::to_string(&toml::from_str::<Value>(&toml).unwrap()).unwrap();
    for text in [toml, json] {
        let out = croc()
            .args(["solve", "-", "--json"])
            .write_stdin(text)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v, from_file);
    }
    let out = croc()
        .args(["solve", "-"])
        .write_stdin("mass = ")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("croc: <stdin>:1:"));
}

/// `croc batch --json --results` carries each whole answer, curves
/// included, the same object `croc solve --json` prints.
#[test]
fn batch_results_are_the_answers_solve_prints() {
    let file = scenarios().join("one_step.toml");
    let out = croc()
        .args(["batch", "--json", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let (_, solved) = solve_json(&file);
    assert_eq!(v["scenarios"][0]["result"], solved);
    assert!(solved["curve"]["control_points"].is_array());
    // Without --json there is nothing to carry them.
    let out = croc()
        .args(["batch", "--results"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// A free end the scenario does not bound can fall below the feet: the
/// answer says so (issue 23, item 5), in the text and the JSON, and says
/// nothing for a curve that stays up.
#[test]
fn a_com_far_below_the_contacts_is_a_warning() {
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml")).unwrap();
    let falling = text
        .replace("dc = [0.1, 0.0, 0.0]", "dc = [0.1, 0.0, -3.0]")
        .replace("durations = [[0.5], [1.0], [1.5]]", "durations = [[2.0]]");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("falling.toml");
    std::fs::write(&path, falling).unwrap();
    let (code, v) = solve_json(&path);
    assert_eq!(code, 0);
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{v}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .starts_with("the CoM goes 1.82 m below the lowest contact"),
        "{warnings:?}"
    );
    let out = croc().arg("solve").arg(&path).output().unwrap();
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("\nwarning     the CoM goes"));
    let (_, standing) = solve_json(&scenarios().join("zero_step_capturable.toml"));
    assert_eq!(standing["warnings"], serde_json::json!([]));
}

/// A missing table or field is named itself, not the place it is missing
/// from (a JSON scenario without `schema` was `file:1:340`).
#[test]
fn a_missing_field_is_named() {
    let text = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let start = text.find("durations = ").unwrap();
    let end = start + text[start..].find('\n').unwrap();
    refused(
        &format!("{}{}", &text[..start], &text[end..]),
        "croc: problem.durations: missing field `durations`",
    );
    let mut table: Value = toml::from_str(&text).unwrap();
    table.as_object_mut().unwrap().remove("schema");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no_schema.json");
    std::fs::write(&path, table.to_string()).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        "croc: schema: missing field `schema`\n"
    );
}

#[test]
fn a_bound_on_the_angular_momentum_takes_a_slower_capture() {
    let path = scenarios().join("zero_step_angular_momentum.toml");
    let bounded = std::fs::read_to_string(&path).unwrap().replace(
        "durations = [[0.5], [1.0], [1.5]]",
        "durations = [[0.5], [1.0], [1.5]]\nmax_angular_momentum = 1.5\nmax_angular_rate = 5.0",
    );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bounded.toml");
    std::fs::write(&file, &bounded).unwrap();
    let (code, v) = solve_json(&file);
    // Unbounded, half a second captures the push with L up to 2 kg m^2/s;
    // at most 1.5 (and 5 kg m^2/s^2), it takes a second.
    assert_eq!((code, v["winner"].as_u64()), (0, Some(1)), "{v}");
    let l: Vec<[f64; 3]> =
        serde_json::from_value(v["angular_momentum"]["control_points"].clone()).unwrap();
    // From l0 = 0 to l1 = 0 the rate binds first: 2 z / T <= 5 at T = 1 s,
    // so z = 2.5 and L peaks at z / 2 = 1.25, within its own bound.
    assert!((l[1][1].abs() - 2.5).abs() < 1e-6, "{l:?}");
    let (vc, text) = verify(&file, &v);
    assert_eq!(vc, 0, "{text}");
    // The verifier samples L and dL/dt itself: a tighter bound, the same
    // answer, a violation.
    std::fs::write(
        &file,
        bounded.replace("max_angular_momentum = 1.5", "max_angular_momentum = 1.2"),
    )
    .unwrap();
    let (vc, text) = verify(&file, &v);
    assert_eq!(vc, 1, "{text}");
    assert!(
        text.contains("ang_momentum") && text.contains("VIOLATED"),
        "{text}"
    );
    // A bound where there is no angular momentum is a mistake, named.
    let plain = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml"))
        .unwrap()
        .replace(
            "kind = \"zero_step\"",
            "kind = \"zero_step\"\nmax_angular_rate = 1.0",
        );
    let (code, _, stderr) = solve_text(&plain, "plain.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("problem.max_angular_rate") && stderr.contains("init_am"),
        "{stderr}"
    );
}

#[test]
fn an_end_velocity_target_is_a_cost_where_end_vel_is_not_a_constraint() {
    let walking = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let aimed = walking
        .replace(
            r#"["init_pos", "init_vel", "init_acc", "end_pos", "end_vel", "end_acc"]"#,
            r#"["init_pos", "init_vel", "end_pos"]"#,
        )
        .replace(
            r#"cost = "acceleration""#,
            "cost = { end_velocity = [0.3, 0.0, 0.0] }",
        );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("aimed.toml");
    std::fs::write(&file, &aimed).unwrap();
    let (code, v) = solve_json(&file);
    assert_eq!((code, v["status"].as_str()), (0, Some("feasible")), "{v}");
    // The cost is the squared distance of the curve's own end velocity.
    let pts = points(&v);
    let t = v["curve"]["t_max"].as_f64().unwrap();
    let n = pts.len() - 1;
    let end: Vec<f64> = (0..3)
        .map(|k| n as f64 / t * (pts[n][k] - pts[n - 1][k]))
        .collect();
    let squared = (end[0] - 0.3).powi(2) + end[1].powi(2) + end[2].powi(2);
    let cost = v["cost"].as_f64().unwrap();
    assert!(
        (cost - squared).abs() <= 1e-9 * (1.0 + squared),
        "{cost} {squared}"
    );
    assert!(end[0] > 0.05, "the end velocity is pulled forward: {end:?}");
    let (vc, text) = verify(&file, &v);
    assert_eq!(vc, 0, "{text}");
    // With end_vel the end velocity is given: the target would do nothing.
    let fixed = walking.replace(
        r#"cost = "acceleration""#,
        "cost = { end_velocity = [0.3, 0.0, 0.0] }",
    );
    let (code, _, stderr) = solve_text(&fixed, "fixed.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("problem.cost.end_velocity") && stderr.contains("end_vel"),
        "{stderr}"
    );
}

/// `cost = { free_point = [x, y, z] }`: the feasible free point nearest
/// the given point. The walking step's own answer (in 0.8 s a phase, where
/// its feasible set is not a sliver) given back is its own answer; a point
/// above the kinematic box pulls the free point up, and the cost is the
/// squared distance to it. A table with two costs and a point out of range
/// are refused, named.
#[test]
fn a_free_point_cost_gives_the_feasible_free_point_nearest_it() {
    let walking = std::fs::read_to_string(scenarios().join("walking_step.toml"))
        .unwrap()
        .replace(
            "durations = [[0.3, 0.3, 0.3], [0.6, 0.6, 0.6], [0.8, 0.8, 0.8]]",
            "durations = [[0.8, 0.8, 0.8]]",
        );
    let dir = tempfile::tempdir().unwrap();
    let slow = dir.path().join("slow.toml");
    std::fs::write(&slow, &walking).unwrap();
    let (_, plain) = solve_json(&slow);
    let y: [f64; 3] = serde_json::from_value(plain["free_point"].clone()).unwrap();
    let with_point = |point: [f64; 3], name: &str| {
        let text = walking.replace(
            r#"cost = "acceleration""#,
            &format!("cost = {{ free_point = {point:?} }}"),
        );
        let file = dir.path().join(name);
        std::fs::write(&file, &text).unwrap();
        let (code, v) = solve_json(&file);
        assert_eq!((code, v["status"].as_str()), (0, Some("feasible")), "{v}");
        let (vc, report) = verify(&file, &v);
        assert_eq!(vc, 0, "{report}");
        let at: [f64; 3] = serde_json::from_value(v["free_point"].clone()).unwrap();
        (at, v["cost"].as_f64().unwrap())
    };
    let (at, cost) = with_point(y, "kept.toml");
    assert!(close(at, y) && cost <= 1e-12, "{at:?} {y:?} {cost}");
    let above = [y[0], y[1], 2.0];
    let (at, cost) = with_point(above, "above.toml");
    let squared: f64 = (0..3).map(|k| (at[k] - above[k]).powi(2)).sum();
    assert!(
        (cost - squared).abs() <= 1e-9 * (1.0 + squared),
        "{cost} {squared}"
    );
    assert!(at[2] > y[2] + 1e-3, "pulled up: {at:?} from {y:?}");

    let two = walking.replace(
        r#"cost = "acceleration""#,
        "cost = { free_point = [0.0, 0.0, 0.8], end_target = [0.0, 0.0, 0.8] }",
    );
    let (code, _, stderr) = solve_text(&two, "two.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("problem.cost") && stderr.contains("free_point"),
        "{stderr}"
    );
    let far = walking.replace(
        r#"cost = "acceleration""#,
        "cost = { free_point = [0.0, 0.0, 1e9] }",
    );
    let (code, _, stderr) = solve_text(&far, "far.toml");
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("problem.cost.free_point") && stderr.contains("1e9"),
        "{stderr}"
    );
}

/// `rows_on_demand = true` on every shipped scenario: the same verdict and
/// free point as every row formed, fewer rows formed (the others counted
/// in `deferred_rows`), no margin; with the margin asked for (a margin
/// cost), the same answer as without the setting.
#[test]
fn rows_on_demand_keep_every_shipped_answer() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut fewer = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let json = |text: &str| -> serde_json::Value {
            let tmp = tempfile::tempdir().unwrap();
            let file = tmp.path().join("s.toml");
            std::fs::write(&file, text).unwrap();
            let out = croc()
                .arg("solve")
                .arg(&file)
                .arg("--json")
                .output()
                .unwrap();
            serde_json::from_slice(&out.stdout).unwrap()
        };
        let full = json(&text);
        let lazy = json(&text.replacen("[problem]", "[problem]\nrows_on_demand = true", 1));
        let name = path.display();
        assert_eq!(full["status"], lazy["status"], "{name}");
        assert_eq!(full["durations"], lazy["durations"], "{name}");
        let close =
            |a: &serde_json::Value, b: &serde_json::Value| match (a.as_array(), b.as_array()) {
                (Some(a), Some(b)) => a.iter().zip(b).all(|(a, b)| {
                    let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
                    (a - b).abs() <= 1e-9 * (1.0 + a.abs())
                }),
                _ => a == b,
            };
        assert!(close(&full["free_point"], &lazy["free_point"]), "{name}");
        let scenario: toml::Value = toml::from_str(&text).unwrap();
        let problem = &scenario["problem"];
        let margin_asked = problem.get("cost").and_then(|c| c.as_str()) == Some("margin")
            || problem
                .get("margin")
                .and_then(|m| m.as_float())
                .unwrap_or(0.0)
                != 0.0;
        if margin_asked {
            assert_eq!(full, lazy, "{name}: the margin asked for");
        } else if lazy["deferred_rows"].as_u64().unwrap() > 0 {
            fewer += 1;
            assert!(lazy["rows"].as_u64() < full["rows"].as_u64(), "{name}");
            assert!(lazy["margin"].is_null(), "{name}");
        }
    }
    assert!(fewer >= 8, "{fewer}");
}

#[test]
fn a_contact_placed_by_a_homogeneous_matrix_or_a_rotation_is_the_same_contact() {
    // The walking step with each flat foot given as a placement (the foot
    // frame: identity rotation, the centre as translation), as a 4x4
    // matrix, as { rotation, translation } with a 3x3 matrix, and as a
    // centre with a 3x3 rotation: each the same problem, the same answer.
    let text = std::fs::read_to_string(scenarios().join("walking_step.toml")).unwrap();
    let (_, expected) = solve_json(&scenarios().join("walking_step.toml"));
    let dir = tempfile::tempdir().unwrap();
    /// A contact's placement written from its centre's numbers.
    type Form = fn(&str) -> String;
    let forms: [(&str, Form); 3] = [
        ("matrix", |c| {
            let [x, y, z] = numbers(c);
            format!("placement = [[1, 0, 0, {x}], [0, 1, 0, {y}], [0, 0, 1, {z}], [0, 0, 0, 1]]")
        }),
        ("table", |c| {
            format!("placement = {{ rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 1]], translation = [{c}] }}")
        }),
        ("rotation", |c| {
            format!("center = [{c}], rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]")
        }),
    ];
    fn numbers(c: &str) -> [f64; 3] {
        let v: Vec<f64> = c.split(',').map(|x| x.trim().parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    }
    for (name, form) in forms {
        let mut changed = String::new();
        for line in text.lines() {
            let placed = line.split_once("center = [").and_then(|(head, rest)| {
                rest.split_once("], normal = [0.0, 0.0, 1.0]")
                    .map(|(c, tail)| (head, c, tail))
            });
            match placed {
                Some((head, c, tail)) => changed.push_str(&format!("{head}{}{tail}\n", form(c))),
                None => changed.push_str(&format!("{line}\n")),
            }
        }
        assert_eq!(
            changed.matches("normal = [0.0, 0.0, 1.0]").count(),
            0,
            "{name}"
        );
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, &changed).unwrap();
        let (code, answer) = solve_json(&path);
        assert_eq!(code, 0, "{name}: {answer}");
        assert_eq!(answer["status"], expected["status"], "{name}");
        let (a, b) = (points(&answer), points(&expected));
        assert!(
            a.len() == b.len() && a.iter().zip(&b).all(|(p, q)| close(*p, *q)),
            "{name}"
        );
    }
    // Not a rotation, and a matrix whose last row is not [0, 0, 0, 1]:
    // refused, naming the field.
    for (bad, field, says) in [
        (
            "placement = [[2, 0, 0, 0], [0, 1, 0, 0.1], [0, 0, 1, 0], [0, 0, 0, 1]]",
            "phase[0].contacts[0].rectangle.placement",
            "not a rotation matrix",
        ),
        (
            "placement = [[1, 0, 0, 0], [0, 1, 0, 0.1], [0, 0, 1, 0], [0, 0, 1, 1]]",
            "phase[0].contacts[0].rectangle.placement",
            "the last row of a homogeneous matrix is [0, 0, 0, 1]",
        ),
        (
            "center = [0.0, 0.1, 0.0], rotation = [[1, 0, 0], [0, 1, 0]]",
            "phase[0].contacts[0].rectangle.rotation",
            "a 3x3 rotation matrix",
        ),
    ] {
        let changed = text.replacen("center = [0.0, 0.1, 0.0], normal = [0.0, 0.0, 1.0]", bad, 1);
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, &changed).unwrap();
        let out = croc().arg("solve").arg(&path).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(field) && stderr.contains(says), "{stderr}");
    }
}

/// `croc durations --cover FILES... --json` on a grid of three values.
fn cover_json(files: &[PathBuf], grid: &str) -> Value {
    let out = croc()
        .arg("durations")
        .arg("--cover")
        .args(files)
        .args(["--grid", grid, "--json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// A scenario file's text with its candidates replaced by `durations`.
fn with_durations(text: &str, durations: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("durations") {
            out += &format!("durations = {durations}\n");
        } else {
            out += line;
            out += "\n";
        }
    }
    out
}

#[test]
fn the_duration_cover_counts_what_a_solve_of_each_combination_says() {
    let names = [
        "walking_step.toml",
        "inclined_platform.toml",
        "gap_crossing.toml",
    ];
    let files: Vec<PathBuf> = names.iter().map(|n| scenarios().join(n)).collect();
    let v = cover_json(&files, "0.2:1.0:0.4");
    let values = [0.2, 0.6, 1.0];
    assert_eq!(v["combinations"], 27);
    let tmp = tempfile::tempdir().unwrap();
    let mut feasible_sets = Vec::new();
    for (i, file) in files.iter().enumerate() {
        let text = std::fs::read_to_string(file).unwrap();
        let mut feasible = Vec::new();
        // The last phase's duration changing fastest, as the grid counts.
        let combos = values
            .iter()
            .flat_map(|&a| values.iter().map(move |&b| (a, b)))
            .flat_map(|(a, b)| values.iter().map(move |&c| (a, b, c)));
        for (a, b, c) in combos {
            let path = tmp.path().join(format!("{i}.toml"));
            std::fs::write(&path, with_durations(&text, &format!("[[{a}, {b}, {c}]]"))).unwrap();
            let (code, answer) = solve_json(&path);
            assert!(code == 0 || code == 1, "{}: exit {code}", path.display());
            if answer["status"] == "feasible" {
                feasible.push(vec![a, b, c]);
            }
        }
        assert_eq!(
            v["scenarios"][i]["feasible"],
            feasible.len(),
            "{}",
            names[i]
        );
        feasible_sets.push(feasible);
    }
    // The picks cover exactly what they claim, and every coverable step.
    let mut covered = vec![false; files.len()];
    for pick in v["cover"].as_array().unwrap() {
        let d: Vec<f64> = serde_json::from_value(pick["durations"].clone()).unwrap();
        let newly = (0..files.len())
            .filter(|&i| !covered[i] && feasible_sets[i].contains(&d))
            .count();
        assert_eq!(pick["newly"], newly);
        for i in 0..files.len() {
            covered[i] |= feasible_sets[i].contains(&d);
        }
    }
    let coverable = feasible_sets.iter().filter(|f| !f.is_empty()).count();
    assert_eq!(v["coverable"], coverable);
    assert_eq!(covered.iter().filter(|&&c| c).count(), coverable);
    // The gap needs a flight of 0.1 s, off this grid.
    assert_eq!(
        v["feasible_for_none"][0].as_str().unwrap(),
        files[2].display().to_string()
    );
}

#[test]
fn the_duration_cover_prints_a_durations_line_a_scenario_reads() {
    let file = scenarios().join("walking_step.toml");
    let out = croc()
        .args(["durations", "--cover"])
        .arg(&file)
        .args(["--grid", "0.3:0.9:0.3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text.lines().last().unwrap();
    assert!(line.starts_with("durations = [["), "{text}");
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("covered.toml");
    let scenario = std::fs::read_to_string(&file).unwrap();
    std::fs::write(
        &path,
        with_durations(&scenario, line.trim_start_matches("durations = ")),
    )
    .unwrap();
    let (code, answer) = solve_json(&path);
    assert_eq!((code, answer["winner"].as_u64()), (0, Some(0)), "{text}");
}

#[test]
fn the_duration_cover_refuses_bad_input_by_name() {
    let run = |args: &[&str]| {
        let out = croc().arg("durations").args(args).output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let step = scenarios().join("walking_step.toml");
    let step = step.to_str().unwrap();
    let capture = scenarios().join("zero_step_capturable.toml");
    let (code, err) = run(&[
        "--cover",
        step,
        capture.to_str().unwrap(),
        "--grid",
        "0.5:1:0.5",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("zero_step_capturable.toml") && err.contains("1 phases"),
        "{err}"
    );
    for (grid, says) in [
        ("0.5:0.2:0.1", "below"),
        ("0:1:0.1", "> 0"),
        ("0.2:1", "MIN:MAX:STEP"),
        ("0.2:1:nan", "finite"),
    ] {
        let (code, err) = run(&["--cover", step, "--grid", grid]);
        assert_eq!(code, 2, "{grid}");
        assert!(err.contains(says), "{grid}: {err}");
    }
    let (code, err) = run(&["--cover", "/no/such/folder"]);
    assert_eq!(code, 2);
    assert!(err.contains("/no/such/folder"), "{err}");
}

#[test]
fn steps_names_the_shipped_duration_cover() {
    let tmp = tempfile::tempdir().unwrap();
    // Every shipped step (three phases) but the gap, whose flight is
    // shorter than the grid's shortest duration, is covered by it.
    for name in [
        "walking_step.toml",
        "inclined_platform.toml",
        "quick_step.toml",
    ] {
        let text = std::fs::read_to_string(scenarios().join(name)).unwrap();
        let path = tmp.path().join(name);
        std::fs::write(&path, with_durations(&text, "\"steps\"")).unwrap();
        let (code, answer) = solve_json(&path);
        assert_eq!(code, 0, "{name}: {answer}");
    }
    let text = std::fs::read_to_string(scenarios().join("zero_step_capturable.toml")).unwrap();
    let path = tmp.path().join("capture.toml");
    std::fs::write(&path, with_durations(&text, "\"steps\"")).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("problem.durations") && err.contains("three phases"),
        "{err}"
    );
}
