/* A C firmware calling CROC through croc.h: a 50 kg robot on rectangular
 * feet (0.2172 m x 0.138 m, friction 0.5), every buffer static, f32 only.
 *
 *   1. Zero-step captures on one foot, the phase given by its contacts:
 *      pushed at 0.1 m/s (feasible) and at 1.5 m/s (infeasible, with a
 *      certificate); and the same capture posed on a transition variant,
 *      which the library refuses.
 *   2. The cones of the walking step's three stances, computed once by
 *      croc_cone_f32, each checked on two static wrenches (the weight over
 *      the stance holds, far off it does not); and a cone offered too few
 *      rows, which is refused.
 *   3. The walking step (double support, single support on the left foot,
 *      double support with the right foot 0.3 m ahead) as a transition
 *      from rest to rest 0.15 m ahead, on those cones
 *      (CROC_SUPPORT_CONE_ROWS), then on the contacts themselves, which
 *      must give the same bits.
 *
 * Prints one line per answer and exits with the number of answers that
 * were not the expected one (0: all were). */
#include <stdbool.h>
#include <stdint.h>

#include "board.h"
#include "croc.h"
/* This build's capacities and solver size: written by croc-ffi/build.rs
 * next to libcroc.a (croc.h includes it too; it has an include guard). */
#include "croc_config.h"

#if !defined(CROC_SOLVER_BYTES_F32) || !defined(CROC_SOLVER_ALIGN) || !defined(CROC_MAX_CONE_ROWS)
#error "croc_config.h lacks CROC_SOLVER_BYTES_F32, CROC_SOLVER_ALIGN or CROC_MAX_CONE_ROWS (no f32?)"
#endif

/* ---- static storage ---------------------------------------------------- */

/* The solver's memory, sized and aligned at compile time for this build
 * of the library (croc_config.h). */
static _Alignas(CROC_SOLVER_ALIGN) uint8_t solver_memory[CROC_SOLVER_BYTES_F32];

/* Rows a stance's cone may take here: the walking step's need 16 (one foot
 * or two side by side) and 38 (one foot ahead). */
#define CONE_CAPACITY (CROC_MAX_CONE_ROWS < 64 ? CROC_MAX_CONE_ROWS : 64)
#define STANCES 3
static float cone_rows[STANCES][CONE_CAPACITY][6];
static size_t cone_count[STANCES];
/* The right-hand sides of contact cones, `H w <= 0`. */
static const float zeros[CONE_CAPACITY];

static CrocContact_f32 feet[5];
static CrocPhase_f32 phases[STANCES];
static CrocProblem_f32 problem;
static CrocSolution_f32 solution;
static CrocErrorInfo error;

static int failures;

/* ---- helpers ----------------------------------------------------------- */

static CrocContact_f32 foot(float x, float y) {
    CrocContact_f32 c = {0};
    c.kind = CROC_CONTACT_RECTANGLE;
    c.position[0] = x;
    c.position[1] = y;
    c.normal[2] = 1.0f;
    c.length = 0.2172f;
    c.width = 0.138f;
    c.mu = 0.5f;
    return c;
}

static float absf(float x) { return x < 0.0f ? -x : x; }

static uint32_t bits_of(float x) {
    union {
        float f;
        uint32_t u;
    } b = {.f = x};
    return b.u;
}

static void fail(const char *why) {
    out_str("  unexpected: ");
    out_str(why);
    out_end();
    failures++;
}

/* A call's code's name and, from `error`, the input at fault: one line,
 * after `label`. */
static void print_error(const char *label, CrocError code) {
    out_str(label);
    out_str(croc_error_name((uint32_t)code));
    out_str(" what=\"");
    out_str(error.what);
    out_str("\" index=");
    out_u32(error.index);
    out_end();
}

/* A call that did not return CROC_ERROR_OK. */
static void report_error(const char *call, CrocError code) {
    out_str("error ");
    out_str(call);
    print_error(" ", code);
    failures++;
}

