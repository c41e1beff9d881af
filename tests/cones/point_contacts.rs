//! One point contact: a cone of rank 3 whose H-representation has equality
//! pairs, the case where rounding noise once became constraints. Standing
//! still above the point satisfies every constraint exactly and must be
//! feasible, for every problem kind, variant and formulation, wherever the
//! point is and however high the CoM; moving along the line through the
//! point stays feasible; moving across it is infeasible, with a certificate
//! that holds on rows rebuilt independently of the kernel.

use croc_kernel::problem::{solve, Cost, Formulation, ProblemKind, State, Status, Workspace};
use croc_kernel::Constraint;
use croc_tests::*;
use rand::Rng;

const FORMULATIONS: [Formulation<f64>; 3] = [
    Formulation::Continuous,
    Formulation::PointsPerPhase(6),
    Formulation::TimeStep(0.1),
];

/// A point contact somewhere, its normal tilted a little from vertical
/// (less than the pyramid's half-angle, so a vertical push is inside),
/// and the CoM straight above it.
struct Stance {
    contact: [f64; 3],
    normal: [f64; 3],
    mu: f64,
    com: [f64; 3],
}

fn random_stance(rng: &mut rand_chacha::ChaCha8Rng) -> Stance {
    let contact = [
        rng.gen_range(-2.0..2.0),
        rng.gen_range(-2.0..2.0),
        rng.gen_range(-0.3..0.3),
    ];
    let mu: f64 = rng.gen_range(0.3..1.0);
    // The inscribed pyramid contains directions within atan(mu / sqrt 2) of n.
    let tilt = rng.gen_range(0.0..0.5) * (mu / 2f64.sqrt()).atan();
    let heading: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
    let normal = [
        tilt.sin() * heading.cos(),
        tilt.sin() * heading.sin(),
        tilt.cos(),
    ];
    let height = rng.gen_range(0.2..2.0);
    Stance {
        contact,
        normal,
        mu,
        com: [contact[0], contact[1], contact[2] + height],
    }
}

fn phase(s: &Stance) -> TestPhase {
    TestPhase::contacts(vec![point(s.contact, s.normal, s.mu)])
}

