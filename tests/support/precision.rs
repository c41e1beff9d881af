//! The same random problems in f32 and in f64: contacts rounded to f32,
//! cones computed in f32 by the kernel, every number of the problem rounded
//! once, then the two verdicts compared outside a band around the boundary
//! decided in f64 ([`Band`]). Shared by `crosscheck/f32_verdicts.rs` (the
//! default run) and its long run (`measure f32-verdicts`).

use croc_cli::scenario::ContactSpec;
use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};
use croc_kernel::problem::{solve, Cost, Phase, Problem, Settings, Solution, Status, Workspace};
use rand_chacha::ChaCha8Rng;

use crate::crosscheck::{random_case, Case};
use crate::stance::TestSupport;

/// How far from the boundary, in metres of the free point, a verdict must
/// be to count: feasible with the contact rows shrunk by this margin, or
/// infeasible with a certificate gap below minus this (no free point comes
/// closer than that to satisfying every row).
pub const BAND: f64 = 1e-3;

/// Where an f64 answer lies with respect to the boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Band {
    /// Feasible with every contact row shrunk by [`BAND`].
    ClearlyFeasible,
    /// Infeasible by more than [`BAND`].
    ClearlyInfeasible,
    /// Within [`BAND`] of the boundary.
    Near,
}

/// One case's outcome.
#[derive(Clone, Copy, Debug)]
pub struct Outcome {
    /// The f64 verdict's band.
    pub band: Band,
    /// The f64 status.
    pub f64: Status,
    /// The f32 status (cones and problem in f32).
    pub f32: Status,
}

/// Counts over a run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Counts {
    /// Cases solved.
    pub cases: usize,
    /// Clearly feasible, and feasible in f32.
    pub feasible: usize,
    /// Clearly infeasible, and infeasible in f32.
    pub infeasible: usize,
    /// Within the band (any f32 verdict).
    pub near: usize,
    /// Outside the band, no verdict in f32 (numerical error or iteration
    /// limit), or a stance whose cone f32 refuses.
    pub no_verdict: usize,
    /// Outside the band, the opposite verdict in f32 (must stay 0).
    pub disagreements: usize,
}