/* A variant of this build by name; false (and a failure) when absent. */
static bool variant(const char *name, uint32_t *id) {
    int32_t v = croc_variant_by_name(name);
    if (v < 0) {
        out_str("error: this libcroc.a has no variant ");
        out_str(name);
        out_str(" (CROC_VARIANTS)");
        out_end();
        failures++;
        return false;
    }
    *id = (uint32_t)v;
    return true;
}

static CrocSolverF32 *solver;

/* Solves `problem` at `durations` (one per phase) and prints
 * `answer NAME ok STATUS y=[...] rows=N iterations=N`; false, after
 * printing the error, when the call did not return CROC_ERROR_OK. */
static bool solve_and_print(const char *name, const float *durations) {
    CrocError code = croc_solve_f32(solver, &problem, durations, &solution, &error);
    if (code != CROC_ERROR_OK) {
        report_error(name, code);
        return false;
    }
    out_str("answer ");
    out_str(name);
    out_str(" ok ");
    out_str(croc_status_name(solution.status));
    out_str(" y=");
    out_vec3(solution.y);
    out_str(" rows=");
    out_u32(solution.rows);
    out_str(" iterations=");
    out_u32(solution.iterations);
    out_end();
    return true;
}

/* The answer's status is `status` and, when feasible, its free point is
 * within 0.1 mm of `expected` (unread otherwise). */
static void expect(uint32_t status, const float expected[3]) {
    if (solution.status != status) {
        fail("status");
        return;
    }
    if (status == CROC_STATUS_FEASIBLE) {
        for (int i = 0; i < 3; i++)
            if (!(absf(solution.y[i] - expected[i]) <= 1.0e-4f)) fail("free point");
    }
    if (status == CROC_STATUS_INFEASIBLE) {
        /* A certificate: 1 to 4 rows (three unknowns), reaching at least
         * CROC_CERTIFICATE_REACH metres. */
        if (solution.certificate_len < 1 || solution.certificate_len > 4) fail("certificate rows");
        /* (CROC_CERTIFICATE_REACH is a double literal: compared as it is,
         * the float would be promoted, a soft-float call on this FPU.) */
        if (!(solution.certificate_reach >= (float)CROC_CERTIFICATE_REACH))
            fail("certificate reach");
        if (!(solution.certificate_gap < 0.0f)) fail("certificate gap");
    }
}

/* ---- 1. zero-step captures --------------------------------------------- */

static void captures(void) {
    uint32_t capture, transition;
    if (!variant("c0_dc0_dc1_ddc1", &capture) || !variant("c0_dc0_dc1_c1", &transition)) return;

    feet[0] = foot(0.0f, 0.0f);
    phases[0] = (CrocPhase_f32){0};
    phases[0].support = CROC_SUPPORT_CONTACTS;
    phases[0].contacts = feet;
    phases[0].contact_count = 1;

    problem = (CrocProblem_f32){0};
    problem.mass = 50.0f;
    problem.gravity[2] = -9.81f;
    problem.kind = CROC_KIND_ZERO_STEP;
    problem.variant = capture;
    problem.phases = phases;
    problem.phase_count = 1;
    problem.start.c[2] = 0.8f;
    problem.formulation = CROC_FORMULATION_CONTINUOUS;
    problem.cost = CROC_COST_ACCELERATION;
    problem.max_iterations = croc_default_max_iterations();
    static const float half_second[1] = {0.5f};

    problem.start.dc[0] = 0.1f;
    static const float slow[3] = {0.021875f, 0.0f, 0.8f};
    if (solve_and_print("capture_slow", half_second)) expect(CROC_STATUS_FEASIBLE, slow);

    problem.start.dc[0] = 1.5f;
    if (solve_and_print("capture_fast", half_second)) {
        expect(CROC_STATUS_INFEASIBLE, 0);
        out_str("  certificate: ");
        out_u32(solution.certificate_len);
        out_str(" rows, gap ");
        out_f32(solution.certificate_gap);
        out_end();
    }

    /* A capture ends at rest at a free point: a variant that fixes the end
     * position (c1) cannot pose it. */
    problem.variant = transition;
    CrocError code = croc_solve_f32(solver, &problem, half_second, &solution, &error);
    print_error("refused capture_on_transition_variant ", code);
    if (code != CROC_ERROR_VARIANT_MISMATCH)
        fail("a capture on c0_dc0_dc1_c1 was not refused as a variant mismatch");
}

