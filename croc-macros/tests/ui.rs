//! Compile-fail cases: every misuse of `curve_variants!` is a spanned
//! `compile_error!` naming what is wrong.

#[test]
fn misuse_gives_spanned_errors() {
    let cases = trybuild::TestCases::new();
    cases.compile_fail("tests/ui/*.rs");
}
