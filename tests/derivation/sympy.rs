//! The generated Rust against sympy itself: `derivation/fixture.json` holds
//! random exact (dyadic) inputs and the outputs sympy evaluated for them in
//! exact rational arithmetic. Every output of every generated function must
//! match to 1e-12 relative (to the largest output of that function, the
//! scale its rounding is proportional to).

use std::collections::HashMap;

use croc_kernel::{BoundaryConditions, VariantId};
use croc_tests::{assert_close_to_largest, flatten_cost, flatten_points, flatten_wrenches};
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    variants: Vec<FixtureVariant>,
}

#[derive(Deserialize)]
struct FixtureVariant {
    name: String,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    inputs: HashMap<String, f64>,
    outputs: Outputs,
}

#[derive(Deserialize)]
struct Outputs {
    control_points: Points,
    wrench_points: Wrench,
    wrench_polynomial: Wrench,
    curve_polynomial: CurvePolynomial,
    acceleration_cost: Cost,
    /// Only for the variants with angular momentum.
    angular_points: Option<Points>,
    angular_rate_points: Option<Points>,
    angular_cost: Option<Cost>,
}

#[derive(Deserialize)]
struct Points {
    alpha: Vec<f64>,
    b: Vec<[f64; 3]>,
}

#[derive(Deserialize)]
struct Wrench {
    wy: Vec<[[f64; 3]; 6]>,
    ws: Vec<[f64; 6]>,
}

#[derive(Deserialize)]
struct CurvePolynomial {
    position: Points,
    velocity: Points,
    acceleration: Points,
}

#[derive(Deserialize)]
struct Cost {
    q_matrix: [[f64; 3]; 3],
    q_vector: [f64; 3],
    r: f64,
}

fn vector(inputs: &HashMap<String, f64>, name: &str) -> [f64; 3] {
    ["x", "y", "z"].map(|a| inputs[&format!("{name}{a}")])
}

/// A vector only the variants that read it are given (the angular momentum's).
fn vector_if_given(inputs: &HashMap<String, f64>, name: &str) -> [f64; 3] {
    ["x", "y", "z"].map(|a| inputs.get(&format!("{name}{a}")).copied().unwrap_or(0.0))
}

fn flat_cost(c: &Cost) -> Vec<f64> {
    c.q_matrix
        .iter()
        .flatten()
        .copied()
        .chain(c.q_vector)
        .chain([c.r])
        .collect()
}

fn expected_points(p: &Points) -> Vec<f64> {
    p.alpha
        .iter()
        .zip(&p.b)
        .flat_map(|(a, b)| std::iter::once(*a).chain(*b))
        .collect()
}

fn expected_wrenches(w: &Wrench) -> Vec<f64> {
    w.wy.iter()
        .zip(&w.ws)
        .flat_map(|(wy, ws)| wy.iter().flatten().copied().chain(*ws).collect::<Vec<_>>())
        .collect()
}

fn check(actual: &[f64], expected: &[f64], what: &str) {
    assert_close_to_largest(actual, expected, 1e-12, what);
}

#[test]
fn every_generated_function_matches_sympy() {
    let path = croc_codegen::python::derivation_dir().join("fixture.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let fixture: Fixture = serde_json::from_str(&text).unwrap();
    assert_eq!(
        fixture.variants.len(),
        VariantId::ALL.len(),
        "one fixture entry per variant"
    );
    let mut checked = 0;
    let mut angular_checked = 0;
    for fv in &fixture.variants {
        let v =
            VariantId::from_name(&fv.name).unwrap_or_else(|| panic!("{} not generated", fv.name));
        assert_eq!(v.name(), fv.name);
        assert!(!fv.cases.is_empty());
        for (i, case) in fv.cases.iter().enumerate() {
            let inp = &case.inputs;
            let bc = BoundaryConditions {
                c0: vector(inp, "c0"),
                dc0: vector(inp, "dc0"),
                ddc0: vector(inp, "ddc0"),
                dddc0: vector(inp, "dddc0"),
                c1: vector(inp, "c1"),
                dc1: vector(inp, "dc1"),
                ddc1: vector(inp, "ddc1"),
                dddc1: vector(inp, "dddc1"),
                l0: vector_if_given(inp, "l0"),
                l1: vector_if_given(inp, "l1"),
                duration: inp["T"],
            };
            let g = vector(inp, "g");
            let out = &case.outputs;
            let what = |f: &str| format!("{} case {i}: {f}", fv.name);
            check(
                &flatten_points(&v.control_points(&bc)),
                &expected_points(&out.control_points),
                &what("control_points"),
            );
            check(
                &flatten_wrenches(&v.wrench_points(&bc, &g)),
                &expected_wrenches(&out.wrench_points),
                &what("wrench_points"),
            );
            check(
                &flatten_wrenches(&v.wrench_polynomial(&bc, &g)),
                &expected_wrenches(&out.wrench_polynomial),
                &what("wrench_polynomial"),
            );
            let cp = v.curve_polynomial(&bc);
            let ep = &out.curve_polynomial;
            check(
                &flatten_points(&cp.position),
                &expected_points(&ep.position),
                &what("position"),
            );
            check(
                &flatten_points(&cp.velocity),
                &expected_points(&ep.velocity),
                &what("velocity"),
            );
            check(
                &flatten_points(&cp.acceleration),
                &expected_points(&ep.acceleration),
                &what("acceleration"),
            );
            let cost = v.acceleration_cost(&bc);
            check(
                &flatten_cost(&cost),
                &flat_cost(&out.acceleration_cost),
                &what("acceleration_cost"),
            );
            // The angular momentum's functions: given exactly for the
            // variants that have it, and then equal to sympy's.
            let angular = v.info().angular_momentum();
            match (
                &out.angular_points,
                &out.angular_rate_points,
                &out.angular_cost,
            ) {
                (Some(points), Some(rates), Some(cost)) => {
                    assert!(angular, "{}: angular outputs without init_am", fv.name);
                    check(
                        &flatten_points(&v.angular_points(&bc)),
                        &expected_points(points),
                        &what("angular_points"),
                    );
                    check(
                        &flatten_points(&v.angular_rate_points(&bc)),
                        &expected_points(rates),
                        &what("angular_rate_points"),
                    );
                    check(
                        &flatten_cost(&v.angular_cost(&bc)),
                        &flat_cost(cost),
                        &what("angular_cost"),
                    );
                    angular_checked += 1;
                }
                (None, None, None) => {
                    assert!(!angular, "{}: no angular outputs in the fixture", fv.name);
                    assert!(v.angular_points(&bc).is_empty());
                    assert!(v.angular_rate_points(&bc).is_empty());
                    assert_eq!(flatten_cost(&v.angular_cost(&bc)), vec![0.0; 13]);
                }
                _ => panic!("{}: some angular outputs but not all", fv.name),
            }
            checked += 1;
        }
    }
    assert!(angular_checked >= 4, "the angular variants were checked");
    assert!(checked >= VariantId::ALL.len());
}
