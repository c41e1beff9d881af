/* Calling CROC from C: a walking step (double support, single support on
 * the left foot, double support with the right foot 0.3 m ahead) as a
 * transition, and 0-step captures at 0.1 and 3 m/s, in f64 and in f32,
 * with the solvers in memory this program provides: the f32 one static,
 * sized by the build's constants, as a firmware declares it.
 *
 *     cargo build --release --manifest-path croc-ffi/staticlib/Cargo.toml \
 *         --target-dir target/staticlib
 *     cc -I croc-ffi/include -I target/staticlib/release croc-ffi/c/example.c \
 *         target/staticlib/release/libcroc.a -lm -o example && ./example
 *
 * (croc.h includes croc_config.h, which the build writes beside libcroc.a.)
 *
 * Prints one line per answer, `name precision status y0 y1 y2`, which
 * croc-ffi/tests/c_example.rs compares with the Rust kernel's answers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "croc.h"

/* Memory for the f32 solver, as firmware reserves it: static, its size
 * and alignment the build's (croc_config.h). */
static _Alignas(CROC_SOLVER_ALIGN) unsigned char memory_f32[CROC_SOLVER_BYTES_F32];

/* Memory for the f64 solver from the heap, as a program that learns the
 * size at run time reserves it. */
static void *reserve(size_t bytes) {
    size_t align = croc_solver_align();
    return aligned_alloc(align, (bytes + align - 1) / align * align);
}


/* ---- f64 ------------------------------------------------------------ */

static CrocContact_f64 foot_f64(double x, double y) {
    CrocContact_f64 c = {0};
    c.kind = CROC_CONTACT_RECTANGLE;
    c.position[0] = x;
    c.position[1] = y;
    c.normal[2] = 1;
    c.length = 0.2172;
    c.width = 0.138;
    c.mu = 0.5;
    return c;
}

static int run_f64(void) {
    size_t bytes = croc_solver_bytes_f64();
    void *memory = reserve(bytes);
    CrocSolverF64 *solver = croc_solver_init_f64(memory, bytes);
    if (!solver) return 1;

    const CrocContact_f64 feet[5] = {foot_f64(0, 0.1), foot_f64(0, -0.1), foot_f64(0, 0.1),
                                     foot_f64(0, 0.1), foot_f64(0.3, -0.1)};
    CrocPhase_f64 phases[3] = {{0}};
    const size_t first[3] = {0, 2, 3}, count[3] = {2, 1, 2};
    for (int i = 0; i < 3; i++) {
        phases[i].support = CROC_SUPPORT_CONTACTS;
        phases[i].contacts = feet + first[i];
        phases[i].contact_count = count[i];
    }
    CrocProblem_f64 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81;
    p.kind = CROC_KIND_TRANSITION;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_c1");
    p.phases = phases;
    p.phase_count = 3;
    p.start.c[2] = 0.8;
    p.goal.c[0] = 0.15;
    p.goal.c[2] = 0.8;
    p.formulation = CROC_FORMULATION_CONTINUOUS;
    p.cost = CROC_COST_ACCELERATION;
    p.max_iterations = croc_default_max_iterations();

    CrocSolution_f64 s;
    CrocErrorInfo error;
    const double step[3] = {0.6, 0.6, 0.6};
    if (croc_solve_f64(solver, &p, step, &s, &error) != CROC_ERROR_OK) {
        fprintf(stderr, "walking step: error %d (%s)\n", (int)error.code, error.what);
        return 1;
    }
    printf("walking_step f64 %s %.17g %.17g %.17g\n", croc_status_name(s.status), s.y[0], s.y[1],
           s.y[2]);

    /* The same step with the wrench elevated by two degrees, then refined
     * adaptively (at most the solver's rows, 16 rounds). */
    p.formulation = CROC_FORMULATION_ELEVATED;
    p.elevation = 2;
    if (croc_solve_f64(solver, &p, step, &s, &error) != CROC_ERROR_OK) return 1;
    printf("walking_step_elevated f64 %s %.17g %.17g %.17g\n", croc_status_name(s.status), s.y[0],
           s.y[1], s.y[2]);
    p.formulation = CROC_FORMULATION_ADAPTIVE;
    p.max_rows = 0;
    p.max_rounds = 16;
    if (croc_solve_f64(solver, &p, step, &s, &error) != CROC_ERROR_OK) return 1;
    printf("walking_step_adaptive f64 %s %.17g %.17g %.17g\n", croc_status_name(s.status), s.y[0],
           s.y[1], s.y[2]);
    printf("#   %u round(s), %u piece(s)\n", s.rounds, s.pieces);
    p.formulation = CROC_FORMULATION_CONTINUOUS;

    /* 0-step capture on the first double support. */
    p.kind = CROC_KIND_ZERO_STEP;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1");
    p.phase_count = 1;
    const double one[1] = {1.0};
    const double speeds[2] = {0.1, 3.0};
    const char *names[2] = {"capture_slow", "capture_fast"};
    for (int k = 0; k < 2; k++) {
        p.start.dc[0] = speeds[k];
        if (croc_solve_f64(solver, &p, one, &s, &error) != CROC_ERROR_OK) return 1;
        printf("%s f64 %s %.17g %.17g %.17g\n", names[k], croc_status_name(s.status), s.y[0],
               s.y[1], s.y[2]);
        if (s.status == CROC_STATUS_INFEASIBLE)
            printf("#   certificate: %u rows, gap %g\n", s.certificate_len, s.certificate_gap);
    }

    /* On the single support, pushed at 0.35 m/s: captured only by also
     * swinging the upper body, with the angular momentum about the CoM
     * part of the curve (L(0) = start.l, L(T) = 0), its rate weighed
     * against the CoM's acceleration. The solver's memory is laid out
     * again, for six unknowns. */
    solver = croc_solver_init_angular_f64(memory, bytes);
    if (!solver) return 1;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1_l0_l1");
    p.phases = phases + 1;
    p.start.c[1] = 0.1;
    p.start.dc[0] = 0.35;
    p.cost = CROC_COST_EFFORT;
    p.angular_weight = 1;
    if (croc_solve_f64(solver, &p, one, &s, &error) != CROC_ERROR_OK) return 1;
    printf("capture_angular f64 %s %.17g %.17g %.17g\n", croc_status_name(s.status), s.y[0],
           s.y[1], s.y[2]);
    if (s.has_angular)
        printf("#   L(T/2) control point z = (%g, %g, %g) kg m^2/s\n", s.angular[1][0],
               s.angular[1][1], s.angular[1][2]);

    /* A bad input is an error code naming the field, not a crash. */
    p.mass = -1;
    if (croc_solve_f64(solver, &p, one, &s, &error) != CROC_ERROR_OUT_OF_RANGE ||
        strcmp(error.what, "mass") != 0) {
        fprintf(stderr, "a negative mass was not refused\n");
        return 1;
    }
    free(memory);
    return 0;
}

