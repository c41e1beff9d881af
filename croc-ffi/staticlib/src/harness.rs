//! Entry points for `c/harness.c` beyond the C ABI: every generated
//! variant, the cone by its separate steps, the QP alone, and a walking
//! step through the cone cache, every cost and formulation and the
//! duration searches, in f32 and f64. Together with the C ABI they call
//! every public computational entry point of the kernel, so the library's
//! panic handler (which cannot link) proves the whole API panic-free, and
//! `c/harness.c` measures each one's peak stack.
//!
//! Every workspace, cache and result lives in a `static`, built by the
//! kernel's `const fn` constructors, as firmware keeps them. Formatting
//! (`Display` of the error types) is for hosts and is not called.

use core::cell::UnsafeCell;

use croc_kernel::cone::{
    cone_facets, contact_points, generators, rectangle_cone, wrench_cone, ConeCache, ConeWorkspace,
    Contact, HalfSpaces, Orientation,
};
use croc_kernel::problem::{
    rows_needed, solve, solve_best, solve_first_feasible, Cost, Formulation, Phase, Problem,
    ProblemKind, Region, Settings, Stance, State, Workspace,
};
use croc_kernel::solver::{solve_qp, DenseRows, QpSolution};
use croc_kernel::variants::C0Dc0Dc1Ddc1;
use croc_kernel::{BoundaryConditions, Real, VariantId};

/// Rows of a problem's workspace in the harness.
const ROWS: usize = 2048;
/// Rays of the cone workspace, and rows of a cone.
const RAYS: usize = 1024;
const CONE_ROWS: usize = 256;

/// Storage for one float type, all in statics.
struct Storage<F> {
    problem: Workspace<F, ROWS>,
    rays: ConeWorkspace<F, RAYS>,
    cone: HalfSpaces<F, CONE_ROWS>,
    cache: ConeCache<F, 4, CONE_ROWS>,
}

impl<F: Real> Storage<F> {
    const fn new() -> Self {
        Storage {
            problem: Workspace::new(),
            rays: ConeWorkspace::new(),
            cone: HalfSpaces::new(),
            cache: ConeCache::new(),
        }
    }
}

/// A `static` the single-threaded C caller hands out one `&mut` at a time.
struct Static<T>(UnsafeCell<T>);

// SAFETY: the harness is called from one thread, one entry point at a time.
unsafe impl<T> Sync for Static<T> {}

impl<T> Static<T> {
    /// SAFETY: no other reference to the content may be alive.
    #[allow(clippy::mut_from_ref)]
    unsafe fn get(&self) -> &mut T {
        unsafe { &mut *self.0.get() }
    }
}

static STORAGE_F32: Static<Storage<f32>> = Static(UnsafeCell::new(Storage::new()));
static STORAGE_F64: Static<Storage<f64>> = Static(UnsafeCell::new(Storage::new()));

/// A rectangular foot as C passes it: centre, unit normal, length, width, mu.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Foot<F> {
    pub center: [F; 3],
    pub normal: [F; 3],
    pub length: F,
    pub width: F,
    pub mu: F,
}

fn contacts<F: Real>(feet: &[Foot<F>]) -> [Contact<'static, F>; 2] {
    let mut out = [Contact::Point {
        position: [F::ZERO; 3],
        normal: [F::ZERO, F::ZERO, F::ONE],
        mu: F::ONE,
    }; 2];
    for (slot, f) in out.iter_mut().zip(feet) {
        *slot = Contact::Rectangle {
            center: f.center,
            orientation: Orientation::Normal(f.normal),
            length: f.length,
            width: f.width,
            mu: f.mu,
        };
    }
    out
}

