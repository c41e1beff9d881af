//! The committed derivation output equals a fresh run of the derivation.
//!
//! Runs `derivation/derivate.py --check` with the pinned sympy, which this
//! test provisions itself (a virtual environment under `target/`, created
//! once), so it passes on a fresh machine with only Python 3 installed.

#[test]
fn committed_derivation_output_is_fresh() {
    let mut cmd = croc_codegen::python::derivation_command(&["--check"])
        .unwrap_or_else(|e| panic!("cannot run the derivation: {e}"));
    let out = cmd.output().expect("derivate.py could not be started");
    assert!(
        out.status.success(),
        "croc-kernel/curves.json or fixture.json is stale; run `cargo run -p croc-codegen-cli -- regenerate`\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
