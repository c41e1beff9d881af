//! The generated Rust against sympy itself: `derivation/fixture.json` holds
//! random exact (dyadic) inputs and the outputs sympy evaluated for them in
//! exact rational arithmetic. Every output of every generated function must
//! match to 1e-12 relative (to the largest output of that function, the
//! scale its rounding is proportional to).

use std::collections::HashMap;

use croc_kernel::{AffinePoint, AffineWrench, BoundaryConditions, VariantId};
use croc_tests::assert_close;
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

fn points_flat(p: &[AffinePoint<f64>]) -> Vec<f64> {
    p.iter()
        .flat_map(|p| std::iter::once(p.alpha).chain(p.b))
        .collect()
}

fn expected_points_flat(p: &Points) -> Vec<f64> {
    p.alpha
        .iter()
        .zip(&p.b)
        .flat_map(|(a, b)| std::iter::once(*a).chain(*b))
        .collect()
}

fn wrench_flat(w: &[AffineWrench<f64>]) -> Vec<f64> {
    w.iter()
        .flat_map(|w| {
            w.wy.iter()
                .flatten()
                .copied()
                .chain(w.ws)
                .collect::<Vec<_>>()
        })
        .collect()
}

fn expected_wrench_flat(w: &Wrench) -> Vec<f64> {
    w.wy.iter()
        .zip(&w.ws)
        .flat_map(|(wy, ws)| wy.iter().flatten().copied().chain(*ws).collect::<Vec<_>>())
        .collect()
}

fn check(actual: &[f64], expected: &[f64], what: &str) {
    let scale = croc_tests::max_abs(expected.iter().copied());
    assert_close(actual, expected, 1e-12, scale, what);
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
                c1: vector(inp, "c1"),
                dc1: vector(inp, "dc1"),
                ddc1: vector(inp, "ddc1"),
                duration: inp["T"],
            };
            let g = vector(inp, "g");
            let out = &case.outputs;
            let what = |f: &str| format!("{} case {i}: {f}", fv.name);
            check(
                &points_flat(&v.control_points(&bc)),
                &expected_points_flat(&out.control_points),
                &what("control_points"),
            );
            check(
                &wrench_flat(&v.wrench_points(&bc, &g)),
                &expected_wrench_flat(&out.wrench_points),
                &what("wrench_points"),
            );
            check(
                &wrench_flat(&v.wrench_polynomial(&bc, &g)),
                &expected_wrench_flat(&out.wrench_polynomial),
                &what("wrench_polynomial"),
            );
            let cp = v.curve_polynomial(&bc);
            let ep = &out.curve_polynomial;
            check(
                &points_flat(&cp.position),
                &expected_points_flat(&ep.position),
                &what("position"),
            );
            check(
                &points_flat(&cp.velocity),
                &expected_points_flat(&ep.velocity),
                &what("velocity"),
            );
            check(
                &points_flat(&cp.acceleration),
                &expected_points_flat(&ep.acceleration),
                &what("acceleration"),
            );
            let cost = v.acceleration_cost(&bc);
            let ec = &out.acceleration_cost;
            let flat = |q: &[[f64; 3]; 3], v: &[f64; 3], r: f64| {
                q.iter()
                    .flatten()
                    .copied()
                    .chain(*v)
                    .chain([r])
                    .collect::<Vec<_>>()
            };
            check(
                &flat(&cost.q_matrix, &cost.q_vector, cost.r),
                &flat(&ec.q_matrix, &ec.q_vector, ec.r),
                &what("acceleration_cost"),
            );
            checked += 1;
        }
    }
    assert!(checked >= VariantId::ALL.len());
}
