//! The f32 instantiation of every generated function agrees with the f64
//! one to 1e-4 relative (to the largest output of the function): one code
//! path serves both float types.

use croc_kernel::{BoundaryConditions, VariantId};
use croc_tests::*;

fn to_f32(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

#[test]
fn f32_agrees_with_f64() {
    let mut rng = rng(4);
    for v in VariantId::ALL {
        for case in 0..200 {
            let bc64 = random_boundary(&mut rng);
            // Round the inputs once so both types see the same numbers.
            let bc32 = BoundaryConditions {
                c0: to_f32(bc64.c0),
                dc0: to_f32(bc64.dc0),
                ddc0: to_f32(bc64.ddc0),
                c1: to_f32(bc64.c1),
                dc1: to_f32(bc64.dc1),
                ddc1: to_f32(bc64.ddc1),
                dddc0: to_f32(bc64.dddc0),
                dddc1: to_f32(bc64.dddc1),
                l0: to_f32(bc64.l0),
                l1: to_f32(bc64.l1),
                duration: bc64.duration as f32,
            };
            let widen = |v: [f32; 3]| v.map(f64::from);
            let bc = BoundaryConditions {
                c0: widen(bc32.c0),
                dc0: widen(bc32.dc0),
                ddc0: widen(bc32.ddc0),
                c1: widen(bc32.c1),
                dc1: widen(bc32.dc1),
                ddc1: widen(bc32.ddc1),
                dddc0: widen(bc32.dddc0),
                dddc1: widen(bc32.dddc1),
                l0: widen(bc32.l0),
                l1: widen(bc32.l1),
                duration: f64::from(bc32.duration),
            };
            let g32 = to_f32(random_vec(&mut rng, -10.0, 10.0));
            let g = widen(g32);
            let what = |f: &str| format!("{} case {case}: {f}", v.name());
            let tol = 1e-4;
            assert_close_to_largest(
                &flatten_points(&v.control_points(&bc32)),
                &flatten_points(&v.control_points(&bc)),
                tol,
                &what("control_points"),
            );
            assert_close_to_largest(
                &flatten_wrenches(&v.wrench_points(&bc32, &g32)),
                &flatten_wrenches(&v.wrench_points(&bc, &g)),
                tol,
                &what("wrench_points"),
            );
            assert_close_to_largest(
                &flatten_wrenches(&v.wrench_polynomial(&bc32, &g32)),
                &flatten_wrenches(&v.wrench_polynomial(&bc, &g)),
                tol,
                &what("wrench_polynomial"),
            );
            let (p32, p64) = (v.curve_polynomial(&bc32), v.curve_polynomial(&bc));
            for (name, a, b) in [
                ("position", &p32.position, &p64.position),
                ("velocity", &p32.velocity, &p64.velocity),
                ("acceleration", &p32.acceleration, &p64.acceleration),
            ] {
                assert_close_to_largest(&flatten_points(a), &flatten_points(b), tol, &what(name));
            }
            assert_close_to_largest(
                &flatten_cost(&v.acceleration_cost(&bc32)),
                &flatten_cost(&v.acceleration_cost(&bc)),
                tol,
                &what("acceleration_cost"),
            );
            assert_close_to_largest(
                &flatten_points(&v.angular_points(&bc32)),
                &flatten_points(&v.angular_points(&bc)),
                tol,
                &what("angular_points"),
            );
            assert_close_to_largest(
                &flatten_points(&v.angular_rate_points(&bc32)),
                &flatten_points(&v.angular_rate_points(&bc)),
                tol,
                &what("angular_rate_points"),
            );
            assert_close_to_largest(
                &flatten_cost(&v.angular_cost(&bc32)),
                &flatten_cost(&v.angular_cost(&bc)),
                tol,
                &what("angular_cost"),
            );
        }
    }
}
