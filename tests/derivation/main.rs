//! The derivation and the generated code: the committed sympy output is
//! what a fresh derivation gives, the generated Rust computes what sympy
//! and an independent numeric computation compute, and a new variant list
//! goes through the whole toolchain. One module per aspect.

mod coverage_snapshot;
mod new_variant;
mod numeric;
mod regeneration;
mod static_dispatch;
mod sympy;
mod variants;
