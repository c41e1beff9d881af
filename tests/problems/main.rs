//! Whole problems through the kernel's API: each problem kind and
//! formulation, the costs and bounds, bad input, solver settings, and the
//! inputs the fuzz targets and the Cortex-M4F image replay. One module per
//! aspect; the comparisons with other solvers are in `crosscheck`.

mod adaptive;
mod angular_momentum;
mod boundary;
mod flight;
mod fuzz_regressions;
mod inputs;
mod margin;
mod nalgebra;
mod on_demand;
mod on_target_cases;
mod one_step;
mod settings;
mod subdivisions;
mod transition;
mod warm_start;
mod zero_step;
