//! Verdicts at the feasibility boundary: bisecting a random feasible
//! problem's friction (every contact's `mu` scaled) or its durations
//! (all scaled) towards the value where it stops being feasible, a probe
//! gets a verdict, feasible (the verifier passes its curve) or infeasible
//! (its certificate holds on rebuilt rows), also where the rows are
//! inconsistent by less than the tolerance (feasible: a point violating
//! none by more). The one band left undecided is within rounding of the
//! tolerance itself (a certificate's gap `-tolerance` to a part in 10^4),
//! where a proof cannot reach `CERTIFICATE_REACH`.

use croc_kernel::problem::{solve, Status, Workspace};
use croc_tests::crosscheck::{random_case, Case};
use croc_tests::{certificate_holds, kernel_phases, rng, verify_answer, TestPhase, TestSupport};

type Ws = Box<Workspace<f64, 16384>>;

/// `case` with every contact's friction scaled by `k`.
fn with_friction(case: &Case, k: f64) -> Vec<TestPhase> {
    case.phases
        .iter()
        .map(|ph| match &ph.support {
            TestSupport::Contacts { contacts, .. } => {
                let scaled = contacts
                    .iter()
                    .map(|c| {
                        let mut c = c.clone();
                        *c.mu_mut() *= k;
                        c
                    })
                    .collect();
                TestPhase {
                    kinematics: ph.kinematics.clone(),
                    ..TestPhase::contacts(scaled)
                }
            }
            _ => ph.clone(),
        })
        .collect()
}

/// The statuses seen bisecting `probe` over `(lo, hi)` (feasible at `hi`,
/// not at `lo`), each answer checked on its own.
fn bisect(
    what: &str,
    case: &Case,
    (mut lo, mut hi): (f64, f64),
    steps: usize,
    ws: &mut Ws,
    probe: &dyn Fn(f64) -> (Vec<TestPhase>, Vec<f64>),
) -> [usize; 3] {
    let mut seen = [0; 3];
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        let (phases, durations) = probe(mid);
        let kernel = kernel_phases(&phases);
        let p = case.problem(&kernel);
        let s = *solve(&p, &durations, ws).unwrap();
        match s.status {
            Status::Feasible => {
                seen[0] += 1;
                if let Err(e) = verify_answer(&p, &phases, &durations, &s, 50) {
                    panic!("{what} at {mid}: {e}");
                }
                hi = mid;
            }
            Status::Infeasible => {
                seen[1] += 1;
                if let Err(e) = certificate_holds(&p, &durations, &s) {
                    panic!("{what} at {mid}: {e}");
                }
                lo = mid;
            }
            other => {
                // Left undecided only within rounding of the tolerance: a
                // certificate whose gap is -tolerance to a part in 10^4,
                // too close to it to reach CERTIFICATE_REACH.
                let gap = s.certificate.map_or(f64::NAN, |c| c.gap);
                assert!(
                    other == Status::NumericalError
                        && (gap + s.tolerance).abs() <= 1e-4 * s.tolerance,
                    "{what} at {mid}: {other:?}, gap {gap:e}, tolerance {:e}",
                    s.tolerance
                );
                seen[2] += 1;
                // No verdict: move on as if infeasible.
                lo = mid;
            }
        }
    }
    seen
}

#[test]
fn the_feasibility_boundary_has_a_verdict_on_both_sides() {
    let mut rng = rng(3501);
    let mut ws: Ws = Box::default();
    let (mut searches, mut no_verdict, mut probes) = (0, 0, 0);
    let mut index = 0;
    while searches < 50 {
        let case = random_case(&mut rng, index);
        index += 1;
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        if solve(&p, &case.durations, &mut ws).unwrap().status != Status::Feasible {
            continue;
        }
        // Friction from a hundredth of the case's (nearly none: a force but
        // straight up) to the case's; durations from a hundredth of theirs.
        let friction = |k: f64| (with_friction(&case, k), case.durations.clone());
        let durations = |k: f64| {
            (
                case.phases.clone(),
                case.durations.iter().map(|d| d * k).collect::<Vec<f64>>(),
            )
        };
        for (what, range, probe) in [
            (
                "friction",
                (0.01, 1.0),
                &friction as &dyn Fn(f64) -> (Vec<TestPhase>, Vec<f64>),
            ),
            ("durations", (0.01, 1.0), &durations),
        ] {
            let (phases, d) = probe(range.0);
            let kernel = kernel_phases(&phases);
            if solve(&case.problem(&kernel), &d, &mut ws).unwrap().status == Status::Feasible {
                continue;
            }
            let seen = bisect(
                &format!("case {index} {what}"),
                &case,
                range,
                40,
                &mut ws,
                probe,
            );
            probes += seen.iter().sum::<usize>();
            no_verdict += seen[2];
            searches += 1;
        }
    }
    // Each of those a probe a bisection drove there (it homes in on the
    // switch); before 2026-12-24, 243 of these 2,000 probes had none, in
    // the whole band (-tolerance, 0).
    assert!(
        no_verdict * 100 <= probes,
        "{no_verdict} of {probes} probes had no verdict"
    );
}
