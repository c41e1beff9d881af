//! A C library built for a firmware: one variant (`CROC_VARIANTS`), f32
//! only, cone rows given (`--no-default-features --features f32`). It
//! offers exactly that variant, refuses phases given by contacts, and
//! defines no f64 or angular-momentum entry point; what it offers works.

use crate::common;
use std::path::Path;
use std::process::{Command, Stdio};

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
        // No input: cargo's probe of the compiler reads its standard input.
        .stdin(Stdio::null())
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

/// The C side of a library sized for the walking step: its memory declared
/// by the build's constants, the walking step solved from contacts, and
/// the capacities refused by name (a fourth phase; a cone past 64 rows).
const WALKING: &str = r#"
#include <stdio.h>
#include <string.h>
#include "croc.h"

#if CROC_MAX_ROWS != 512 || CROC_MAX_PHASES != 3 || CROC_MAX_CONE_ROWS != 64 || CROC_MAX_RAYS != 96
#error "croc_config.h does not hold the build's capacities"
#endif

static _Alignas(CROC_SOLVER_ALIGN) unsigned char memory[CROC_SOLVER_BYTES_F32];

static CrocContactF32 foot(float x, float y, float tilt) {
    CrocContactF32 c = {0};
    c.kind = CROC_CONTACT_RECTANGLE;
    c.position[0] = x;
    c.position[1] = y;
    c.normal[0] = tilt;
    c.normal[1] = tilt * y;
    c.normal[2] = 1;
    c.length = 0.2172f;
    c.width = 0.138f;
    c.mu = 0.5f;
    return c;
}

int main(void) {
    if (croc_solver_bytes_f32() != CROC_SOLVER_BYTES_F32) return 10;
    if (croc_solver_align() != CROC_SOLVER_ALIGN) return 11;
    if (croc_solver_init_f32(memory, sizeof memory - 1) != NULL) return 12;
    CrocSolverF32 *solver = croc_solver_init_f32(memory, sizeof memory);
    if (!solver) return 13;
    const CrocContactF32 feet[5] = {foot(0, 0.1f, 0), foot(0, -0.1f, 0), foot(0, 0.1f, 0),
                                    foot(0, 0.1f, 0), foot(0.3f, -0.1f, 0)};
    CrocPhaseF32 phases[4] = {{0}};
    const size_t first[4] = {0, 2, 3, 3}, count[4] = {2, 1, 2, 2};
    for (int i = 0; i < 4; i++) {
        phases[i].support = CROC_SUPPORT_CONTACTS;
        phases[i].contacts = feet + first[i];
        phases[i].contact_count = count[i];
    }
    CrocProblemF32 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81f;
    p.kind = CROC_KIND_TRANSITION;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_c1");
    p.phases = phases;
    p.phase_count = 3;
    p.start.c[2] = 0.8f;
    p.goal.c[0] = 0.15f;
    p.goal.c[2] = 0.8f;
    CrocSolutionF32 s;
    CrocErrorInfo error;
    const float step[4] = {0.6f, 0.6f, 0.6f, 0.6f};
    if (croc_solve_f32(solver, &p, step, &s, &error) != CROC_ERROR_OK) return 20;
    if (s.status != CROC_STATUS_FEASIBLE) return 21;
    printf("walking step %s, %u rows\n", croc_status_name(s.status), s.rows);
    p.phase_count = 4;
    if (croc_solve_f32(solver, &p, step, &s, &error) != CROC_ERROR_CAPACITY) return 30;
    if (strcmp(error.what, "phases") != 0 || error.index != 4) return 31;
    /* Four tilted feet: a cone past the build's 64 rows (or 96 rays). */
    const CrocContactF32 four[4] = {foot(0, 0.1f, 0.3f), foot(0, -0.1f, -0.2f),
                                    foot(0.3f, 0.2f, 0.1f), foot(0.3f, -0.2f, 0.25f)};
    phases[0].contacts = four;
    phases[0].contact_count = 4;
    p.phase_count = 3;
    if (croc_solve_f32(solver, &p, step, &s, &error) != CROC_ERROR_CAPACITY) return 40;
    if (strcmp(error.what, "cone_rows") != 0 && strcmp(error.what, "rays") != 0) return 41;
    printf("four feet: %s %s %u\n", croc_error_name(error.code), error.what, error.index);
    return 0;
}
"#;

/// A library built with the walking step's capacities (one variant, f32,
/// cones from contacts, 512 rows, 3 phases, 64 cone rows, 96 rays) needs
/// at most 40,000 bytes of solver memory (15,296 from given rows): what
/// its `croc_config.h` says, what `croc_solver_bytes_f32()` returns, and
/// what a C program declares statically to solve the walking step.
#[test]
fn a_library_sized_for_the_walking_step() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let target = common::in_target_dir("staticlib-walking");
    let status = Command::new(env!("CARGO"))
        // No input: cargo's probe of the compiler reads its standard input.
        .stdin(Stdio::null())
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("croc-ffi/staticlib/Cargo.toml"))
        .args(["--no-default-features", "--features", "f32,contacts"])
        .arg("--target-dir")
        .arg(&target)
        .env("CROC_VARIANTS", "c0_dc0_dc1_c1")
        .env("CROC_MAX_ROWS", "512")
        .env("CROC_MAX_PHASES", "3")
        .env("CROC_MAX_CONE_ROWS", "64")
        .env("CROC_MAX_RAYS", "96")
        .status()
        .expect("cargo runs");
    assert!(
        status.success(),
        "building the walking-step libcroc.a failed"
    );
    let lib = target.join("release/libcroc.a");
    let config = std::fs::read_to_string(target.join("release/croc_config.h")).unwrap();
    let constant = |name: &str| -> usize {
        let line = config
            .lines()
            .find(|l| l.starts_with(&format!("#define {name} ")))
            .unwrap_or_else(|| panic!("croc_config.h has no {name}"));
        line.rsplit(' ').next().unwrap().parse().unwrap()
    };
    let bytes = constant("CROC_SOLVER_BYTES_F32");
    assert!(bytes <= 40_000, "{bytes} bytes of solver memory");
    assert!(
        !config.contains("CROC_SOLVER_BYTES_F64"),
        "an f32 library has no f64 size"
    );
    let source = target.join("walking.c");
    std::fs::write(&source, WALKING).unwrap();
    let exe = target.join("walking");
    common::compile_c(&source, &lib, &exe);
    let run = Command::new(&exe).output().expect("the program runs");
    assert!(
        run.status.success(),
        "the walking-step library answered wrong (exit code {:?}: see the program's checks)\n{}",
        run.status.code(),
        String::from_utf8_lossy(&run.stdout)
    );
}

/// A capacity given out of its range fails the build, naming it.
#[test]
fn a_capacity_out_of_range_fails_the_build_by_name() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let target = common::in_target_dir("staticlib-bad-capacity");
    let out = Command::new(env!("CARGO"))
        // No input: cargo's probe of the compiler reads its standard input.
        .stdin(Stdio::null())
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(root.join("croc-ffi/staticlib/Cargo.toml"))
        .args(["--no-default-features", "--features", "f32", "--target-dir"])
        .arg(&target)
        .env("CROC_MAX_PHASES", "9")
        .output()
        .expect("cargo runs");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("CROC_MAX_PHASES=`9`: expected a whole number from 1 to 8"),
        "{stderr}"
    );
}
