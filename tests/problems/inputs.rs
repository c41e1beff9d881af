//! Bad input is a typed error naming what is wrong; no input, however
//! broken (NaN, infinities, 1e300, zero rows, degenerate cones), panics.

use croc_cli::scenario::ContactSpec;
use croc_kernel::cone::Orientation;
use croc_kernel::limits::{InputValue, Range};
use croc_kernel::problem::{
    rows_needed, solve, solve_best, solve_first_feasible, Cost, Field, Formulation, Phase, Problem,
    ProblemError, ProblemKind, Region, RowKind, State, StatePart, Status, Workspace,
};
use croc_kernel::{Constraint, VariantId};
use croc_tests::*;
use proptest::prelude::*;

const G: [f64; 3] = [0.0, 0.0, -9.81];

/// A 0.3 m square foot under the CoM: the kernel's 16-row cone.
fn foot() -> (Vec<[f64; 6]>, Vec<f64>) {
    let h = kernel_cone(&[ContactSpec::Rectangle {
        center: [0.0; 3],
        orientation: Orientation::Normal([0.0, 0.0, 1.0]),
        length: 0.3,
        width: 0.3,
        mu: 0.5,
    }]);
    let z = vec![0.0; h.len()];
    (h, z)
}

fn base<'a>(phases: &'a [Phase<'a, f64>]) -> Problem<'a, f64> {
    let mut p = croc_tests::problem(phases, ProblemKind::Transition, "c0_dc0_dc1_c1");
    p.goal.c = [0.05, 0.0, 0.8];
    p
}

#[test]
fn every_bad_input_has_its_error() {
    let (h, z) = foot();
    let phase = Phase::contact(&h, &z);
    let one = [phase];
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    let check = |p: Problem<'_, f64>, d: &[f64], ws: &mut Workspace<f64, 1024>, e: ProblemError| {
        assert_eq!(solve(&p, d, ws).unwrap_err(), e);
    };
    let mut p = base(&one);
    p.mass = 0.0;
    let zero_mass = ProblemError::NonPositive {
        field: Field::Mass,
        value: InputValue::from(0.0),
    };
    check(p, &[1.0], &mut ws, zero_mass);
    assert_eq!(zero_mass.to_string(), "mass: must be positive, found 0");
    p.mass = f64::NAN;
    check(p, &[1.0], &mut ws, ProblemError::NonFinite(Field::Mass));
    let mut p = base(&one);
    p.start.dc[1] = f64::INFINITY;
    let velocity = Field::Start(StatePart::Velocity);
    check(p, &[1.0], &mut ws, ProblemError::NonFinite(velocity));
    assert_eq!(velocity.to_string(), "start.dc");
    check(
        base(&one),
        &[0.0],
        &mut ws,
        ProblemError::NonPositive {
            field: Field::Duration(0),
            value: InputValue::from(0.0),
        },
    );
    check(
        base(&one),
        &[1.0, 1.0],
        &mut ws,
        ProblemError::DurationCount {
            phases: 1,
            durations: 2,
        },
    );
    check(base(&[]), &[], &mut ws, ProblemError::NoPhase);
    let nine = [phase; 9];
    check(
        base(&nine),
        &[0.1; 9],
        &mut ws,
        ProblemError::TooManyPhases(9),
    );
    // Out of the accepted ranges (crate::limits): named, with the value;
    // the field holds its range, which the message states.
    assert_eq!(Field::Mass.accepted(), Some(Range::positive(1e-3, 1e6)));
    assert_eq!(
        Field::Start(StatePart::Position).accepted(),
        Some(Range::magnitude(1e4))
    );
    assert_eq!(
        Field::Duration(3).accepted(),
        Some(Range::positive(1e-3, 1e3))
    );
    assert_eq!(Field::Margin.accepted(), Some(Range::positive(0.0, 1e4)));
    assert_eq!(Field::Cost.accepted(), None);
    let heavy = ProblemError::OutOfRange {
        field: Field::Mass,
        value: InputValue::from(1e7),
    };
    assert_eq!(
        heavy.to_string(),
        "mass: 1e7 is out of range (accepted: 1e-3 to 1e6 kg)"
    );
    let mut p = base(&one);
    p.mass = 1e7;
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::OutOfRange {
            field: Field::Mass,
            value: InputValue::from(1e7),
        },
    );
    let mut p = base(&one);
    p.start.c[0] = 1e200;
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::OutOfRange {
            field: Field::Start(StatePart::Position),
            value: InputValue::from(1e200),
        },
    );
    check(
        base(&one),
        &[5e-324],
        &mut ws,
        ProblemError::OutOfRange {
            field: Field::Duration(0),
            value: InputValue::from(5e-324),
        },
    );
    for margin in [1e308, -0.1] {
        let mut p = base(&one);
        p.margin = margin;
        check(
            p,
            &[1.0],
            &mut ws,
            ProblemError::OutOfRange {
                field: Field::Margin,
                value: InputValue::from(margin),
            },
        );
    }
    let mut p = base(&one);
    p.region = Some(Region {
        min: [0.0, 1.0, 0.0],
        max: [1.0, 0.0, 1.0],
    });
    check(p, &[1.0], &mut ws, ProblemError::EmptyRegion(1));
    // Capturability names the constraint at fault; a transition takes any variant.
    let mut p = base(&one);
    p.kind = ProblemKind::ZeroStep;
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::VariantMismatch {
            kind: ProblemKind::ZeroStep,
            constraint: Constraint::EndPos,
            missing: false,
        },
    );
    let mut p = base(&one);
    p.variant = VariantId::from_name("c0_dc0_dc1_ddc1").unwrap();
    assert!(solve(&p, &[1.0], &mut ws).is_ok());
    let mut p = base(&one);
    p.formulation = Formulation::PointsPerPhase(1);
    check(p, &[1.0], &mut ws, ProblemError::BadSampling);
    p.formulation = Formulation::TimeStep(-0.1);
    check(p, &[1.0], &mut ws, ProblemError::BadSampling);
    let mut p = base(&one);
    p.cost = Cost::EndTarget([0.0; 3]);
    check(p, &[1.0], &mut ws, ProblemError::CostNeedsFreeEnd);
    p.cost = Cost::EndVelocity([0.1, 0.0, 0.0]);
    check(p, &[1.0], &mut ws, ProblemError::CostNeedsFreeEndVelocity);
    p.variant = VariantId::from_name("c0_dc0_c1").unwrap();
    p.cost = Cost::EndVelocity([f64::NAN, 0.0, 0.0]);
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::NonFinite(Field::EndVelocity),
    );
    p.cost = Cost::FreePoint([0.0, f64::INFINITY, 0.0]);
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::NonFinite(Field::FreePoint),
    );
    p.cost = Cost::FreePoint([0.0, 0.0, 1e9]);
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::OutOfRange {
            field: Field::FreePoint,
            value: InputValue::from(1e9),
        },
    );
    let mut p = base(&one);
    p.max_acceleration = Some(-1.0);
    check(
        p,
        &[1.0],
        &mut ws,
        ProblemError::NonPositive {
            field: Field::MaxAcceleration,
            value: InputValue::from(-1.0),
        },
    );
    let short = [Phase::contact(&h, &z[..3])];
    check(
        base(&short),
        &[1.0],
        &mut ws,
        ProblemError::RowLengthMismatch(Field::ConeRhs(0)),
    );
    let mut bad_h = h.clone();
    bad_h[2][4] = f64::NAN;
    let nan = [Phase::contact(&bad_h, &z)];
    let nan_row = ProblemError::NonFinite(Field::ConeRows { phase: 0, row: 2 });
    check(base(&nan), &[1.0], &mut ws, nan_row);
    // The error names the phase and the row, by its path in the problem.
    assert_eq!(
        nan_row.to_string(),
        "phases[0].cone.h_rows[2]: not a finite number"
    );
    let none: [&[f64]; 0] = [];
    assert_eq!(
        solve_first_feasible(&base(&one), &none, &mut ws).unwrap_err(),
        ProblemError::NoDurations
    );
}

