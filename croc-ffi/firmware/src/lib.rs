//! What a firmware image holds of croc-kernel: a walking-step test (three
//! phases, transition, continuous formulation) in f32, on one curve variant
//! fixed at compile time, every buffer a `static` sized at compile time.
//! The control loop calls [`step_is_feasible`] each cycle; only this
//! variant's code is linked, and nothing is allocated or can panic.
//!
//! With the `contacts` feature the cones come from the feet (the double
//! description runs on the target); without it the cone rows are given,
//! computed offline (by `croc cone`, say).

#![no_std]

use core::cell::UnsafeCell;

use croc_kernel::problem::{
    rows_for, solve, Phase, PhaseShape, Problem, ProblemKind, Sampling, Shape, State, Status,
    Workspace,
};
use croc_kernel::variants::C0Dc0Dc1C1;
use croc_kernel::CurveVariant;

/// Rows of each phase's cone (16 for one foot, 38 for two).
const CONE_ROWS: usize = 40;
const PHASE: PhaseShape = PhaseShape {
    cone_rows: Some(CONE_ROWS),
    kinematic_rows: 0,
    sampling: Sampling::Continuous,
};
/// The problem's shape, so its rows are counted at compile time.
const SHAPE: Shape<'static> = Shape {
    variant: C0Dc0Dc1C1::INFO,
    phases: &[PHASE; 3],
    region: false,
    max_velocity: false,
    max_acceleration: false,
    max_angular_momentum: false,
    max_angular_rate: false,
};
const ROWS: usize = rows_for(&SHAPE);

/// A `static` the single control loop hands out one `&mut` at a time.
struct Static<T>(UnsafeCell<T>);
// SAFETY: used from one thread (the control loop), one call at a time.
unsafe impl<T> Sync for Static<T> {}

static WORKSPACE: Static<Workspace<f32, ROWS>> = Static(UnsafeCell::new(Workspace::new()));
static ZEROS: [f32; CONE_ROWS] = [0.0; CONE_ROWS];

#[cfg(feature = "contacts")]
mod cones {
    use super::{Static, CONE_ROWS};
    use core::cell::UnsafeCell;
    use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};

    static RAYS: Static<ConeWorkspace<f32, 256>> = Static(UnsafeCell::new(ConeWorkspace::new()));
    pub static CONES: Static<[HalfSpaces<f32, CONE_ROWS>; 3]> = Static(UnsafeCell::new([
        HalfSpaces::new(),
        HalfSpaces::new(),
        HalfSpaces::new(),
    ]));

    /// The cones of three stances of rectangular feet (`centres[i]` of
    /// `counts[i]` feet, flat ground, friction 0.5); false on bad feet.
    pub fn compute(centres: &[[[f32; 3]; 2]; 3], counts: &[usize; 3]) -> bool {
        // SAFETY: one call at a time (see `Static`).
        let (rays, cones) = unsafe { (&mut *RAYS.0.get(), &mut *CONES.0.get()) };
        for ((cone, feet), n) in cones.iter_mut().zip(centres).zip(counts) {
            let foot = |center: [f32; 3]| Contact::Rectangle {
                center,
                orientation: Orientation::Normal([0.0, 0.0, 1.0]),
                length: 0.2172,
                width: 0.138,
                mu: 0.5,
            };
            let stance = [foot(feet[0]), foot(feet[1])];
            let Some(stance) = stance.get(..(*n).min(2)) else {
                return false;
            };
            if wrench_cone(stance, rays, cone).is_err() {
                return false;
            }
        }
        true
    }
}

/// A phase on `rows` (`H w <= 0`).
fn phase(rows: &[[f32; 6]]) -> Phase<'_, f32> {
    Phase::contact(rows, ZEROS.get(..rows.len()).unwrap_or(&[]))
}

/// One control cycle's question: can the CoM go from `start` (at rest) to
/// `goal` (at rest) through the three phases of `durations` seconds? 1 yes,
/// 0 no, -1 no verdict or bad input.
///
/// Without `contacts`: `rows` holds 3 x 40 cone rows (`H w <= 0`), the
/// first `counts[i]` of block `i` in use. With `contacts`: `feet` holds the
/// foot centres of each stance, `counts[i]` of them (1 or 2).
///
/// # Safety
/// The pointers are valid for what they describe; one call at a time.
#[no_mangle]
pub unsafe extern "C" fn step_is_feasible(
    #[cfg(not(feature = "contacts"))] rows: *const [[f32; 6]; CONE_ROWS],
    #[cfg(feature = "contacts")] feet: *const [[f32; 3]; 2],
    counts: *const [usize; 3],
    start: *const [f32; 3],
    goal: *const [f32; 3],
    durations: *const [f32; 3],
) -> i32 {
    // SAFETY: as documented.
    let (Some(counts), Some(start), Some(goal), Some(durations)) = (unsafe {
        (
            counts.as_ref(),
            start.as_ref(),
            goal.as_ref(),
            durations.as_ref(),
        )
    }) else {
        return -1;
    };
    #[cfg(not(feature = "contacts"))]
    let blocks: [&[[f32; 6]]; 3] = {
        if rows.is_null() {
            return -1;
        }
        // SAFETY: three blocks of rows, as documented.
        let all = unsafe { core::slice::from_raw_parts(rows, 3) };
        let block = |i: usize| {
            all.get(i)
                .and_then(|b| b.get(..counts[i].min(CONE_ROWS)))
                .unwrap_or(&[])
        };
        [block(0), block(1), block(2)]
    };
    #[cfg(feature = "contacts")]
    let blocks: [&[[f32; 6]]; 3] = {
        // SAFETY: three stances of feet, as documented.
        let Some(feet) = (unsafe { (feet as *const [[[f32; 3]; 2]; 3]).as_ref() }) else {
            return -1;
        };
        if !cones::compute(feet, counts) {
            return -1;
        }
        // SAFETY: one call at a time; the cones are only read from here on.
        let cones = unsafe { &*cones::CONES.0.get() };
        [cones[0].rows(), cones[1].rows(), cones[2].rows()]
    };
    let phases = [phase(blocks[0]), phase(blocks[1]), phase(blocks[2])];
    let at_rest = |c: [f32; 3]| State {
        c,
        ..Default::default()
    };
    let problem = Problem {
        start: at_rest(*start),
        goal: at_rest(*goal),
        ..Problem::new(50.0, ProblemKind::Transition, C0Dc0Dc1C1, &phases)
    };
    // SAFETY: one call at a time (see `Static`).
    let workspace = unsafe { &mut *WORKSPACE.0.get() };
    match solve(&problem, durations, workspace) {
        Ok(answer) if answer.status == Status::Feasible => 1,
        Ok(answer) if answer.status == Status::Infeasible => 0,
        _ => -1,
    }
}

extern "C" {
    /// Defined nowhere: referenced only if a panic path survives.
    fn croc_kernel_panic_is_reachable() -> !;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never called; a reference to it makes the link fail.
    unsafe { croc_kernel_panic_is_reachable() }
}

/// The precompiled `core` of a std target references the unwinding
/// personality even with `panic = "abort"`; nothing calls it here.
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}
