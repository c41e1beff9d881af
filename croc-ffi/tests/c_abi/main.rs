//! The C ABI's tests, one binary with a module an area (one link of the
//! kernel instead of seven): the answers against the Rust API's, the error
//! codes, the names, the header, the C programs, the build options.

mod common;

mod angular;
mod build_options;
mod c_example;
mod errors;
mod header;
mod names;
mod search;
