//! Verdicts at the feasibility boundary: bisecting a random feasible
//! problem's friction (every contact's `mu` scaled), its durations (all
//! scaled) or a foot's position (the first contact of the last phase slid
//! over its own surface, along a horizontal direction) towards the value
//! where it stops being feasible, a probe gets a verdict, feasible (the
//! verifier passes its curve) or infeasible (its certificate holds), also
//! where the rows are inconsistent by less than the tolerance (feasible:
//! a point violating none by more). What is left undecided in f64 is
//! within rounding of the tolerance itself (a certificate's gap
//! `-tolerance` to a part in 10^4) on friction and durations, where a
//! proof cannot reach `CERTIFICATE_REACH`; on position, also rows
//! inconsistent by a little more than the tolerance whose certificate
//! does not cancel enough to reach it. The same bisections in f32 (cones
//! and problem rounded to f32, as `crosscheck/f32_verdicts.rs` solves
//! them), measured and checked for what holds there (docs/MATH.md
//! section 7).

use std::collections::BTreeMap;

use croc_cli::scenario::ContactSpec;
use croc_kernel::problem::{solve, Cost, Problem, Settings, Status, Workspace};
use croc_tests::crosscheck::{random_case, Case};
use croc_tests::precision::{solve_f32, BAND};
use croc_tests::{
    certificate_holds, kernel_phases, rebuild_all, rng, slid, verify_answer, TestPhase, TestSupport,
};

type Ws = Box<Workspace<f64, 16384>>;

/// How far the foot slides at most (m).
const SLIDE: f64 = 1.0;

/// The golden angle (rad): the cases' slide directions spread over the
/// horizontal plane.
const GOLDEN_ANGLE: f64 = 2.399_963_229_728_653;

/// The float the kernel solves in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Float {
    F64,
    F32,
}

impl Float {
    /// The steps of a bisection: 40 in f64; 20 in f32, whose problem
    /// no longer changes past a part in 10^6 of the probe's scale.
    fn steps(self) -> usize {
        match self {
            Float::F64 => 40,
            Float::F32 => 20,
        }
    }

    /// The durations' scale a bisection starts from: a hundredth of the
    /// case's in f64; a tenth in f32, whose curve over a few milliseconds
    /// is known only to f32's rounding of metres over their square.
    fn shortest(self) -> f64 {
        match self {
            Float::F64 => 0.01,
            Float::F32 => 0.1,
        }
    }
}

/// A probe: the case with its phases and durations changed.
struct Probe {
    phases: Vec<TestPhase>,
    durations: Vec<f64>,
}

/// A probe at each value of its parameter.
type Probing<'a> = Box<dyn Fn(f64) -> Probe + 'a>;

/// A probe's answer, checked.
enum Verdict {
    Feasible,
    Infeasible,
    /// No verdict: the certificate's gap and the tolerance.
    Undecided {
        gap: f64,
        tolerance: f64,
    },
    /// A verdict its check refutes: why, and the verdict.
    Wrong(String, Status),
}

/// What the bisections saw.
#[derive(Debug, Default)]
struct Seen {
    cases: usize,
    searches: usize,
    feasible: usize,
    infeasible: usize,
    undecided: usize,
    /// The largest `|gap + tolerance| / tolerance` of an undecided probe,
    /// by probe.
    widest: BTreeMap<&'static str, f64>,
    /// The verdicts refuted, with the verdict.
    wrong: Vec<(String, Status)>,
}

impl Seen {
    fn probes(&self) -> usize {
        self.feasible + self.infeasible + self.undecided
    }
}

/// `phases` with every contact changed by `change` (given the phase's
/// index and the contact's).
fn with_contacts(
    phases: &[TestPhase],
    change: impl Fn(usize, usize, &ContactSpec) -> ContactSpec,
) -> Vec<TestPhase> {
    phases
        .iter()
        .enumerate()
        .map(|(i, ph)| match &ph.support {
            TestSupport::Contacts { contacts, .. } => TestPhase {
                kinematics: ph.kinematics.clone(),
                ..TestPhase::contacts(
                    contacts
                        .iter()
                        .enumerate()
                        .map(|(j, c)| change(i, j, c))
                        .collect(),
                )
            },
            _ => ph.clone(),
        })
        .collect()
}

