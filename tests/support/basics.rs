//! The basics every test uses: seeded random inputs, the plain f64 Bezier
//! and wrench arithmetic written from the definitions, quadrature,
//! comparisons, clarabel as the reference solver, and a problem's
//! defaults for the tests' robot.

use croc_kernel::BoundaryConditions;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A reproducible random generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A vector with components uniform in `[lo, hi]`.
pub fn random_vec(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> [f64; 3] {
    [
        rng.gen_range(lo..=hi),
        rng.gen_range(lo..=hi),
        rng.gen_range(lo..=hi),
    ]
}

/// Random boundary states in `[-1, 1]^3` and a duration in `[0.1, 3]`.
pub fn random_boundary(rng: &mut ChaCha8Rng) -> BoundaryConditions<f64> {
    BoundaryConditions {
        c0: random_vec(rng, -1.0, 1.0),
        dc0: random_vec(rng, -1.0, 1.0),
        ddc0: random_vec(rng, -1.0, 1.0),
        c1: random_vec(rng, -1.0, 1.0),
        dc1: random_vec(rng, -1.0, 1.0),
        ddc1: random_vec(rng, -1.0, 1.0),
        duration: rng.gen_range(0.1..=3.0),
        dddc0: random_vec(rng, -3.0, 3.0),
        dddc1: random_vec(rng, -3.0, 3.0),
        l0: random_vec(rng, -5.0, 5.0),
        l1: random_vec(rng, -5.0, 5.0),
    }
}

/// `C(n, k)` as a float.
pub fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, j| acc * (n - j) as f64 / (j + 1) as f64)
}

/// The Bernstein polynomial `B_i^n(s)`.
pub fn bernstein(i: usize, n: usize, s: f64) -> f64 {
    binomial(n, i) * s.powi(i as i32) * (1.0 - s).powi((n - i) as i32)
}

/// `sum_i B_i^n(s) P_i` for control points of any dimension.
pub fn bezier<const D: usize>(points: &[[f64; D]], s: f64) -> [f64; D] {
    let n = points.len() - 1;
    let mut out = [0.0; D];
    for (i, p) in points.iter().enumerate() {
        let b = bernstein(i, n, s);
        for (o, x) in out.iter_mut().zip(p) {
            *o += b * x;
        }
    }
    out
}

/// Control points of the time derivative of a Bezier curve on `[0, T]`:
/// `n / T (P_{i+1} - P_i)`. A degree-0 curve has derivative zero.
pub fn derivative(points: &[[f64; 3]], duration: f64) -> Vec<[f64; 3]> {
    let n = points.len() - 1;
    if n == 0 {
        return vec![[0.0; 3]];
    }
    points
        .windows(2)
        .map(|w| std::array::from_fn(|k| n as f64 / duration * (w[1][k] - w[0][k])))
        .collect()
}

/// `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `w = [ddc; c x ddc + g x c]` (docs/MATH.md section 2).
pub fn wrench(c: [f64; 3], ddc: [f64; 3], g: [f64; 3]) -> [f64; 6] {
    let m = cross(c, ddc);
    let gc = cross(g, c);
    [
        ddc[0],
        ddc[1],
        ddc[2],
        m[0] + gc[0],
        m[1] + gc[1],
        m[2] + gc[2],
    ]
}

/// Nodes and weights of `points`-point Gauss-Legendre quadrature on
/// `[0, 1]` (exact for polynomials of degree `2 points - 1`), by Newton
/// iteration on the Legendre polynomial.
pub fn gauss_legendre(points: usize) -> Vec<(f64, f64)> {
    (0..points)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (points as f64 + 0.5)).cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=points {
                    let k = k as f64;
                    (p0, p1) = (p1, ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k);
                }
                derivative = points as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / derivative;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
            ((x + 1.0) / 2.0, weight / 2.0)
        })
        .collect()
}

