//! The command's workspace capacities: what a runner holds, and so the
//! most rows a scenario may ask for (`max_rows` of adaptive refinement).

/// Rows the command's workspace holds.
pub const MAX_ROWS: usize = 32_768;

/// Rows the workspace of the variants with angular momentum holds (six
/// columns: a megabyte).
pub const MAX_ANGULAR_ROWS: usize = 16_384;
