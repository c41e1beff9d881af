croc_macros::curve_variants!(file = "derivation/curves.json");

fn main() {}