#[test]
fn the_issue_case_standing_still_above_a_point_off_the_origin() {
    // The point at (0.1, 0.1, 0), the CoM 0.8 m above it, at rest.
    let stance = Stance {
        contact: [0.1, 0.1, 0.0],
        normal: [0.0, 0.0, 1.0],
        mu: 0.5,
        com: [0.1, 0.1, 0.8],
    };
    let phases = [phase(&stance)];
    let kernel = kernel_phases(&phases);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for formulation in FORMULATIONS {
        let mut p = problem(&kernel, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
        p.start.c = stance.com;
        p.formulation = formulation;
        let s = *solve(&p, &[1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        assert_close(&s.y, &stance.com, 1e-9, 1.0, "stays put");
        assert_verified(&p, &phases, &[1.0], &s, 2000);
        let mut t = problem(&kernel, ProblemKind::Transition, "c0_dc0_dc1_c1");
        t.start.c = stance.com;
        t.goal.c = stance.com;
        t.formulation = formulation;
        let s = *solve(&t, &[1.0], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        assert_verified(&t, &phases, &[1.0], &s, 2000);
    }
}

#[test]
fn standing_still_above_a_point_is_feasible_for_every_kind_variant_and_formulation() {
    let mut rng = rng(11);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let mut answers = 0;
    for _ in 0..12 {
        let stance = random_stance(&mut rng);
        let one = [phase(&stance)];
        // The second phase of a 1-step problem adds a point beside the first.
        let mut second = stance.contact;
        second[0] += 0.3;
        let two = [
            phase(&stance),
            TestPhase::contacts(vec![
                point(stance.contact, stance.normal, stance.mu),
                point(second, [0.0, 0.0, 1.0], stance.mu),
            ]),
        ];
        let duration: f64 = rng.gen_range(0.3..1.5);
        let at_rest = State {
            c: stance.com,
            ..Default::default()
        };
        for formulation in FORMULATIONS {
            for v in variants_without_angular_momentum() {
                let c = v.info().constraints;
                let kinds: &[ProblemKind] =
                    if !c.contains(Constraint::EndPos) && c.contains(Constraint::EndVel) {
                        &[
                            ProblemKind::Transition,
                            ProblemKind::ZeroStep,
                            ProblemKind::OneStep,
                        ]
                    } else {
                        &[ProblemKind::Transition]
                    };
                for &kind in kinds {
                    let phases: &[TestPhase] = if kind == ProblemKind::OneStep {
                        &two
                    } else {
                        &one
                    };
                    let kernel = kernel_phases(phases);
                    let durations = vec![duration / phases.len() as f64; phases.len()];
                    let mut p = problem(&kernel, kind, v.name());
                    p.start = at_rest;
                    p.goal = at_rest;
                    p.formulation = formulation;
                    p.cost = Cost::Acceleration;
                    let s = *solve(&p, &durations, &mut ws).unwrap();
                    assert_eq!(
                        s.status,
                        Status::Feasible,
                        "{} {kind:?} {formulation:?}, contact {:?}, com {:?}",
                        v.name(),
                        stance.contact,
                        stance.com
                    );
                    // Staying put is the smoothest answer: no acceleration
                    // at all, every control point at the start.
                    for c in s.curve.control_points() {
                        assert_close(c, &stance.com, 1e-7, 1.0, "stays put");
                    }
                    assert_verified(&p, phases, &durations, &s, 500);
                    answers += 1;
                }
            }
        }
    }
    assert!(answers > 1000);
}

#[test]
fn moving_along_the_line_through_the_point_is_feasible() {
    // Rising or sinking slowly straight above the point: the contact force
    // stays along c - p, the CoM can stop anywhere on the line.
    let mut rng = rng(12);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    for _ in 0..10 {
        let mut stance = random_stance(&mut rng);
        stance.normal = [0.0, 0.0, 1.0];
        let phases = [phase(&stance)];
        let kernel = kernel_phases(&phases);
        let speed = rng.gen_range(-0.2..0.2);
        let duration = rng.gen_range(0.6..1.5);
        for formulation in FORMULATIONS {
            let mut p = problem(&kernel, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
            p.start.c = stance.com;
            p.start.dc = [0.0, 0.0, speed];
            p.formulation = formulation;
            let s = *solve(&p, &[duration], &mut ws).unwrap();
            assert_eq!(s.status, Status::Feasible, "v = {speed}, {formulation:?}");
            assert_verified(&p, &phases, &[duration], &s, 1000);
            // It stops on the vertical line through the contact.
            assert!((s.y[0] - stance.contact[0]).abs() < 1e-7);
            assert!((s.y[1] - stance.contact[1]).abs() < 1e-7);
        }
    }
}

#[test]
fn moving_across_the_point_is_infeasible_with_a_certificate_on_real_rows() {
    // A point contact pushes only along c - p: a horizontal velocity cannot
    // be stopped (the inverted pendulum falls), nor reversed to come back.
    let mut rng = rng(13);
    let mut ws: Box<Workspace<f64, 4096>> = Box::default();
    let mut certificates = 0;
    for _ in 0..10 {
        let stance = random_stance(&mut rng);
        let phases = [phase(&stance)];
        let kernel = kernel_phases(&phases);
        let heading: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
        let speed = rng.gen_range(0.1..1.0);
        let dc = [speed * heading.cos(), speed * heading.sin(), 0.0];
        for duration in [0.5, 1.0, 2.0] {
            for formulation in FORMULATIONS {
                let mut zero = problem(&kernel, ProblemKind::ZeroStep, "c0_dc0_dc1_ddc1");
                zero.start.c = stance.com;
                zero.start.dc = dc;
                zero.formulation = formulation;
                let mut back = problem(&kernel, ProblemKind::Transition, "c0_dc0_dc1_c1");
                back.start = zero.start;
                back.goal.c = stance.com;
                back.formulation = formulation;
                for p in [zero, back] {
                    let s = *solve(&p, &[duration], &mut ws).unwrap();
                    assert_eq!(s.status, Status::Infeasible, "{:?} T = {duration}", p.kind);
                    assert_certificate(&p, &[duration], &s);
                    certificates += 1;
                }
            }
        }
    }
    assert_eq!(certificates, 180);
}

/// The same in f32 (cones computed in f32 from the rounded contacts): the
/// rounding noise of f32 rows must not make standing still infeasible
/// either, and the noise threshold must not drop real rows (see
/// `f32_verdicts.rs`).
#[test]
fn standing_still_above_a_point_is_feasible_in_f32_too() {
    use croc_kernel::problem::{Formulation, Phase, Problem};
    let mut rng = rng(12);
    let mut ws: Box<Workspace<f32, 4096>> = Box::default();
    let mut answers = 0;
    for _ in 0..8 {
        let stance = random_stance(&mut rng);
        let rows =
            croc_tests::precision::cone_f32(&[point(stance.contact, stance.normal, stance.mu)])
                .expect("an f32 cone");
        let zeros = vec![0f32; rows.len()];
        let phases = [Phase::contact(&rows, &zeros)];
        let com = stance.com.map(|x| x as f32);
        let at_rest = State {
            c: com,
            ..Default::default()
        };
        for formulation in [
            Formulation::Continuous,
            Formulation::PointsPerPhase(5),
            Formulation::TimeStep(0.1),
        ] {
            for v in croc_tests::variants_without_angular_momentum() {
                let c = v.info().constraints;
                let kind = if !c.contains(Constraint::EndPos) && c.contains(Constraint::EndVel) {
                    ProblemKind::ZeroStep
                } else {
                    ProblemKind::Transition
                };
                let p = Problem {
                    start: at_rest,
                    goal: at_rest,
                    formulation,
                    cost: Cost::Acceleration,
                    ..Problem::new(50.0f32, kind, v, &phases)
                };
                let s = solve(&p, &[0.8], &mut ws).unwrap();
                assert_eq!(
                    s.status,
                    Status::Feasible,
                    "{} {kind:?} {formulation:?}, contact {:?}, com {:?}",
                    v.name(),
                    stance.contact,
                    stance.com
                );
                answers += 1;
            }
        }
    }
    assert!(answers >= 8 * 3 * 24);
}
