//! The rest of the Rust API in C: a stance's cone alone (`croc_cone_*`),
//! which solves then take as rows, and the searches over duration
//! candidates (`croc_solve_best_*`, `croc_solve_first_feasible_*`),
//! checked against single solves through the same ABI.

use crate::common::{contact_phase, zero_step, Memory, FOOT};
use croc_ffi::*;
use croc_kernel::cone::{wrench_cone, ConeWorkspace, Contact, HalfSpaces, Orientation};

fn foot_at(y: f64) -> CrocContactF64 {
    CrocContact {
        position: [0.0, y, 0.0],
        ..FOOT
    }
}

/// The zero-step on one foot pushed at `speed` (acceleration cost).
fn capture(speed: f64) -> CrocProblemF64 {
    zero_step(c"c0_dc0_dc1_ddc1", speed, CROC_COST_ACCELERATION)
}

/// The cone of `feet` through `croc_cone_f64` into `capacity` rows.
fn c_cone(
    memory: &mut Memory,
    feet: &[CrocContactF64],
    capacity: usize,
) -> Result<Vec<[f64; 6]>, (CrocError, u32, String)> {
    let mut rows = vec![[0.0; 6]; capacity];
    let mut count = usize::MAX;
    let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer is valid for what it describes.
    let code = unsafe {
        croc_cone_f64(
            memory.solver,
            feet.as_ptr(),
            feet.len(),
            rows.as_mut_ptr(),
            capacity,
            &mut count,
            error.as_mut_ptr(),
        )
    };
    // SAFETY: the call fills the error in.
    let error = unsafe { error.assume_init() };
    if code != CrocError::Ok {
        // SAFETY: NUL-terminated.
        let what = unsafe { std::ffi::CStr::from_ptr(error.what.as_ptr()) };
        return Err((code, error.index, what.to_string_lossy().into_owned()));
    }
    rows.truncate(count);
    Ok(rows)
}

#[test]
fn a_cone_alone_is_the_kernels_and_serves_as_rows() {
    let mut memory = Memory::new(false);
    // Two feet, one ahead: the double description's path.
    let feet = [
        foot_at(0.1),
        CrocContact {
            position: [0.3, -0.1, 0.0],
            ..FOOT
        },
    ];
    let rows = c_cone(&mut memory, &feet, CROC_MAX_CONE_ROWS).unwrap();
    let mut rays: Box<ConeWorkspace<f64, CROC_MAX_RAYS>> = Box::default();
    let mut cone: Box<HalfSpaces<f64, CROC_MAX_CONE_ROWS>> = Box::default();
    let kernel_feet = feet.map(|f| Contact::Rectangle {
        center: f.position,
        orientation: Orientation::Normal(f.normal),
        length: f.length,
        width: f.width,
        mu: f.mu,
    });
    wrench_cone(&kernel_feet, &mut rays, &mut cone).unwrap();
    assert_eq!(rows.as_slice(), cone.rows());
    assert_eq!(rows.len(), 38);

    // Too small a buffer: the rows it needs, nothing half-written.
    assert_eq!(
        c_cone(&mut memory, &feet, 10).unwrap_err(),
        (CrocError::Capacity, 38, "rows".to_string())
    );
    // A bad contact is named as in a phase.
    let mut bad = feet;
    bad[1].mu = -1.0;
    let (code, _, what) = c_cone(&mut memory, &bad, CROC_MAX_CONE_ROWS).unwrap_err();
    assert_eq!(
        (code, what.as_str()),
        (CrocError::BadContact, "phases[0].contacts[1].mu")
    );

    // The rows as CROC_SUPPORT_CONE_ROWS answer as the contacts do.
    let one = c_cone(&mut memory, &[foot_at(0.0)], CROC_MAX_CONE_ROWS).unwrap();
    let zeros = vec![0.0; one.len()];
    let by_rows = CrocPhase {
        support: CROC_SUPPORT_CONE_ROWS,
        contacts: std::ptr::null(),
        contact_count: 0,
        cone_rows: one.as_ptr(),
        cone_rhs: zeros.as_ptr(),
        cone_count: one.len(),
        kinematic_rows: std::ptr::null(),
        kinematic_rhs: std::ptr::null(),
        kinematic_count: 0,
    };
    for speed in [0.1, 0.3, 1.0] {
        let from_contacts = memory.solve(&capture(speed), 1.0).unwrap();
        let p = CrocProblemF64 {
            phases: &by_rows,
            phase_count: 1,
            ..capture(speed)
        };
        let from_rows = memory.solve_phases(&p, &[1.0]).unwrap();
        assert_eq!(
            (from_rows.status, from_rows.y),
            (from_contacts.status, from_contacts.y),
            "{speed}"
        );
    }
}

