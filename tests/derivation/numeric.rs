//! Every generated variant against an independent numeric computation.
//!
//! For each variant and 1000 random inputs (states in [-1, 1]^3, T in
//! [0.1, 3], y in [-1, 1]^3, gravity in [-10, 10]^3), the curve is rebuilt
//! from its numeric control points and `w(t) = [ddc; c x ddc + g x c]` is
//! evaluated from it at 21 times; it must match both the generated Bezier
//! control points of `w` and the generated polynomial `W(s) y + s(s)` to
//! 1e-10 relative. The boundary conditions must hold, and the generated
//! cost must match Gauss-Legendre quadrature of `|ddc|^2` to 1e-9 relative.
//!
//! "Relative" is relative to the magnitude of the terms each side sums
//! (`sum_k |s^k| |W_k y + s_k|` for the power basis, `|c| |ddc| + |g| |c|`
//! for the cross products), the scale floating-point rounding is
//! proportional to: the power basis of a degree-9 curve sums large terms of
//! alternating sign, and its rounding is relative to them, not to the sum.

use croc_kernel::{AffineWrench, Constraint, VariantId};
use croc_tests::*;

const CASES: usize = 1000;
const TIMES: usize = 21;

fn wrench_at(points: &[AffineWrench<f64>], y: &[f64; 3]) -> Vec<[f64; 6]> {
    points.iter().map(|w| w.at(y)).collect()
}

