//! The tiny dense optimisation the kernel solves: 3 unknowns (4 for the
//! robust margin, 6 with angular momentum) and hundreds to thousands of
//! rows.
//!
//! One method serves every problem: the dual active-set QP of [`qp`].
//! Feasibility is solved as the QP "nearest feasible `y` to a reference
//! point", which is exact for the yes/no question (the QP is feasible iff
//! the LP is), gives a unique, deterministic answer, and returns the same
//! Farkas certificate when infeasible. The robust-margin LP in `(y, t)` is
//! solved as a slightly regularised QP by the same routine and then
//! polished to the exact vertex of its active set. A separate Seidel-type
//! LP would add a second code path, randomisation (or a worse worst case)
//! and no certificate of its own.

mod certificate;
pub(crate) mod dense;
pub mod qp;
mod rowset;
mod settings;

pub use certificate::{reach, Certificate, Combination};
pub use qp::{solve_qp, solve_qp_from, QpSolution};
pub(crate) use rowset::scan_columns;
pub use rowset::{DenseRows, RowSet, Scan};
pub use settings::{Settings, Status};
