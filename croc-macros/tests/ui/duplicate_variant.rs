croc_macros::curve_variants!(path = "../../../../croc-kernel/curves.json", variants = [c0_c1, c0_c1]);

fn main() {}
