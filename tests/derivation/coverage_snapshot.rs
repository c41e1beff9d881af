//! The operator-coverage snapshot (`codegen/tests/snapshots/coverage.rs`)
//! compiled and run, not only diffed as text by croc-codegen's emission test.
//!
//! The committed file is included as Rust, its functions are called for f64
//! and f32, and the results are compared with the same quantities written out
//! by hand in plain f64 Rust:
//! - `C0::control_points` is the coverage fixture of `codegen/tests/emission.rs`
//!   (rationals, negation, `+ - * /`, nested parentheses, positive and
//!   negative `powi`, temporaries reading temporaries), so a printer that
//!   drops a parenthesis, flips a sign or misplaces a reciprocal gives a
//!   wrong number here;
//! - the other functions come from the committed derivation for `c0` (the
//!   line `c0 -> y`) and `c0_c1` (the quadratic `c0, y, c1`), whose `ddc` is
//!   constant, so `w = [ddc; c x ddc + g x c]`, the power bases and the cost
//!   `T |ddc|^2` follow from the definitions in a few lines; they are reached
//!   through the emitted `VariantId` dispatch and `INFO`.
//!
//! `CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-codegen` rewrites the snapshot.

mod coverage {
    include!("../../codegen/tests/snapshots/coverage.rs");
}

use coverage::{VariantId, C0};
use croc_kernel::{BoundaryConditions, ConstraintSet, CurveVariant, Real};

/// `(c0, c1, T)`: away from cancellations, so each operator shows in the result.
const CASES: [([f64; 3], [f64; 3], f64); 3] = [
    ([0.7, -0.4, 0.9], [0.2, 0.1, 0.8], 1.3),
    ([-1.2, 0.5, 2.0], [-0.3, 0.6, 1.1], 0.6),
    ([1.5, 0.8, -0.6], [1.0, -1.0, 0.5], 2.2),
];
const FREE_POINTS: [[f64; 3]; 3] = [[0.0; 3], [0.3, -0.8, 1.1], [-1.4, 0.2, 0.5]];
const GRAVITY: [f64; 3] = [0.4, -0.3, -9.81];