/* ---- 2. the walking step's cones --------------------------------------- */

/* The stances: feet[stance_first[i]], stance_feet[i] of them, and a point
 * of their support polygon (the CoM over it can stand still). */
static const size_t stance_first[STANCES] = {0, 2, 3};
static const size_t stance_feet[STANCES] = {2, 1, 2};
static const char *const stance_names[STANCES] = {"double_support", "single_support",
                                                  "step_ahead"};
static const float stance_centre[STANCES][2] = {{0.0f, 0.0f}, {0.0f, 0.1f}, {0.15f, 0.0f}};

static void walking_feet(void) {
    feet[0] = foot(0.0f, 0.1f);
    feet[1] = foot(0.0f, -0.1f);
    feet[2] = foot(0.0f, 0.1f);
    feet[3] = foot(0.0f, 0.1f);
    feet[4] = foot(0.3f, -0.1f);
}

/* The largest `H w` over the rows of stance `s`'s cone, with `w` the
 * contact wrench (force; torque about the origin) that holds the robot's
 * weight at rest with its CoM above (x, y): negative inside the cone. */
static float largest_row(size_t s, float x, float y) {
    const float weight = 50.0f * 9.81f;
    const float w[6] = {0.0f, 0.0f, weight, y * weight, -x * weight, 0.0f};
    float largest = -1.0e30f;
    for (size_t r = 0; r < cone_count[s]; r++) {
        float dot = 0.0f;
        for (int k = 0; k < 6; k++) dot += cone_rows[s][r][k] * w[k];
        if (dot > largest) largest = dot;
    }
    return largest;
}

static bool cones(void) {
    bool ok = true;
    for (size_t s = 0; s < STANCES; s++) {
        CrocError code = croc_cone_f32(solver, feet + stance_first[s], stance_feet[s], cone_rows[s],
                                       CONE_CAPACITY, &cone_count[s], &error);
        if (code != CROC_ERROR_OK) {
            report_error(stance_names[s], code);
            ok = false;
            continue;
        }
        float inside = largest_row(s, stance_centre[s][0], stance_centre[s][1]);
        float outside = largest_row(s, 0.6f, 0.0f);
        out_str("cone ");
        out_str(stance_names[s]);
        out_str(" ok rows=");
        out_u32((uint32_t)cone_count[s]);
        out_str(" weight_over_stance=");
        out_f32(inside);
        out_str(" weight_0.6m_ahead=");
        out_f32(outside);
        out_end();
        if (cone_count[s] == 0) fail("a cone without rows");
        if (!(inside < 0.0f)) fail("the cone does not hold the weight over the stance");
        if (!(outside > 0.0f)) fail("the cone holds the weight 0.6 m ahead");
    }

    /* Too few rows offered: refused, with the rows the cone needs. */
    static float four[4][6];
    size_t count = 0;
    CrocError code =
        croc_cone_f32(solver, feet + stance_first[1], stance_feet[1], four, 4, &count, &error);
    print_error("refused cone_in_4_rows ", code);
    if (code != CROC_ERROR_CAPACITY || error.index != cone_count[1])
        fail("a cone in 4 rows was not refused with the rows it needs");
    return ok;
}

/* ---- 3. the walking step ------------------------------------------------ */

