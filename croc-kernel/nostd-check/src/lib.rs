//! A `#![no_std]` static library over croc-kernel, exporting C functions
//! that instantiate every generated variant in f32 and f64. No allocator is
//! defined, so any use of `alloc` by the kernel fails to link.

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

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
