//! The kernel's dual active-set QP against clarabel (an interior-point
//! solver sharing no code with it) on random strictly convex QPs,
//! feasible and infeasible: 10,000 in three unknowns (the curve's free
//! point) and 3,000 in six (the free point and an angular-momentum point,
//! docs/MATH.md's next size): same status, minimisers within 1e-6, every
//! infeasibility certificate verified with at most `N + 1` rows, the
//! iteration cap respected. Disagreements are only allowed when clarabel's
//! own status is inconclusive, and are counted.

use clarabel::solver::SolverStatus;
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
