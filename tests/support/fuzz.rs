//! The bodies of the cargo-fuzz targets (`tests/fuzz/`), as plain functions
//! so that the stable test suite replays every stored input through the
//! same code (`tests/problems/fuzz_regressions.rs`).
//!
//! Each body decodes its bytes and asserts properties; a failed assertion
//! or any other panic is what the fuzzer reports as a crash.
//!
//! - [`scenario_bytes`]: the bytes as scenario text, read as TOML and as
//!   JSON; a valid scenario small enough to run fast goes through
//!   [`Runner::run`], and its answer must be trustworthy;
//! - [`contacts`]: the bytes decoded into a stance (points, rectangles,
//!   point lists; any floats); when the kernel returns a cone, in f64 and
//!   in f32, through [`wrench_cone`] and through [`cone_facets`] on the
//!   generators, every generator satisfies every row and the rows are
//!   finite, of unit norm, with `2 (6 - dimension)` rows confining the span;
//! - [`solve_floats`]: the bytes decoded into a whole problem (any floats in
//!   every field, f64 and the same numbers rounded to f32); an error is
//!   fine, a feasible answer has a finite `y` and satisfies every assembled
//!   row to its tolerance (recomputed here, not only the kernel's
//!   `max_violation`), an infeasible one carries a Farkas certificate whose
//!   residual and gap, recomputed on the assembled rows, prove it.

use std::cell::RefCell;

use arbitrary::Unstructured;
use croc_cli::run::Runner;
use croc_cli::scenario::{parse, ContactSpec, Scenario, SupportSpec};
use croc_kernel::cone::{
    cone_facets, contact_points, generators, wrench_cone, ConeError, ConeWorkspace, Contact,
    HalfSpaces, Orientation,
};
use croc_kernel::problem::{
    rows_needed, solve, Cost, Formulation, Kinematics, Phase, Problem, ProblemError, ProblemKind,
    Region, Solution, State, Status, Support, Workspace, WrenchCone,
};
use croc_kernel::{Real, Settings, VariantId};

/// Most constraint rows (summed over the duration combinations) of a
/// scenario that [`scenario_bytes`] still runs; larger ones are only parsed.
pub const RUN_ROWS: usize = 2048;
/// Most duration combinations of a scenario that is run.
pub const RUN_COMBINATIONS: usize = 4;
/// Most contact points (a rectangle counts four) of a scenario that is run.
pub const RUN_POINTS: usize = 24;
/// Rows of the workspace [`solve_floats`] solves in.
pub const SOLVE_ROWS: usize = 1024;
/// Rays of the cone workspace [`contacts`] computes in (as `croc` does).
pub const CONE_RAYS: usize = 4096;
/// Rows of the cone output.
pub const CONE_ROWS: usize = 1024;

// ---------------------------------------------------------------------------
// Decoding.

/// A number from the input: mostly moderate values (so that some problems
/// are well posed), often one of the awkward ones (NaN, infinities, huge,
/// tiny, subnormal, the edges of the kernel's accepted ranges), sometimes
/// any bit pattern.
pub fn float(u: &mut Unstructured<'_>) -> f64 {
    const SPECIAL: [f64; 24] = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        1e300,
        -1e300,
        1e-300,
        -1e-300,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        1e4,
        -1e4,
        1e3,
        1e-3,
        1e6,
        1e9,
        -1e9,
        1e38,
        3.5e38,
        1e-45,
    ];
    let tag = byte(u);
    match tag % 16 {
        0..=6 => f64::from(i16::from_le_bytes([byte(u), byte(u)])) / 1000.0,
        7..=8 => f64::from(u16::from_le_bytes([byte(u), byte(u)])) / 65535.0,
        9 => SPECIAL[usize::from(byte(u)) % SPECIAL.len()],
        10 => f64::from_bits(u64::from_le_bytes(std::array::from_fn(|_| byte(u)))),
        11 => {
            // A mantissa times any power of ten f64 can hold (and beyond).
            let mantissa = f64::from(i16::from_le_bytes([byte(u), byte(u)]));
            let exponent = i32::from(i16::from_le_bytes([byte(u), byte(u)])) % 330;
            mantissa * 10f64.powi(exponent)
        }
        12 => {
            // Just inside or outside an accepted range.
            let edge = SPECIAL[14 + usize::from(byte(u)) % 8];
            let nudge = [1.0 - 1e-12, 1.0, 1.0 + 1e-12, -1.0][usize::from(byte(u)) % 4];
            edge * nudge
        }
        13 => 0.0,
        14 => [1.0, -1.0, 0.5, 9.81, -9.81, 0.8, 50.0, 0.1][usize::from(byte(u)) % 8],
        _ => f64::from(byte(u)) / 16.0,
    }
}