/* ---- f32: the 0-step capture, on rows computed once ----------------- */

static int run_f32(void) {
    CrocSolverF32 *solver = croc_solver_init_f32(memory_f32, sizeof memory_f32);
    if (!solver) return 1;

    CrocContact_f32 feet[2] = {{0}};
    for (int i = 0; i < 2; i++) {
        feet[i].kind = CROC_CONTACT_RECTANGLE;
        feet[i].position[1] = i == 0 ? 0.1f : -0.1f;
        feet[i].normal[2] = 1;
        feet[i].length = 0.2172f;
        feet[i].width = 0.138f;
        feet[i].mu = 0.5f;
    }
    CrocPhase_f32 phase = {0};
    phase.support = CROC_SUPPORT_CONTACTS;
    phase.contacts = feet;
    phase.contact_count = 2;
    CrocProblem_f32 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81f;
    p.kind = CROC_KIND_ZERO_STEP;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1");
    p.phases = &phase;
    p.phase_count = 1;
    p.start.c[2] = 0.8f;
    p.formulation = CROC_FORMULATION_CONTINUOUS;
    p.cost = CROC_COST_ACCELERATION;
    p.max_iterations = croc_default_max_iterations();

    CrocSolution_f32 s;
    CrocErrorInfo error;
    const float one[1] = {1.0f};
    const float speeds[2] = {0.1f, 3.0f};
    const char *names[2] = {"capture_slow", "capture_fast"};
    for (int k = 0; k < 2; k++) {
        p.start.dc[0] = speeds[k];
        if (croc_solve_f32(solver, &p, one, &s, &error) != CROC_ERROR_OK) {
            fprintf(stderr, "%s: error %d (%s)\n", names[k], (int)error.code, error.what);
            return 1;
        }
        printf("%s f32 %s %.9g %.9g %.9g\n", names[k], croc_status_name(s.status), s.y[0], s.y[1],
               s.y[2]);
    }
    return 0;
}

int main(void) {
    printf("# croc %s: %zu bytes per f32 solver, %zu per f64 solver, %u variants\n",
           croc_version(), croc_solver_bytes_f32(), croc_solver_bytes_f64(),
           croc_variant_count());
    return run_f64() || run_f32();
}
