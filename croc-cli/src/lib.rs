//! The library behind the `croc` command: scenario files, running them
//! through the kernel, reports, plots, batches and the independent
//! verifier. The tests and the fuzz targets use it too.

pub mod batch;
pub mod plot;
pub mod report;
pub mod run;
pub mod scenario;
pub mod verify;
