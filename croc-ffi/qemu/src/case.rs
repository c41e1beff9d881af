//! What a case is: a shipped scenario in the float type of the image, as
//! `src/cases.rs` (generated) writes it and both the kernel's and the C
//! ABI's runs read it.

use croc_kernel::cone::Contact;
use croc_kernel::problem::{Cost, Formulation, Kinematics, ProblemKind, State};

/// The float type of every case here: f32 (the Cortex-M4F image) or, with
/// the `f64` feature, f64 (the Cortex-M7 image, on its double-precision FPU).
#[cfg(not(feature = "f64"))]
pub type R = f32;
/// The float type of every case here (see above).
#[cfg(feature = "f64")]
pub type R = f64;

/// One phase of a case: contacts (none: flight) and optional kinematics.
pub struct CasePhase {
    /// The stance; empty in flight.
    pub contacts: &'static [Contact<'static, R>],
    /// `A c <= b`.
    pub kinematics: Option<Kinematics<'static, R>>,
}

/// A shipped scenario, as `src/cases.rs` (generated) writes it.
pub struct Case {
    /// The scenario's file name without `.toml`.
    pub name: &'static str,
    /// Robot mass.
    pub mass: R,
    /// Gravity.
    pub gravity: [R; 3],
    /// The question.
    pub kind: ProblemKind,
    /// Start state.
    pub start: State<R>,
    /// Goal state.
    pub goal: State<R>,
    /// What to minimise.
    pub cost: Cost<R>,
    /// How the curve becomes rows.
    pub formulation: Formulation<R>,
    /// Subtracted from each normalised dynamic row.
    pub margin: R,
    /// Componentwise velocity bound.
    pub max_velocity: Option<R>,
    /// Componentwise acceleration bound.
    pub max_acceleration: Option<R>,
    /// The phases.
    pub phases: &'static [CasePhase],
    /// The candidate durations, one per phase each.
    pub durations: &'static [&'static [R]],
}