/// Every generated function of every variant, through `VariantId`; a sum.
fn variants<F: Real>(c0: [F; 3], c1: [F; 3], duration: F, y: [F; 3]) -> F {
    let bc = BoundaryConditions {
        c0,
        c1,
        duration,
        ..Default::default()
    };
    let g = [F::ZERO, F::ZERO, F::from_f64(-9.81)];
    let half = F::from_f64(0.5);
    let mut sum = F::ZERO;
    for v in VariantId::ALL {
        let sums = [
            v.wrench_points(&bc, &g).bezier_at(half).at(&y),
            v.wrench_polynomial(&bc, &g).polynomial_at(half).at(&y),
        ];
        for x in sums.iter().flatten() {
            sum += *x;
        }
        let c = v.curve_polynomial(&bc);
        for p in [
            c.position_at(half),
            c.velocity_at(half),
            c.acceleration_at(half),
        ] {
            for x in p.at(&y) {
                sum += x;
            }
        }
        sum += v.acceleration_cost(&bc).at(&y);
        let points = v.control_points(&bc);
        sum += points.bezier_at(F::ONE).at(&y)[0];
        sum += points
            .segment(F::ZERO, half)
            .differences(F::ONE)
            .bezier_at(half)
            .at(&y)[0];
    }
    sum
}

/// The cone of `count` feet (1 or 2) by `wrench_cone`: its facets, or -1.
fn cone<F: Real>(feet: &[Foot<F>], s: &mut Storage<F>) -> i32 {
    let all = contacts(feet);
    let Some(stance) = all.get(..feet.len().min(2)) else {
        return -1;
    };
    match wrench_cone(stance, &mut s.rays, &mut s.cone) {
        Ok(()) => s.cone.facets as i32,
        Err(_) => -1,
    }
}

/// The same cone by the separate steps (points, generators, facets, the
/// closed form): its facets when every path agrees, or -1.
fn cone_by_steps<F: Real>(feet: &[Foot<F>], s: &mut Storage<F>) -> i32 {
    let all = contacts(feet);
    let Some(stance) = all.get(..feet.len().min(2)) else {
        return -1;
    };
    let Ok(points) = contact_points(stance) else {
        return -1;
    };
    let g = generators(&points);
    if cone_facets(g.as_slice(), &mut s.rays, &mut s.cone).is_err() {
        return -1;
    }
    let facets = s.cone.facets;
    if let [single] = stance {
        match rectangle_cone(single) {
            Ok(Some(rows)) if rows.len() == facets => {}
            _ => return -1,
        }
    }
    facets as i32
}

/// `solve` alone, as firmware calls it: a 0-step capture at `speed` on
/// the rows of the last cone computed (`croc_harness_cone_*`), the variant
/// fixed at compile time (`static_variant`) or chosen at run time.
fn capture<F: Real>(speed: F, static_variant: bool, s: &mut Storage<F>) -> i32 {
    let zeros = [F::ZERO; CONE_ROWS];
    let rows = s.cone.rows();
    let phases = [Phase::contact(rows, zeros.get(..rows.len()).unwrap_or(&[]))];
    let start = State {
        c: [F::ZERO, F::ZERO, F::from_f64(0.8)],
        dc: [speed, F::ZERO, F::ZERO],
        ddc: [F::ZERO; 3],
        dddc: [F::ZERO; 3],
        l: [F::ZERO; 3],
    };
    let problem = Problem {
        gravity: [F::ZERO, F::ZERO, F::from_f64(-9.81)],
        start,
        cost: Cost::Acceleration,
        margin: F::ZERO,
        ..Problem::new(
            F::from_f64(50.0),
            ProblemKind::ZeroStep,
            C0Dc0Dc1Ddc1,
            &phases,
        )
    };
    let answer = if static_variant {
        solve(&problem, &[F::ONE], &mut s.problem).map(|a| a.status)
    } else {
        let by_id = problem.with_variant(VariantId::C0Dc0Dc1Ddc1);
        solve(&by_id, &[F::ONE], &mut s.problem).map(|a| a.status)
    };
    answer.map_or(-1, |status| croc_ffi::status_code(status) as i32)
}

/// The QP alone: nearest point to `target` in the box `|x| <= 1`.
fn qp<F: Real>(target: [F; 3]) -> i32 {
    let one = F::ONE;
    let z = F::ZERO;
    let rows = [
        [one, z, z],
        [-one, z, z],
        [z, one, z],
        [z, -one, z],
        [z, z, one],
        [z, z, -one],
    ];
    let rhs = [one; 6];
    let identity = [[one, z, z], [z, one, z], [z, z, one]];
    let two = F::from_f64(2.0);
    let linear = target.map(|t| -two * t);
    let identity = identity.map(|r| r.map(|v| two * v));
    let dense = DenseRows {
        rows: &rows,
        rhs: &rhs,
    };
    let s: QpSolution<F, 3, 4> = solve_qp(&identity, &linear, &dense, &Settings::new());
    croc_ffi::status_code(s.status) as i32
}

