//! How a solve ended, as C codes (`CROC_STATUS_*`), and their names.

use core::ffi::c_char;

use croc_kernel::problem::Status;

/// `CrocSolution*.status`: a feasible curve, optimal for its cost.
pub const CROC_STATUS_FEASIBLE: u32 = 0;

/// `CrocSolution*.status`: no curve exists; the certificate proves it.
pub const CROC_STATUS_INFEASIBLE: u32 = 1;

/// `CrocSolution*.status`: the iteration budget ran out first (no verdict).
pub const CROC_STATUS_ITERATION_LIMIT: u32 = 2;

/// `CrocSolution*.status`: numerical breakdown (no verdict).
pub const CROC_STATUS_NUMERICAL_ERROR: u32 = 3;

/// `CrocSolution*.status`: `CROC_FORMULATION_ADAPTIVE` ran out of budget
/// with the curve feasible at the samples but not yet proved (no verdict).
pub const CROC_STATUS_UNDECIDED: u32 = 4;

/// The C ABI's number of a status (`CROC_STATUS_*`).
pub fn status_code(status: Status) -> u32 {
    match status {
        Status::Feasible => CROC_STATUS_FEASIBLE,
        Status::Infeasible => CROC_STATUS_INFEASIBLE,
        Status::IterationLimit => CROC_STATUS_ITERATION_LIMIT,
        Status::NumericalError => CROC_STATUS_NUMERICAL_ERROR,
        Status::Undecided => CROC_STATUS_UNDECIDED,
    }
}

/// The word for a `CROC_STATUS_*` number (`"feasible"`, `"infeasible"`,
/// `"iteration_limit"`, `"numerical_error"`, `"undecided"`: the words of
/// the `croc` command and its JSON), NUL-terminated and static; `"unknown"`
/// for any other number.
#[no_mangle]
pub extern "C" fn croc_status_name(status: u32) -> *const c_char {
    let name = match Status::ALL.iter().find(|s| status_code(**s) == status) {
        Some(s) => s.c_name(),
        None => c"unknown",
    };
    name.as_ptr()
}
