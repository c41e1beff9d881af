//! The kernel's answers against independent computations: clarabel on the
//! same QPs and problems, f32 against f64, the shipped scenarios in f32,
//! the kernel's curve evaluation against the verifier's, and the
//! workspace's module graph against circles. One module per aspect.

mod curve;
mod f32_scenarios;
mod f32_verdicts;
mod f32_vs_f64;
mod imports;
mod problems;
mod qp;