/// A vector rounded to f32.
pub fn f32s(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// The contacts in f32 (owned points).
enum Owned {
    Rectangle(Contact<'static, f32>),
    Points(Vec<[f32; 3]>, [f32; 3], f32),
}

fn owned(c: &ContactSpec) -> Owned {
    match c {
        ContactSpec::Rectangle {
            center,
            orientation,
            length,
            width,
            mu,
        } => Owned::Rectangle(Contact::Rectangle {
            center: f32s(*center),
            orientation: match orientation {
                Orientation::Normal(n) => Orientation::Normal(f32s(*n)),
                Orientation::Rotation(r) => Orientation::Rotation(r.map(f32s)),
            },
            length: *length as f32,
            width: *width as f32,
            mu: *mu as f32,
        }),
        ContactSpec::Points { points, normal, mu } => Owned::Points(
            points.iter().map(|p| f32s(*p)).collect(),
            f32s(*normal),
            *mu as f32,
        ),
    }
}

/// The f32 kernel's cone of `contacts`, or `None` when it refuses them.
pub fn cone_f32(contacts: &[ContactSpec]) -> Option<Vec<[f32; 6]>> {
    let owned: Vec<Owned> = contacts.iter().map(owned).collect();
    let kernel: Vec<Contact<'_, f32>> = owned
        .iter()
        .map(|o| match o {
            Owned::Rectangle(c) => *c,
            Owned::Points(points, normal, mu) => Contact::Points {
                points,
                normal: *normal,
                mu: *mu,
            },
        })
        .collect();
    let mut ws: Box<ConeWorkspace<f32, 4096>> = Box::default();
    let mut out: Box<HalfSpaces<f32, 1024>> = Box::default();
    wrench_cone(&kernel, &mut ws, &mut out).ok()?;
    Some(out.rows().to_vec())
}

/// The case solved in f32, or `None` when a cone is refused in f32.
pub fn status_f32(case: &Case, cost: Cost<f64>) -> Option<Status> {
    Some(solve_f32(case, cost, Settings::default())?.status)
}

/// The case's answer in f32 with `settings`, or `None` when a cone is
/// refused in f32.
pub fn solve_f32(case: &Case, cost: Cost<f64>, settings: Settings<f32>) -> Option<Solution<f32>> {
    let mut cones = Vec::new();
    for ph in &case.phases {
        match &ph.support {
            TestSupport::Contacts { contacts, .. } => cones.push(cone_f32(contacts)?),
            _ => unreachable!("random cases stand on contacts"),
        }
    }
    let zeros = vec![0f32; cones.iter().map(Vec::len).max().unwrap_or(0)];
    let phases: Vec<Phase<'_, f32>> = cones
        .iter()
        .map(|c| Phase::contact(c, &zeros[..c.len()]))
        .collect();
    let p = Problem {
        cost: cost.map(|v| v as f32),
        settings,
        ..case.problem(&[]).map(&phases, |v| v as f32)
    };
    let durations: Vec<f32> = case.durations.iter().map(|d| *d as f32).collect();
    let mut ws: Box<Workspace<f32, 16384>> = Box::default();
    Some(*solve(&p, &durations, &mut ws).ok()?)
}

/// The band of a case's f64 answer.
pub fn band(case: &Case) -> (Band, Status) {
    let phases = crate::kernel_phases(&case.phases);
    let mut p = case.problem(&phases);
    let mut ws: Box<Workspace<f64, 16384>> = Box::default();
    let s = *solve(&p, &case.durations, &mut ws).unwrap();
    let band = match s.status {
        Status::Feasible => {
            p.margin = BAND;
            p.cost = Cost::None;
            match solve(&p, &case.durations, &mut ws).unwrap().status {
                Status::Feasible => Band::ClearlyFeasible,
                _ => Band::Near,
            }
        }
        Status::Infeasible => match s.certificate {
            Some(c) if c.gap < -BAND => Band::ClearlyInfeasible,
            _ => Band::Near,
        },
        other => panic!("the f64 answer has no verdict: {other:?}"),
    };
    (band, s.status)
}

/// Runs `cases` random cases (every third with the robust margin); the
/// counts, the wrong verdicts and the cases without an f32 verdict.
pub fn run(rng: &mut ChaCha8Rng, cases: usize) -> (Counts, Vec<String>, Vec<String>) {
    let mut counts = Counts::default();
    let mut disagreements = Vec::new();
    let mut no_verdict = Vec::new();
    for index in 0..cases {
        let mut case = random_case(rng, index);
        if index % 3 == 2 {
            case.cost = Cost::RobustMargin;
        }
        let (band, status64) = band(&case);
        counts.cases += 1;
        let what = format!(
            "case {index} ({:?} {} {:?} {:?})",
            case.kind,
            case.variant.name(),
            case.formulation,
            case.cost
        );
        let Some(status32) = status_f32(&case, case.cost) else {
            counts.no_verdict += 1;
            no_verdict.push(format!("{what}: a cone refused in f32"));
            continue;
        };
        match (band, status32) {
            (Band::Near, _) => counts.near += 1,
            (Band::ClearlyFeasible, Status::Feasible) => counts.feasible += 1,
            (Band::ClearlyInfeasible, Status::Infeasible) => counts.infeasible += 1,
            (b, s @ (Status::NumericalError | Status::IterationLimit)) => {
                counts.no_verdict += 1;
                no_verdict.push(format!("{what}: f64 {status64:?} ({b:?}), f32 {s:?}"));
            }
            (b, s) => {
                counts.disagreements += 1;
                disagreements.push(format!("{what}: f64 {status64:?} ({b:?}), f32 {s:?}"));
            }
        }
    }
    (counts, disagreements, no_verdict)
}

/// [`run`] on `cases` problems from `seed`, with what a run must show: f32
/// never gives the opposite verdict outside the band, and never none; the
/// band is a band, not the whole run; both outcomes are exercised. Prints
/// the counts (recorded in `tests/results/f32_verdicts.md` for the long
/// run) and panics on a failure.
pub fn check(seed: u64, cases: usize) {
    let (counts, disagreements, no_verdict) = run(&mut crate::rng(seed), cases);
    println!("{counts:?}");
    for line in &no_verdict {
        println!("no f32 verdict: {line}");
    }
    assert!(
        disagreements.is_empty(),
        "{} wrong f32 verdicts:\n{}",
        disagreements.len(),
        disagreements.join("\n")
    );
    // Never none (tests/results/f32_verdicts.md: 83 of 10^4 once, 61 of
    // them certificates of nearly antiparallel f32 rows that reach tens of
    // metres but did not cancel to the tolerance).
    assert_eq!(counts.no_verdict, 0, "{counts:?}");
    assert!(counts.near * 100 < 15 * counts.cases, "{counts:?}");
    assert!(counts.feasible > counts.cases / 5 && counts.infeasible > counts.cases / 5);
}
