//! Emission snapshots and validation errors, without a compiler.
//!
//! Snapshots are committed under `tests/snapshots/`; when emission changes on
//! purpose, rewrite them with `CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-codegen`
//! and review the diff.

use std::path::PathBuf;

use croc_codegen::{emit, load, python};
use serde_json::{json, Value};

fn committed_json() -> Value {
    let text = std::fs::read_to_string(python::curves_path()).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The committed derivation reduced to the variants named.
fn with_variants(names: &[&str]) -> Value {
    let mut v = committed_json();
    let all = v["variants"].as_array().unwrap().clone();
    v["variants"] = Value::Array(
        names
            .iter()
            .map(|n| all.iter().find(|x| x["name"] == *n).unwrap().clone())
            .collect(),
    );
    v
}

fn assert_snapshot(name: &str, actual: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(name);
    if std::env::var_os("CROC_UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    if expected != actual {
        let diff = similar::TextDiff::from_lines(expected.as_str(), actual)
            .unified_diff()
            .header("committed", "emitted")
            .to_string();
        panic!(
            "snapshot {} is stale (CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-codegen rewrites it):\n{diff}",
            path.display()
        );
    }
}

#[test]
fn snapshot_of_a_real_variant() {
    let d = load(&committed_json().to_string()).unwrap();
    let v = d.variant("c0_dc0_c1").unwrap();
    assert_snapshot(
        "c0_dc0_c1.rs",
        &emit::pretty(&emit::variant_type(v)).unwrap(),
    );
}

/// One variant whose control points use every construct of the grammar:
/// rationals, negation, all four operators, nested parentheses, positive
/// and negative powers, temporaries reading temporaries.
#[test]
fn snapshot_of_the_operator_coverage_fixture() {
    let mut v = with_variants(&["c0", "c0_c1"]);
    v["variants"][0]["functions"]["control_points"] = json!({
        "temporaries": [
            ["x0", "-(T + c0x)*powi(T, 3)/7 - c0y/(c0z*T)"],
            ["x1", "1/powi(T, 2) - 3/5 + x0*(c0x - (c0y - c0z))"],
            ["x2", "powi(x1 + T, 2) - 1/T + powi(c0x, -3)"],
        ],
        "outputs": { "alpha": ["0", "1"], "b": [["x0", "x1", "x2"], ["-x2", "0", "-1/2"]] }
    });
    let d = load(&v.to_string()).unwrap();
    let selected: Vec<_> = d.variants.iter().collect();
    let module = emit::variants_module(&d, &selected);
    assert_snapshot("coverage.rs", &emit::pretty(&module).unwrap());
}

#[test]
fn type_names_follow_variant_names() {
    assert_eq!(
        emit::type_name("c0_dc0_ddc0_ddc1_dc1_c1"),
        "C0Dc0Ddc0Ddc1Dc1C1"
    );
    assert_eq!(emit::type_name("c0"), "C0");
}

#[test]
fn the_committed_output_loads() {
    let d = load(&committed_json().to_string()).unwrap();
    assert!(d.variants.len() >= 9);
    for v in &d.variants {
        assert!(v.wrench_points.op_count().total() > 0, "{}", v.name);
    }
}

fn errors_of(v: Value) -> String {
    load(&v.to_string()).unwrap_err().to_string()
}

fn first_variant(v: &mut Value) -> &mut Value {
    &mut v["variants"][0]
}

#[test]
fn unknown_symbols_are_named_with_their_place() {
    let mut v = with_variants(&["c0_dc0_c1"]);
    first_variant(&mut v)["functions"]["wrench_points"]["outputs"]["wy"][1][3][0] =
        json!("q1x + 1");
    let e = errors_of(v);
    assert!(
        e.contains("variants[0] (c0_dc0_c1).wrench_points.outputs"),
        "{e}"
    );
    assert!(e.contains("unknown symbol `q1x`"), "{e}");
}

#[test]
fn temporaries_cannot_be_read_before_they_are_defined() {
    let mut v = with_variants(&["c0_dc0_c1"]);
    first_variant(&mut v)["functions"]["control_points"]["temporaries"] =
        json!([["x0", "x1*T"], ["x1", "T/3"]]);
    let e = errors_of(v);
    assert!(
        e.contains("temporaries[0] (x0): unknown symbol `x1`"),
        "{e}"
    );
}

#[test]
fn wrong_shapes_are_reported() {
    let mut v = with_variants(&["c0_dc0_c1"]);
    let f = &mut first_variant(&mut v)["functions"];
    f["wrench_points"]["outputs"]["wy"]
        .as_array_mut()
        .unwrap()
        .pop();
    f["acceleration_cost"]["outputs"]["q_vector"] = json!(["0", "0"]);
    f["wrench_polynomial"]["outputs"]["wy"][0][2] = json!(["0", "0"]);
    let e = errors_of(v);
    assert!(
        e.contains("wrench_points.outputs: expected 4 points, found 3 wy and 4 ws"),
        "{e}"
    );
    assert!(e.contains("q_vector: expected 3 entries, found 2"), "{e}");
    assert!(
        e.contains("wrench_polynomial.outputs.wy[0][2]: expected 3 entries, found 2"),
        "{e}"
    );
    assert!(
        e.starts_with("invalid derivation output (3 problems)"),
        "{e}"
    );
}

#[test]
fn angular_functions_come_exactly_with_the_angular_constraints() {
    // Missing from a variant with init_am and end_am.
    let mut v = with_variants(&["c0_dc0_dc1_c1_l0_l1"]);
    let f = first_variant(&mut v)["functions"].as_object_mut().unwrap();
    let rates = f.remove("angular_rate_points").unwrap();
    let e = errors_of(v);
    assert!(
        e.contains("angular_rate_points: missing: the variant has init_am and end_am"),
        "{e}"
    );
    // Given to a variant without them.
    let mut v = with_variants(&["c0_dc0_dc1_c1"]);
    first_variant(&mut v)["functions"]["angular_rate_points"] = rates.clone();
    let e = errors_of(v);
    assert!(
        e.contains("angular_rate_points: given for a variant without init_am and end_am"),
        "{e}"
    );
    // One of the two constraints alone.
    let mut v = with_variants(&["c0_dc0_dc1_c1_l0_l1"]);
    let constraints = first_variant(&mut v)["constraints"].as_array_mut().unwrap();
    constraints.retain(|c| c != "end_am");
    let e = errors_of(v);
    assert!(e.contains("init_am and end_am come together"), "{e}");
    // The rate points are sized by the wrench degree (5: six points).
    let mut v = with_variants(&["c0_dc0_dc1_c1_l0_l1"]);
    let out = &mut first_variant(&mut v)["functions"]["angular_rate_points"]["outputs"];
    out["alpha"].as_array_mut().unwrap().pop();
    out["b"].as_array_mut().unwrap().pop();
    let e = errors_of(v);
    assert!(
        e.contains("angular_rate_points.outputs: expected 6 points"),
        "{e}"
    );
}

#[test]
fn duplicate_variants_are_rejected() {
    let e = errors_of(with_variants(&["c0_dc0_c1", "c0", "c0_dc0_c1"]));
    assert!(
        e.contains("variants[2] (c0_dc0_c1): duplicate variant name"),
        "{e}"
    );
}

#[test]
fn gravity_is_only_read_by_the_wrench() {
    let mut v = with_variants(&["c0_dc0_c1"]);
    first_variant(&mut v)["functions"]["control_points"]["outputs"]["alpha"][0] = json!("gz");
    let e = errors_of(v);
    assert!(
        e.contains("`gz`: control_points does not take gravity"),
        "{e}"
    );
}

#[test]
fn bad_expressions_constraints_and_versions_are_rejected() {
    let mut v = with_variants(&["c0_dc0_c1"]);
    v["format"] = json!(7);
    let var = first_variant(&mut v);
    var["constraints"][0] = json!("init_snap");
    var["wrench_degree"] = json!(5);
    let f = &mut var["functions"];
    f["control_points"]["outputs"]["alpha"][0] = json!("0.5*T");
    f["control_points"]["outputs"]["alpha"][1] = json!("sqrt(T)");
    f["control_points"]["temporaries"] = json!([["x0", "T/3"], ["x0", "T/3"]]);
    let e = errors_of(v);
    for needle in [
        "format: format 7 is not the supported 1",
        "unknown constraint `init_snap`",
        "wrench_degree: 5 but a degree-3 curve has a degree-3 wrench",
        "only integer constants are exact",
        "unknown function call `sqrt (T)`",
        "temporaries[1] (x0): temporary defined twice",
    ] {
        assert!(e.contains(needle), "missing `{needle}` in:\n{e}");
    }
}

#[test]
fn malformed_json_is_an_error_not_a_panic() {
    let e = load("{\"format\": 1").unwrap_err().to_string();
    assert!(e.contains("<json>"), "{e}");
}
