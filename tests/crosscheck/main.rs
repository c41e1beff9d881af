//! The kernel's answers against independent computations: clarabel on the
//! same QPs and problems, f32 against f64, the shipped scenarios in f32,
//! and the kernel's curve evaluation against the verifier's. One module
//! per aspect.

mod curve;
mod f32_scenarios;
mod f32_verdicts;
mod f32_vs_f64;
mod problems;
mod qp;
