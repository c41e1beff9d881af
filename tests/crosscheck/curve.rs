//! The kernel's evaluation of its answers (`CurvePiece::position` and
//! `derivative`, what the plot and croc-py read) against the verifier's own
//! de Casteljau steps and differences, on every shipped scenario's answer.

use croc_cli::run::Runner;
use croc_cli::scenario;
use croc_cli::verify::{casteljau, derivative};
use croc_kernel::problem::{CurvePiece, Status};

#[test]
fn the_kernel_evaluates_its_curves_as_the_verifier_does() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../croc-cli/scenarios");
    let mut runner = Runner::default();
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let s = scenario::load(&path).unwrap();
        let answer = runner.run(&s).unwrap().solution;
        if answer.status != Status::Feasible {
            continue;
        }
        let total = answer.curve.t_max;
        let mut piece = answer.curve;
        let mut points = piece.control_points().to_vec();
        for order in 0..3 {
            let scale = points.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
            for j in 0..=50 {
                let t = total * j as f64 / 50.0;
                let (kernel, verifier) = (piece.position(t), casteljau(&points, t / total));
                for (a, b) in kernel.iter().zip(verifier) {
                    assert!(
                        (a - b).abs() <= 1e-12 * scale,
                        "{}: order {order} at t = {t}: {kernel:?} vs {verifier:?}",
                        path.display()
                    );
                }
            }
            piece = piece.derivative();
            points = derivative(&points, total);
            assert_eq!(piece.control_points().len(), points.len());
        }
        checked += 1;
    }
    assert!(checked >= 8, "{checked} feasible scenarios");
}

#[test]
fn a_piece_holds_at_most_the_kernel_s_control_points() {
    let points = vec![[1.0, 2.0, 3.0]; croc_kernel::MAX_CURVE_POINTS + 1];
    assert!(CurvePiece::new(0.0, 1.0, &points).is_none());
    let piece = CurvePiece::new(0.0, 2.0, &points[..3]).unwrap();
    assert_eq!(piece.control_points(), &points[..3]);
    // A constant's derivative is the zero point, on the same span.
    let d = CurvePiece::new(0.5, 2.0, &points[..1])
        .unwrap()
        .derivative();
    assert_eq!(
        (d.control_points(), d.t_min, d.t_max),
        (&[[0.0; 3]][..], 0.5, 2.0)
    );
}
