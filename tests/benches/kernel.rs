//! Kernel timings: the generated closed forms and whole problems (assembly
//! plus QP), the figures the paper quotes (one QP for three phases: 40 us
//! with QuadProg on a 3.7 GHz Xeon). Run with
//! `cargo bench -p croc-tests --bench kernel`.

// `criterion_group!` writes a public `fn benches` without a doc comment,
// and the workspace's `[lints]` deny `missing_docs`.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use croc_kernel::problem::{solve, Cost, Formulation, ProblemKind, Workspace};
use croc_kernel::{BoundaryConditions, VariantId};
use croc_tests::{foot, kernel_phases, TestPhase};

fn generated(c: &mut Criterion) {
    let v = VariantId::from_name("c0_dc0_ddc0_ddc1_dc1_c1").unwrap();
    let bc = BoundaryConditions {
        c0: [0.0, 0.0, 0.8],
        c1: [0.15, 0.0, 0.8],
        duration: 1.8,
        ..Default::default()
    };
    let g = [0.0, 0.0, -9.81];
    c.bench_function("wrench_points n=6 f64", |b| {
        b.iter(|| v.wrench_points(black_box(&bc), black_box(&g)))
    });
    let bc32 = BoundaryConditions {
        c0: [0.0f32, 0.0, 0.8],
        c1: [0.15, 0.0, 0.8],
        duration: 1.8,
        ..Default::default()
    };
    let g32 = [0.0f32, 0.0, -9.81];
    c.bench_function("wrench_points n=6 f32", |b| {
        b.iter(|| v.wrench_points(black_box(&bc32), black_box(&g32)))
    });
    c.bench_function("wrench_polynomial n=6 f64", |b| {
        b.iter(|| v.wrench_polynomial(black_box(&bc), black_box(&g)))
    });
}

fn problems(c: &mut Criterion) {
    // The shipped walking step: both feet, the left foot, both feet with
    // the right one 0.3 m ahead; the kernel's cones (16, 16, 38 rows).
    let (left, right, ahead) = ([0.0, 0.1, 0.0], [0.0, -0.1, 0.0], [0.3, -0.1, 0.0]);
    let (lo, hi) = ([-0.7, -0.4, 0.6], [0.7, 0.4, 0.9]);
    let step = [
        TestPhase::contacts(vec![foot(left), foot(right)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left)]).with_box(lo, hi),
        TestPhase::contacts(vec![foot(left), foot(ahead)]).with_box(lo, hi),
    ];
    let phases = kernel_phases(&step);
    let mut problem =
        croc_tests::problem(&phases, ProblemKind::Transition, "c0_dc0_ddc0_ddc1_dc1_c1");
    problem.goal.c = [0.15, 0.0, 0.8];
    problem.cost = Cost::Acceleration;
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let durations = [0.6, 0.6, 0.6];
    c.bench_function("transition 3 phases continuous, acceleration cost", |b| {
        b.iter(|| {
            solve(black_box(&problem), &durations, &mut ws)
                .unwrap()
                .status
        })
    });
    problem.cost = Cost::None;
    c.bench_function("transition 3 phases continuous, feasibility", |b| {
        b.iter(|| {
            solve(black_box(&problem), &durations, &mut ws)
                .unwrap()
                .status
        })
    });
    problem.cost = Cost::RobustMargin;
    c.bench_function("transition 3 phases continuous, robust margin", |b| {
        b.iter(|| {
            solve(black_box(&problem), &durations, &mut ws)
                .unwrap()
                .status
        })
    });
    problem.cost = Cost::Acceleration;
    problem.formulation = Formulation::PointsPerPhase(5);
    c.bench_function(
        "transition 3 phases 5 samples/phase, acceleration cost",
        |b| {
            b.iter(|| {
                solve(black_box(&problem), &durations, &mut ws)
                    .unwrap()
                    .status
            })
        },
    );
    problem.formulation = Formulation::Continuous;
    problem.phases = &phases[..1];
    problem.kind = ProblemKind::ZeroStep;
    problem.variant = VariantId::from_name("c0_dc0_dc1_ddc1").unwrap();
    problem.start.dc = [0.1, 0.0, 0.0];
    c.bench_function("0-step continuous, acceleration cost", |b| {
        b.iter(|| solve(black_box(&problem), &[1.0], &mut ws).unwrap().status)
    });
}

fn cones(c: &mut Criterion) {
    use croc_kernel::cone::{
        cone_facets, contact_points, generators, wrench_cone, ConeCache, ConeWorkspace, Contact,
        HalfSpaces, Orientation,
    };
    let foot = |center: [f64; 3], normal: [f64; 3]| Contact::Rectangle {
        center,
        orientation: Orientation::Normal(normal),
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    };
    let flat = [0.0, 0.0, 1.0];
    let tilt = 25f64.to_radians();
    let inclined = [tilt.sin(), 0.0, tilt.cos()];
    let stances: [(&str, Vec<Contact<'static, f64>>); 5] = [
        (
            "one rectangle (closed form)",
            vec![foot([0.0, 0.0, 0.0], flat)],
        ),
        (
            "two coplanar feet",
            vec![foot([0.0, 0.1, 0.0], flat), foot([0.0, -0.1, 0.0], flat)],
        ),
        (
            "two feet offset in x",
            vec![foot([0.3, 0.1, 0.0], flat), foot([0.0, -0.1, 0.0], flat)],
        ),
        (
            "inclined 25 deg + flat foot",
            vec![
                foot([0.3, 0.1, 0.1], inclined),
                foot([0.0, -0.1, 0.0], flat),
            ],
        ),
        (
            "four contacts",
            vec![
                foot([0.3, 0.1, 0.1], inclined),
                foot([0.0, -0.1, 0.0], flat),
                // Hands on a table top.
                Contact::Point {
                    position: [0.5, 0.3, 0.8],
                    normal: flat,
                    mu: 0.5,
                },
                Contact::Point {
                    position: [0.5, -0.3, 0.8],
                    normal: flat,
                    mu: 0.5,
                },
            ],
        ),
    ];
    let mut ws: Box<ConeWorkspace<f64, 4096>> = Box::default();
    let mut out: Box<HalfSpaces<f64, 1024>> = Box::default();
    for (name, contacts) in &stances {
        wrench_cone(contacts, &mut ws, &mut out).unwrap();
        let label = format!("cone: {name} ({} facets)", out.facets);
        c.bench_function(&label, |b| {
            b.iter(|| wrench_cone(black_box(contacts), &mut ws, &mut out).unwrap())
        });
    }
    let g = generators(&contact_points(&stances[0].1).unwrap());
    c.bench_function("cone: one rectangle, general algorithm", |b| {
        b.iter(|| cone_facets(black_box(g.as_slice()), &mut ws, &mut out).unwrap())
    });
    let mut cache: Box<ConeCache<f64, 8, 1024>> = Box::default();
    c.bench_function("cone: two feet offset in x, cached", |b| {
        b.iter(|| {
            cache
                .cone(black_box(&stances[2].1), &mut ws)
                .unwrap()
                .facets
        })
    });
}

criterion_group!(benches, generated, problems, cones);
criterion_main!(benches);
