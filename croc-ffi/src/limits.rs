//! The library's capacities. Rows, phases, cone rows and rays are chosen
//! when it is built (`build.rs`: `CROC_MAX_ROWS`, `CROC_MAX_ANGULAR_ROWS`,
//! `CROC_MAX_PHASES`, `CROC_MAX_CONE_ROWS`, `CROC_MAX_RAYS`), with the
//! bytes a solver then needs; C reads them in `croc_config.h`. The rest
//! are fixed: contacts, curve points, candidates and certificate rows.

use croc_kernel::problem::{CERTIFICATE_REACH, MAX_CERTIFICATE_ROWS};
use croc_kernel::MAX_CURVE_POINTS;

include!(concat!(env!("OUT_DIR"), "/capacities.rs"));

/// Contacts of one phase.
pub const CROC_MAX_CONTACTS: usize = 8;

/// Control points of a returned curve (its degree plus one, at most).
pub const CROC_MAX_CURVE_POINTS: usize = 7;

/// Duration candidates of one `croc_solve_best_*` / `croc_solve_first_feasible_*`.
pub const CROC_MAX_CANDIDATES: usize = 32;

/// The largest iteration budget per QP a problem may ask for
/// (`CrocProblem*.max_iterations`, from 1; 0 asks for the default,
/// `croc_default_max_iterations()`). It bounds a call's work: see
/// croc-ffi/README.md, "Worst case".
pub const CROC_MAX_ITERATIONS: u32 = 10_000;

/// Rows of an infeasibility certificate: one more than the unknowns.
pub const CROC_MAX_CERTIFICATE_ROWS: usize = 7;

/// Metres an infeasibility certificate must reach (`certificate_reach`).
pub const CROC_CERTIFICATE_REACH: f64 = 10.0;

// Written as literals for the header (cbindgen does not evaluate another
// crate's constants); the kernel's values, checked here.
const _: () = assert!(
    CROC_MAX_PHASES <= croc_kernel::problem::MAX_PHASES
        && CROC_MAX_CURVE_POINTS == MAX_CURVE_POINTS
        && CROC_MAX_CERTIFICATE_ROWS == MAX_CERTIFICATE_ROWS
        && CROC_CERTIFICATE_REACH == CERTIFICATE_REACH
);
