//! Shared helpers of the cross-crate tests: seeded random inputs and an
//! independent, deliberately plain f64 implementation of Bezier curves and
//! of the wrench `w = [ddc; c x ddc + g x c]`, written from the definitions
//! (explicit Bernstein sums, finite differences of control points) so that
//! nothing here shares code with what it checks; test phases built from
//! contacts ([`stance`]) with every answer checked by the independent
//! verifier; rows rebuilt independently of the kernel ([`rows`]).

mod basics;
pub mod crosscheck;
pub mod exact;
pub mod fuzz;
pub mod on_target;
pub mod precision;
pub mod rows;
pub mod stance;

pub use basics::*;
pub use rows::{
    assert_certificate, certificate_holds, clarabel_margin, rebuild, rebuild_all,
    recheck_certificate, Rebuilt,
};
pub use stance::{
    assert_verified, foot, kernel_cone, kernel_phases, point, requirements, slid, verify_answer,
    TestPhase, TestSupport, FOOT,
};

/// The README's Rust snippets, compiled and run by `cargo test` as this
/// item's doctests, so that what a newcomer copies still builds.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeSnippets;

/// The Rust snippets of `docs/RUST.md` (the API tour), compiled and run.
#[cfg(doctest)]
#[doc = include_str!("../../docs/RUST.md")]
pub struct RustTourSnippets;

/// The Rust snippets of `docs/EMBEDDING.md` (firmware), compiled and run.
#[cfg(doctest)]
#[doc = include_str!("../../docs/EMBEDDING.md")]
pub struct EmbeddingSnippets;
