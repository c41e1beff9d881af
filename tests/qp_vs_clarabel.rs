//! The kernel's dual active-set QP against clarabel (an interior-point
//! solver sharing no code with it) on 10,000 random strictly convex QPs in
//! three unknowns, feasible and infeasible: same status, minimisers within
//! 1e-6, every infeasibility certificate verified. Disagreements are only
//! allowed when clarabel's own status is inconclusive, and are counted.

use clarabel::solver::SolverStatus;
use croc_kernel::solver::{solve_qp, DenseRows, QpSolution, Settings, Status};
use croc_tests::{clarabel_qp, rng};
use rand::Rng;

struct Problem {
    hessian: [[f64; 3]; 3],
    linear: [f64; 3],
    rows: Vec<[f64; 3]>,
    rhs: Vec<f64>,
}

fn random_problem(rng: &mut rand_chacha::ChaCha8Rng) -> Problem {
    // G = B B^T + d I: symmetric positive definite, moderately conditioned.
    let b: [[f64; 3]; 3] =
        std::array::from_fn(|_| std::array::from_fn(|_| rng.gen_range(-1.0..1.0)));
    let d = rng.gen_range(0.05..1.0);
    let hessian = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..3).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { d } else { 0.0 }
        })
    });
    let linear = std::array::from_fn(|_| rng.gen_range(-3.0..3.0));
    let m = rng.gen_range(1..80);
    let mut rows = Vec::with_capacity(m);
    let mut rhs = Vec::with_capacity(m);
    // Rows tangent to a random ball: feasible when its radius is positive,
    // infeasible (for enough rows) when the offsets are pushed negative.
    let center: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-2.0..2.0));
    let radius = rng.gen_range(-0.3..1.0);
    for _ in 0..m {
        let mut n: [f64; 3] = std::array::from_fn(|_| rng.gen_range(-1.0..1.0));
        let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt().max(1e-3);
        n.iter_mut().for_each(|v| *v /= norm);
        let offset = radius + rng.gen_range(0.0..0.5);
        rhs.push(n[0] * center[0] + n[1] * center[1] + n[2] * center[2] + offset);
        rows.push(n);
    }
    Problem {
        hessian,
        linear,
        rows,
        rhs,
    }
}

fn clarabel(p: &Problem) -> (SolverStatus, Vec<f64>) {
    let hessian: Vec<Vec<f64>> = p.hessian.iter().map(|r| r.to_vec()).collect();
    let rows: Vec<Vec<f64>> = p.rows.iter().map(|r| r.to_vec()).collect();
    clarabel_qp(&hessian, &p.linear, &rows, &p.rhs)
}

#[test]
fn agrees_with_clarabel_on_random_qps() {
    let mut rng = rng(5);
    let (mut optimal, mut infeasible, mut inconclusive) = (0, 0, 0);
    for case in 0..10_000 {
        let p = random_problem(&mut rng);
        let rows = DenseRows {
            rows: &p.rows,
            rhs: &p.rhs,
        };
        let ours: QpSolution<f64, 3, 4> =
            solve_qp(&p.hessian, &p.linear, &rows, &Settings::default());
        let (status, x) = clarabel(&p);
        match (status, ours.status) {
            (SolverStatus::Solved, Status::Feasible) => {
                optimal += 1;
                for k in 0..3 {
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
                assert!(cert.terms().count() <= 4);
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
                    "case {case}: clarabel {status:?}, kernel {ours_status:?} ({} rows)",
                    p.rows.len()
                );
            }
            _ => inconclusive += 1,
        }
    }
    eprintln!("optimal {optimal}, infeasible {infeasible}, clarabel inconclusive {inconclusive}");
    assert!(
        optimal > 3000 && infeasible > 1000,
        "the generator must exercise both outcomes"
    );
    assert!(inconclusive < 100);
}
