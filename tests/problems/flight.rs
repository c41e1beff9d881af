//! Phases without contact (flight: the contact wrench is zero, the CoM
//! ballistic) and phases whose contacts allow every wrench (two facing
//! walls squeezed: a cone with no rows) are different things, and both are
//! answered right.

use croc_cli::scenario::ContactSpec;
use croc_kernel::cone::Orientation;
use croc_kernel::problem::{solve, Cost, Formulation, ProblemKind, RowKind, Status, Workspace};
use croc_tests::*;

const FORMULATIONS: [Formulation<f64>; 3] = [
    Formulation::Continuous,
    Formulation::PointsPerPhase(6),
    Formulation::TimeStep(0.1),
];

/// Where a ballistic CoM is after `t` seconds.
fn ballistic(c0: [f64; 3], dc0: [f64; 3], t: f64) -> [f64; 3] {
    std::array::from_fn(|k| c0[k] + dc0[k] * t + 0.5 * GRAVITY[k] * t * t)
}

#[test]
fn a_flight_phase_follows_the_ballistic_arc() {
    let phases = [TestPhase::flight()];
    let kernel = kernel_phases(&phases);
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    let (c0, dc0) = ([0.0, 0.0, 1.0], [1.0, 0.2, 2.0]);
    for formulation in FORMULATIONS {
        for t in [0.2, 0.5, 0.8] {
            // Free end: the curve (a parabola) lands where gravity takes it.
            let mut p = problem(&kernel, ProblemKind::Transition, "c0_dc0");
            p.start.c = c0;
            p.start.dc = dc0;
            p.formulation = formulation;
            let s = *solve(&p, &[t], &mut ws).unwrap();
            assert_eq!(s.status, Status::Feasible, "{formulation:?} T = {t}");
            assert_close(&s.y, &ballistic(c0, dc0, t), 1e-9, 1.0, "landing");
            let report = assert_verified(&p, &phases, &[t], &s, 1000);
            assert!(report.dynamics.value <= 1e-9, "{report}");
            assert_eq!(s.margin, None, "no contact, no margin");
            // A cubic through the landing point is the same parabola ...
            let mut p = problem(&kernel, ProblemKind::Transition, "c0_dc0_c1");
            p.start.c = c0;
            p.start.dc = dc0;
            p.goal.c = ballistic(c0, dc0, t);
            p.formulation = formulation;
            let s = *solve(&p, &[t], &mut ws).unwrap();
            assert_eq!(s.status, Status::Feasible, "{formulation:?} T = {t}");
            assert_verified(&p, &phases, &[t], &s, 1000);
            // ... and 10 cm off it there is none.
            p.goal.c[0] += 0.1;
            let s = *solve(&p, &[t], &mut ws).unwrap();
            assert_eq!(s.status, Status::Infeasible, "{formulation:?} T = {t}");
            assert_certificate(&p, &[t], &s);
            let cert = s.certificate.unwrap();
            assert!(cert.origins[..cert.len]
                .iter()
                .all(|o| o.kind == RowKind::Flight));
        }
    }
}

#[test]
fn a_take_off_then_flight_makes_the_whole_curve_ballistic() {
    // One polynomial over both phases: ddc = g during the flight makes it g
    // everywhere, which the stance accepts (a zero wrench is in every cone).
    let phases = [
        TestPhase::contacts(vec![foot([0.0, 0.1, 0.0]), foot([0.0, -0.1, 0.0])]),
        TestPhase::flight(),
    ];
    let kernel = kernel_phases(&phases);
    let mut ws: Box<Workspace<f64, 2048>> = Box::default();
    let durations = [0.3, 0.4];
    for formulation in FORMULATIONS {
        let mut p = problem(&kernel, ProblemKind::Transition, "c0_dc0_ddc0");
        p.start.c = [0.0, 0.0, 0.8];
        p.start.dc = [0.5, 0.0, 1.5];
        p.start.ddc = GRAVITY; // already falling freely at take-off
        p.formulation = formulation;
        p.cost = Cost::Acceleration;
        let s = *solve(&p, &durations, &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        assert_close(
            &s.y,
            &ballistic(p.start.c, p.start.dc, 0.7),
            1e-9,
            1.0,
            "end",
        );
        assert_verified(&p, &phases, &durations, &s, 1000);
        // Pushing off (ddc(0) = g + 5 m/s^2 up) cannot end in a ballistic flight.
        p.start.ddc = [0.0, 0.0, -4.81];
        let s = *solve(&p, &durations, &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{formulation:?}");
        assert_certificate(&p, &durations, &s);
    }
}

#[test]
fn squeezing_two_walls_allows_any_motion_and_flight_does_not() {
    let wall = |y: f64, ny: f64| ContactSpec::Rectangle {
        center: [0.0, y, 1.0],
        orientation: Orientation::Normal([0.0, ny, 0.0]),
        length: 0.1,
        width: 0.1,
        mu: 0.5,
    };
    let walls = TestPhase::contacts(vec![wall(0.4, -1.0), wall(-0.4, 1.0)]);
    let TestSupport::Contacts { rows, .. } = &walls.support else {
        unreachable!()
    };
    assert!(rows.is_empty(), "the whole wrench space: no rows");
    let mut ws: Box<Workspace<f64, 1024>> = Box::default();
    for formulation in FORMULATIONS {
        // Climbing 0.5 m in 0.5 s between the walls, from rest to rest.
        let phases = [walls.clone()];
        let kernel = kernel_phases(&phases);
        let mut p = problem(&kernel, ProblemKind::Transition, "c0_dc0_dc1_c1");
        p.goal.c = [0.0, 0.0, 1.3];
        p.formulation = formulation;
        let s = *solve(&p, &[0.5], &mut ws).unwrap();
        assert_eq!(s.status, Status::Feasible, "{formulation:?}");
        assert_eq!(s.margin, None);
        assert_verified(&p, &phases, &[0.5], &s, 1000);
        // The same motion without any contact is impossible.
        let phases = [TestPhase::flight()];
        let kernel = kernel_phases(&phases);
        let mut p = problem(&kernel, ProblemKind::Transition, "c0_dc0_dc1_c1");
        p.goal.c = [0.0, 0.0, 1.3];
        p.formulation = formulation;
        let s = *solve(&p, &[0.5], &mut ws).unwrap();
        assert_eq!(s.status, Status::Infeasible, "{formulation:?}");
        assert_certificate(&p, &[0.5], &s);
    }
}
