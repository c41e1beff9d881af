//! A `#![no_std]` static library over croc-kernel, exporting C functions
//! that instantiate every generated variant and the problem solver in f32
//! and f64. No allocator is defined, so any use of `alloc` by the kernel
//! fails to link.

#![no_std]

use croc_kernel::{BoundaryConditions, VariantId};

fn checksum<F: croc_kernel::Real>(c0: [F; 3], c1: [F; 3], duration: F, y: [F; 3]) -> F {
    let bc = BoundaryConditions {
        c0,
        c1,
        duration,
        ..Default::default()
    };
    let g = [F::ZERO, F::ZERO, F::from_f64(-9.81)];
    let mut sum = F::ZERO;
    for v in VariantId::ALL {
        let w = v.wrench_points(&bc, &g);
        let p = v.wrench_polynomial(&bc, &g);
        let c = v.curve_polynomial(&bc);
        for x in w.bezier_at(F::from_f64(0.5)).at(&y) {
            sum += x;
        }
        for x in p.polynomial_at(F::from_f64(0.5)).at(&y) {
            sum += x;
        }
        for x in c.position_at(F::from_f64(0.5)).at(&y) {
            sum += x;
        }
        sum += v.acceleration_cost(&bc).at(&y);
        sum += v.control_points(&bc).bezier_at(F::ONE).at(&y)[0];
    }
    sum
}

/// Sum of every generated function of every variant (f64).
#[no_mangle]
pub extern "C" fn croc_check_f64(c0: &[f64; 3], c1: &[f64; 3], duration: f64, y: &[f64; 3]) -> f64 {
    checksum(*c0, *c1, duration, *y)
}

/// Sum of every generated function of every variant (f32).
#[no_mangle]
pub extern "C" fn croc_check_f32(c0: &[f32; 3], c1: &[f32; 3], duration: f32, y: &[f32; 3]) -> f32 {
    checksum(*c0, *c1, duration, *y)
}

/// A 0-step capturability test on one flat contact given as cone rows
/// (`rows` 6-vectors, `H w_full <= 0`); returns the status as an integer
/// (`Status` is `repr(C)`), or -1 for bad input.
fn zero_step<F: croc_kernel::Real>(rows: &[[F; 6]], c0: [F; 3], dc0: [F; 3], duration: F) -> i32 {
    use croc_kernel::problem::{solve, Cost, Formulation, Phase, Problem, ProblemKind, State, Workspace};
    let zeros = [F::ZERO; 64];
    let Some(rhs) = zeros.get(..rows.len()) else {
        return -1;
    };
    let phases = [Phase::contact(rows, rhs)];
    let Some(variant) = VariantId::from_name("c0_dc0_dc1_ddc1") else {
        return -1;
    };
    let problem = Problem {
        mass: F::from_f64(50.0),
        gravity: [F::ZERO, F::ZERO, F::from_f64(-9.81)],
        kind: ProblemKind::ZeroStep,
        variant,
        phases: &phases,
        start: State { c: c0, dc: dc0, ddc: [F::ZERO; 3] },
        goal: State::default(),
        formulation: Formulation::Continuous,
        cost: Cost::RobustMargin,
        max_velocity: None,
        max_acceleration: None,
        margin: F::ZERO,
        region: None,
        settings: croc_kernel::Settings::new(),
    };
    let mut workspace = Workspace::<F, 512>::new();
    match solve(&problem, &[duration], &mut workspace) {
        Ok(solution) => solution.status as i32,
        Err(_) => -1,
    }
}

/// 0-step capturability in f64 (see `zero_step`).
#[no_mangle]
pub extern "C" fn croc_zero_step_f64(rows: *const [f64; 6], count: usize, c0: &[f64; 3], dc0: &[f64; 3], duration: f64) -> i32 {
    if rows.is_null() || count > 64 {
        return -1;
    }
    // SAFETY: the caller passes `count` readable rows.
    let rows = unsafe { core::slice::from_raw_parts(rows, count) };
    zero_step(rows, *c0, *dc0, duration)
}

/// 0-step capturability in f32 (see `zero_step`).
#[no_mangle]
pub extern "C" fn croc_zero_step_f32(rows: *const [f32; 6], count: usize, c0: &[f32; 3], dc0: &[f32; 3], duration: f32) -> i32 {
    if rows.is_null() || count > 64 {
        return -1;
    }
    // SAFETY: the caller passes `count` readable rows.
    let rows = unsafe { core::slice::from_raw_parts(rows, count) };
    zero_step(rows, *c0, *dc0, duration)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// The precompiled `core` of a std target references the unwinding
/// personality even with `panic = "abort"`; nothing calls it here.
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}
