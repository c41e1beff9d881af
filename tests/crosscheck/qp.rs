//! The kernel's dual active-set QP against clarabel (an interior-point
//! solver sharing no code with it) on random strictly convex QPs,
//! feasible and infeasible: 10,000 in three unknowns (the curve's free
//! point) and 3,000 in six (the free point and an angular-momentum point,
//! docs/MATH.md's next size): same status, minimisers within 1e-6, every
//! infeasibility certificate verified with at most `N + 1` rows, the
//! iteration cap respected. Disagreements are only allowed when clarabel's
//! own status is inconclusive, and are counted.

use clarabel::solver::SolverStatus;
use croc_kernel::problem::CERTIFICATE_REACH;
use croc_kernel::solver::{solve_qp, DenseRows, QpSolution, Settings, Status};
use croc_tests::{clarabel_qp, rng};
use rand::Rng;

struct Problem<const N: usize> {
    hessian: [[f64; N]; N],
    linear: [f64; N],
    rows: Vec<[f64; N]>,
    rhs: Vec<f64>,
}

fn random_problem<const N: usize>(rng: &mut rand_chacha::ChaCha8Rng) -> Problem<N> {
    // G = B B^T + d I: symmetric positive definite, moderately conditioned.
    let b: [[f64; N]; N] =
        std::array::from_fn(|_| std::array::from_fn(|_| rng.gen_range(-1.0..1.0)));
    let d = rng.gen_range(0.05..1.0);
    let hessian = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..N).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { d } else { 0.0 }
        })
    });
    let linear = std::array::from_fn(|_| rng.gen_range(-3.0..3.0));
    let m = rng.gen_range(1..80);
    let mut rows = Vec::with_capacity(m);
    let mut rhs = Vec::with_capacity(m);
    // Rows tangent to a random ball: feasible when its radius is positive,
    // infeasible (for enough rows) when the offsets are pushed negative.
    let center: [f64; N] = std::array::from_fn(|_| rng.gen_range(-2.0..2.0));
    let radius = rng.gen_range(-0.3..1.0);
    for _ in 0..m {
        let mut n: [f64; N] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        let norm = n.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-3);
        n.iter_mut().for_each(|v| *v /= norm);
        let offset = radius + rng.gen_range(0.0..0.5);
        rhs.push(n.iter().zip(&center).map(|(a, b)| a * b).sum::<f64>() + offset);
        rows.push(n);
    }
    Problem {
        hessian,
        linear,
        rows,
        rhs,
    }
}

fn clarabel<const N: usize>(p: &Problem<N>) -> (SolverStatus, Vec<f64>) {
    let hessian: Vec<Vec<f64>> = p.hessian.iter().map(|r| r.to_vec()).collect();
    let rows: Vec<Vec<f64>> = p.rows.iter().map(|r| r.to_vec()).collect();
    clarabel_qp(&hessian, &p.linear, &rows, &p.rhs)
}

/// `cases` random QPs in `N` unknowns (`K = N + 1` certificate rows):
/// `(optimal, infeasible, inconclusive)` counts.
fn against_clarabel<const N: usize, const K: usize>(seed: u64, cases: usize) -> [usize; 3] {
    let mut rng = rng(seed);
    let (mut optimal, mut infeasible, mut inconclusive) = (0, 0, 0);
    let settings = Settings::default();
    for case in 0..cases {
        let p = random_problem::<N>(&mut rng);
        let rows = DenseRows {
            rows: &p.rows,
            rhs: &p.rhs,
        };
        let ours: QpSolution<f64, N, K> = solve_qp(&p.hessian, &p.linear, &rows, &settings);
        assert!(ours.iterations <= settings.max_iterations, "case {case}");
        let (status, x) = clarabel(&p);
        match (status, ours.status) {
            (SolverStatus::Solved, Status::Feasible) => {
                optimal += 1;
                for k in 0..N {
                    assert!(
                        (ours.x[k] - x[k]).abs() <= 1e-6,
                        "case {case}: x {:?} vs clarabel {x:?}",
                        ours.x
                    );
                }
                assert!(
                    ours.max_violation <= 1e-9,
                    "case {case}: violation {}",
                    ours.max_violation
                );
            }
            (SolverStatus::PrimalInfeasible, Status::Infeasible) => {
                infeasible += 1;
                let cert = ours
                    .certificate
                    .expect("an infeasible answer carries a certificate");
                assert!(cert.terms().count() <= N + 1);
                assert!(
                    cert.verify(&rows, 1e-9),
                    "case {case}: {:?}",
                    cert.evaluate(&rows)
                );
            }
            (SolverStatus::Solved | SolverStatus::PrimalInfeasible, ours_status) => {
                std::fs::write(
                    std::env::temp_dir().join("croc-qp-mismatch.json"),
                    format!(
                        "{:?}\n{:?}\n{:?}\n{:?}\n",
                        p.hessian, p.linear, p.rows, p.rhs
                    ),
                )
                .ok();
                panic!(
                    "{N} unknowns, case {case}: clarabel {status:?}, kernel {ours_status:?} ({} rows)",
                    p.rows.len()
                );
            }
            _ => inconclusive += 1,
        }
    }
    eprintln!(
        "{N} unknowns: optimal {optimal}, infeasible {infeasible}, clarabel inconclusive {inconclusive}"
    );
    [optimal, infeasible, inconclusive]
}

