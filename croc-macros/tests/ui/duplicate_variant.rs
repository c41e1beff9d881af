croc_macros::curve_variants!(path = "curves.json", variants = [c0_c1, c0_c1]);

fn main() {}