#[test]
fn running_out_of_rows_is_an_error_with_the_count() {
    let (h, z) = foot();
    let one = [Phase::contact(&h, &z)];
    let mut small: Box<Workspace<f64, 32>> = Box::default();
    let mut p = base(&one);
    p.formulation = Formulation::TimeStep(1e-3);
    let needed = rows_needed(&p, &[1.0]);
    assert_eq!(needed, 1001 * 16);
    assert_eq!(
        solve(&p, &[1.0], &mut small).unwrap_err(),
        ProblemError::Capacity {
            needed,
            capacity: 32
        }
    );
    // The continuous problem: 6 wrench points x 16 cone rows.
    let p = base(&one);
    assert_eq!(rows_needed(&p, &[1.0]), 6 * 16);
    assert!(matches!(
        solve(&p, &[1.0], &mut small),
        Err(ProblemError::Capacity { capacity: 32, .. })
    ));
    let mut enough: Box<Workspace<f64, 96>> = Box::default();
    assert_eq!(
        solve(&p, &[1.0], &mut enough).unwrap().status,
        Status::Feasible
    );
    const { assert!(Workspace::<f64, 96>::BYTES >= 96 * 4 * 8) };
}

#[test]
fn velocity_bounds_bind() {
    let (h, z) = foot();
    let one = [Phase::contact(&h, &z)];
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    for formulation in [Formulation::Continuous, Formulation::PointsPerPhase(8)] {
        let mut p = base(&one);
        p.formulation = formulation;
        // 0.05 m in 1 s needs a speed of at least 0.05 m/s.
        p.max_velocity = Some(0.02);
        let s = *solve(&p, &[1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{formulation:?}");
        let cert = s.certificate.unwrap();
        assert!(cert.origins[..cert.len]
            .iter()
            .any(|o| o.kind == RowKind::Velocity));
        p.max_velocity = Some(0.2);
        let s = *solve(&p, &[1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible);
        let pts = s.curve.control_points();
        for v in derivative(pts, 1.0) {
            assert!(max_abs(v) <= 0.2 + 1e-9, "{v:?}");
        }
    }
}

#[test]
fn best_cost_search_looks_at_every_combination() {
    let (h, z) = foot();
    let one = [Phase::contact(&h, &z)];
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    let mut p = base(&one);
    p.cost = Cost::Acceleration;
    let candidates: [&[f64]; 3] = [&[0.5], &[2.0], &[1.0]];
    let (first, i) = solve_first_feasible(&p, &candidates, &mut ws).unwrap();
    let first = *first;
    assert_eq!(i, Some(0));
    // Slower is smoother: the 2 s combination has the lowest acceleration cost.
    let (best, j) = solve_best(&p, &candidates, &mut ws).unwrap();
    assert_eq!(j, Some(1));
    assert!(best.cost.unwrap() < first.cost.unwrap());
    // The best is solved again at the end (the last one tried was not it):
    // the answer is that of its combination alone.
    let best = *best;
    assert_eq!(best, *solve(&p, candidates[1], &mut ws).unwrap());
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0f64,
        1 => prop::num::f64::ANY,
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e-300),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Nothing panics: any numbers in, an error or a status out.
    #[test]
    fn no_input_panics(
        mass in any_f64(),
        state in prop::array::uniform9(any_f64()),
        rows in prop::collection::vec((prop::array::uniform6(any_f64()), any_f64()), 0..24),
        durations in prop::collection::vec(any_f64(), 1..3),
        variant in 0..VariantId::ALL.len(),
        kind in 0..3usize,
        formulation in 0..3usize,
        cost in 0..5usize,
        margin in any_f64(),
    ) {
        let (h, rhs): (Vec<[f64; 6]>, Vec<f64>) = rows.into_iter().unzip();
        let phases: Vec<Phase<'_, f64>> = durations
            .iter()
            .map(|_| Phase::contact(&h, &rhs))
            .collect();
        let p = Problem {
            gravity: G,
            start: State { c: [state[0], state[1], state[2]], dc: [state[3], state[4], state[5]], ddc: [state[6], state[7], state[8]], dddc: [state[8], state[6], state[7]], l: [0.0; 3] },
            goal: State { c: [state[2], state[0], state[1]], ..Default::default() },
            formulation: [Formulation::Continuous, Formulation::PointsPerPhase(4), Formulation::TimeStep(0.1)][formulation],
            cost: [Cost::None, Cost::Acceleration, Cost::Distance, Cost::EndTarget([0.0, 0.0, 1.0]), Cost::RobustMargin][cost],
            max_acceleration: Some(5.0),
            margin,
            ..Problem::new(mass, [ProblemKind::Transition, ProblemKind::ZeroStep, ProblemKind::OneStep][kind], VariantId::ALL[variant], &phases)
        };
        let mut ws: Box<Workspace<f64, 2048>> = Box::default();
        if let Ok(s) = solve(&p, &durations, &mut ws) {
            if s.status == Status::Feasible {
                prop_assert!(s.y.iter().all(|v| v.is_finite()));
                prop_assert!(s.max_violation <= s.tolerance);
            }
            if s.status == Status::Infeasible {
                let cert = s.certificate.unwrap();
                prop_assert!(cert.reach >= croc_kernel::problem::CERTIFICATE_REACH);
            }
        }
        // f32 through the same code path.
        let h32: Vec<[f32; 6]> = h.iter().map(|r| r.map(|v| v as f32)).collect();
        let rhs32: Vec<f32> = rhs.iter().map(|v| *v as f32).collect();
        let phases32: Vec<Phase<'_, f32>> = durations
            .iter()
            .map(|_| Phase::contact(&h32, &rhs32))
            .collect();
        let to32 = |v: [f64; 3]| v.map(|x| x as f32);
        let p32 = Problem {
            gravity: to32(G),
            start: State { c: to32(p.start.c), dc: to32(p.start.dc), ddc: to32(p.start.ddc), dddc: to32(p.start.dddc), l: to32(p.start.l) },
            goal: State { c: to32(p.goal.c), ..Default::default() },
            formulation: Formulation::PointsPerPhase(4),
            cost: Cost::Acceleration,
            max_velocity: Some(3.0),
            margin: margin as f32,
            ..Problem::new(mass as f32, p.kind, p.variant, &phases32)
        };
        let d32: Vec<f32> = durations.iter().map(|v| *v as f32).collect();
        let mut ws32: Box<Workspace<f32, 2048>> = Box::default();
        let _ = solve(&p32, &d32, &mut ws32);
    }
}
