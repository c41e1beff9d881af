//! The cases the Cortex-M4F image runs (`croc-ffi/qemu/src/cases.rs`) are
//! the shipped scenarios as they are now: regenerated here and compared
//! with the committed file, which `CROC_UPDATE_SNAPSHOTS=1` rewrites.

use croc_tests::on_target::{render, PATH};

#[test]
fn committed_target_cases_are_fresh() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let fresh = render(&root).unwrap_or_else(|e| panic!("cannot write the cases: {e}"));
    let path = root.join(PATH);
    if std::env::var_os("CROC_UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, &fresh).expect("cannot write the cases");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let diff = similar::TextDiff::from_lines(&committed, &fresh);
        panic!(
            "{PATH} is stale; rewrite it with `CROC_UPDATE_SNAPSHOTS=1 cargo test -p croc-tests --test problems -- on_target_cases`\n{}",
            diff.unified_diff().header("committed", "fresh")
        );
    }
}
