//! A phase's contact wrench cone, for C.

use croc_kernel::Real;

use crate::error::{info, report, CrocError, CrocErrorInfo};
use crate::pointer;
use crate::problem::CrocContact;
#[cfg(feature = "f32")]
use crate::problem::CrocContactF32;
#[cfg(feature = "f64")]
use crate::problem::CrocContactF64;
use crate::solver::CrocSolver;
#[cfg(feature = "f32")]
use crate::solver::CrocSolverF32;
#[cfg(feature = "f64")]
use crate::solver::CrocSolverF64;

/// The contact wrench cone of `contact_count` contacts (at most
/// `CROC_MAX_CONTACTS`), as a solve computes it for a phase given by
/// contacts: its rows `H` of `H w <= 0`, six numbers each, on the total
/// wrench `w = (f, tau)` about the world origin, written to `rows`
/// (`capacity` rows) and their number to `row_count`. A planner computes
/// a stance's cone once and passes it as `CROC_SUPPORT_CONE_ROWS` to many
/// solves. Errors name the contacts as `phases[0].contacts[c]`; a cone of
/// more rows than `capacity` is `CROC_ERROR_CAPACITY` (`index`: the rows).
/// A stance that can push every way (hands braced on opposite walls, with
/// friction) has the cone of every wrench: no rows. A solve takes such a
/// phase from its contacts; as `CROC_SUPPORT_CONE_ROWS` zero rows are
/// refused (`"cone_count"`, a planner's likelier mistake). f32 has one
/// tolerance: near degeneracy (normals 1e-5 to 1e-3 rad apart, parallel
/// feet on a slope) its rows may admit wrenches up to 1.7e-1 of their
/// length that the contacts cannot make; `croc_cone_f64`'s rows rounded
/// to f32 stay within 3.0e-5 (docs/MATH.md section 3, "f32 cones").
///
/// Worst case, with P the contacts' points (a rectangle has 4), G = 4 P
/// their generators and rho the rays the double description holds (at
/// most `CROC_MAX_RAYS`; the bound holds up to 512, where a build's
/// incidence rows end; 0 for the closed form). In f64 a cone on which
/// some product of a ray and a generator falls between the two
/// tolerances is described twice (docs/MATH.md section 3), and the M7's
/// constants are fitted with such cones among the others. The constants are
/// croc-ffi/qemu/bounds', measured on QEMU in the harness image and checked
/// on 300 random stances in CI (croc-ffi/README.md, "Worst case"):
/// - M4F (f32): 36800 + 1280 P + 447 G rho instructions, stack 4568 B
/// - M7 (f64): 80700 + 1770 P + 748 G rho instructions, stack 7936 B
///
/// # Safety
/// `solver` comes from `croc_solver_init_f32`; `contacts` is valid for
/// `contact_count` contacts, `rows` for `capacity` rows, `row_count` for
/// one write; `error` is null or valid.
#[cfg(all(feature = "f32", feature = "contacts"))]
#[no_mangle]
pub unsafe extern "C" fn croc_cone_f32(
    solver: *mut CrocSolverF32,
    contacts: *const CrocContactF32,
    contact_count: usize,
    rows: *mut [f32; 6],
    capacity: usize,
    row_count: *mut usize,
    error: *mut CrocErrorInfo,
) -> CrocError {
    // SAFETY: the arguments go to `cone` unchanged, which asks what this
    // function's contract (`# Safety`, the header's) gives: a solver from
    // `croc_solver_init_f32` or null, `contacts` valid for `contact_count`
    // contacts, `rows` for `capacity` rows, `row_count` for one write, `error`
    // null or valid.
    unsafe {
        cone(
            solver,
            contacts,
            contact_count,
            rows,
            capacity,
            row_count,
            error,
        )
    }
}

/// `croc_cone_f32` in f64 (its worst case is there too).
///
/// # Safety
/// As for `croc_cone_f32`.
#[cfg(all(feature = "f64", feature = "contacts"))]
#[no_mangle]
pub unsafe extern "C" fn croc_cone_f64(
    solver: *mut CrocSolverF64,
    contacts: *const CrocContactF64,
    contact_count: usize,
    rows: *mut [f64; 6],
    capacity: usize,
    row_count: *mut usize,
    error: *mut CrocErrorInfo,
) -> CrocError {
    // SAFETY: the arguments go to `cone` unchanged, which asks what this
    // function's contract (as `croc_cone_f32`'s, the solver from
    // `croc_solver_init_f64`) gives.
    unsafe {
        cone(
            solver,
            contacts,
            contact_count,
            rows,
            capacity,
            row_count,
            error,
        )
    }
}

/// [`croc_cone_f32`] for either float type.
///
/// # Safety
/// As for `croc_cone_f32`.
#[cfg(feature = "contacts")]
pub(crate) unsafe fn cone<F: Real>(
    solver: *mut CrocSolver<F>,
    contacts: *const CrocContact<F>,
    contact_count: usize,
    rows: *mut [F; 6],
    capacity: usize,
    row_count: *mut usize,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let result = (|| {
        // SAFETY: `solver` is null (refused here) or, by the contract, one
        // that `croc_solver_init_*` laid out in memory the caller gives it
        // alone, so this is the only reference to it during the call.
        let solver = unsafe { pointer::write(solver) }
            .ok_or_else(|| info(CrocError::NullPointer, 0, "solver"))?;
        if !pointer::usable(row_count.cast_const()) {
            return Err(info(CrocError::NullPointer, 0, "row_count"));
        }
        // SAFETY: `contacts` is null or valid for `contact_count` contacts,
        // what `alone` needs: this function's contract, passed on.
        let computed = unsafe { solver.cones.alone(contacts, contact_count) }?;
        if computed.len() > capacity {
            return Err(info(CrocError::Capacity, computed.len(), "rows"));
        }
        if !computed.is_empty() && !pointer::usable(rows.cast_const()) {
            return Err(info(CrocError::NullPointer, 0, "rows"));
        }
        for (k, row) in computed.iter().enumerate() {
            // SAFETY: `rows` is valid for `capacity` rows (the contract),
            // non-null and aligned (checked above), and `k < computed.len()`,
            // which is at most `capacity` (checked above).
            unsafe { rows.add(k).write(*row) };
        }
        // SAFETY: `row_count` is non-null and aligned (checked first) and, by the contract,
        // valid for one write.
        unsafe { row_count.write(computed.len()) };
        Ok(())
    })();
    report(result, error)
}
