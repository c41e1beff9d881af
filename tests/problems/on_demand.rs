//! Rows on demand (`Settings::rows_on_demand`): the wrench rows formed
//! only where the QP's point violates them give the full assembly's
//! verdict and free point, to rounding, on random physical problems of
//! every kind, variant and formulation (the cross-check's generator, as
//! the warm starts' test); each answer is checked on its own too (the
//! verifier samples the curve against the contacts, the certificate is
//! rebuilt from the rows), and it forms fewer rows than the full assembly.

use croc_kernel::problem::{solve, Cost, Problem, Settings, Solution, Status, Workspace};
use croc_tests::crosscheck::random_case;
use croc_tests::{certificate_holds, kernel_phases, rng, verify_answer, TestPhase};

type Ws = Box<Workspace<f64, 16384>>;

/// `p` with rows on demand.
fn on_demand<'a>(p: &Problem<'a, f64>) -> Problem<'a, f64> {
    Problem {
        settings: Settings {
            rows_on_demand: true,
            ..p.settings
        },
        ..*p
    }
}

/// The on-demand answer agrees with the full one and stands on its own.
fn agrees(
    what: &str,
    p: &Problem<'_, f64>,
    phases: &[TestPhase],
    durations: &[f64],
    full: &Solution<f64>,
    lazy: &Solution<f64>,
) {
    assert_eq!(full.status, lazy.status, "{what}: the verdict");
    match lazy.status {
        Status::Feasible => {
            let close =
                (0..3).all(|k| (full.y[k] - lazy.y[k]).abs() <= 1e-7 * (1.0 + full.y[k].abs()));
            assert!(close, "{what}: y {:?} on demand, {:?} full", lazy.y, full.y);
            assert!(lazy.max_violation <= lazy.tolerance, "{what}");
            // (Where the verifier rejects the full answer too, the cone's
            // rows differ from its generators: issue 35's degenerate cones.)
            let full_passes = verify_answer(p, phases, durations, full, 50).is_ok();
            if let (true, Err(e)) = (full_passes, verify_answer(p, phases, durations, lazy, 50)) {
                panic!("{what}: {e}");
            }
        }
        Status::Infeasible => {
            if let Err(e) = certificate_holds(p, durations, lazy) {
                panic!("{what}: {e}");
            }
        }
        _ => {}
    }
}

#[test]
fn rows_on_demand_give_the_full_answer() {
    let mut rng = rng(35);
    let (mut full_ws, mut lazy_ws): (Ws, Ws) = (Box::default(), Box::default());
    let (mut feasible, mut infeasible, mut fewer) = (0, 0, 0);
    let (mut formed, mut all, mut fallback, mut asked_for) = (0, 0, 0, 0);
    for index in 0..2000 {
        let case = random_case(&mut rng, index);
        let phases = kernel_phases(&case.phases);
        let p = case.problem(&phases);
        let d = &case.durations;
        let what = format!(
            "case {index} ({:?} {} {:?} {:?})",
            case.kind,
            case.variant.name(),
            case.formulation,
            p.cost
        );
        let full = *solve(&p, d, &mut full_ws).unwrap();
        let lazy = *solve(&on_demand(&p), d, &mut lazy_ws).unwrap();
        agrees(&what, &p, &case.phases, d, &full, &lazy);
        if index % 4 == 0 {
            // The margin asked for (as the cost, or as a requirement):
            // every row formed, the same answer to the bit.
            let margin = Problem {
                cost: Cost::RobustMargin,
                ..p
            };
            let required = Problem { margin: 1e-3, ..p };
            for asked in [margin, required] {
                let full = *solve(&asked, d, &mut full_ws).unwrap();
                let lazy = *solve(&on_demand(&asked), d, &mut lazy_ws).unwrap();
                assert_eq!(full, lazy, "{what}: the margin asked for");
                asked_for += 1;
            }
        }
        if lazy.deferred_rows == 0 {
            // The full assembly decided (see `form_on_demand`): its answer.
            assert_eq!(full, lazy, "{what}: decided by every row");
            fallback += 1;
            eprintln!(
                "{what}: full {:?} rows {} single-row {}",
                full.status,
                full.rows,
                full.certificate.is_some_and(|c| c.len == 1)
            );
            continue;
        }
        assert_eq!(lazy.margin, None, "{what}");
        match lazy.status {
            Status::Feasible => feasible += 1,
            Status::Infeasible => infeasible += 1,
            _ => {}
        }
        if lazy.deferred_rows > 0 {
            fewer += 1;
            formed += lazy.rows;
            all += full.rows;
            assert!(
                lazy.rows <= full.rows,
                "{what}: {} of {}",
                lazy.rows,
                full.rows
            );
        }
    }
    eprintln!(
        "{feasible} feasible, {infeasible} infeasible; {fewer} formed fewer rows: {formed} of {all}; {fallback} decided by every row; {asked_for} with the margin asked for"
    );
    assert!(feasible > 300 && infeasible > 300 && fewer > 600 && asked_for >= 1000);
}

/// The same in f32 (contacts rounded, cones computed in f32): the full
/// assembly's verdict and free point, to f32's rounding.
#[test]
fn rows_on_demand_give_the_full_answer_in_f32() {
    use croc_tests::precision::solve_f32;
    let mut rng = rng(36);
    let (mut compared, mut fewer) = (0, 0);
    for index in 0..600 {
        let case = random_case(&mut rng, index);
        let lazy = Settings {
            rows_on_demand: true,
            ..Settings::default()
        };
        let (Some(full), Some(lazy)) = (
            solve_f32(&case, case.cost, Settings::default()),
            solve_f32(&case, case.cost, lazy),
        ) else {
            continue;
        };
        let what = format!("case {index} ({:?} {})", case.kind, case.variant.name());
        assert_eq!(full.status, lazy.status, "{what}: the verdict");
        if full.status == Status::Feasible {
            let close =
                (0..3).all(|k| (full.y[k] - lazy.y[k]).abs() <= 1e-3 * (1.0 + full.y[k].abs()));
            assert!(close, "{what}: y {:?} on demand, {:?} full", lazy.y, full.y);
        }
        compared += 1;
        fewer += usize::from(lazy.rows < full.rows);
    }
    eprintln!("f32: {compared} compared, {fewer} with fewer rows");
    assert!(compared > 500 && fewer > 300);
}