/// The case's probes: friction scaled by `k` (from a hundredth, nearly
/// none: a force but straight up); durations scaled by `k`; the last
/// phase's first foot slid by `(1 - k) SLIDE` along `direction`, in its
/// plane. Each feasible at
/// `k = 1` (the case).
fn probes(
    case: &Case,
    direction: [f64; 3],
    shortest: f64,
) -> [(&'static str, f64, Probing<'_>); 3] {
    let last = case.phases.len() - 1;
    [
        (
            "friction",
            0.01,
            Box::new(move |k| Probe {
                phases: with_contacts(&case.phases, |_, _, c| {
                    let mut c = c.clone();
                    *c.mu_mut() *= k;
                    c
                }),
                durations: case.durations.clone(),
            }),
        ),
        (
            "durations",
            shortest,
            Box::new(move |k| Probe {
                phases: case.phases.clone(),
                durations: case.durations.iter().map(|d| d * k).collect(),
            }),
        ),
        (
            "position",
            0.0,
            Box::new(move |k| Probe {
                phases: with_contacts(&case.phases, |i, j, c| {
                    if (i, j) == (last, 0) {
                        slid(c, direction.map(|v| v * (1.0 - k) * SLIDE))
                    } else {
                        c.clone()
                    }
                }),
                durations: case.durations.clone(),
            }),
        ),
    ]
}

/// The largest violation, in metres of the free point, of the f64 rows
/// rebuilt independently of the kernel (each normalised by its
/// coefficients) at `y`, beyond f32's rounding of the row.
fn rebuilt_violation(p: &Problem<'_, f64>, durations: &[f64], y: [f64; 3]) -> f64 {
    let size = y.iter().map(|v| v.abs()).sum::<f64>();
    rebuild_all(p, durations)
        .iter()
        .filter_map(|r| {
            let norm = r.e.iter().map(|v| v * v).sum::<f64>().sqrt();
            // What f32 rounding of the numbers forming the row moves it by,
            // in metres of the free point: large for a row nearly
            // independent of `y` (a few eps of magnitudes that cancel).
            let rounding = 8.0 * f64::from(f32::EPSILON) * (r.rhs.abs() + norm * size) / norm;
            let violation = r.e.iter().zip(&y).map(|(e, y)| e * y).sum::<f64>() - r.rhs;
            // (A row independent of `y` to rounding: no point violates it.)
            (norm > 1e-9 * (r.rhs.abs() + norm * size)).then(|| violation / norm - rounding)
        })
        .fold(0.0, f64::max)
}

/// The probe solved in `float`, its answer checked: a feasible f64 curve
/// by the verifier, a feasible f32 point on the rows rebuilt in f64; an
/// infeasible f64 answer's certificate on rebuilt rows,
/// an infeasible f32 answer by f64 finding no point that clears every
/// contact row by `BAND` (the f32 cones' rows are not the f64 ones, so
/// its certificate's rows cannot be rebuilt; `BAND` is how far apart the
/// two floats' boundaries may be, as `crosscheck/f32_verdicts.rs` has it).
fn verdict(float: Float, case: &Case, probe: &Probe, what: &str, ws: &mut Ws) -> Verdict {
    let kernel = kernel_phases(&probe.phases);
    let mut p = case.problem(&kernel);
    let durations = &probe.durations;
    let (status, certificate, tolerance) = match float {
        Float::F64 => {
            let s = *solve(&p, durations, ws).unwrap();
            match s.status {
                Status::Feasible => {
                    if let Err(e) = verify_answer(&p, &probe.phases, durations, &s, 50) {
                        return Verdict::Wrong(format!("{what}: {e}"), Status::Feasible);
                    }
                }
                Status::Infeasible => {
                    if let Err(e) = certificate_holds(&p, durations, &s) {
                        return Verdict::Wrong(format!("{what}: {e}"), Status::Infeasible);
                    }
                }
                _ => {}
            }
            (s.status, s.certificate.map(|c| c.gap), s.tolerance)
        }
        Float::F32 => {
            let rounded = Case {
                phases: probe.phases.clone(),
                durations: durations.clone(),
                ..*case
            };
            let s = solve_f32(&rounded, case.cost, Settings::default())
                .unwrap_or_else(|| panic!("{what}: a cone refused in f32"));
            match s.status {
                Status::Feasible => {
                    // The f32 cones are the f64 ones to within BAND.
                    let violation = rebuilt_violation(&p, durations, s.y.map(f64::from));
                    if violation > BAND {
                        return Verdict::Wrong(
                            format!("{what}: feasible in f32, a row violated by {violation:e} m"),
                            Status::Feasible,
                        );
                    }
                }
                Status::Infeasible => {
                    p.margin = BAND;
                    p.cost = Cost::None;
                    let clear = solve(&p, durations, ws).unwrap().status;
                    if clear == Status::Feasible {
                        return Verdict::Wrong(
                            format!(
                                "{what}: infeasible in f32, feasible in f64 by {:e} m",
                                p.margin
                            ),
                            Status::Infeasible,
                        );
                    }
                }
                _ => {}
            }
            (
                s.status,
                s.certificate.map(|c| f64::from(c.gap)),
                f64::from(s.tolerance),
            )
        }
    };
    match status {
        Status::Feasible => Verdict::Feasible,
        Status::Infeasible => Verdict::Infeasible,
        Status::NumericalError => Verdict::Undecided {
            gap: certificate.unwrap_or(f64::NAN),
            tolerance,
        },
        other => panic!("{what}: {other:?}"),
    }
}