#[test]
fn agrees_with_clarabel_on_random_qps() {
    let [optimal, infeasible, inconclusive] = against_clarabel::<3, 4>(5, 10_000);
    assert!(
        optimal > 3000 && infeasible > 1000,
        "the generator must exercise both outcomes"
    );
    assert!(inconclusive < 100);
}

#[test]
fn six_unknowns_keep_the_guarantees() {
    let [optimal, infeasible, inconclusive] = against_clarabel::<6, 7>(6, 3_000);
    assert!(
        optimal > 1000 && infeasible > 300,
        "the generator must exercise both outcomes: {optimal} optimal, {infeasible} infeasible"
    );
    assert!(inconclusive < 60, "{inconclusive} inconclusive");
}

/// A random unit vector.
fn unit<const N: usize>(rng: &mut rand_chacha::ChaCha8Rng) -> [f64; N] {
    loop {
        let n: [f64; N] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        let norm = n.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm > 0.1 {
            return n.map(|v| v / norm);
        }
    }
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Rows around a random box-like polytope (tangent to a ball), with one or
/// two pairs of nearly antiparallel rows, at angles from 1e-11 to 1e-5 rad
/// (from rows dependent at the precision to rows independent): a thin slab
/// (feasible), or an inverted one, whose two rows meet only `width /
/// angle` away (infeasible where the polytope stops them). This is the
/// class the continuous formulation's consecutive control points produce.
fn antiparallel_problem(rng: &mut rand_chacha::ChaCha8Rng) -> Problem<3> {
    let center: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-2.0..2.0));
    let mut rows = vec![];
    let mut rhs = vec![];
    for _ in 0..rng.gen_range(4..40) {
        let n = unit::<3>(rng);
        rhs.push(dot3(&n, &center) + rng.gen_range(0.5..1.5));
        rows.push(n);
    }
    let inverted = rng.gen_bool(0.5);
    for _ in 0..rng.gen_range(1..3) {
        let n = unit::<3>(rng);
        let angle = 10f64.powf(rng.gen_range(-11.0..-5.0));
        let d = unit::<3>(rng);
        let m: [f64; 3] = std::array::from_fn(|k| -n[k] + angle * d[k]);
        let norm = m.iter().map(|v| v * v).sum::<f64>().sqrt();
        let m = m.map(|v| v / norm);
        let width = if inverted {
            -10f64.powf(rng.gen_range(-3.0..0.0))
        } else {
            10f64.powf(rng.gen_range(-6.0..-1.0))
        };
        // n.x <= a + width / 2 and m.x <= -(a - width / 2) near the centre.
        let a = dot3(&n, &center) + rng.gen_range(-0.3..0.3);
        rows.push(n);
        rhs.push(a + width / 2.0);
        rows.push(m);
        rhs.push(-(a - width / 2.0) + dot3(&m, &center) + dot3(&n, &center));
    }
    Problem {
        hessian: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        linear: std::array::from_fn(|_| rng.gen_range(-3.0..3.0)),
        rows,
        rhs,
    }
}

