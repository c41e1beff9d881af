//! From the sympy derivation to Rust: the typed model of
//! `croc-kernel/curves.json`, its validation, and the emission of unrolled,
//! allocation-free kernel code generic over the float type.
//!
//! The pipeline is `derivation/derivate.py` (sympy, exact) ->
//! `curves.json` -> [`model::load`] (typed, validated) -> [`emit`] (tokens)
//! -> `croc-macros` (expanded inside croc-kernel). This crate is plain std
//! code so every step is unit-tested without a compiler and reused by the
//! `croc-codegen` command.

pub mod emit;
pub mod expr;
pub mod model;
pub mod python;

pub use model::{load, Derivation, ModelError, Variant};
