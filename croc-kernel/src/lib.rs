//! The CROC kernel: `#![no_std]`, no heap, no panics.
//!
//! - [`variants`] and [`curve`]: the curve variants generated from the sympy
//!   derivation (`croc-kernel/curves.json`, expanded by
//!   `croc_macros::curve_variants!`): for each set of boundary constraints,
//!   the CoM Bezier curve with one free control point `y` and the 6-D wrench
//!   curve `w(t) = W(t) y + s(t)` that makes the centroidal dynamics linear
//!   in `y` (Fernbach, Tonneau, Taix, IROS 2018; conventions in docs/MATH.md);
//! - [`cone`]: contact wrench cones from contacts;
//! - `convert` (feature `nalgebra`): nalgebra rotations, quaternions and
//!   vectors at the API boundary;
//! - [`problem`]: transition and capturability problems, assembled and solved;
//! - [`limits`]: the ranges of input accepted (beyond them: an error);
//! - [`solver`]: the dense dual active-set QP with its certificates.
//!
//! ```
//! use croc_kernel::{BoundaryConditions, CurveVariant, VariantId};
//! use croc_kernel::variants::C0Dc0Ddc0Ddc1Dc1C1;
//!
//! let bc = BoundaryConditions {
//!     c0: [0.0, 0.0, 0.8],
//!     c1: [0.2, 0.0, 0.8],
//!     duration: 1.2,
//!     ..Default::default()
//! };
//! let w = C0Dc0Ddc0Ddc1Dc1C1::wrench_points(&bc, &[0.0, 0.0, -9.81]);
//! assert_eq!(w.len(), 10); // degree 2n - 3 = 9
//! let same = VariantId::from_name("c0_dc0_ddc0_ddc1_dc1_c1").unwrap();
//! assert_eq!(same.wrench_points(&bc, &[0.0, 0.0, -9.81]), w);
//! ```

#![no_std]
// `missing_docs` and the SAFETY comments come from the workspace's
// `[lints]` (the root Cargo.toml). This stricter rule is the library's
// alone, kept here because a crate attribute reaches only this target, not
// its tests, examples and benches: the kernel's own code paths cannot panic, so
// none of them may unwrap, expect, index unchecked or give up. The same
// list stands in croc-kernel's and croc-ffi's lib.rs.
#![deny(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::unreachable,
    clippy::todo,
    clippy::unimplemented
)]

// Generated code names kernel items as `::croc_kernel::...`, also from inside this crate.
extern crate self as croc_kernel;

pub mod cone;
#[cfg(feature = "nalgebra")]
pub mod convert;
pub mod curve;
pub mod limits;

/// The formulation the kernel implements, in the project's own words:
/// `MATH.md`, shipped inside this crate (the repository links it as
/// `docs/MATH.md`). Every "docs/MATH.md section N" in these docs is a
/// section of this page.
#[doc = include_str!("../MATH.md")]
pub mod math {}

pub mod problem;
pub mod real;
pub mod solver;
pub mod variant;

pub mod variants;

pub use curve::{
    Affine, AffinePoint, AffineWrench, BoundaryConditions, ControlPoints, CurvePolynomial, Points,
    QuadraticCost, RatePoints, WrenchPoints, MAX_CURVE_POINTS, MAX_WRENCH_POINTS,
};
pub use real::Real;
pub use solver::{Settings, Status};
pub use variant::{Constraint, ConstraintSet, CurveVariant, Variant, VariantInfo};
pub use variants::{VariantId, MAX_DEGREE, MAX_WRENCH_DEGREE};
