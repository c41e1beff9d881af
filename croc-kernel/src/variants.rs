//! The generated variants: one zero-sized type per constraint set, each
//! implementing [`CurveVariant`](crate::CurveVariant), and
//! [`VariantId`] to pick one at run time. Generated at build time from the
//! committed derivation (`croc-kernel/curves.json`) by
//! `croc_macros::curve_variants!`; `croc expand VARIANT` prints the code.

croc_macros::curve_variants!(path = "curves.json");