fn byte(u: &mut Unstructured<'_>) -> u8 {
    u.arbitrary::<u8>().unwrap_or(0)
}

/// An index below `n` (0 when the input is exhausted).
fn pick(u: &mut Unstructured<'_>, n: usize) -> usize {
    if n == 0 {
        0
    } else {
        usize::from(byte(u)) % n
    }
}

fn vec3(u: &mut Unstructured<'_>) -> [f64; 3] {
    [float(u), float(u), float(u)]
}

/// A normal: usually normalised from arbitrary components (so validation
/// passes), sometimes exactly the components given.
fn normal(u: &mut Unstructured<'_>) -> [f64; 3] {
    let n = vec3(u);
    match byte(u) % 4 {
        0 => n,
        1 => [0.0, 0.0, 1.0],
        _ => {
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len > 0.0 && len.is_finite() {
                n.map(|v| v / len)
            } else {
                [0.0, 0.0, 1.0]
            }
        }
    }
}

/// The rotation matrix of a quaternion (normalised when possible), or
/// arbitrary entries.
fn rotation(u: &mut Unstructured<'_>) -> [[f64; 3]; 3] {
    if byte(u) % 4 == 0 {
        return [vec3(u), vec3(u), vec3(u)];
    }
    let q = [float(u), float(u), float(u), float(u)];
    let len = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let [x, y, z, w] = if len > 0.0 && len.is_finite() {
        q.map(|v| v / len)
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - z * w),
            2.0 * (x * z + y * w),
        ],
        [
            2.0 * (x * y + z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - x * w),
        ],
        [
            2.0 * (x * z - y * w),
            2.0 * (y * z + x * w),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// A contact that owns its points (the kernel's borrows them).
#[derive(Clone, Debug)]
pub enum OwnedContact<F> {
    /// [`Contact::Point`].
    Point {
        /// Position.
        position: [F; 3],
        /// Normal.
        normal: [F; 3],
        /// Friction.
        mu: F,
    },
    /// [`Contact::Rectangle`].
    Rectangle {
        /// Centre.
        center: [F; 3],
        /// Normal or rotation.
        orientation: Orientation<F>,
        /// Length.
        length: F,
        /// Width.
        width: F,
        /// Friction.
        mu: F,
    },
    /// [`Contact::Points`].
    Points {
        /// Points.
        points: Vec<[F; 3]>,
        /// Normal.
        normal: [F; 3],
        /// Friction.
        mu: F,
    },
}

impl<F: Real> OwnedContact<F> {
    /// The kernel's view.
    pub fn contact(&self) -> Contact<'_, F> {
        match self {
            OwnedContact::Point {
                position,
                normal,
                mu,
            } => Contact::Point {
                position: *position,
                normal: *normal,
                mu: *mu,
            },
            OwnedContact::Rectangle {
                center,
                orientation,
                length,
                width,
                mu,
            } => Contact::Rectangle {
                center: *center,
                orientation: *orientation,
                length: *length,
                width: *width,
                mu: *mu,
            },
            OwnedContact::Points { points, normal, mu } => Contact::Points {
                points,
                normal: *normal,
                mu: *mu,
            },
        }
    }
}

impl OwnedContact<f64> {
    /// The same contact rounded to f32 (huge values become infinite, tiny
    /// ones zero).
    pub fn to_f32(&self) -> OwnedContact<f32> {
        let v = |a: [f64; 3]| a.map(|x| x as f32);
        match self {
            OwnedContact::Point {
                position,
                normal,
                mu,
            } => OwnedContact::Point {
                position: v(*position),
                normal: v(*normal),
                mu: *mu as f32,
            },
            OwnedContact::Rectangle {
                center,
                orientation,
                length,
                width,
                mu,
            } => OwnedContact::Rectangle {
                center: v(*center),
                orientation: match orientation {
                    Orientation::Normal(n) => Orientation::Normal(v(*n)),
                    Orientation::Rotation(r) => Orientation::Rotation(r.map(v)),
                },
                length: *length as f32,
                width: *width as f32,
                mu: *mu as f32,
            },
            OwnedContact::Points { points, normal, mu } => OwnedContact::Points {
                points: points.iter().map(|p| v(*p)).collect(),
                normal: v(*normal),
                mu: *mu as f32,
            },
        }
    }
}

