//! A bad input through the C ABI names its field by its path in the C
//! problem, as the command names a scenario's (`phases[0].contacts[0].mu`).

use crate::common;
use crate::common::{zero_step, Memory, FOOT};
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
            p.cost = CROC_COST_FREE_POINT;
            p.free_point = [0.0, f64::NAN, 0.8];
        })
        .0,
        "free_point"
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

/// Every scalar is checked before any contact (so before any cone): a
/// problem with a bad contact and a bad scalar is refused for the scalar.
#[test]
fn scalars_are_refused_before_the_contacts_are_read() {
    let bad_foot = |f: &mut CrocContact<f64>| f.mu = -0.5;
    assert_eq!(
        what(|_, f| bad_foot(f)).0,
        "phases[0].contacts[0].mu",
        "the contact alone"
    );
    for (name, edit) in [
        (
            "mass",
            (|p: &mut CrocProblemF64| p.mass = f64::NAN) as fn(&mut CrocProblemF64),
        ),
        ("gravity", |p| p.gravity[0] = f64::INFINITY),
        ("variant", |p| p.variant = 99),
        ("kind", |p| p.kind = 7),
        ("formulation", |p| p.formulation = 42),
        ("cost", |p| p.cost = 99),
        ("margin", |p| p.margin = -1.0),
        ("max_velocity", |p| p.max_velocity = -1.0),
        ("tolerance", |p| p.tolerance = f64::NAN),
        ("max_iterations", |p| {
            p.max_iterations = CROC_MAX_ITERATIONS + 1
        }),
        ("start.dc", |p| p.start.dc[1] = f64::NAN),
        ("region", |p| {
            p.has_region = true;
            p.region_min = [1.0; 3];
        }),
    ] {
        assert_eq!(
            what(|p, f| {
                bad_foot(f);
                edit(p);
            })
            .0,
            name
        );
    }
}

/// A bad duration is refused before the contacts too, naming its phase.
#[test]
fn a_bad_duration_is_refused_before_the_contacts() {
    let mut foot = FOOT;
    foot.mu = -0.5;
    let p = common::zero_step(c"c0_dc0_dc1_ddc1", 0.0, CROC_COST_ACCELERATION);
    for d in [-1.0, 0.0, f64::NAN] {
        assert_eq!(
            Memory::new(false).solve_on(&p, &foot, d).unwrap_err(),
            ("durations".into(), 0)
        );
    }
}

/// The iteration budget: 0 asks for the default, 1 to
/// `CROC_MAX_ITERATIONS` are taken as given, more is out of range.
#[test]
fn the_iteration_budget_has_a_stated_range() {
    assert_eq!(what(|p, _| p.max_iterations = 0).0, "ok");
    assert_eq!(what(|p, _| p.max_iterations = 1).0, "ok");
    assert_eq!(what(|p, _| p.max_iterations = CROC_MAX_ITERATIONS).0, "ok");
    assert_eq!(what(|p, _| p.max_iterations = u32::MAX).0, "max_iterations");
}

/// A phase of cone rows with no row would constrain nothing: refused,
/// naming the phase, where before it solved as unconstrained.
#[test]
fn a_phase_of_zero_cone_rows_is_refused() {
    let mut memory = Memory::new(false);
    let p = common::zero_step(c"c0_dc0_dc1_ddc1", 0.0, CROC_COST_ACCELERATION);
    let mut phases = [
        common::contact_phase(&FOOT, 1),
        common::contact_phase(&FOOT, 1),
    ];
    phases[1].support = CROC_SUPPORT_CONE_ROWS;
    let row = [[0.0, 0.0, -1.0, 0.0, 0.0, 0.0]];
    let rhs = [0.0];
    for (rows, rhs, count) in [
        (std::ptr::null(), std::ptr::null(), 0),
        (row.as_ptr(), rhs.as_ptr(), 0),
    ] {
        phases[1].cone_rows = rows;
        phases[1].cone_rhs = rhs;
        phases[1].cone_count = count;
        let two = CrocProblem {
            kind: CROC_KIND_ONE_STEP,
            phases: phases.as_ptr(),
            phase_count: 2,
            ..p
        };
        assert_eq!(
            memory.solve_phases(&two, &[0.5, 0.5]).unwrap_err(),
            ("cone_count".into(), 1)
        );
    }
    // One row is a constraint: the problem is posed (whatever its answer).
    phases[1].cone_count = 1;
    let two = CrocProblem {
        kind: CROC_KIND_ONE_STEP,
        phases: phases.as_ptr(),
        phase_count: 2,
        ..p
    };
    assert!(memory.solve_phases(&two, &[0.5, 0.5]).is_ok());
}

