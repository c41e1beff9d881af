croc_macros::curve_variants!(
    path = "curves.json",
    variants = [c0_dc0_c1, c0_dc0_jump, c0_c2]
);

fn main() {}
