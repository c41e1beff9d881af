//! A bad input through the C ABI names its field by its path in the C
//! problem, as the command names a scenario's (`phases[0].contacts[0].mu`).

mod common;

use common::{zero_step, Memory, FOOT};
use croc_ffi::*;

/// A zero-step on one flat foot, with `edit` applied; the error's `what`
/// and `index` (or "ok").
fn what(edit: impl Fn(&mut CrocProblemF64, &mut CrocContact<f64>)) -> (String, u32) {
    let mut foot = FOOT;
    let mut p = zero_step(c"c0_dc0_dc1_ddc1", 0.0, CROC_COST_ACCELERATION);
    edit(&mut p, &mut foot);
    match Memory::new(false).solve_on(&p, &foot, 1.0) {
        Ok(_) => ("ok".into(), 0),
        Err(error) => error,
    }
}

#[test]
fn a_bad_contact_is_named_by_its_path_and_field() {
    assert_eq!(what(|_, _| {}).0, "ok");
    assert_eq!(
        what(|_, f| f.mu = -0.5),
        ("phases[0].contacts[0].mu".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.mu = 1e9),
        ("phases[0].contacts[0].mu".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.normal = [0.0; 3]),
        ("phases[0].contacts[0].normal".into(), 0)
    );
    // A normal is a direction: any length is normalised, as the command does.
    assert_eq!(what(|_, f| f.normal = [0.0, 0.0, 2.0]).0, "ok");
    assert_eq!(
        what(|_, f| f.normal = [0.0, 0.0, 2e9]),
        ("phases[0].contacts[0].normal".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.width = 0.0),
        ("phases[0].contacts[0].width".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.length = 1e9),
        ("phases[0].contacts[0].length".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.position[0] = f64::NAN),
        ("phases[0].contacts[0]".into(), 0)
    );
    assert_eq!(
        what(|_, f| f.position[0] = 1e9),
        ("phases[0].contacts[0].position".into(), 0)
    );
}

#[test]
fn a_bad_problem_field_is_named_as_in_the_c_problem() {
    assert_eq!(what(|p, _| p.tolerance = f64::NAN).0, "tolerance");
    assert_eq!(what(|p, _| p.start.c[2] = f64::INFINITY).0, "start.c");
    assert_eq!(what(|p, _| p.mass = -1.0).0, "mass");
    assert_eq!(what(|p, _| p.cost = 99).0, "cost");
    assert_eq!(what(|p, _| p.start.l[0] = f64::NAN).0, "start.l");
    assert_eq!(
        what(|p, _| {
            p.cost = CROC_COST_EFFORT;
            p.angular_weight = -1.0;
        })
        .0,
        "angular_weight"
    );
    assert_eq!(
        what(|p, _| {
            p.formulation = CROC_FORMULATION_TIME_STEP;
            p.time_step = 1e9;
        })
        .0,
        "time_step"
    );
}
