// The file exists in the workspace, but not in this crate's directory: it
// is not found (no search upwards picks up a file outside the crate).
croc_macros::curve_variants!(path = "croc-kernel/curves.json");

fn main() {}
