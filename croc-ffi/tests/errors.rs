//! A bad input through the C ABI names its field by its path in the C
//! problem, as the command names a scenario's (`phases[0].contacts[0].mu`).

use std::alloc::{alloc_zeroed, dealloc, Layout};
use std::ffi::CStr;

use croc_ffi::*;

/// A zero-step on one flat foot, with `edit` applied; the error's `what`
/// and `index` (or "ok").
fn what(edit: impl Fn(&mut CrocProblemF64, &mut CrocContact<f64>)) -> (String, u32) {
    let layout = Layout::from_size_align(croc_solver_bytes_f64(), croc_solver_align()).unwrap();
    // SAFETY: a non-zero layout; freed below.
    let memory = unsafe { alloc_zeroed(layout) };
    // SAFETY: `memory` holds the solver's bytes, aligned.
    let solver = unsafe { croc_solver_init_f64(memory, layout.size()) };
    assert!(!solver.is_null());
    let mut foot = CrocContact {
        kind: CROC_CONTACT_RECTANGLE,
        position: [0.0; 3],
        normal: [0.0, 0.0, 1.0],
        rotation: [[0.0; 3]; 3],
        length: 0.2172,
        width: 0.138,
        mu: 0.5,
    };
    let name = c"c0_dc0_dc1_ddc1";
    // SAFETY: a NUL-terminated name.
    let variant = u32::try_from(unsafe { croc_variant_by_name(name.as_ptr()) }).unwrap();
    let mut p = CrocProblemF64 {
        mass: 50.0,
        gravity: [0.0, 0.0, -9.81],
        kind: CROC_KIND_ZERO_STEP,
        variant,
        phase_count: 1,
        start: CrocState {
            c: [0.0, 0.0, 0.8],
            ..Default::default()
        },
        cost: CROC_COST_ACCELERATION,
        ..Default::default()
    };
    edit(&mut p, &mut foot);
    let phase = CrocPhase {
        support: CROC_SUPPORT_CONTACTS,
        contacts: &foot,
        contact_count: 1,
        cone_rows: std::ptr::null(),
        cone_rhs: std::ptr::null(),
        cone_count: 0,
        kinematic_rows: std::ptr::null(),
        kinematic_rhs: std::ptr::null(),
        kinematic_count: 0,
    };
    p.phases = &phase;
    let mut out = std::mem::MaybeUninit::<CrocSolutionF64>::uninit();
    let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer is valid for what it describes.
    let code = unsafe {
        croc_solve_f64(
            solver,
            &p,
            [1.0].as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    // SAFETY: the call fills the error in.
    let error = unsafe { error.assume_init() };
    // SAFETY: allocated above with this layout.
    unsafe { dealloc(memory, layout) };
    if code == CrocError::Ok {
        return ("ok".into(), 0);
    }
    // SAFETY: `what` is NUL-terminated.
    let what = unsafe { CStr::from_ptr(error.what.as_ptr()) };
    (what.to_str().unwrap().to_string(), error.index)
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
        ("phases[0].contacts[0].size".into(), 0)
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
}