/// More phases than the build holds is a capacity error naming them, and
/// null pointers are named one by one.
#[test]
fn phases_past_the_capacity_and_null_pointers_are_named() {
    let mut memory = Memory::new(false);
    let p = common::zero_step(c"c0_dc0_dc1_ddc1", 0.0, CROC_COST_ACCELERATION);
    let phases = [common::contact_phase(&FOOT, 1); CROC_MAX_PHASES + 1];
    let many = CrocProblem {
        kind: CROC_KIND_TRANSITION,
        phases: phases.as_ptr(),
        phase_count: CROC_MAX_PHASES + 1,
        ..p
    };
    let durations = [0.5; CROC_MAX_PHASES + 1];
    assert_eq!(
        memory.solve_phases(&many, &durations).unwrap_err(),
        ("phases".into(), (CROC_MAX_PHASES + 1) as u32)
    );
    let mut out = std::mem::MaybeUninit::<CrocSolutionF64>::uninit();
    let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: null where named; every other pointer valid.
    let code = unsafe {
        croc_solve_f64(
            memory.solver,
            std::ptr::null(),
            durations.as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    assert_eq!(code, CrocError::NullPointer);
    // SAFETY: the call wrote `error`.
    let error = unsafe { error.assume_init() };
    // SAFETY: a NUL-terminated name.
    let name = unsafe { std::ffi::CStr::from_ptr(error.what.as_ptr()) };
    assert_eq!(name.to_str().unwrap(), "problem");
}

/// A struct pointer misaligned for its type is refused as a null one is,
/// named, and never read: the problem, the answer's `out`.
#[test]
fn misaligned_struct_pointers_are_refused_by_name() {
    let memory = Memory::new(false);
    let p = common::zero_step(c"c0_dc0_dc1_ddc1", 0.0, CROC_COST_ACCELERATION);
    let phases = [common::contact_phase(&FOOT, 1)];
    let p = CrocProblem {
        phases: phases.as_ptr(),
        phase_count: 1,
        ..p
    };
    let durations = [0.5];
    // Room for a problem and a solution one byte past an aligned address.
    let mut bytes =
        vec![0u8; 2 * size_of::<CrocProblemF64>() + 2 * size_of::<CrocSolutionF64>() + 64];
    let base = bytes.as_mut_ptr();
    let offset = base.align_offset(align_of::<CrocProblemF64>()) + 1;
    // SAFETY: `offset` is within `bytes` (its first 64 bytes reach any
    // alignment of a problem, plus one).
    let shifted = unsafe { base.add(offset) };
    // SAFETY: `shifted` has room for a problem in `bytes`; the copy is
    // bytewise (no alignment needed) from a valid problem.
    unsafe {
        std::ptr::copy_nonoverlapping(
            (&raw const p).cast::<u8>(),
            shifted,
            size_of::<CrocProblemF64>(),
        )
    };
    let mut out = std::mem::MaybeUninit::<CrocSolutionF64>::uninit();
    let name = |code: CrocError, error: &std::mem::MaybeUninit<CrocErrorInfo>| {
        assert_eq!(code, CrocError::NullPointer);
        // SAFETY: the call wrote `error`.
        let error = unsafe { error.assume_init_ref() };
        // SAFETY: its name is NUL-terminated.
        unsafe { std::ffi::CStr::from_ptr(error.what.as_ptr()) }
            .to_str()
            .unwrap()
            .to_string()
    };
    let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer valid but the misaligned problem, refused unread.
    let code = unsafe {
        croc_solve_f64(
            memory.solver,
            shifted.cast(),
            durations.as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    assert_eq!(name(code, &error), "problem");
    // The answer's `out`, misaligned: refused before anything is written.
    // SAFETY: within `bytes` (room for two problems and two solutions).
    let misaligned_out = unsafe { shifted.add(size_of::<CrocProblemF64>() + 8) };
    let misaligned_out = if (misaligned_out as usize) % align_of::<CrocSolutionF64>() == 0 {
        // SAFETY: one byte further, still within `bytes`.
        unsafe { misaligned_out.add(1) }
    } else {
        misaligned_out
    };
    // SAFETY: every pointer valid but `out`, refused unwritten.
    let code = unsafe {
        croc_solve_f64(
            memory.solver,
            &raw const p,
            durations.as_ptr(),
            misaligned_out.cast(),
            error.as_mut_ptr(),
        )
    };
    assert_eq!(name(code, &error), "out");
    drop(bytes);
}
