//! Angular momentum through the C ABI: `L` in the states, the effort cost,
//! the `L` curve and certificates of up to seven rows in the answer, all
//! equal to the Rust API's on the same problem; solver memory laid out for
//! six unknowns or three, and laid out again to switch.

use crate::common::{variant, zero_step, Memory, FOOT};
use croc_ffi::*;
use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};
use croc_kernel::problem::{
    self, AngularWorkspace, Cost, Phase, Problem, ProblemKind, State, Status, Support, WrenchCone,
};
use croc_kernel::VariantId;

/// The scenario's zero-step, pushed at `speed` m/s, with `cost`.
fn capture(speed: f64, cost: u32) -> CrocProblemF64 {
    CrocProblemF64 {
        angular_weight: 0.25,
        ..zero_step(c"c0_dc0_dc1_ddc1_l0_l1", speed, cost)
    }
}

/// The same problem through the Rust API: the kernel's answer.
fn rust_answer(p: &CrocProblemF64, duration: f64) -> problem::Solution<f64> {
    let mut rays: Box<ConeWorkspace<f64, CROC_MAX_RAYS>> = Box::default();
    let mut cone: Box<HalfSpaces<f64, CROC_MAX_CONE_ROWS>> = Box::default();
    let foot = Contact::Rectangle {
        center: FOOT.position,
        orientation: Orientation::Normal(FOOT.normal),
        length: FOOT.length,
        width: FOOT.width,
        mu: FOOT.mu,
    };
    wrench_cone(&[foot], &mut rays, &mut cone).unwrap();
    let zeros = vec![0.0; cone.rows().len()];
    let phases = [Phase {
        support: Support::Contact(WrenchCone {
            h_rows: cone.rows(),
            h_rhs: &zeros,
        }),
        kinematics: None,
    }];
    let state = |s: &CrocStateF64| State {
        c: s.c,
        dc: s.dc,
        ddc: s.ddc,
        dddc: s.dddc,
        l: s.l,
    };
    let problem = Problem {
        gravity: p.gravity,
        start: state(&p.start),
        cost: match p.cost {
            CROC_COST_ACCELERATION => Cost::Acceleration,
            CROC_COST_EFFORT => Cost::Effort {
                angular_weight: p.angular_weight,
            },
            CROC_COST_NONE => Cost::None,
            other => panic!("cost {other}"),
        },
        max_angular_momentum: (p.max_angular_momentum != 0.0).then_some(p.max_angular_momentum),
        max_angular_rate: (p.max_angular_rate != 0.0).then_some(p.max_angular_rate),
        ..Problem::new(
            p.mass,
            ProblemKind::ZeroStep,
            VariantId::ALL[p.variant as usize],
            &phases,
        )
    };
    let mut ws: Box<AngularWorkspace<f64, CROC_MAX_ANGULAR_ROWS>> = Box::default();
    *problem::solve(&problem, &[duration], &mut ws).unwrap()
}

fn status(s: Status) -> u32 {
    status_code(s)
}

