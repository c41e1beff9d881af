croc_macros::curve_variants!(file = "curves.json");

fn main() {}