/// A walking-step query: the cones of `stances` (1 or 2 feet each) from
/// the cache, then `kind` with every cost and formulation, and the duration
/// searches. Writes the last answer and returns its status (or -1-code).
fn step<F: Real>(
    stances: &[&[Foot<F>]],
    kind: ProblemKind,
    start: State<F>,
    goal: State<F>,
    durations: &[F],
    s: &mut Storage<F>,
) -> i32 {
    let feet: [[Contact<'static, F>; 2]; 3] = [
        stances.first().map_or(contacts(&[]), |f| contacts(f)),
        stances.get(1).map_or(contacts(&[]), |f| contacts(f)),
        stances.get(2).map_or(contacts(&[]), |f| contacts(f)),
    ];
    let mut list = [Stance {
        contacts: &[],
        kinematics: None,
    }; 3];
    for ((slot, stance), contacts) in list.iter_mut().zip(stances).zip(&feet) {
        slot.contacts = contacts.get(..stance.len().min(2)).unwrap_or(&[]);
    }
    let Some(list) = list.get(..stances.len()) else {
        return -1;
    };
    let Ok(phases) = s.cache.phases(list, &mut s.rays) else {
        return -2;
    };
    let variant = match kind {
        ProblemKind::Transition => VariantId::from_name("c0_dc0_dc1_c1"),
        _ => VariantId::from_name("c0_dc0_dc1_ddc1"),
    };
    let Some(variant) = variant else { return -3 };
    let mut problem = Problem {
        gravity: [F::ZERO, F::ZERO, F::from_f64(-9.81)],
        start,
        goal,
        margin: F::ZERO,
        ..Problem::new(F::from_f64(50.0), kind, variant, phases.as_slice())
    };
    if rows_needed(&problem, durations) > ROWS {
        return -4;
    }
    let mut status = -5;
    let high = F::from_f64(2.0);
    for formulation in [
        Formulation::Continuous,
        Formulation::PointsPerPhase(6),
        Formulation::TimeStep(F::from_f64(0.1)),
    ] {
        for cost in [
            Cost::None,
            Cost::Acceleration,
            Cost::Distance,
            Cost::RobustMargin,
        ] {
            problem.formulation = formulation;
            problem.cost = cost;
            problem.region = (cost == Cost::RobustMargin).then_some(Region {
                min: [-high, -high, F::ZERO],
                max: [high, high, high],
            });
            match solve(&problem, durations, &mut s.problem) {
                Ok(answer) => {
                    if formulation == Formulation::Continuous && cost == Cost::None {
                        status = croc_ffi::status_code(answer.status) as i32;
                    }
                    // Pieces are computed on demand: every phase's, once.
                    if answer.pieces().count() != answer.phase_count {
                        return -8;
                    }
                }
                Err(_) => return -6,
            }
        }
    }
    problem.formulation = Formulation::Continuous;
    problem.cost = Cost::None;
    problem.region = None;
    let candidates = [durations, durations];
    if solve_first_feasible(&problem, &candidates, &mut s.problem).is_err()
        || solve_best(&problem, &candidates, &mut s.problem).is_err()
    {
        return -7;
    }
    status
}

macro_rules! exports {
    ($f:ty, $storage:ident, $variants:ident, $cone:ident, $steps:ident, $qp:ident, $step:ident, $capture:ident) => {
        /// Every generated function of every variant; a checksum.
        #[no_mangle]
        pub extern "C" fn $variants(c0: &[$f; 3], c1: &[$f; 3], duration: $f, y: &[$f; 3]) -> $f {
            variants(*c0, *c1, duration, *y)
        }

        /// The facets of the cone of `count` (1 or 2) feet, or -1.
        ///
        /// # Safety
        /// `feet` points to `count` readable feet.
        #[no_mangle]
        pub unsafe extern "C" fn $cone(feet: *const Foot<$f>, count: usize) -> i32 {
            if feet.is_null() || count == 0 || count > 2 {
                return -1;
            }
            // SAFETY: the caller passes `count` readable feet; one entry
            // point runs at a time.
            let (feet, s) = unsafe { (core::slice::from_raw_parts(feet, count), $storage.get()) };
            cone(feet, s)
        }

        /// The same cone by the separate steps, or -1.
        ///
        /// # Safety
        /// `feet` points to `count` readable feet.
        #[no_mangle]
        pub unsafe extern "C" fn $steps(feet: *const Foot<$f>, count: usize) -> i32 {
            if feet.is_null() || count == 0 || count > 2 {
                return -1;
            }
            // SAFETY: as for the cone.
            let (feet, s) = unsafe { (core::slice::from_raw_parts(feet, count), $storage.get()) };
            cone_by_steps(feet, s)
        }

        /// `solve` alone on the last cone's rows (see `capture`).
        #[no_mangle]
        pub extern "C" fn $capture(speed: $f, static_variant: bool) -> i32 {
            // SAFETY: one entry point runs at a time.
            let s = unsafe { $storage.get() };
            capture(speed, static_variant, s)
        }

        /// The QP on a box: the status of the nearest point to `target`.
        #[no_mangle]
        pub extern "C" fn $qp(target: &[$f; 3]) -> i32 {
            qp(*target)
        }

        /// A step over `phases` (1-3) stances of `per_phase[i]` feet (1 or
        /// 2) taken in order from `feet`: `kind` 0 transition, 1 zero-step,
        /// 2 one-step; states as `[c, dc, ddc]`. The status of the
        /// continuous feasibility answer, or a negative error.
        ///
        /// # Safety
        /// `feet` holds the sum of `per_phase` feet, `per_phase` and
        /// `durations` hold `phases` entries.
        #[no_mangle]
        pub unsafe extern "C" fn $step(
            feet: *const Foot<$f>,
            per_phase: *const usize,
            durations: *const $f,
            phases: usize,
            kind: u32,
            start: &[[$f; 3]; 3],
            goal: &[[$f; 3]; 3],
        ) -> i32 {
            if feet.is_null()
                || per_phase.is_null()
                || durations.is_null()
                || phases == 0
                || phases > 3
            {
                return -1;
            }
            // SAFETY: as documented; one entry point runs at a time.
            let (per_phase, durations) = unsafe {
                (
                    core::slice::from_raw_parts(per_phase, phases),
                    core::slice::from_raw_parts(durations, phases),
                )
            };
            let total: usize = per_phase.iter().sum();
            // SAFETY: as documented.
            let feet = unsafe { core::slice::from_raw_parts(feet, total) };
            let mut split: [&[Foot<$f>]; 3] = [&[]; 3];
            let mut rest = feet;
            for (slot, n) in split.iter_mut().zip(per_phase) {
                let Some((head, tail)) = rest.split_at_checked(*n) else {
                    return -1;
                };
                *slot = head;
                rest = tail;
            }
            let kind = match kind {
                0 => ProblemKind::Transition,
                1 => ProblemKind::ZeroStep,
                2 => ProblemKind::OneStep,
                _ => return -1,
            };
            let state = |s: &[[$f; 3]; 3]| State {
                c: s[0],
                dc: s[1],
                ddc: s[2],
                dddc: [0.0; 3],
                l: [0.0; 3],
            };
            // SAFETY: one entry point runs at a time.
            let s = unsafe { $storage.get() };
            step(
                split.get(..phases).unwrap_or(&[]),
                kind,
                state(start),
                state(goal),
                durations,
                s,
            )
        }
    };
}

exports!(
    f32,
    STORAGE_F32,
    croc_harness_variants_f32,
    croc_harness_cone_f32,
    croc_harness_cone_steps_f32,
    croc_harness_qp_f32,
    croc_harness_step_f32,
    croc_harness_capture_f32
);
exports!(
    f64,
    STORAGE_F64,
    croc_harness_variants_f64,
    croc_harness_cone_f64,
    croc_harness_cone_steps_f64,
    croc_harness_qp_f64,
    croc_harness_step_f64,
    croc_harness_capture_f64
);