/// The fixture's control points `(alpha_i, b_i)`, from its expressions.
fn coverage_points(c0: [f64; 3], t: f64) -> [(f64, [f64; 3]); 2] {
    let [cx, cy, cz] = c0;
    let x0 = -(t + cx) * t.powi(3) / 7.0 - cy / (cz * t);
    let x1 = 1.0 / t.powi(2) - 3.0 / 5.0 + x0 * (cx - (cy - cz));
    let x2 = (x1 + t).powi(2) - 1.0 / t + cx.powi(-3);
    [(0.0, [x0, x1, x2]), (1.0, [-x2, 0.0, -0.5])]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(k: f64, a: [f64; 3]) -> [f64; 3] {
    a.map(|x| k * x)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `[top; c x ddc + g x c]`.
fn wrench(top: [f64; 3], c: [f64; 3], ddc: [f64; 3], g: [f64; 3]) -> Vec<f64> {
    let mut w = top.to_vec();
    w.extend(add(cross(c, ddc), cross(g, c)));
    w
}

fn assert_close<F: Real>(actual: &[F], expected: &[f64], what: &str) {
    let tol = 1e3 * F::EPSILON.to_f64();
    assert_eq!(actual.len(), expected.len(), "{what}");
    for (a, e) in actual.iter().zip(expected) {
        let a = a.to_f64();
        assert!(
            (a - e).abs() <= tol * e.abs().max(1.0),
            "{what}: {actual:?} vs {expected:?}"
        );
    }
}

fn check<F: Real>() {
    let to_f = |v: [f64; 3]| v.map(F::from_f64);
    let to_f64 = |v: [F; 3]| v.map(F::to_f64);
    let g = to_f(GRAVITY);
    for (c0, c1, t) in CASES {
        let bc = BoundaryConditions {
            c0: to_f(c0),
            c1: to_f(c1),
            duration: F::from_f64(t),
            // Not read by these variants: any value must do.
            dc0: to_f([5.0, -6.0, 7.0]),
            ddc0: to_f([-8.0, 9.0, 3.0]),
            dc1: to_f([2.0, 4.0, -5.0]),
            ddc1: to_f([6.0, -7.0, 8.0]),
            dddc0: to_f([1.0, -3.0, 2.0]),
            dddc1: to_f([-4.0, 5.0, 1.5]),
            l0: to_f([3.0, -1.0, 2.5]),
            l1: to_f([-2.0, 0.5, 4.0]),
        };
        // The reference starts from the inputs as rounded to F.
        let (c0, c1, t, gv) = (
            to_f64(bc.c0),
            to_f64(bc.c1),
            bc.duration.to_f64(),
            to_f64(g),
        );

        let p = C0::control_points(&bc);
        assert_eq!(p.len(), 2, "coverage control points");
        for (i, (point, (alpha, b))) in p.iter().zip(coverage_points(c0, t)).enumerate() {
            let what = format!("coverage P{i}, c0 = {c0:?}, T = {t}");
            assert_close(&[point.alpha], &[alpha], &what);
            assert_close(&point.b, &b, &what);
        }

        for id in VariantId::ALL {
            let info = id.info();
            assert_eq!(
                ConstraintSet::from_variant_name(info.name),
                Some(info.constraints)
            );
            let n = if id == VariantId::C0 { 1 } else { 2 };
            // No angular momentum in these variants: the trait's defaults.
            assert!(!info.angular_momentum(), "{}", info.name);
            assert!(id.angular_points(&bc).is_empty(), "{}", info.name);
            assert!(id.angular_rate_points(&bc).is_empty(), "{}", info.name);
            assert_eq!(
                (info.degree, info.free_index, info.wrench_degree),
                (n, 1, n),
                "{}",
                info.name
            );
            for y in FREE_POINTS {
                let yf = to_f(y);
                let y = to_f64(yf);
                let what = format!("{}, c0 = {c0:?}, T = {t}, y = {y:?}", info.name);
                let curve: &[[f64; 3]] = if n == 1 { &[c0, y] } else { &[c0, y, c1] };
                // Power basis of c(s), s = t / T.
                let power = if n == 1 {
                    vec![c0, add(y, scale(-1.0, c0))]
                } else {
                    let d = add(y, scale(-1.0, c0));
                    vec![c0, scale(2.0, d), add(add(c0, scale(-2.0, y)), c1)]
                };
                let ddc = if n == 1 {
                    [0.0; 3]
                } else {
                    scale(2.0 / (t * t), power[2])
                };

                if id != VariantId::C0 {
                    let p = id.control_points(&bc);
                    assert_eq!(p.len(), n + 1, "{what}");
                    for (point, expected) in p.iter().zip(curve) {
                        assert_close(&point.at(&yf), expected, &what);
                    }
                }

                // ddc is constant, so w is affine in c and maps the control points.
                let w = id.wrench_points(&bc, &g);
                assert_eq!(w.len(), n + 1, "{what}: wrench points");
                for (wi, pi) in w.iter().zip(curve) {
                    assert_close(&wi.at(&yf), &wrench(ddc, *pi, ddc, gv), &what);
                }
                let w = id.wrench_polynomial(&bc, &g);
                assert_eq!(w.len(), n + 1, "{what}: wrench polynomial");
                for (k, (wk, ck)) in w.iter().zip(&power).enumerate() {
                    let top = if k == 0 { ddc } else { [0.0; 3] };
                    assert_close(&wk.at(&yf), &wrench(top, *ck, ddc, gv), &what);
                }

                let cp = id.curve_polynomial(&bc);
                let velocity: Vec<_> = (1..=n).map(|k| scale(k as f64 / t, power[k])).collect();
                for (actual, expected) in [
                    (&cp.position, &power[..]),
                    (&cp.velocity, &velocity[..]),
                    (&cp.acceleration, &[ddc][..]),
                ] {
                    assert_eq!(actual.len(), expected.len(), "{what}");
                    for (a, e) in actual.iter().zip(expected) {
                        assert_close(&a.at(&yf), e, &what);
                    }
                }

                let cost = id.acceleration_cost(&bc).at(&yf);
                let r = t * (ddc[0] * ddc[0] + ddc[1] * ddc[1] + ddc[2] * ddc[2]);
                assert_close(&[cost], &[r], &format!("{what}: cost"));
            }
        }
    }
    // c0 is linear, c0_c1 quadratic; wrench degree max(2n - 3, n).
    assert_eq!((coverage::MAX_DEGREE, coverage::MAX_WRENCH_DEGREE), (2, 2));
}

#[test]
fn coverage_snapshot_computes_its_expressions_in_f64() {
    check::<f64>();
}

#[test]
fn coverage_snapshot_computes_its_expressions_in_f32() {
    check::<f32>();
}
