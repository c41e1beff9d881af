//! The committed C header is what cbindgen generates from the source now.
//! `CROC_UPDATE_HEADER=1 cargo test -p croc-ffi --test header` rewrites it.

use std::path::PathBuf;

#[test]
fn the_committed_header_is_up_to_date() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut generated = Vec::new();
    cbindgen::generate(&dir)
        .expect("cbindgen reads croc-ffi")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/croc.h");
    if std::env::var_os("CROC_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        let diff = similar::TextDiff::from_lines(committed.as_str(), generated.as_str())
            .unified_diff()
            .header("committed", "generated")
            .to_string();
        panic!(
            "{} is stale (CROC_UPDATE_HEADER=1 cargo test -p croc-ffi --test header rewrites it):\n{diff}",
            path.display()
        );
    }
}
