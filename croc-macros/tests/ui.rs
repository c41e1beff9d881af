//! Compile-fail cases: every misuse of `curve_variants!` is a spanned
//! `compile_error!` naming what is wrong.
//!
//! trybuild builds the cases in a crate of its own, `tests/trybuild/croc-macros`
//! in the target directory (wherever `CARGO_TARGET_DIR` puts it), and `path`
//! is relative to the invoking crate: the cases that need the real
//! derivation output name it as `curves.json`, which this test copies from
//! the kernel into that crate's directory first.

use std::path::PathBuf;

#[test]
fn misuse_gives_spanned_errors() {
    // `CARGO_TARGET_TMPDIR` is `<target>/tmp`: trybuild's crate is
    // `<target>/tests/trybuild/<this crate>`.
    let target = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("the target directory")
        .to_path_buf();
    let project = target.join("tests/trybuild").join(env!("CARGO_PKG_NAME"));
    std::fs::create_dir_all(&project).expect("trybuild's directory");
    let curves = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../croc-kernel/curves.json");
    std::fs::copy(&curves, project.join("curves.json")).expect("the derivation output");
    let cases = trybuild::TestCases::new();
    cases.compile_fail("tests/ui/*.rs");
}
