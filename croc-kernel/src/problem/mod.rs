//! The CROC problems: transition, 0-step and 1-step capturability, in the
//! continuous (conservative) or discretized formulation, assembled into
//! `E y <= e` and solved by the dual active-set QP.
//!
//! Everything lives in a caller-provided [`Workspace`] whose row capacity is
//! a const generic: no heap, and running out of rows is an error value. A
//! variant with angular momentum (docs/MATH.md section 9) adds the middle
//! point `z` of `L(t)` to the unknowns, `x = (y, z)`, and solves in an
//! [`AngularWorkspace`] (six columns).
//!
//! - `definition`: the problem: phases, states, kind, formulation, cost;
//! - `error`: [`ProblemError`], each bad input a typed value;
//! - `field`: [`Field`], the input an error names, as a typed path;
//! - `answer`: the [`Solution`] and its certificate;
//! - `check`: the checks an input is put through (finite, in range);
//! - `shape`: what decides a problem's rows ([`Shape`]), the points a
//!   phase's rows are taken at;
//! - `plan`: the pieces a continuous formulation constrains;
//! - `layout`: where a formulation takes its rows (pieces, samples);
//! - `rows`: a row stored normalised, or dropped when independent of `y`;
//! - `family`: the row families, one module each (wrench, kinematics,
//!   region, speed and acceleration, angular momentum), each with its
//!   validation, its row count and its rows;
//! - `validate`: input checks, each failure a [`ProblemError`];
//! - `sizing`: how many rows a problem's shape can assemble (`rows_for`);
//! - `assembly`: the rows of a layout, from the curve, family by family;
//! - `workspace`: the caller's storage for rows, curves and the answer;
//! - `cost`: the cost as the QP's objective;
//! - `margin`: the robust margin, measured and maximised;
//! - `certificate`: certificates of infeasibility, recomputed on the rows;
//! - `round`: one round, rows assembled and solved, the answer written;
//! - `refine`: the adaptive formulation's rounds of refinement;
//! - `solve`: the entry points and the searches over durations;
//! - `stance`: phases from contacts, their cones from a cone cache.
//!
//! Imports go one way, down this list's pipeline: `solve` calls `refine`
//! and `round`, `refine` calls `round`, `round` calls `assembly`, `cost`,
//! `margin` and `certificate`; `validate`, `sizing` and `assembly` call
//! each row family; none calls back.

mod answer;
mod assembly;
mod certificate;
mod check;
mod cost;
mod definition;
mod error;
mod family;
mod field;
mod layout;
mod margin;
mod plan;
mod refine;
mod round;
mod rows;
mod shape;
mod sizing;
mod solve;
mod stance;
mod validate;
mod workspace;

pub use crate::solver::{Settings, Status};
pub(crate) use answer::{curve_piece, Present};
pub use answer::{
    ActiveRows, CurvePiece, Infeasibility, Refinement, RowKind, RowOrigin, Solution,
    CERTIFICATE_REACH, MAX_ACTIVE, MAX_CERTIFICATE_ROWS,
};
pub use definition::{
    Cost, Formulation, Kinematics, Phase, Problem, ProblemKind, Region, State, Support, WrenchCone,
    MAX_ELEVATION, MAX_PHASES, MAX_SUBDIVISIONS,
};
pub use error::{ProblemError, Reason};
pub use field::{Field, StatePart};
pub use plan::{Piece, Plan, MAX_LEVEL, MAX_PIECES};
pub use shape::{PhaseShape, Sampling, Shape};
pub use sizing::{rows_for, rows_needed};
pub use solve::{solve, solve_best, solve_first_feasible};
pub use stance::{CachedPhases, Stance};
pub use workspace::{workspace_bytes, AngularWorkspace, Workspace};
