//! A C library built for a firmware: one variant (`CROC_VARIANTS`), f32
//! only, cone rows given (`--no-default-features --features f32`). It
//! offers exactly that variant, refuses phases given by contacts, and
//! defines no f64 or angular-momentum entry point; what it offers works.

mod common;

use std::path::Path;
use std::process::Command;

/// The C side: the variant set, a refused contact phase, and a flight
/// phase solved on the ballistic arc from (0, 0, 1) at (1, 0, 3) m/s.
const PROGRAM: &str = r#"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "croc.h"

int main(void) {
    if (croc_variant_count() != 1) return 10;
    if (croc_variant_by_name("c0_dc0_c1_dc1") != 0) return 11;
    if (croc_variant_by_name("c0_dc0_dc1_ddc1") != -1) return 12;
    size_t bytes = croc_solver_bytes_f32(), align = croc_solver_align();
    void *memory = aligned_alloc(align, (bytes + align - 1) / align * align);
    CrocSolverF32 *solver = croc_solver_init_f32(memory, bytes);
    if (!solver) return 13;
    CrocContact_f32 foot = {0};
    foot.kind = CROC_CONTACT_POINT;
    foot.normal[2] = 1;
    foot.mu = 0.5f;
    CrocPhase_f32 phase = {0};
    phase.support = CROC_SUPPORT_CONTACTS;
    phase.contacts = &foot;
    phase.contact_count = 1;
    CrocProblem_f32 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81f;
    p.kind = CROC_KIND_TRANSITION;
    p.variant = 0;
    p.phases = &phase;
    p.phase_count = 1;
    p.start.c[2] = 1;
    p.start.dc[0] = 1;
    p.start.dc[2] = 3;
    const float t = 0.5f;
    p.goal.c[0] = t;
    p.goal.c[2] = 1 + 3 * t - 9.81f * t * t / 2;
    p.goal.dc[0] = 1;
    p.goal.dc[2] = 3 - 9.81f * t;
    p.max_iterations = croc_default_max_iterations();
    CrocSolution_f32 s;
    CrocErrorInfo error;
    if (croc_solve_f32(solver, &p, &t, &s, &error) != CROC_ERROR_BAD_CHOICE) return 14;
    if (strcmp(error.what, "support") != 0 || error.index != 0) return 15;
    phase.support = CROC_SUPPORT_FLIGHT;
    if (croc_solve_f32(solver, &p, &t, &s, &error) != CROC_ERROR_OK) return 16;
    if (s.status != CROC_STATUS_FEASIBLE) return 17;
    p.variant = 1;
    if (croc_solve_f32(solver, &p, &t, &s, &error) != CROC_ERROR_BAD_CHOICE) return 18;
    printf("%s\n", croc_status_name(CROC_STATUS_FEASIBLE));
    free(memory);
    return 0;
}
"#;

#[test]
fn a_library_of_one_variant_in_f32_from_given_rows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let target = common::in_target_dir("staticlib-one-variant");
    let status = Command::new(env!("CARGO"))
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("croc-ffi/staticlib/Cargo.toml"))
        .args(["--no-default-features", "--features", "f32", "--target-dir"])
        .arg(&target)
        .env("CROC_VARIANTS", "c0_dc0_dc1_c1")
        .status()
        .expect("cargo runs");
    assert!(
        status.success(),
        "building the one-variant libcroc.a failed"
    );
    let lib = target.join("release/libcroc.a");

    // Defined: the f32 entry points; not defined: what was left out.
    let nm = Command::new("nm")
        .args(["--defined-only", "--format=just-symbols"])
        .arg(&lib)
        .output()
        .expect("nm runs");
    let symbols = String::from_utf8_lossy(&nm.stdout);
    let defined = |name: &str| symbols.lines().any(|s| s == name);
    assert!(defined("croc_solve_f32") && defined("croc_solver_init_f32"));
    for absent in [
        "croc_solve_f64",
        "croc_solver_init_f64",
        "croc_solver_init_angular_f32",
    ] {
        assert!(!defined(absent), "{absent} is defined");
    }

    let source = target.join("one_variant.c");
    std::fs::write(&source, PROGRAM).unwrap();
    let exe = target.join("one-variant");
    common::compile_c(&source, &lib, &exe);
    let run = Command::new(&exe).output().expect("the program runs");
    assert!(
        run.status.success(),
        "the one-variant library answered wrong (exit code {:?}: see the program's checks)",
        run.status.code()
    );
}
