//! The library's capacities, fixed at build time: rows, rays, cone rows,
//! contacts, phases, candidates and certificate rows.

use croc_kernel::problem::{
    AngularWorkspace, Workspace, CERTIFICATE_REACH, MAX_CERTIFICATE_ROWS, MAX_PHASES,
};
use croc_kernel::MAX_CURVE_POINTS;

/// Rows a solver's workspace holds (the constraint rows of one problem).
pub const CROC_MAX_ROWS: usize = 2048;

/// Rows it holds for a variant with angular momentum (six unknowns, so
/// longer rows in the same memory).
pub const CROC_MAX_ANGULAR_ROWS: usize = 1024;

/// Rays a cone computation holds at once: the current ones and, during an
/// insertion, the new ones. (768: the double description now holds an
/// insertion's new rays before the old ones leave, 1.2 times as many at
/// its peak on average and at most 1.5 times on 400 random stances, and a
/// ray takes 92 bytes in f64 where it took 156, so the stances 512 rays
/// held before still fit, in less memory.)
pub const CROC_MAX_RAYS: usize = 768;

/// Rows of the wrench cone of one phase given by contacts.
pub const CROC_MAX_CONE_ROWS: usize = 192;

/// Contacts of one phase.
pub const CROC_MAX_CONTACTS: usize = 8;

/// Phases of a problem.
pub const CROC_MAX_PHASES: usize = 8;

/// Control points of a returned curve (its degree plus one, at most).
pub const CROC_MAX_CURVE_POINTS: usize = 7;

/// Duration candidates of one `croc_solve_best_*` / `croc_solve_first_feasible_*`.
pub const CROC_MAX_CANDIDATES: usize = 32;

/// Rows of an infeasibility certificate: one more than the unknowns.
pub const CROC_MAX_CERTIFICATE_ROWS: usize = 7;

/// Metres an infeasibility certificate must reach (`certificate_reach`).
pub const CROC_CERTIFICATE_REACH: f64 = 10.0;

// Written as literals for the header (cbindgen does not evaluate another
// crate's constants); the kernel's values, checked here.
const _: () = assert!(
    CROC_MAX_PHASES == MAX_PHASES
        && CROC_MAX_CURVE_POINTS == MAX_CURVE_POINTS
        && CROC_MAX_CERTIFICATE_ROWS == MAX_CERTIFICATE_ROWS
        && CROC_CERTIFICATE_REACH == CERTIFICATE_REACH
);

// Six unknowns take no more memory than three: a solver is one size.
const _: () = assert!(
    AngularWorkspace::<f32, CROC_MAX_ANGULAR_ROWS>::BYTES <= Workspace::<f32, CROC_MAX_ROWS>::BYTES
        && AngularWorkspace::<f64, CROC_MAX_ANGULAR_ROWS>::BYTES
            <= Workspace::<f64, CROC_MAX_ROWS>::BYTES
);