/// A stance: one to four contacts (sometimes none, sometimes more points
/// than the kernel takes).
pub fn stance(u: &mut Unstructured<'_>) -> Vec<OwnedContact<f64>> {
    let count = [1, 1, 2, 2, 3, 4, 0, 1][pick(u, 8)];
    (0..count).map(|_| contact(u)).collect()
}

fn contact(u: &mut Unstructured<'_>) -> OwnedContact<f64> {
    match byte(u) % 3 {
        0 => OwnedContact::Point {
            position: vec3(u),
            normal: normal(u),
            mu: float(u),
        },
        1 => OwnedContact::Rectangle {
            center: vec3(u),
            orientation: if byte(u) % 2 == 0 {
                Orientation::Normal(normal(u))
            } else {
                Orientation::Rotation(rotation(u))
            },
            length: float(u),
            width: float(u),
            mu: float(u),
        },
        _ => {
            // Usually a few points; rarely more than a stance may hold.
            let len = match byte(u) {
                255 => 33,
                b => usize::from(b % 7),
            };
            OwnedContact::Points {
                points: (0..len).map(|_| vec3(u)).collect(),
                normal: normal(u),
                mu: float(u),
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Scratch space, reused between calls (the kernel resets what it reads).

/// The float types the bodies run in, each with its own reusable scratch.
pub trait FuzzReal: Real {
    /// Runs `f` with this thread's cone workspace and output.
    fn with_cone_scratch<R>(
        f: impl FnOnce(&mut ConeWorkspace<Self, CONE_RAYS>, &mut HalfSpaces<Self, CONE_ROWS>) -> R,
    ) -> R;
    /// Runs `f` with this thread's problem workspace.
    fn with_workspace<R>(f: impl FnOnce(&mut Workspace<Self, SOLVE_ROWS>) -> R) -> R;
}

macro_rules! fuzz_real {
    ($t:ty) => {
        impl FuzzReal for $t {
            fn with_cone_scratch<R>(
                f: impl FnOnce(
                    &mut ConeWorkspace<Self, CONE_RAYS>,
                    &mut HalfSpaces<Self, CONE_ROWS>,
                ) -> R,
            ) -> R {
                type Scratch = (
                    Box<ConeWorkspace<$t, CONE_RAYS>>,
                    Box<HalfSpaces<$t, CONE_ROWS>>,
                );
                thread_local! {
                    static SCRATCH: RefCell<Scratch> = RefCell::new(Default::default());
                }
                SCRATCH.with(|s| {
                    let (ws, out) = &mut *s.borrow_mut();
                    f(ws, out)
                })
            }
            fn with_workspace<R>(f: impl FnOnce(&mut Workspace<Self, SOLVE_ROWS>) -> R) -> R {
                thread_local! {
                    static WORKSPACE: RefCell<Box<Workspace<$t, SOLVE_ROWS>>> =
                        RefCell::new(Default::default());
                }
                WORKSPACE.with(|w| f(&mut w.borrow_mut()))
            }
        }
    };
}
fuzz_real!(f64);
fuzz_real!(f32);

// ---------------------------------------------------------------------------
// Target 1: the scenario parser.

/// The bytes as scenario text (invalid UTF-8 replaced), read as TOML and as
/// JSON. Errors must name a field and say something; a valid scenario with
/// at most [`RUN_COMBINATIONS`] duration combinations, [`RUN_POINTS`]
/// contact points and [`RUN_ROWS`] rows is run, and its answer checked by
/// [`check_outcome`].
pub fn scenario_bytes(data: &[u8]) {
    scenario_readings(data);
}

/// How far one reading of a scenario input got.
#[derive(Clone, Debug, PartialEq)]
pub enum Reading {
    /// `parse` refused it.
    Refused,
    /// Valid, but too large to run ([`RUN_ROWS`], ...).
    Parsed,
    /// Run: the status of the answer, or the runner's error.
    Ran(Result<Status, String>),
}

/// [`scenario_bytes`], telling how far the TOML and the JSON reading got.
pub fn scenario_readings(data: &[u8]) -> [Reading; 2] {
    let text = String::from_utf8_lossy(data);
    [(false, "fuzz.toml"), (true, "fuzz.json")].map(|(is_json, file)| {
        match parse(&text, is_json, file) {
            Err(e) => {
                assert!(!e.field.is_empty(), "an error that names no field: {e:?}");
                assert!(
                    !e.message.trim().is_empty(),
                    "an error that says nothing: {e:?}"
                );
                Reading::Refused
            }
            Ok(s) => run_small(&s),
        }
    })
}

fn contact_point_count(s: &Scenario) -> usize {
    s.phases
        .iter()
        .map(|ph| match &ph.support {
            SupportSpec::Contacts(list) => list
                .iter()
                .map(|c| match c {
                    ContactSpec::Rectangle { .. } => 4,
                    ContactSpec::Points { points, .. } => points.len(),
                })
                .sum(),
            _ => 0,
        })
        .sum()
}

/// Runs a parsed scenario when it is small enough; checks the answer.
pub fn run_small(s: &Scenario) -> Reading {
    if s.durations.len() > RUN_COMBINATIONS || contact_point_count(s) > RUN_POINTS {
        return Reading::Parsed;
    }
    // A fresh runner per scenario: nothing carries over between inputs, so
    // a stored input replays exactly.
    let mut runner = Runner::default();
    let cones = match runner.cones(s) {
        Ok(cones) => cones,
        Err(e) => return Reading::Ran(Err(e.to_string())), // `run` reports the same
    };
    let phases = croc_cli::run::kernel_phases(s, &cones);
    let problem = croc_cli::run::kernel_problem(s, &phases);
    let rows = s
        .durations
        .iter()
        .fold(0usize, |n, d| n.saturating_add(rows_needed(&problem, d)));
    if rows > RUN_ROWS {
        return Reading::Parsed;
    }
    match runner.run(s) {
        Ok(outcome) => {
            check_outcome(&outcome.solution);
            if let Some(i) = outcome.winner {
                assert_eq!(outcome.solution.status, Status::Feasible, "winner {i}");
            }
            Reading::Ran(Ok(outcome.solution.status))
        }
        Err(e) => {
            assert!(!e.field.is_empty() && !e.message.is_empty(), "{e:?}");
            Reading::Ran(Err(e.to_string()))
        }
    }
}

/// `Err(message)` unless `cond`.
macro_rules! ensure {
    ($cond:expr, $($fmt:tt)+) => {
        let holds: bool = $cond;
        if !holds {
            return Err(format!($($fmt)+));
        }
    };
}

/// What every answer must satisfy, from its own fields: a feasible answer
/// has a finite `y` and curve and `max_violation <= tolerance`; an
/// infeasible one a certificate that reaches at least
/// `CERTIFICATE_REACH`. Panics with the solution otherwise.
pub fn check_outcome<F: Real>(s: &Solution<F>) {
    if let Err(message) = outcome_fault(s) {
        panic!("{message}\nsolution: {s:?}");
    }
}

fn outcome_fault<F: Real>(s: &Solution<F>) -> Result<(), String> {
    match s.status {
        // Undecided: feasible at the samples, which are the rows kept.
        Status::Feasible | Status::Undecided => {
            ensure!(s.y.iter().all(|v| v.is_finite()), "feasible y {:?}", s.y);
            ensure!(
                s.curve
                    .control_points()
                    .iter()
                    .flatten()
                    .all(|v| v.is_finite()),
                "feasible curve {:?}",
                s.curve.control_points()
            );
            ensure!(
                s.max_violation <= s.tolerance,
                "feasible with max_violation {:?} > tolerance {:?}",
                s.max_violation,
                s.tolerance
            );
            if let Some(m) = s.margin {
                ensure!(m.is_finite(), "feasible margin {m:?}");
            }
        }
        Status::Infeasible => {
            let Some(cert) = &s.certificate else {
                return Err("an infeasible answer without a certificate".into());
            };
            ensure!(
                cert.reach >= F::from_f64(croc_kernel::problem::CERTIFICATE_REACH),
                "certificate residual {:?} gap {:?} reach {:?} tolerance {:?}",
                cert.residual,
                cert.gap,
                cert.reach,
                s.tolerance
            );
        }
        Status::IterationLimit | Status::NumericalError => {}
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Target 2: contact wrench cones.

/// The bytes as a stance; its cone in f64 and in f32 (the same numbers
/// rounded), through [`wrench_cone`] and through [`cone_facets`] on the
/// stance's generators, checked by [`check_cone`].
pub fn contacts(data: &[u8]) {
    let _ = cone_results(data);
}

/// [`contacts`], returning what [`wrench_cone`] gave in f64 and in f32
/// (the cone's dimension, or the error).
pub fn cone_results(data: &[u8]) -> [Result<usize, ConeError>; 2] {
    let mut u = Unstructured::new(data);
    let stance = stance(&mut u);
    // A generator within Real::DEGENERACY of a facet counts as on it: the
    // rows may cut one by a few times that (the kernel's own check allows 4).
    let r64 = cone_case::<f64>(&stance, 4.0 * <f64 as croc_kernel::Real>::DEGENERACY);
    let stance32: Vec<OwnedContact<f32>> = stance.iter().map(OwnedContact::to_f32).collect();
    [r64, cone_case::<f32>(&stance32, 1e-3)]
}

fn cone_case<F: FuzzReal>(stance: &[OwnedContact<F>], tol: f64) -> Result<usize, ConeError> {
    let contacts: Vec<Contact<'_, F>> = stance.iter().map(OwnedContact::contact).collect();
    let points = contact_points(&contacts);
    F::with_cone_scratch(|ws, out| {
        let result = wrench_cone(&contacts, ws, out).map(|()| out.dimension);
        if result.is_ok() {
            let points = points.as_ref().unwrap_or_else(|e| {
                panic!("wrench_cone gives a cone, contact_points {e:?}, for {contacts:?}")
            });
            let what = ("wrench_cone", &contacts);
            check_cone(out, generators(points).as_slice(), tol, &what);
        }
        if let Ok(points) = &points {
            let g = generators(points);
            if cone_facets(g.as_slice(), ws, out).is_ok() {
                check_cone(out, g.as_slice(), tol, &("cone_facets", &contacts));
            }
        }
        result
    })
}

/// Every generator `g` satisfies every row (`H g / |g| <= tol`); rows are
/// finite and of unit norm; the rows after the facets are the `2 (6 -
/// dimension)` that confine the cone to its span.
pub fn check_cone<F: Real, const ROWS: usize>(
    h: &HalfSpaces<F, ROWS>,
    generators: &[[F; 6]],
    tol: f64,
    what: &dyn std::fmt::Debug,
) {
    let rows = h.rows();
    assert!(
        h.dimension <= 6 && h.facets <= rows.len(),
        "{what:?}: dimension {} facets {} rows {}",
        h.dimension,
        h.facets,
        rows.len()
    );
    assert_eq!(
        rows.len() - h.facets,
        2 * (6 - h.dimension),
        "{what:?}: a {}-dimensional cone needs {} rows confining its span",
        h.dimension,
        2 * (6 - h.dimension)
    );
    let wide = |v: &[F; 6]| v.map(F::to_f64);
    for (i, row) in rows.iter().map(wide).enumerate() {
        let norm = row.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(
            row.iter().all(|x| x.is_finite()) && (norm - 1.0).abs() <= tol,
            "{what:?}: row {i} {row:?} is not a finite unit vector"
        );
        for (j, g) in generators.iter().map(wide).enumerate() {
            let len = g.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!(
                len > 0.0 && len.is_finite(),
                "{what:?}: generator {j} {g:?} is zero or not finite"
            );
            let value = row.iter().zip(&g).map(|(a, b)| a * b).sum::<f64>() / len;
            assert!(
                value <= tol,
                "{what:?}: generator {j} {g:?} violates row {i} {row:?}: {value:e} > {tol:e}"
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Target 3: whole problems.

/// A decoded problem in f64, owning its rows.
#[derive(Clone, Debug)]
pub struct ProblemInput {
    mass: f64,
    gravity: [f64; 3],
    kind: ProblemKind,
    variant: VariantId,
    phases: Vec<PhaseInput>,
    start: State<f64>,
    goal: State<f64>,
    formulation: Formulation<f64>,
    cost: Cost<f64>,
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    margin: f64,
    region: Option<Region<f64>>,
    durations: Vec<f64>,
    /// `None`: the default settings.
    max_iterations: Option<usize>,
    tolerance: Option<f64>,
}

#[derive(Clone, Debug)]
enum SupportInput {
    Rows(Vec<[f64; 6]>, Vec<f64>),
    Flight,
}

#[derive(Clone, Debug)]
struct PhaseInput {
    support: SupportInput,
    kinematics: Option<(Vec<[f64; 3]>, Vec<f64>)>,
}

fn state(u: &mut Unstructured<'_>) -> State<f64> {
    match byte(u) % 4 {
        0 => State::default(),
        1 => State {
            c: vec3(u),
            ..Default::default()
        },
        _ => State {
            c: vec3(u),
            dc: vec3(u),
            ddc: vec3(u),
            dddc: vec3(u),
            // No variant the fuzzer picks reads it.
            l: [0.0; 3],
        },
    }
}

fn optional(u: &mut Unstructured<'_>) -> Option<f64> {
    (byte(u) % 2 == 0).then(|| float(u))
}

/// Rows and right-hand sides; the right-hand side sometimes one short.
fn rows<const N: usize>(u: &mut Unstructured<'_>, max: usize) -> (Vec<[f64; N]>, Vec<f64>) {
    let n = pick(u, max + 1);
    let rows: Vec<[f64; N]> = (0..n).map(|_| std::array::from_fn(|_| float(u))).collect();
    let mut rhs: Vec<f64> = (0..n).map(|_| float(u)).collect();
    if byte(u) == 255 {
        rhs.pop();
    }
    (rows, rhs)
}

/// A phase: a real foot's cone (a rectangle at a decoded place, the closed
/// form; sometimes with one entry replaced by a decoded number), rows of
/// decoded numbers, no rows, or flight; optional kinematic rows.
fn phase(u: &mut Unstructured<'_>) -> PhaseInput {
    let support = match byte(u) % 6 {
        0..=2 => {
            let contact = Contact::Rectangle {
                center: [float(u), float(u), 0.0],
                orientation: Orientation::Normal(normal(u)),
                length: float(u).abs(),
                width: float(u).abs(),
                mu: float(u).abs(),
            };
            let mut h = f64::with_cone_scratch(|ws, out| {
                wrench_cone(&[contact], ws, out)
                    .map(|()| out.rows().to_vec())
                    .unwrap_or_default()
            });
            let mut rhs = vec![0.0; h.len()];
            if byte(u) % 4 == 0 && !h.is_empty() {
                let (i, k) = (pick(u, h.len()), pick(u, 7));
                match h[i].get_mut(k) {
                    Some(x) => *x = float(u),
                    None => rhs[i] = float(u),
                }
            }
            SupportInput::Rows(h, rhs)
        }
        3 => {
            let (h, rhs) = rows::<6>(u, 20);
            SupportInput::Rows(h, rhs)
        }
        4 => SupportInput::Rows(Vec::new(), Vec::new()),
        _ => SupportInput::Flight,
    };
    let kinematics = (byte(u) % 3 == 0).then(|| rows::<3>(u, 6));
    PhaseInput {
        support,
        kinematics,
    }
}

/// A whole problem from the bytes.
pub fn problem_input(u: &mut Unstructured<'_>) -> ProblemInput {
    let mass = [50.0, 1.0][pick(u, 2)] * float(u).abs().max(f64::from(byte(u)));
    let mass = if byte(u) % 4 == 0 { float(u) } else { mass };
    let gravity = if byte(u) % 2 == 0 {
        [0.0, 0.0, -9.81]
    } else {
        vec3(u)
    };
    let kind = [
        ProblemKind::Transition,
        ProblemKind::ZeroStep,
        ProblemKind::OneStep,
    ][pick(u, 3)];
    let variant = VariantId::ALL[pick(u, VariantId::ALL.len())];
    let count = [1, 1, 2, 2, 3, 3, 0, 9][pick(u, 8)];
    let phases: Vec<PhaseInput> = (0..count).map(|_| phase(u)).collect();
    let start = state(u);
    let goal = state(u);
    let formulation = match byte(u) % 5 {
        0 | 1 => Formulation::Continuous,
        // 0 and past 64 are bad input; the last few picks refine adaptively
        // (0 rounds being bad input too).
        2 => match pick(u, 70) {
            k if k >= 66 => Formulation::Adaptive {
                max_rows: 1 + pick(u, 4000),
                max_rounds: pick(u, 12),
            },
            k => Formulation::Subdivided(k),
        },
        3 => Formulation::PointsPerPhase(pick(u, 12)),
        _ => Formulation::TimeStep(float(u)),
    };
    let cost = match byte(u) % 7 {
        0 => Cost::None,
        1 => Cost::Acceleration,
        2 => Cost::Distance,
        3 => Cost::EndTarget(vec3(u)),
        4 => Cost::EndVelocity(vec3(u)),
        5 => Cost::FreePoint(vec3(u)),
        _ => Cost::RobustMargin,
    };
    let max_velocity = optional(u);
    let max_acceleration = optional(u);
    let margin = if byte(u) % 2 == 0 { 0.0 } else { float(u) };
    let region = (byte(u) % 3 == 0).then(|| Region {
        min: vec3(u),
        max: vec3(u),
    });
    let mut durations: Vec<f64> = (0..count).map(|_| float(u).abs()).collect();
    if byte(u) == 255 {
        durations.push(1.0);
    }
    // Read last, so that inputs written before settings existed keep their
    // meaning (an exhausted input reads as zeros: the defaults).
    let (max_iterations, tolerance) = match byte(u) % 4 {
        1 => (Some(usize::from(byte(u) % 16)), None),
        2 => (None, Some(float(u))),
        _ => (None, None),
    };
    ProblemInput {
        mass,
        gravity,
        kind,
        variant,
        phases,
        start,
        goal,
        formulation,
        cost,
        max_velocity,
        max_acceleration,
        margin,
        region,
        durations,
        max_iterations,
        tolerance,
    }
}

/// The same problem with every number rounded to `F` (`to` is `f64 ->
/// F`): huge values become infinite in f32, tiny ones zero.
fn solve_in<F: FuzzReal>(
    input: &ProblemInput,
    to: impl Fn(f64) -> F,
) -> Result<Status, ProblemError> {
    let v3 = |a: [f64; 3]| a.map(&to);
    let st = |s: State<f64>| State {
        c: v3(s.c),
        dc: v3(s.dc),
        ddc: v3(s.ddc),
        dddc: v3(s.dddc),
        l: v3(s.l),
    };
    type Owned<F> = (Option<(Vec<[F; 6]>, Vec<F>)>, Option<(Vec<[F; 3]>, Vec<F>)>);
    let owned: Vec<Owned<F>> = input
        .phases
        .iter()
        .map(|ph| {
            let support = match &ph.support {
                SupportInput::Rows(h, rhs) => Some((
                    h.iter().map(|r| r.map(&to)).collect(),
                    rhs.iter().map(|x| to(*x)).collect(),
                )),
                SupportInput::Flight => None,
            };
            let kinematics = ph.kinematics.as_ref().map(|(a, b)| {
                (
                    a.iter().map(|r| r.map(&to)).collect(),
                    b.iter().map(|x| to(*x)).collect(),
                )
            });
            (support, kinematics)
        })
        .collect();
    let phases: Vec<Phase<'_, F>> = owned
        .iter()
        .map(|(support, kinematics)| Phase {
            support: match support {
                Some((h, rhs)) => Support::Contact(WrenchCone {
                    h_rows: h,
                    h_rhs: rhs,
                }),
                None => Support::Flight,
            },
            kinematics: kinematics
                .as_ref()
                .map(|(a, b)| Kinematics { rows: a, rhs: b }),
        })
        .collect();
    let problem = Problem {
        mass: to(input.mass),
        gravity: v3(input.gravity),
        kind: input.kind,
        variant: input.variant,
        phases: &phases,
        start: st(input.start),
        goal: st(input.goal),
        formulation: input.formulation.map(&to),
        cost: input.cost.map(&to),
        max_velocity: input.max_velocity.map(&to),
        max_acceleration: input.max_acceleration.map(&to),
        max_angular_momentum: None,
        max_angular_rate: None,
        margin: to(input.margin),
        region: input.region.map(|r| Region {
            min: v3(r.min),
            max: v3(r.max),
        }),
        settings: {
            let mut settings = Settings::default();
            if let Some(n) = input.max_iterations {
                settings.max_iterations = n;
            }
            if let Some(t) = input.tolerance {
                settings.tolerance = to(t);
            }
            settings
        },
    };
    let durations: Vec<F> = input.durations.iter().map(|d| to(*d)).collect();
    F::with_workspace(|ws| {
        let s = *solve(&problem, &durations, ws)?;
        check_solution(&s, ws, &(&problem, &durations));
        Ok(s.status)
    })
}

/// [`check_outcome`], and the same claims recomputed here on the rows the
/// solve assembled (in f64, allowing for the rounding of evaluating them in
/// `F`): a feasible `y` satisfies every row, NaN rows included; a
/// certificate's weights are non-negative and sum to 1, its combination of
/// rows vanishes and its combination of right-hand sides is negative.
pub fn check_solution<F: Real, const ROWS: usize>(
    s: &Solution<F>,
    ws: &Workspace<F, ROWS>,
    context: &dyn std::fmt::Debug,
) {
    if let Err(message) = solution_fault(s, ws) {
        panic!("{message}\nsolution: {s:?}\nproblem: {context:?}");
    }
}

fn solution_fault<F: Real, const ROWS: usize>(
    s: &Solution<F>,
    ws: &Workspace<F, ROWS>,
) -> Result<(), String> {
    outcome_fault(s)?;
    let eps = F::EPSILON.to_f64();
    let tol = s.tolerance.to_f64();
    let rows: Vec<[F; 3]> = ws.rows().collect();
    let rhs = ws.rhs();
    ensure!(
        rows.len() == s.rows,
        "{} rows reported, {} assembled",
        s.rows,
        rows.len()
    );
    match s.status {
        Status::Feasible | Status::Undecided => {
            let y = s.y.map(F::to_f64);
            for (j, (row, e)) in rows.iter().zip(rhs).enumerate() {
                let row = row.map(F::to_f64);
                let e = e.to_f64();
                let value: f64 = row.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>() - e;
                let size: f64 =
                    row.iter().zip(&y).map(|(a, b)| (a * b).abs()).sum::<f64>() + e.abs();
                ensure!(
                    value <= tol + 8.0 * eps * size,
                    "feasible y {y:?} violates row {j} {row:?} <= {e}: {value:e} \
                     (tolerance {tol:e}, origin {:?})",
                    ws.origins().get(j)
                );
            }
        }
        Status::Infeasible => {
            let Some(cert) = s.certificate else {
                return Err("no certificate".into());
            };
            ensure!(
                (1..=4).contains(&cert.len),
                "certificate of {} terms",
                cert.len
            );
            let mut combo = [0.0f64; 3];
            let mut size = [0.0f64; 3];
            let (mut gap, mut gap_size, mut sum) = (0.0f64, 0.0f64, 0.0f64);
            for (&j, &w) in cert.rows.iter().zip(&cert.weights).take(cert.len) {
                let w = w.to_f64();
                ensure!(w >= 0.0, "negative weight {w}");
                sum += w;
                let (Some(row), Some(e)) = (rows.get(j), rhs.get(j)) else {
                    return Err(format!("certificate row {j} of {}", rows.len()));
                };
                let (row, e) = (row.map(F::to_f64), e.to_f64());
                for k in 0..3 {
                    combo[k] += w * row[k];
                    size[k] += (w * row[k]).abs();
                }
                gap += w * e;
                gap_size += (w * e).abs();
            }
            ensure!((sum - 1.0).abs() <= 8.0 * eps * 4.0, "weights sum to {sum}");
            // What the recomputed combination proves around the kernel's
            // centre, each sum's rounding counted against it.
            let centre: [f64; 3] = std::array::from_fn(|k| cert.centre[k].to_f64());
            let rounding =
                8.0 * eps * (gap_size + (0..3).map(|k| size[k] * centre[k].abs()).sum::<f64>());
            let excess = (0..3).map(|k| combo[k] * centre[k]).sum::<f64>() - gap - tol - rounding;
            let spread = (0..3)
                .map(|k| combo[k].abs() + 8.0 * eps * size[k])
                .sum::<f64>();
            let reach = if excess <= 0.0 { 0.0 } else { excess / spread };
            ensure!(
                reach >= 0.99 * croc_kernel::problem::CERTIFICATE_REACH,
                "the certificate reaches {reach:e} m (combination {combo:?}, gap {gap:e}, \
                 tolerance {tol:e}; the kernel says {:?})",
                cert.reach
            );
        }
        Status::IterationLimit | Status::NumericalError => {}
    }
    Ok(())
}

/// The bytes as a whole problem, solved in f64 and in f32; see the module
/// documentation for what is checked.
pub fn solve_floats(data: &[u8]) {
    let _ = solve_results(data);
}

/// [`solve_floats`], returning the f64 and the f32 outcome.
pub fn solve_results(data: &[u8]) -> [Result<Status, ProblemError>; 2] {
    let mut u = Unstructured::new(data);
    let input = problem_input(&mut u);
    [
        solve_in::<f64>(&input, |x| x),
        solve_in::<f32>(&input, |x| x as f32),
    ]
}
