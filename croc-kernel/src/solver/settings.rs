//! What a solve is told (its [`Settings`]: iteration budget, tolerance)
//! and how it ended (its [`Status`]), shared by the QP and every problem.

use crate::real::Real;

/// How a solve ended: the one status a caller reads, from the QP as from
/// a whole problem.
///
/// [`Status::NumericalError`] comes first, so that "no verdict" is the
/// value zero: an answer that was never written (an empty
/// [`crate::problem::Workspace`]) says so, and a workspace built by its
/// `const fn new` is all zero bytes, which puts a `static` one in `.bss`
/// rather than in `.data` copied from flash at start-up. The C ABI numbers
/// statuses itself (`croc-ffi`), not by this order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(C)]
pub enum Status {
    /// Breakdown (a non-finite value, a dependent active set): no verdict.
    NumericalError,
    /// A point satisfying every row to the tolerance (for a problem: a
    /// feasible curve, optimal for its cost).
    Feasible,
    /// No point satisfies the rows; a certificate (a Farkas combination of
    /// at most `N + 1` rows) proves it.
    Infeasible,
    /// [`Settings::max_iterations`] ran out first: no verdict.
    IterationLimit,
    /// Only from [`crate::problem::Formulation::Adaptive`]: its budget ran
    /// out with the curve feasible at the samples (necessary conditions)
    /// but not yet proved at every time (sufficient ones): no verdict,
    /// the sampled answer returned.
    Undecided,
}

impl Status {
    /// Every status, in the order the C ABI (`CROC_STATUS_*`) and Python's
    /// result sets (`Solutions.status_codes`) number them.
    pub const ALL: [Status; 5] = [
        Status::Feasible,
        Status::Infeasible,
        Status::IterationLimit,
        Status::NumericalError,
        Status::Undecided,
    ];

    /// The status as a word (`"feasible"`, `"iteration_limit"`, ...): what
    /// the command, the JSON output, Python and C (`croc_status_name`) say.
    pub const fn name(self) -> &'static str {
        match core::str::from_utf8(self.c_name().to_bytes()) {
            Ok(name) => name,
            Err(_) => "",
        }
    }

    /// [`Self::name`], NUL-terminated (for C).
    pub const fn c_name(self) -> &'static core::ffi::CStr {
        match self {
            Status::NumericalError => c"numerical_error",
            Status::Feasible => c"feasible",
            Status::Infeasible => c"infeasible",
            Status::IterationLimit => c"iteration_limit",
            Status::Undecided => c"undecided",
        }
    }
}

/// Writes [`Status::name`], so that a status formats as the word the
/// command, Python and C print (`format!("{}", status)` is `"feasible"`),
/// padded and aligned as the format asks.
impl core::fmt::Display for Status {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(self.name())
    }
}

/// Solver settings, given per call (a problem carries them in
/// `Problem::settings`).
///
/// # Worst-case work
///
/// One iteration of the active-set method adds or drops one row. Each add
/// scans every row once for the most violated (`m (2N + 1)` flops for `m`
/// rows of `N` unknowns), and each iteration solves in the active set
/// (modified Gram-Schmidt, at most `N` rows: under `4 N^3` flops). So one
/// QP costs at most `max_iterations (m (2N + 1) + 4 N^3)` flops plus
/// `O(N^3)` set-up, with `N = 3` (curve), `4` (robust margin) or `6` (angular momentum), and no
/// allocation. A problem solve runs one QP, and with
/// `Cost::RobustMargin` up to nine more (the recession test with `N = 3`
/// and at most eight proximal steps of the margin LP with `N = 4`, usually
/// two or three): at most `10 max_iterations` iterations in all,
/// `Solution::iterations` reporting how many were used. The assembly
/// before it is linear in the rows it produces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings<F> {
    /// Hard cap on active-set steps (adds and drops) per QP. Reaching it
    /// ends the solve with [`Status::IterationLimit`].
    pub max_iterations: usize,
    /// A row counts as satisfied when `n_j^T x - b_j <= tolerance` (rows are
    /// normalised, so this is a distance in the unknowns' units, metres for
    /// a problem). A certificate must reach a gap below `-tolerance`.
    pub tolerance: F,
    /// Start from the rows active at the workspace's last answer
    /// (`Workspace::active`, or what `Workspace::warm_start` put there):
    /// in a search over durations each candidate from the one before, in
    /// a planner's run each problem from its neighbour. The active-set
    /// method then takes those rows first, each while it is violated, and
    /// passes over every row only once they are spent, so a near-identical
    /// problem costs one or two passes instead of one per row added. The
    /// verdict and the free point are the cold start's, to rounding (not
    /// to the bit: the rows are added in another order). The adaptive
    /// formulation starts cold (its rounds lay their rows out anew), but
    /// leaves its active rows for the next solve. Off by default.
    pub warm_start: bool,
    /// Form the contact-wrench rows on demand (docs/MATH.md section 7):
    /// the other families' rows are formed as always, the QP solved on
    /// them, and each wrench row is checked at the QP's point through the
    /// wrench curve (six multiply-adds a row, no norm); only the rows that
    /// point violates beyond the tolerance are formed, normalised and
    /// stored, and the QP solved again, until none is. The verdict, the
    /// free point (to rounding) and every certificate are the full
    /// assembly's; the workspace then holds only the rows formed
    /// ([`Solution::deferred_rows`](crate::problem::Solution::deferred_rows)
    /// counts the others), and the answer has no
    /// [`Solution::margin`](crate::problem::Solution::margin) (the smallest
    /// slack of rows never formed is not known). Applies only when the
    /// margin is not asked for: with [`Cost::RobustMargin`](crate::problem::Cost::RobustMargin)
    /// or a margin requirement every row is formed. Off by default.
    pub rows_on_demand: bool,
}

impl<F: Real> Settings<F> {
    /// 200 iterations, tolerance `sqrt(eps) / 10` (1.5e-9 in f64, 3.5e-5 in
    /// f32), a cold start.
    pub const fn new() -> Self {
        Settings {
            max_iterations: 200,
            tolerance: F::TOLERANCE,
            warm_start: false,
            rows_on_demand: false,
        }
    }
}

impl<F: Real> Default for Settings<F> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::format;

    use super::Status;

    /// `Status::ALL` holds every status once: a status added to the enum
    /// fails to compile here until it is given its place in the list.
    #[test]
    fn every_status_is_listed_once() {
        let place = |s: Status| match s {
            Status::Feasible => 0,
            Status::Infeasible => 1,
            Status::IterationLimit => 2,
            Status::NumericalError => 3,
            Status::Undecided => 4,
        };
        for (k, s) in Status::ALL.iter().enumerate() {
            assert_eq!(place(*s), k, "{s:?}");
        }
    }

    #[test]
    fn a_status_displays_as_its_name() {
        for status in Status::ALL {
            assert_eq!(format!("{status}"), status.name());
        }
        assert_eq!(format!("{}", Status::IterationLimit), "iteration_limit");
        // The format's width and alignment apply, as for a `str`.
        assert_eq!(format!("[{:>10}]", Status::Feasible), "[  feasible]");
    }
}