#[test]
fn duration_searches_pick_as_single_solves_say() {
    let mut memory = Memory::new(false);
    let phase = contact_phase(&FOOT, 1);
    let candidates = [0.3, 0.5, 0.8, 1.2, 2.0];
    for speed in [0.1, 0.25, 0.3, 3.0] {
        let p = CrocProblemF64 {
            phases: &phase,
            phase_count: 1,
            ..capture(speed)
        };
        // Each candidate alone.
        let single: Vec<CrocSolutionF64> = candidates
            .iter()
            .map(|d| memory.solve_phases(&p, &[*d]).unwrap())
            .collect();
        let feasible = |s: &CrocSolutionF64| s.status == CROC_STATUS_FEASIBLE;
        let first = single.iter().position(feasible);
        let best = single
            .iter()
            .enumerate()
            .filter(|(_, s)| feasible(s))
            .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
            .map(|(i, _)| i);
        for (search, expected) in [("best", best), ("first", first)] {
            let (s, winner) = memory.search(&p, &candidates, search == "best").unwrap();
            let expected_i32 = expected.map_or(-1, |i| i as i32);
            assert_eq!(winner, expected_i32, "{search} at {speed} m/s");
            let reference = expected.map_or(single.last().unwrap(), |i| &single[i]);
            assert_eq!((s.status, s.y), (reference.status, reference.y), "{search}");
            // Warm, each candidate from the one before: the same winner and
            // verdict, the free point to rounding.
            let warm = CrocProblemF64 {
                warm_start: true,
                ..p
            };
            let (w, warm_winner) = memory.search(&warm, &candidates, search == "best").unwrap();
            assert_eq!(warm_winner, expected_i32, "warm {search} at {speed} m/s");
            assert_eq!(w.status, reference.status, "warm {search}");
            let apart = (0..3).map(|k| (w.y[k] - reference.y[k]).abs());
            assert!(apart.fold(0.0, f64::max) < 1e-9, "warm {search}: {:?}", w.y);
        }
    }
    // More candidates than the library takes: a counted error.
    let many = vec![1.0; CROC_MAX_CANDIDATES + 1];
    let p = CrocProblemF64 {
        phases: &phase,
        phase_count: 1,
        ..capture(0.1)
    };
    assert_eq!(
        memory.search(&p, &many, true).unwrap_err(),
        ("candidates".to_string(), CROC_MAX_CANDIDATES as u32 + 1)
    );
}

/// `rows_on_demand` through the C ABI: the same verdict and free point as
/// every row formed, fewer rows held, the others counted in
/// `deferred_rows`, and no margin.
#[test]
fn rows_on_demand_answer_as_every_row_does() {
    let mut memory = Memory::new(false);
    let phase = contact_phase(&FOOT, 1);
    for speed in [0.1, 0.25, 0.3, 3.0] {
        let p = CrocProblemF64 {
            phases: &phase,
            phase_count: 1,
            ..capture(speed)
        };
        let full = memory.solve_phases(&p, &[0.8]).unwrap();
        let lazy = CrocProblemF64 {
            rows_on_demand: true,
            ..p
        };
        let lazy = memory.solve_phases(&lazy, &[0.8]).unwrap();
        assert_eq!(lazy.status, full.status, "{speed} m/s");
        let apart = (0..3).map(|k| (lazy.y[k] - full.y[k]).abs());
        assert!(
            apart.fold(0.0, f64::max) < 1e-9,
            "{speed} m/s: {:?}",
            lazy.y
        );
        assert_eq!(full.deferred_rows, 0);
        assert!(lazy.deferred_rows > 0, "{speed} m/s");
        assert!(lazy.rows < full.rows, "{speed} m/s");
        assert!(!lazy.has_margin, "{speed} m/s");
    }
}

/// `CROC_COST_FREE_POINT` reaches the kernel's `Cost::FreePoint`: centred
/// on the start (the zero-step's reference point), it is the distance cost
/// to the bit; centred ahead of the foot, the free point moves towards it
/// and the cost is the squared distance to it.
#[test]
fn the_free_point_cost_is_the_distance_to_the_given_point() {
    let mut memory = Memory::new(false);
    let distance = memory
        .solve(&zero_step(c"c0_dc0_dc1_ddc1", 0.2, CROC_COST_DISTANCE), 1.0)
        .unwrap();
    assert_eq!(distance.status, CROC_STATUS_FEASIBLE);
    let at = |point: [f64; 3], memory: &mut Memory| {
        let p = CrocProblemF64 {
            free_point: point,
            ..zero_step(c"c0_dc0_dc1_ddc1", 0.2, CROC_COST_FREE_POINT)
        };
        let s = memory.solve(&p, 1.0).unwrap();
        assert_eq!(s.status, CROC_STATUS_FEASIBLE);
        s
    };
    let centred = at([0.0, 0.0, 0.8], &mut memory);
    assert_eq!((centred.y, centred.cost), (distance.y, distance.cost));
    let ahead = [0.3, 0.0, 0.8];
    let pulled = at(ahead, &mut memory);
    let squared: f64 = (0..3).map(|k| (pulled.y[k] - ahead[k]).powi(2)).sum();
    assert!(
        pulled.has_cost && (pulled.cost - squared).abs() <= 1e-12,
        "{} {squared}",
        pulled.cost
    );
    assert!(
        pulled.y[0] > distance.y[0] + 1e-3,
        "{:?} {:?}",
        pulled.y,
        distance.y
    );
}