/// `sum_k s^k c_k` and the magnitude of its terms.
fn power_sum(coeffs: &[[f64; 6]], s: f64) -> ([f64; 6], f64) {
    let mut out = [0.0; 6];
    let mut magnitude: f64 = 0.0;
    for (k, c) in coeffs.iter().enumerate() {
        let sk = s.powi(k as i32);
        magnitude += sk * max_abs(*c);
        for (o, x) in out.iter_mut().zip(c) {
            *o += sk * x;
        }
    }
    (out, magnitude)
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn boundary_conditions_hold() {
    let mut rng = rng(1);
    for v in VariantId::ALL {
        let info = v.info();
        for _ in 0..CASES {
            let bc = random_boundary(&mut rng);
            let y = random_vec(&mut rng, -1.0, 1.0);
            let p = curve_points(&v.control_points(&bc), &y);
            assert_eq!(
                p.len(),
                info.degree + 1,
                "{}: control point count",
                info.name
            );
            let dp = derivative(&p, bc.duration);
            let ddp = derivative(&dp, bc.duration);
            let dddp = derivative(&ddp, bc.duration);
            let (first, last) = (0, p.len() - 1);
            let checks: [(Constraint, [f64; 3], [f64; 3]); 8] = [
                (Constraint::InitPos, p[first], bc.c0),
                (Constraint::InitVel, dp[first], bc.dc0),
                (Constraint::InitAcc, ddp[first], bc.ddc0),
                (Constraint::EndPos, p[last], bc.c1),
                (Constraint::EndVel, dp[dp.len() - 1], bc.dc1),
                (Constraint::EndAcc, ddp[ddp.len() - 1], bc.ddc1),
                (Constraint::InitJerk, dddp[first], bc.dddc0),
                (Constraint::EndJerk, dddp[dddp.len() - 1], bc.dddc1),
            ];
            for (c, actual, expected) in checks {
                if info.constraints.contains(c) {
                    let what = format!("{}: {}", info.name, c.name());
                    assert_close(&actual, &expected, 1e-12, 1.0 / bc.duration.powi(3), &what);
                }
            }
            assert_close(
                &p[info.free_index],
                &y,
                1e-15,
                1.0,
                &format!("{}: free point", info.name),
            );
            if info.free_end() {
                assert_close(
                    &p[last],
                    &y,
                    1e-15,
                    1.0,
                    &format!("{}: free end", info.name),
                );
            }
        }
    }
}

#[test]
fn wrench_matches_the_curve_it_comes_from() {
    let mut rng = rng(2);
    let mut worst: f64 = 0.0;
    for v in VariantId::ALL {
        let info = v.info();
        for case in 0..CASES {
            let bc = random_boundary(&mut rng);
            let y = random_vec(&mut rng, -1.0, 1.0);
            let g = random_vec(&mut rng, -10.0, 10.0);
            let p = curve_points(&v.control_points(&bc), &y);
            let dp = derivative(&p, bc.duration);
            let ddp = derivative(&dp, bc.duration);
            let w_points = v.wrench_points(&bc, &g);
            let w_poly = v.wrench_polynomial(&bc, &g);
            assert_eq!(
                w_points.len(),
                info.wrench_degree + 1,
                "{}: wrench points",
                info.name
            );
            assert_eq!(
                w_poly.len(),
                info.wrench_degree + 1,
                "{}: wrench coefficients",
                info.name
            );
            let w_numeric = wrench_at(&w_points, &y);
            let w_coeffs = wrench_at(&w_poly, &y);
            let curve_poly = v.curve_polynomial(&bc);
            for j in 0..TIMES {
                let s = j as f64 / (TIMES - 1) as f64;
                let c = bezier(&p, s);
                let dc = bezier(&dp, s);
                let ddc = bezier(&ddp, s);
                let expected = wrench(c, ddc, g);
                let (from_poly, poly_terms) = power_sum(&w_coeffs, s);
                let scale = max_abs(expected)
                    .max(norm(c) * norm(ddc) + norm(g) * norm(c))
                    .max(poly_terms);
                let what = |form: &str| format!("{} case {case} s={s}: {form}", info.name);
                let from_points = bezier(&w_numeric, s);
                worst = worst
                    .max(max_abs((0..6).map(|k| from_points[k] - expected[k])) / scale.max(1.0));
                assert_close(&from_points, &expected, 1e-10, scale, &what("sum B_i w_i"));
                assert_close(&from_poly, &expected, 1e-10, scale, &what("W(s) y + s(s)"));
                // The kernel's own evaluators agree with the independent sums.
                assert_close(
                    &w_points.bezier_at(s).at(&y),
                    &expected,
                    1e-10,
                    scale,
                    &what("bezier_at"),
                );
                assert_close(
                    &w_poly.polynomial_at(s).at(&y),
                    &expected,
                    1e-10,
                    scale,
                    &what("polynomial_at"),
                );
                assert_close(
                    &curve_poly.position_at(s).at(&y),
                    &c,
                    1e-10,
                    max_abs(c),
                    &what("position"),
                );
                assert_close(
                    &curve_poly.velocity_at(s).at(&y),
                    &dc,
                    1e-10,
                    max_abs(dc),
                    &what("velocity"),
                );
                assert_close(
                    &curve_poly.acceleration_at(s).at(&y),
                    &ddc,
                    1e-10,
                    max_abs(ddc),
                    &what("acceleration"),
                );
            }
        }
    }
    eprintln!("worst relative wrench error: {worst:.3e}");
}

#[test]
fn cost_matches_quadrature() {
    let nodes = gauss_legendre(8); // exact up to degree 15 >= 2 (n - 2)
    let mut rng = rng(3);
    for v in VariantId::ALL {
        let info = v.info();
        assert!(
            2 * info.degree <= 19,
            "quadrature too coarse for {}",
            info.name
        );
        for case in 0..CASES {
            let bc = random_boundary(&mut rng);
            let y = random_vec(&mut rng, -1.0, 1.0);
            let p = curve_points(&v.control_points(&bc), &y);
            let ddp = derivative(&derivative(&p, bc.duration), bc.duration);
            let quadrature: f64 = bc.duration
                * nodes
                    .iter()
                    .map(|(s, w)| {
                        let a = bezier(&ddp, *s);
                        w * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
                    })
                    .sum::<f64>();
            let generated = v.acceleration_cost(&bc).at(&y);
            let bound = 1e-9 * quadrature.abs().max(1e-9);
            assert!(
                (generated - quadrature).abs() <= bound,
                "{} case {case}: cost {generated} vs quadrature {quadrature}",
                info.name
            );
        }
    }
}

#[test]
fn gauss_legendre_is_exact_for_polynomials() {
    let nodes = gauss_legendre(8);
    for k in 0..=15 {
        let integral: f64 = nodes.iter().map(|(s, w)| w * s.powi(k)).sum();
        assert!((integral - 1.0 / (k as f64 + 1.0)).abs() < 1e-14, "s^{k}");
    }
}

/// A wrench curve split at `s` in one pass (`split_left_off`, how rows on
/// demand cut a phase's piece off what is left of the curve) is the curve
/// on each side: each piece, evaluated by the tests' own Bernstein sum at
/// the free point, is the whole curve at the matching time, for every
/// variant; and the pieces are those `segment` cuts, to rounding.
#[test]
fn a_curve_split_in_one_pass_is_the_curve_on_each_side() {
    let mut rng = rng(3);
    for v in VariantId::ALL {
        for case in 0..50 {
            let bc = random_boundary(&mut rng);
            let y = random_vec(&mut rng, -1.0, 1.0);
            let g = random_vec(&mut rng, -10.0, 10.0);
            let whole = v.wrench_points(&bc, &g);
            let s = rand::Rng::gen_range(&mut rng, 0.05..0.95);
            let mut right = whole;
            let mut left = whole;
            right.split_left_off(s, &mut left);
            let (whole_at, left_at, right_at) = (
                wrench_at(&whole, &y),
                wrench_at(&left, &y),
                wrench_at(&right, &y),
            );
            let scale = whole_at.iter().map(|w| max_abs(*w)).fold(1.0, f64::max);
            for j in 0..TIMES {
                let u = j as f64 / (TIMES - 1) as f64;
                let what = |side: &str| format!("{} case {case} s={s} u={u}: {side}", v.name());
                let on_left = bezier(&whole_at, s * u);
                let on_right = bezier(&whole_at, s + (1.0 - s) * u);
                assert_close(&bezier(&left_at, u), &on_left, 1e-12, scale, &what("left"));
                assert_close(
                    &bezier(&right_at, u),
                    &on_right,
                    1e-12,
                    scale,
                    &what("right"),
                );
            }
            for (piece, cut) in [
                (&left, whole.segment(0.0, s)),
                (&right, whole.segment(s, 1.0)),
            ] {
                for (a, b) in piece.iter().zip(cut.iter()) {
                    assert_close(&a.at(&y), &b.at(&y), 1e-12, scale, v.name());
                }
            }
        }
    }
}