/// `|a - b|^2`.
pub fn squared_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// Largest absolute entry.
pub fn max_abs(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Asserts `|a - b| <= tol * max(1, scale)` entry by entry, naming `what`.
pub fn assert_close(actual: &[f64], expected: &[f64], tol: f64, scale: f64, what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}: length");
    let bound = tol * scale.max(1.0);
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            (a - e).abs() <= bound && a.is_finite(),
            "{what}[{i}]: {a} vs expected {e} (|diff| {:.3e} > {bound:.3e})",
            (a - e).abs()
        );
    }
}

/// The numeric control points `alpha_i y + b_i` of a variant's curve.
pub fn curve_points(points: &[croc_kernel::AffinePoint<f64>], y: &[f64; 3]) -> Vec<[f64; 3]> {
    points.iter().map(|p| p.at(y)).collect()
}

/// Every number of a list of affine points (`alpha`, then `b`), widened to f64.
pub fn flatten_points<F: croc_kernel::Real>(points: &[croc_kernel::AffinePoint<F>]) -> Vec<f64> {
    points
        .iter()
        .flat_map(|p| std::iter::once(p.alpha).chain(p.b).map(F::to_f64))
        .collect()
}

/// Every number of a list of affine wrenches (`W` row major, then `s`), widened to f64.
pub fn flatten_wrenches<F: croc_kernel::Real>(
    wrenches: &[croc_kernel::AffineWrench<F>],
) -> Vec<f64> {
    wrenches
        .iter()
        .flat_map(|w| {
            w.wy.iter()
                .flatten()
                .copied()
                .chain(w.ws)
                .map(F::to_f64)
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Every number of a quadratic cost (`Q` row major, `q`, `r`), widened to f64.
pub fn flatten_cost<F: croc_kernel::Real>(cost: &croc_kernel::QuadraticCost<F>) -> Vec<f64> {
    cost.q_matrix
        .iter()
        .flatten()
        .copied()
        .chain(cost.q_vector)
        .chain([cost.r])
        .map(F::to_f64)
        .collect()
}

/// Asserts agreement to `tol` relative to the largest expected entry (the
/// scale rounding in one generated function is proportional to).
pub fn assert_close_to_largest(actual: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_close(
        actual,
        expected,
        tol,
        max_abs(expected.iter().copied()),
        what,
    );
}

/// A kinematic box `lo <= c <= hi` as rows `K c <= k`.
pub fn box_rows(lo: [f64; 3], hi: [f64; 3]) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for k in 0..3 {
        let mut e = [0.0; 3];
        e[k] = 1.0;
        rows.push(e);
        rhs.push(hi[k]);
        e[k] = -1.0;
        rows.push(e);
        rhs.push(-lo[k]);
    }
    (rows, rhs)
}

/// Solves `min 1/2 x^T P x + q^T x` s.t. `rows x <= rhs` with clarabel (an
/// interior-point solver sharing no code with the kernel), at tight
/// tolerances: the comparisons are at 1e-6 and clarabel's defaults (1e-8
/// on the gap) leave `x` about that uncertain. `P` may be zero (an LP).
pub fn clarabel_qp(
    hessian: &[Vec<f64>],
    linear: &[f64],
    rows: &[Vec<f64>],
    rhs: &[f64],
) -> (clarabel::solver::SolverStatus, Vec<f64>) {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT};
    let n = linear.len();
    let upper: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if j >= i { hessian[i][j] } else { 0.0 })
                .collect()
        })
        .collect();
    let p = CscMatrix::from(&upper);
    let a = CscMatrix::from(rows);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .tol_ktratio(1e-10)
        .max_iter(400)
        .build()
        .unwrap();
    let cones = [NonnegativeConeT(rows.len())];
    let mut solver = DefaultSolver::new(&p, linear, &a, rhs, &cones, settings).unwrap();
    solver.solve();
    (solver.solution.status, solver.solution.x.clone())
}

