//! The tiny dense optimisation the kernel solves: 3 (or 4, with a margin)
//! unknowns and hundreds to thousands of rows.

pub(crate) mod dense;
pub mod qp;

pub use qp::{solve_qp, Certificate, DenseRows, QpSettings, QpSolution, QpStatus, RowSet};