/// Bisects `probe` over `(lo, 1)` (feasible at 1, not at `lo`), counting
/// the verdicts into `seen`; an undecided probe counts as infeasible.
fn bisect(
    what: &'static str,
    mut lo: f64,
    steps: usize,
    seen: &mut Seen,
    verdict: &mut dyn FnMut(f64) -> Verdict,
) {
    let mut hi = 1.0;
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        match verdict(mid) {
            Verdict::Feasible => {
                seen.feasible += 1;
                hi = mid;
            }
            Verdict::Infeasible => {
                seen.infeasible += 1;
                lo = mid;
            }
            Verdict::Undecided { gap, tolerance } => {
                seen.undecided += 1;
                let widest = seen.widest.entry(what).or_default();
                *widest = widest.max((gap + tolerance).abs() / tolerance);
                lo = mid;
            }
            Verdict::Wrong(why, status) => {
                seen.wrong.push((why, status));
                match status {
                    Status::Feasible => hi = mid,
                    _ => lo = mid,
                }
            }
        }
    }
}

/// Bisections of 50 random cases feasible in `float`, each on every probe
/// infeasible at its far end.
fn boundary(float: Float, seed: u64) -> Seen {
    let mut rng = rng(seed);
    let mut ws: Ws = Box::default();
    let mut seen = Seen::default();
    let mut index = 0;
    while seen.cases < 50 {
        let case = random_case(&mut rng, index);
        index += 1;
        let angle = index as f64 * GOLDEN_ANGLE;
        let direction = [angle.cos(), angle.sin(), 0.0];
        let at = |probe: &dyn Fn(f64) -> Probe, k: f64, what: &str, ws: &mut Ws| {
            verdict(
                float,
                &case,
                &probe(k),
                &format!("case {index} {what} at {k}"),
                ws,
            )
        };
        let probes = probes(&case, direction, float.shortest());
        let (_, _, same) = &probes[1];
        if !matches!(at(same.as_ref(), 1.0, "itself", &mut ws), Verdict::Feasible) {
            continue;
        }
        let searches = seen.searches;
        for (what, lo, probe) in &probes {
            if matches!(at(probe.as_ref(), *lo, what, &mut ws), Verdict::Feasible) {
                continue;
            }
            bisect(what, *lo, float.steps(), &mut seen, &mut |k| {
                at(probe.as_ref(), k, what, &mut ws)
            });
            seen.searches += 1;
        }
        if seen.searches > searches {
            seen.cases += 1;
        }
    }
    println!(
        "{float:?}: {} cases, {} searches, {} probes: {} feasible, {} infeasible, {} undecided \
         (|gap + tolerance| / tolerance at most {:?}), {} refuted",
        seen.cases,
        seen.searches,
        seen.probes(),
        seen.feasible,
        seen.infeasible,
        seen.undecided,
        seen.widest,
        seen.wrong.len()
    );
    for (why, _) in &seen.wrong {
        println!("refuted: {why}");
    }
    seen
}

#[test]
fn the_feasibility_boundary_has_a_verdict_on_both_sides() {
    let seen = boundary(Float::F64, 3501);
    assert!(seen.wrong.is_empty(), "{:#?}", seen.wrong);
    // Each of those a probe a bisection drove there (it homes in on the
    // switch); before 2026-12-24, 243 of 2,000 probes of friction and
    // durations had none, in the whole band (-tolerance, 0).
    assert!(seen.undecided * 100 <= seen.probes(), "{seen:?}");
    for probe in ["friction", "durations"] {
        assert!(
            seen.widest.get(probe).is_none_or(|w| *w <= 1e-4),
            "{seen:?}"
        );
    }
    // A foot's position: also certificates of rows inconsistent by a
    // little more than the tolerance whose combination does not cancel
    // enough to reach CERTIFICATE_REACH (one search of 104: gaps down to
    // -1.36 tolerance, 5e-10 m).
    assert!(
        seen.widest.get("position").is_none_or(|w| *w <= 1.0),
        "{seen:?}"
    );
}

/// In f32: what holds of the verdicts (docs/MATH.md section 7 states the
/// rest, measured here: about an eighth of the probes undecided, gaps
/// within a few tolerances of it, and a few feasible answers whose point
/// the f64 rows refute by more than `BAND`).
#[test]
fn the_feasibility_boundary_in_f32() {
    let seen = boundary(Float::F32, 3502);
    // An infeasible f32 verdict is never refuted: f64 finds no point
    // clearing every contact row by BAND.
    let refuted = |status| seen.wrong.iter().filter(|(_, s)| *s == status).count();
    assert_eq!(refuted(Status::Infeasible), 0, "{:#?}", seen.wrong);
    // Both verdicts are exercised, and the undecided are not the most.
    assert!(
        seen.feasible > seen.undecided && seen.infeasible > seen.undecided,
        "{seen:?}"
    );
}