/// Whether `w` is a non-negative combination of `generators` (`G lambda =
/// w`, `lambda >= 0`), decided by clarabel; `None` when clarabel is
/// inconclusive.
pub fn clarabel_in_cone(generators: &[[f64; 6]], w: [f64; 6]) -> Option<bool> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
    };
    let k = generators.len();
    // Rows: G lambda + s = w with s in {0}^6, then -lambda + s = 0 with s >= 0.
    let mut rows: Vec<Vec<f64>> = (0..6)
        .map(|i| generators.iter().map(|g| g[i]).collect())
        .collect();
    for j in 0..k {
        let mut r = vec![0.0; k];
        r[j] = -1.0;
        rows.push(r);
    }
    let a = CscMatrix::from(&rows);
    let mut b = w.to_vec();
    b.extend(std::iter::repeat_n(0.0, k));
    let p = CscMatrix::<f64>::zeros((k, k));
    let q = vec![0.0; k];
    let cones = [ZeroConeT(6), NonnegativeConeT(k)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved => Some(true),
        SolverStatus::PrimalInfeasible => Some(false),
        _ => None,
    }
}

/// Rank of a set of 6-vectors (Gram-Schmidt with tolerance `tol`).
pub fn rank(vectors: &[[f64; 6]], tol: f64) -> usize {
    let mut basis: Vec<[f64; 6]> = Vec::new();
    for v in vectors {
        let mut r = *v;
        for q in &basis {
            let k: f64 = r.iter().zip(q).map(|(a, b)| a * b).sum();
            for (a, b) in r.iter_mut().zip(q) {
                *a -= k * b;
            }
        }
        let n = r.iter().map(|a| a * a).sum::<f64>().sqrt();
        if n > tol {
            basis.push(r.map(|a| a / n));
        }
    }
    basis.len()
}

/// The tests' robot: 50 kg, as in the reference implementation's tests.
pub const MASS: f64 = 50.0;
/// Standard gravity.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A problem for the tests' robot starting at rest with its CoM at
/// `(0, 0, 0.8)`; the goal is the same point, continuous formulation, no
/// cost, no bounds, no margin. Tests change what they exercise.
pub fn problem<'a>(
    phases: &'a [croc_kernel::problem::Phase<'a, f64>],
    kind: croc_kernel::problem::ProblemKind,
    variant: &str,
) -> croc_kernel::problem::Problem<'a, f64> {
    use croc_kernel::problem::{Problem, State};
    let at_rest = State {
        c: [0.0, 0.0, 0.8],
        ..Default::default()
    };
    Problem {
        gravity: GRAVITY,
        start: at_rest,
        goal: at_rest,
        ..Problem::new(
            MASS,
            kind,
            croc_kernel::VariantId::from_name(variant)
                .unwrap_or_else(|| panic!("no variant {variant}")),
            phases,
        )
    }
}

/// Every variant on three unknowns (`y` alone): those whose rows the
/// tests rebuild independently. The variants with angular momentum (six
/// unknowns) have their own tests, `angular_momentum.rs`.
pub fn variants_without_angular_momentum() -> impl Iterator<Item = croc_kernel::VariantId> {
    croc_kernel::VariantId::ALL
        .into_iter()
        .filter(|v| !v.info().angular_momentum())
}

/// How far around `centre` a Farkas combination (`combo . x <= gap` for
/// every point satisfying its rows, to `tolerance`) excludes every point:
/// the largest `R` such that no `x` with `|x_k - centre_k| <= R widths_k`
/// has `combo . x <= gap + tolerance` (the minimum of `combo . x` over
/// that box is `combo . centre - R sum |combo_k| widths_k`); infinite for
/// a zero combination with a negative gap, 0 if `centre` is not excluded.
pub fn excluded_box(
    combo: &[f64],
    gap: f64,
    centre: &[f64],
    widths: &[f64],
    tolerance: f64,
) -> f64 {
    let at_centre: f64 = combo.iter().zip(centre).map(|(c, x)| c * x).sum();
    let excess = at_centre - gap - tolerance;
    if excess <= 0.0 {
        return 0.0;
    }
    let spread: f64 = combo.iter().zip(widths).map(|(c, w)| c.abs() * w).sum();
    excess / spread
}
