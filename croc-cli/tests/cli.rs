//! The `croc` binary, run as a user runs it: every shipped scenario with
//! its expected status, malformed files with the field named, JSON output
//! that parses and meets the boundary conditions.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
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

#[test]
fn shipped_scenarios_have_their_expected_status() {
    let expected = [
        ("walking_step.toml", 0, "feasible"),
        ("zero_step_capturable.toml", 0, "feasible"),
        ("zero_step_too_fast.toml", 1, "infeasible"),
        ("one_step.toml", 0, "feasible"),
        ("acceleration_bound_too_small.toml", 1, "infeasible"),
        ("inclined_platform.toml", 0, "feasible"),
        ("gap_crossing.toml", 0, "feasible"),
    ];
    let shipped = std::fs::read_dir(scenarios()).unwrap().count();
    assert_eq!(
        shipped,
        expected.len(),
        "every shipped scenario has an expected status here"
    );
    for (file, code, status) in expected {
        let (c, v) = solve_json(&scenarios().join(file));
        assert_eq!((c, v["status"].as_str().unwrap()), (code, status), "{file}");
        if status == "feasible" {
            let pts = points(&v);
            let text = std::fs::read_to_string(scenarios().join(file)).unwrap();
            let scenario: toml::Value = toml::from_str(&text).unwrap();
            let c0: [f64; 3] = scenario["init"]["c"].clone().try_into().unwrap();
            assert!(close(pts[0], c0), "{file}: c(0)");
            if let Some(goal) = scenario.get("goal") {
                let c1: [f64; 3] = goal["c"].clone().try_into().unwrap();
                assert!(close(*pts.last().unwrap(), c1), "{file}: c(T)");
            } else {
                // Capturability: at rest at the free point y.
                let y: [f64; 3] = serde_json::from_value(v["free_point"].clone()).unwrap();
                let n = pts.len();
                assert!(
                    close(pts[n - 1], y) && close(pts[n - 2], y) && close(pts[n - 3], y),
                    "{file}: at rest"
                );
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
fn the_gap_is_crossed_dynamically_not_quasi_statically() {
    // The slow (near-static) combination fails; the walking-speed one wins.
    let (code, v) = solve_json(&scenarios().join("gap_crossing.toml"));
    assert_eq!((code, v["winner"].as_u64()), (0, Some(1)));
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
            "\"end_acc\"]",
            "\"end_jerk\"]",
            "problem.constraints[5]: unknown constraint `end_jerk`",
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
    assert!(String::from_utf8(out.stdout)
        .unwrap()
        .contains("impl ::croc_kernel::CurveVariant for C0Dc0C1"));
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
fn the_readme_example_scenario_is_valid() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let start = readme
        .find("```toml\n")
        .expect("a toml example in the README")
        + 8;
    let end = start + readme[start..].find("```").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("readme.toml");
    std::fs::write(&path, &readme[start..end]).unwrap();
    let out = croc().arg("solve").arg(&path).output().unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "the README example is rejected: {stderr}"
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
        "CoM path",
        "control points",
        "ddc against time",
        "c0_dc0_ddc0_ddc1_dc1_c1",
    ] {
        assert!(text.contains(needle), "{needle}");
    }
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
        text.contains("7 scenarios: 5 feasible, 2 infeasible, 0 other, 0 errors"),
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
fn nearly_dependent_sampled_rows_give_a_valid_certificate() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/near_dependent_rows.toml");
    let (code, v) = solve_json(&path);
    assert_eq!((code, v["status"].as_str().unwrap()), (1, "infeasible"));
    assert!(v["certificate"]["residual"].as_f64().unwrap() < 1e-12);
    assert!(v["certificate"]["gap"].as_f64().unwrap() < -1e-3);
}
