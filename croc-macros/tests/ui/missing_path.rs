croc_macros::curve_variants!(variants = [c0_c1]);

fn main() {}
