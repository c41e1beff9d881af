//! Compile-fail cases: every misuse of `curve_variants!` is a spanned
//! `compile_error!` naming what is wrong.
//!
//! trybuild builds the cases in its own crate, `target/tests/trybuild/croc-macros`
//! (with the default target directory), and `path` is relative to the
//! invoking crate: the cases that need the real derivation output name it
//! as `../../../../croc-kernel/curves.json` from there.

#[test]
fn misuse_gives_spanned_errors() {
    let cases = trybuild::TestCases::new();
    cases.compile_fail("tests/ui/*.rs");
}