#[test]
fn angular_momentum_answers_are_the_rust_apis() {
    let mut memory = Memory::new(true);
    let mut three = Memory::new(false);
    let (mut infeasible, mut by_bounds) = (0, 0);
    for speed in [0.35, 0.6, 3.0] {
        for cost in [CROC_COST_NONE, CROC_COST_ACCELERATION, CROC_COST_EFFORT] {
            for (duration, bounds) in [0.5, 1.0, 1.5].into_iter().flat_map(|d| {
                // Unbounded, and L within 1.5 kg m^2/s, its rate within 5.
                [(d, (0.0, 0.0)), (d, (1.5, 5.0))]
            }) {
                let p = CrocProblemF64 {
                    max_angular_momentum: bounds.0,
                    max_angular_rate: bounds.1,
                    ..capture(speed, cost)
                };
                let c = memory.solve(&p, duration).unwrap();
                let r = rust_answer(&p, duration);
                let at = format!("speed {speed} cost {cost} duration {duration} {bounds:?}");
                assert_eq!(c.status, status(r.status), "{at}");
                assert_eq!(c.y, r.y, "{at}");
                assert_eq!(c.has_angular, r.angular.is_some(), "{at}");
                if c.status == CROC_STATUS_FEASIBLE {
                    let l = r.angular.unwrap();
                    assert_eq!(c.angular, l, "{at}");
                    // L(0) = start.l and, at rest, L(T) = 0.
                    assert_eq!(c.angular[0], p.start.l, "{at}");
                    assert_eq!(c.angular[2], [0.0; 3], "{at}");
                    assert_eq!(c.certificate_len, 0, "{at}");
                }
                if c.status == CROC_STATUS_INFEASIBLE {
                    infeasible += 1;
                    let k = r.certificate.unwrap();
                    assert_eq!(c.certificate_len as usize, k.len, "{at}");
                    assert!((1..=CROC_MAX_CERTIFICATE_ROWS).contains(&k.len), "{at}");
                    assert_eq!(&c.certificate_weights[..k.len], &k.weights[..k.len], "{at}");
                    let sum: f64 = c.certificate_weights.iter().sum();
                    assert!((sum - 1.0).abs() < 1e-12, "{at}: {sum}");
                    assert!(c.certificate_gap < 0.0, "{at}");
                    for (o, ko) in c.certificate_rows.iter().zip(&k.origins).take(k.len) {
                        assert_eq!(
                            (o.phase, o.point, o.row),
                            (ko.phase.into(), ko.point.into(), ko.row.into())
                        );
                        let whole_motion = [
                            (6, problem::RowKind::AngularMomentum),
                            (7, problem::RowKind::AngularRate),
                        ];
                        for (code, kind) in whole_motion {
                            assert_eq!(o.kind == code, ko.kind == kind, "{at}");
                            by_bounds += usize::from(o.kind == code);
                        }
                    }
                }
            }
        }
    }
    // 3 m/s is more than swinging the upper body can absorb; bounded, the
    // body cannot swing as much, and the certificates say so.
    assert!(
        infeasible >= 3 && by_bounds >= 3,
        "{infeasible} {by_bounds}"
    );
    // And at 0.35 m/s only swinging it captures the push.
    let without = CrocProblemF64 {
        variant: variant(c"c0_dc0_dc1_ddc1"),
        ..capture(0.35, CROC_COST_ACCELERATION)
    };
    for duration in [0.5, 1.0, 1.5] {
        let s = three.solve(&without, duration).unwrap();
        assert_eq!(s.status, CROC_STATUS_INFEASIBLE, "{duration}");
        let s = memory
            .solve(&capture(0.35, CROC_COST_ACCELERATION), duration)
            .unwrap();
        assert_eq!(s.status, CROC_STATUS_FEASIBLE, "{duration}");
    }
}

#[test]
fn memory_is_laid_out_for_six_unknowns_or_three() {
    let three = CrocProblemF64 {
        variant: variant(c"c0_dc0_dc1_ddc1"),
        ..capture(0.2, CROC_COST_ACCELERATION)
    };
    let six = capture(0.35, CROC_COST_ACCELERATION);
    let alone3 = Memory::new(false).solve(&three, 1.0).unwrap();
    let alone6 = Memory::new(true).solve(&six, 1.0).unwrap();
    assert!(!alone3.has_angular && alone6.has_angular);
    // Each layout refuses the other's variants, naming the reason and the
    // variant.
    let mut memory = Memory::new(false);
    assert_eq!(
        memory.solve(&six, 1.0).unwrap_err(),
        ("angular_momentum".to_string(), six.variant)
    );
    assert_eq!(
        Memory::new(true).solve(&three, 1.0).unwrap_err(),
        ("angular_momentum".to_string(), three.variant)
    );
    // Laid out again, the same memory switches, and answers as fresh.
    for p in [&three, &six, &six, &three, &six, &three] {
        let angular = p.variant == six.variant;
        memory.lay_out(angular);
        let s = memory.solve(p, 1.0).unwrap();
        let alone = if angular { &alone6 } else { &alone3 };
        assert_eq!(
            (s.status, s.y, s.angular),
            (alone.status, alone.y, alone.angular)
        );
    }
}

#[test]
fn six_unknowns_have_their_own_row_capacity() {
    let mut memory = Memory::new(true);
    let mut p = capture(0.35, CROC_COST_ACCELERATION);
    p.formulation = CROC_FORMULATION_POINTS_PER_PHASE;
    // 16 cone rows per sample: past CROC_MAX_ANGULAR_ROWS, though within
    // CROC_MAX_ROWS.
    p.points_per_phase = CROC_MAX_ANGULAR_ROWS / 16 + 8;
    let (what, needed) = memory.solve(&p, 1.0).unwrap_err();
    assert_eq!(what, "rows");
    assert!(needed as usize > CROC_MAX_ANGULAR_ROWS, "{needed}");
    assert!((needed as usize) <= CROC_MAX_ROWS, "{needed}");
    p.variant = variant(c"c0_dc0_dc1_ddc1");
    assert!(Memory::new(false).solve(&p, 1.0).is_ok());
    // The robust margin is written for three unknowns.
    let mut p = capture(0.35, CROC_COST_MARGIN);
    assert_eq!(memory.solve(&p, 1.0).unwrap_err().0, "robust_margin");
    p.variant = variant(c"c0_dc0_dc1_ddc1");
    assert!(Memory::new(false).solve(&p, 1.0).is_ok());
}
