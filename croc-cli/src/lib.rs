//! The library behind the `croc` command: scenario files, running them
//! through the kernel, reports, plots, batches and the independent
//! verifier. The tests, the fuzz targets and croc-py use it too.
//!
//! The feature `command` (on by default) adds what only the command needs:
//! its argument parser, its progress bar, its SVG plots and the code
//! generator behind `croc derive` / `croc expand`. croc-py builds without it.

pub mod batch;
pub mod capacity;
pub mod durations;
#[cfg(feature = "command")]
pub mod output;
#[cfg(feature = "command")]
pub mod plot;
pub mod report;
pub mod run;
pub mod scenario;
pub mod verify;