static void walking_step(void) {
    uint32_t transition;
    if (!variant("c0_dc0_dc1_c1", &transition)) return;

    problem = (CrocProblem_f32){0};
    problem.mass = 50.0f;
    problem.gravity[2] = -9.81f;
    problem.kind = CROC_KIND_TRANSITION;
    problem.variant = transition;
    problem.phases = phases;
    problem.phase_count = STANCES;
    problem.start.c[2] = 0.8f;
    problem.goal.c[0] = 0.15f;
    problem.goal.c[2] = 0.8f;
    problem.formulation = CROC_FORMULATION_CONTINUOUS;
    problem.cost = CROC_COST_NONE;
    problem.max_iterations = croc_default_max_iterations();
    static const float durations[STANCES] = {0.3f, 0.3f, 0.3f};
    static const float expected[3] = {0.028200142f, 0.04433086f, 0.8003254f};

    /* On the cones computed once (as a planner reuses them). */
    for (size_t s = 0; s < STANCES; s++) {
        phases[s] = (CrocPhase_f32){0};
        phases[s].support = CROC_SUPPORT_CONE_ROWS;
        /* (float (*)[6] to const float (*)[6]: implicit in C23 and C++,
         * but ISO C before C23 calls the qualifiers incompatible, and
         * -Wpedantic warns without the cast.) */
        phases[s].cone_rows = (const float(*)[6])cone_rows[s];
        phases[s].cone_rhs = zeros;
        phases[s].cone_count = cone_count[s];
    }
    if (!solve_and_print("walking_step_cone_rows", durations)) return;
    expect(CROC_STATUS_FEASIBLE, expected);
    const float from_rows[3] = {solution.y[0], solution.y[1], solution.y[2]};

    /* On the contacts: the library computes the same cones, so the same
     * answer, bit for bit. */
    for (size_t s = 0; s < STANCES; s++) {
        phases[s] = (CrocPhase_f32){0};
        phases[s].support = CROC_SUPPORT_CONTACTS;
        phases[s].contacts = feet + stance_first[s];
        phases[s].contact_count = stance_feet[s];
    }
    if (!solve_and_print("walking_step_contacts", durations)) return;
    expect(CROC_STATUS_FEASIBLE, expected);
    for (int i = 0; i < 3; i++)
        if (bits_of(solution.y[i]) != bits_of(from_rows[i]))
            fail("not the bits of the solve on the cone rows");
}

/* ---- main ---------------------------------------------------------------- */

int main(void) {
    out_str("croc ");
    out_str(croc_version());
    out_str(": f32 solver of ");
    out_u32((uint32_t)croc_solver_bytes_f32());
    out_str(" bytes (static ");
    out_u32((uint32_t)sizeof solver_memory);
    out_str(", aligned to ");
    out_u32((uint32_t)croc_solver_align());
    out_str("), ");
    out_u32(croc_variant_count());
    out_str(" variants");
    out_end();

    /* croc_config.h and the library linked must be of the same build. */
    if (croc_solver_bytes_f32() > sizeof solver_memory ||
        CROC_SOLVER_ALIGN % croc_solver_align() != 0) {
        out_str("error: croc_config.h is not this libcroc.a's (its solver needs more bytes or "
                "alignment)");
        out_end();
        return 1;
    }
    solver = croc_solver_init_f32(solver_memory, sizeof solver_memory);
    if (!solver) {
        out_str("error: croc_solver_init_f32 refused the memory");
        out_end();
        return 1;
    }

    captures();
    walking_feet();
    if (cones()) walking_step();

    /* Within the stack the linker script reserves, with 1 KiB to spare. */
    out_str("stack: ");
    out_u32((uint32_t)board_stack_peak());
    out_str(" of ");
    out_u32((uint32_t)board_stack_bytes());
    out_str(" bytes at the deepest");
    out_end();
    if (board_stack_peak() + 1024 > board_stack_bytes()) fail("the stack nearly overflowed");

    if (failures == 0) {
        out_str("firmware: every answer as expected");
    } else {
        out_str("firmware: ");
        out_u32((uint32_t)failures);
        out_str(" unexpected");
    }
    out_end();
    /* The exit status: how many (an emulator keeps its low 8 bits). */
    return failures < 100 ? failures : 100;
}
