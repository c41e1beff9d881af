croc_macros::curve_variants!(path = "derivation/no_such_file.json");

fn main() {}
