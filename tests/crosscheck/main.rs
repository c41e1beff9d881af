//! The kernel's answers against independent computations: clarabel on the
//! same QPs and problems, f32 against f64, the shipped scenarios in f32,
//! and how conservative the continuous formulation is. One module per
//! aspect.

mod f32_scenarios;
mod f32_verdicts;
mod f32_vs_f64;
mod problems;
mod qp;