/// The kernel's verdict on rows, judged as a problem judges it.
enum Verdict {
    /// Within the tolerance.
    Feasible,
    /// A certificate that excludes the box of half-width `reach` (at
    /// least `CERTIFICATE_REACH`, recomputed here in f64 on the rows as
    /// given) around the QP's start.
    Infeasible { start: [f64; 3], reach: f64 },
    /// Neither.
    None,
}

/// The kernel's [`Verdict`] on the rows in `F`.
fn verdict<F: croc_kernel::Real>(p: &Problem<3>) -> Verdict {
    let cast = |v: &[f64; 3]| v.map(F::from_f64);
    let rows: Vec<[F; 3]> = p.rows.iter().map(cast).collect();
    let rhs: Vec<F> = p.rhs.iter().map(|v| F::from_f64(*v)).collect();
    let set = DenseRows {
        rows: &rows,
        rhs: &rhs,
    };
    let settings = Settings::<F>::default();
    let s: QpSolution<F, 3, 4> = solve_qp(
        &[0, 1, 2].map(|i| cast(&p.hessian[i])),
        &cast(&p.linear),
        &set,
        &settings,
    );
    let tol = settings.tolerance.to_f64();
    match (s.status, s.certificate) {
        (Status::Feasible, _) if s.max_violation.to_f64() <= tol => Verdict::Feasible,
        (Status::Infeasible, Some(cert)) => {
            let mut combo = [0.0; 3];
            let mut gap = 0.0;
            for (j, u) in cert.terms() {
                let u = u.to_f64();
                assert!(u >= 0.0);
                for (c, n) in combo.iter_mut().zip(rows[j]) {
                    *c += u * n.to_f64();
                }
                gap += u * rhs[j].to_f64();
            }
            let start = s.start.map(F::to_f64);
            let reach = croc_tests::excluded_box(&combo, gap, &start, &[1.0; 3], tol);
            if reach >= CERTIFICATE_REACH {
                Verdict::Infeasible { start, reach }
            } else {
                Verdict::None
            }
        }
        _ => Verdict::None,
    }
}

/// Nearly antiparallel rows (issue 23's lost verdict was two of them): in
/// f64 and in f32 every case gets a verdict, a feasible one satisfies the
/// rows, clarabel never proves the opposite, and wherever clarabel finds a
/// point for rows the kernel calls infeasible, that point lies outside the
/// box the certificate excludes. (Before the certificate's criterion was
/// its reach, 25% of the inverted pairs lost their verdict in f64.)
#[test]
fn nearly_antiparallel_rows_keep_their_verdict() {
    let mut rng = rng(23);
    let mut no_verdict = [0usize; 2];
    let mut infeasible = 0;
    let cases = 4000;
    for case in 0..cases {
        let p = antiparallel_problem(&mut rng);
        // f32 solves the rows rounded to f32 (whose pairs may be exactly
        // antiparallel): clarabel judges those.
        let rounded = Problem {
            rows: p
                .rows
                .iter()
                .map(|r| r.map(|v| f64::from(v as f32)))
                .collect(),
            rhs: p.rhs.iter().map(|v| f64::from(*v as f32)).collect(),
            ..p
        };
        for (precision, p) in [p, rounded].iter().enumerate() {
            let (status, x) = clarabel(p);
            let ours = if precision == 0 {
                verdict::<f64>(p)
            } else {
                verdict::<f32>(p)
            };
            match (ours, status) {
                (Verdict::None, _) => no_verdict[precision] += 1,
                (Verdict::Feasible, SolverStatus::PrimalInfeasible) => {
                    panic!("case {case} ({precision}): feasible, clarabel proves infeasible")
                }
                (Verdict::Infeasible { start, reach }, SolverStatus::Solved) => {
                    let distance = (0..3).map(|k| (x[k] - start[k]).abs()).fold(0.0, f64::max);
                    assert!(
                        distance > reach * (1.0 - 1e-6),
                        "case {case} ({precision}): clarabel's point {x:?} is {distance} from {start:?}, inside the reach {reach}"
                    );
                }
                (Verdict::Infeasible { .. }, _) => infeasible += 1,
                _ => {}
            }
        }
    }
    eprintln!("infeasible {infeasible}, no verdict (f64, f32) {no_verdict:?} of {cases}");
    assert!(
        infeasible > cases / 2,
        "the generator must make infeasible pairs"
    );
    assert_eq!(no_verdict, [0, 0], "cases without a verdict");
}
