//! What the examples share (not an example itself).

pub mod walking;
