//! The row families, one module each: what a family's rows are, the rules
//! its inputs meet, and how many rows it adds. Each owns its validation
//! (called by `validate`), its row count from the problem's [`Shape`]
//! (called by `sizing`'s `rows_for`) and its rows (called by `assembly`,
//! through the [`Assembler`](super::rows::Assembler)). A new bound is a new
//! module here plus its three calls (docs/LAYOUT.md, "A bound").
//!
//! - `wrench`: each contact phase's wrench cone (or flight's `ddc = g`),
//!   and rows on demand;
//! - `kinematics`: each phase's `K c <= k`;
//! - `region`: the box the centre of mass stays in;
//! - `motion`: the speed and acceleration bounds;
//! - `angular`: the angular-momentum and angular-rate bounds.
//!
//! [`Shape`]: super::Shape

pub(super) mod angular;
pub(super) mod kinematics;
pub(super) mod motion;
pub(super) mod region;
pub(super) mod wrench;

pub(super) use wrench::{violated_rows, WrenchRows, WrenchScale, Wrenches};
