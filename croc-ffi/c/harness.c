/* The firmware harness: calls every entry point of libcroc.a built with
 * the `harness` feature (the C ABI of croc.h and the extra entry points of
 * staticlib/src/harness.rs) in f32 and f64, checks the answers, and
 * measures the peak stack of each call by running it on a stack of its
 * own painted with a pattern (the deepest byte overwritten is the peak).
 * That it links at all is the no-panic proof (see staticlib/src/lib.rs).
 *
 * Usage: harness [--budgets]   (exit 0 when every answer is the expected
 * one and, with --budgets, every peak is within its stated budget). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <ucontext.h>

#include "croc.h"

typedef struct { float center[3], normal[3], length, width, mu; } foot_f32;
typedef struct { double center[3], normal[3], length, width, mu; } foot_f64;

float croc_harness_variants_f32(const float c0[3], const float c1[3], float duration, const float y[3]);
double croc_harness_variants_f64(const double c0[3], const double c1[3], double duration, const double y[3]);
int croc_harness_cone_f32(const foot_f32 *feet, unsigned long count);
int croc_harness_cone_f64(const foot_f64 *feet, unsigned long count);
int croc_harness_cone_steps_f32(const foot_f32 *feet, unsigned long count);
int croc_harness_cone_steps_f64(const foot_f64 *feet, unsigned long count);
int croc_harness_capture_f32(float speed, bool static_variant);
int croc_harness_capture_f64(double speed, bool static_variant);
int croc_harness_qp_f32(const float target[3]);
int croc_harness_qp_f64(const double target[3]);
int croc_harness_step_f32(const foot_f32 *feet, const unsigned long *per_phase, const float *durations,
                  unsigned long phases, unsigned kind, const float start[3][3], const float goal[3][3]);
int croc_harness_step_f64(const foot_f64 *feet, const unsigned long *per_phase, const double *durations,
                  unsigned long phases, unsigned kind, const double start[3][3], const double goal[3][3]);

/* ---- stack painting ------------------------------------------------- */

#define STACK_BYTES (256 * 1024)
#define PAINT 0xA5
static unsigned char call_stack[STACK_BYTES] __attribute__((aligned(64)));
static ucontext_t caller, callee;
static void (*current)(void);

static void trampoline(void) { current(); }

/* Runs `f` on the painted stack; returns the bytes of it that were used. */
static unsigned long peak_stack(void (*f)(void)) {
    memset(call_stack, PAINT, sizeof call_stack);
    current = f;
    getcontext(&callee);
    callee.uc_stack.ss_sp = call_stack;
    callee.uc_stack.ss_size = sizeof call_stack;
    callee.uc_link = &caller;
    makecontext(&callee, trampoline, 0);
    swapcontext(&caller, &callee);
    unsigned long untouched = 0;
    while (untouched < sizeof call_stack && call_stack[untouched] == PAINT) untouched++;
    return sizeof call_stack - untouched;
}

/* The same run with an empty function: what the trampoline itself takes. */
static void nothing(void) {}

/* ---- the calls ------------------------------------------------------ */

static const float mu = 0.5f, length = 0.2172f, width = 0.138f;
static foot_f32 feet32[5];
static foot_f64 feet64[5];
static int result;
static double value;
static CrocContact_f32 abi_feet32[2];
static CrocContact_f64 abi_feet64[2];

static void make_feet(void) {
    /* Double support, left foot ahead: the shipped walking step. */
    const double centers[5][3] = {
        {0.0, 0.1, 0.0}, {0.0, -0.1, 0.0},   /* double support */
        {0.0, 0.1, 0.0},                     /* single support, left */
        {0.0, 0.1, 0.0}, {0.3, -0.1, 0.0},   /* double support, right ahead */
    };
    for (int i = 0; i < 5; i++) {
        for (int k = 0; k < 3; k++) {
            feet64[i].center[k] = centers[i][k];
            feet32[i].center[k] = (float)centers[i][k];
            feet64[i].normal[k] = feet32[i].normal[k] = (k == 2);
        }
        feet64[i].length = length; feet32[i].length = length;
        feet64[i].width = width;   feet32[i].width = width;
        feet64[i].mu = mu;         feet32[i].mu = mu;
    }
    for (int i = 0; i < 2; i++) {
        abi_feet64[i].kind = abi_feet32[i].kind = CROC_CONTACT_RECTANGLE;
        abi_feet64[i].position[1] = i ? -0.1 : 0.1;
        abi_feet32[i].position[1] = i ? -0.1f : 0.1f;
        abi_feet64[i].normal[2] = abi_feet32[i].normal[2] = 1;
        abi_feet64[i].length = length; abi_feet32[i].length = length;
        abi_feet64[i].width = width;   abi_feet32[i].width = width;
        abi_feet64[i].mu = mu;         abi_feet32[i].mu = mu;
    }
}

static void variants_f32(void) {
    const float c0[3] = {0, 0, 0.8f}, c1[3] = {0.2f, 0, 0.8f}, y[3] = {0.1f, 0, 0.8f};
    value = croc_harness_variants_f32(c0, c1, 1.2f, y);
}
static void variants_f64(void) {
    const double c0[3] = {0, 0, 0.8}, c1[3] = {0.2, 0, 0.8}, y[3] = {0.1, 0, 0.8};
    value = croc_harness_variants_f64(c0, c1, 1.2, y);
}
static void cone_one_f32(void) { result = croc_harness_cone_f32(feet32 + 2, 1); }
static void cone_one_f64(void) { result = croc_harness_cone_f64(feet64 + 2, 1); }
static void cone_two_f32(void) { result = croc_harness_cone_f32(feet32 + 3, 2); }
static void cone_two_f64(void) { result = croc_harness_cone_f64(feet64 + 3, 2); }
static void steps_one_f32(void) { result = croc_harness_cone_steps_f32(feet32 + 2, 1); }
static void steps_one_f64(void) { result = croc_harness_cone_steps_f64(feet64 + 2, 1); }
static void steps_two_f32(void) { result = croc_harness_cone_steps_f32(feet32 + 3, 2); }
static void steps_two_f64(void) { result = croc_harness_cone_steps_f64(feet64 + 3, 2); }
static void qp_f32(void) { const float t[3] = {2, 0.5f, -3}; result = croc_harness_qp_f32(t); }
static void qp_f64(void) { const double t[3] = {2, 0.5, -3}; result = croc_harness_qp_f64(t); }

/* A transition over the three stances, CoM from above the first double
 * support to above the last; a 0-step capture at slow and fast speed. */
static const unsigned long per_phase[3] = {2, 1, 2};
static void step_f32(void) {
    const float d[3] = {0.6f, 0.6f, 0.6f};
    const float s[3][3] = {{0, 0, 0.8f}, {0}, {0}}, g[3][3] = {{0.15f, 0, 0.8f}, {0}, {0}};
    result = croc_harness_step_f32(feet32, per_phase, d, 3, 0, s, g);
}
static void step_f64(void) {
    const double d[3] = {0.6, 0.6, 0.6};
    const double s[3][3] = {{0, 0, 0.8}, {0}, {0}}, g[3][3] = {{0.15, 0, 0.8}, {0}, {0}};
    result = croc_harness_step_f64(feet64, per_phase, d, 3, 0, s, g);
}
static void capture(int fast, int f64) {
    const unsigned long one[1] = {2};
    const double v = fast ? 3.0 : 0.1;
    if (f64) {
        const double d[1] = {1.0}, s[3][3] = {{0, 0, 0.8}, {v, 0, 0}, {0}}, g[3][3] = {{0}};
        result = croc_harness_step_f64(feet64, one, d, 1, 1, s, g);
    } else {
        const float d[1] = {1.0f}, s[3][3] = {{0, 0, 0.8f}, {(float)v, 0, 0}, {0}}, g[3][3] = {{0}};
        result = croc_harness_step_f32(feet32, one, d, 1, 1, s, g);
    }
}
/* The C ABI: solvers in static memory, a 0-step capture from contacts. */
static unsigned char solver_memory32[CROC_SOLVER_BYTES_F32]
    __attribute__((aligned(CROC_SOLVER_ALIGN)));
static unsigned char solver_memory64[CROC_SOLVER_BYTES_F64]
    __attribute__((aligned(CROC_SOLVER_ALIGN)));
static CrocSolverF32 *solver32;
static CrocSolverF64 *solver64;
static void init_f32(void) {
    solver32 = croc_solver_init_f32(solver_memory32, sizeof solver_memory32);
    result = solver32 ? 0 : -1;
}
static void init_f64(void) {
    solver64 = croc_solver_init_f64(solver_memory64, sizeof solver_memory64);
    result = solver64 ? 0 : -1;
}
static void abi_capture_f64(void) {
    CrocPhase_f64 phase = {0};
    phase.support = CROC_SUPPORT_CONTACTS;
    phase.contacts = abi_feet64;
    phase.contact_count = 2;
    CrocProblem_f64 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81;
    p.kind = CROC_KIND_ZERO_STEP;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1");
    p.phases = &phase;
    p.phase_count = 1;
    p.start.c[2] = 0.8;
    p.start.dc[0] = 0.1;
    p.cost = CROC_COST_MARGIN;
    p.has_region = true;
    for (int k = 0; k < 3; k++) p.region_min[k] = -2, p.region_max[k] = 2;
    p.max_iterations = croc_default_max_iterations();
    static CrocSolution_f64 s;
    const double one[1] = {1.0};
    result = croc_solve_f64(solver64, &p, one, &s, NULL) == CROC_ERROR_OK ? (int)s.status : -1;
}
static void abi_capture_f32(void) {
    CrocPhase_f32 phase = {0};
    phase.support = CROC_SUPPORT_CONTACTS;
    phase.contacts = abi_feet32;
    phase.contact_count = 2;
    CrocProblem_f32 p = {0};
    p.mass = 50;
    p.gravity[2] = -9.81f;
    p.kind = CROC_KIND_ZERO_STEP;
    p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1");
    p.phases = &phase;
    p.phase_count = 1;
    p.start.c[2] = 0.8f;
    p.start.dc[0] = 0.1f;
    p.cost = CROC_COST_MARGIN;
    p.has_region = true;
    for (int k = 0; k < 3; k++) p.region_min[k] = -2, p.region_max[k] = 2;
    p.max_iterations = croc_default_max_iterations();
    static CrocSolution_f32 s;
    const float one[1] = {1.0f};
    result = croc_solve_f32(solver32, &p, one, &s, NULL) == CROC_ERROR_OK ? (int)s.status : -1;
}

/* Angular momentum: the same memory laid out for six unknowns, and the
 * scenario zero_step_angular_momentum's capture (pushed at 0.35 m/s on
 * one foot: captured only with L in the curve). */
#define ANGULAR(S, N, T)                                                                    \
    static void init_angular_##S(void) {                                                    \
        solver##N = croc_solver_init_angular_##S(solver_memory##N, sizeof solver_memory##N); \
        result = solver##N ? 0 : -1;                                                        \
    }                                                                                       \
    static void abi_angular_##S(void) {                                                     \
        CrocPhase_##S phase = {0};                                                          \
        phase.support = CROC_SUPPORT_CONTACTS;                                              \
        phase.contacts = abi_feet##N;                                                       \
        phase.contact_count = 1;                                                            \
        CrocProblem_##S p = {0};                                                            \
        p.mass = 50;                                                                        \
        p.gravity[2] = (T)-9.81;                                                            \
        p.kind = CROC_KIND_ZERO_STEP;                                                       \
        p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1_l0_l1");                \
        p.phases = &phase;                                                                  \
        p.phase_count = 1;                                                                  \
        p.start.c[0] = abi_feet##N[0].position[0];                                          \
        p.start.c[1] = abi_feet##N[0].position[1];                                          \
        p.start.c[2] = (T)0.8;                                                              \
        p.start.dc[0] = (T)0.35;                                                            \
        p.cost = CROC_COST_EFFORT;                                                          \
        p.angular_weight = 1;                                                               \
        p.max_iterations = croc_default_max_iterations();                                   \
        static CrocSolution_##S s;                                                          \
        const T one[1] = {1};                                                               \
        result = croc_solve_##S(solver##N, &p, one, &s, NULL) == CROC_ERROR_OK && s.has_angular \
                     ? (int)s.status                                                        \
                     : -1;                                                                  \
    }
ANGULAR(f32, 32, float)
ANGULAR(f64, 64, double)

/* A stance's cone alone (two feet side by side), and the best of three
 * durations of the 0-step capture, on the solver laid out for three
 * unknowns again. */
#define CONE_AND_SEARCH(S, N, T)                                                            \
    static void abi_cone_##S(void) {                                                        \
        static T rows[CROC_MAX_CONE_ROWS][6];                                               \
        size_t count = 0;                                                                   \
        solver##N = croc_solver_init_##S(solver_memory##N, sizeof solver_memory##N);        \
        result = croc_cone_##S(solver##N, abi_feet##N, 2, rows, CROC_MAX_CONE_ROWS, &count, \
                               NULL) == CROC_ERROR_OK && count == 16                         \
                     ? 0                                                                    \
                     : -1;                                                                  \
    }                                                                                       \
    static void abi_best_##S(void) {                                                        \
        CrocPhase_##S phase = {0};                                                          \
        phase.support = CROC_SUPPORT_CONTACTS;                                              \
        phase.contacts = abi_feet##N;                                                       \
        phase.contact_count = 2;                                                            \
        CrocProblem_##S p = {0};                                                            \
        p.mass = 50;                                                                        \
        p.gravity[2] = (T)-9.81;                                                            \
        p.kind = CROC_KIND_ZERO_STEP;                                                       \
        p.variant = (uint32_t)croc_variant_by_name("c0_dc0_dc1_ddc1");                      \
        p.phases = &phase;                                                                  \
        p.phase_count = 1;                                                                  \
        p.start.c[2] = (T)0.8;                                                              \
        p.start.dc[0] = (T)0.1;                                                             \
        p.cost = CROC_COST_ACCELERATION;                                                    \
        p.max_iterations = croc_default_max_iterations();                                   \
        static CrocSolution_##S s;                                                          \
        const T candidates[3] = {(T)0.5, 1, (T)1.5};                                        \
        int32_t winner = -2;                                                                \
        result = croc_solve_best_##S(solver##N, &p, candidates, 3, &s, &winner, NULL) ==    \
                             CROC_ERROR_OK && winner >= 0                                   \
                     ? (int)s.status                                                        \
                     : -1;                                                                  \
    }
CONE_AND_SEARCH(f32, 32, float)
CONE_AND_SEARCH(f64, 64, double)

/* `solve` alone on the two-feet cone (computed first, not measured). */
static void solve_static_f32(void) { result = croc_harness_capture_f32(0.1f, true); }
static void solve_static_f64(void) { result = croc_harness_capture_f64(0.1, true); }
static void solve_dynamic_f32(void) { result = croc_harness_capture_f32(0.1f, false); }
static void solve_dynamic_f64(void) { result = croc_harness_capture_f64(0.1, false); }

static void slow_f32(void) { capture(0, 0); }
static void slow_f64(void) { capture(0, 1); }
static void fast_f32(void) { capture(1, 0); }
static void fast_f64(void) { capture(1, 1); }

/* ---- the table ------------------------------------------------------ */

typedef struct {
    const char *name;
    void (*call)(void);
    int expected;         /* the status or count expected (-99: a finite checksum) */
    unsigned long budget; /* bytes of stack allowed */
} entry;

/* Status codes: 0 feasible, 1 infeasible (croc_kernel::Status is repr(C)).
 * Budgets: the aims of the firmware issue (4 KiB for a cone and for solve
 * in f32, on a variant fixed at compile time) where they are met, else the
 * measured peak (x86-64, rustc 1.95, opt-level 3, fat LTO) with about 20%
 * of headroom; docs/EMBEDDING.md lists the figures. The "steps"
 * entries of the harness include its own frames (contact lists, a problem
 * per phase). The f64 solves of a walking step and of a capture grew past
 * 10 KiB (about 10.3 KiB) with the jerk fields, the elevated formulation
 * and the adaptive one's dispatch (issue 12; the adaptive rounds have a
 * frame of their own, so the other formulations do not carry them): their
 * budget is that peak with about 10% of headroom. */
static const entry entries[] = {
    {"variants (every variant), f32", variants_f32, -99, 8192},
    {"variants (every variant), f64", variants_f64, -99, 8192},
    {"cone, one foot (closed form), f32", cone_one_f32, 16, 4096},
    {"cone, one foot (closed form), f64", cone_one_f64, 16, 6144},
    {"cone, two feet (double description), f32", cone_two_f32, 38, 4096},
    {"cone, two feet (double description), f64", cone_two_f64, 38, 6144},
    {"cone by steps (points, generators, facets), one foot, f32", steps_one_f32, 16, 8192},
    {"cone by steps (points, generators, facets), one foot, f64", steps_one_f64, 16, 16384},
    {"cone by steps (points, generators, facets), two feet, f32", steps_two_f32, 38, 8192},
    {"cone by steps (points, generators, facets), two feet, f64", steps_two_f64, 38, 16384},
    {"qp, box, f32", qp_f32, 0, 2048},
    {"qp, box, f64", qp_f64, 0, 2048},
    /* 4096 until the certificates carried their reach and centre (4080 -> 4108). */
    {"solve, 0-step, static variant (C0Dc0Dc1Ddc1), f32", solve_static_f32, 0, 4608},
    {"solve, 0-step, static variant (C0Dc0Dc1Ddc1), f64", solve_static_f64, 0, 8192},
    /* 7168 / 12288 until rows on demand's state joined the solve's frame
       (2026-12-24: 7124 / 12400 measured, the on-demand code reachable
       where the settings are read at run time). */
    {"solve, 0-step, VariantId, f32", solve_dynamic_f32, 0, 7680},
    {"solve, 0-step, VariantId, f64", solve_dynamic_f64, 0, 12800},
    {"C ABI: croc_solver_init, f32", init_f32, 0, 1024},
    {"C ABI: croc_solver_init, f64", init_f64, 0, 1024},
    {"C ABI: croc_solve, 0-step from contacts, robust margin, f32", abi_capture_f32, 0, 8192},
    {"C ABI: croc_solve, 0-step from contacts, robust margin, f64", abi_capture_f64, 0, 12288},
    {"C ABI: croc_solver_init_angular, f32", init_angular_f32, 0, 1024},
    {"C ABI: croc_solver_init_angular, f64", init_angular_f64, 0, 1024},
    {"C ABI: croc_solve, 0-step with angular momentum, f32", abi_angular_f32, 0, 8192},
    {"C ABI: croc_solve, 0-step with angular momentum, f64", abi_angular_f64, 0, 12288},
    {"C ABI: croc_cone, two feet side by side, f32", abi_cone_f32, 0, 4096},
    {"C ABI: croc_cone, two feet side by side, f64", abi_cone_f64, 0, 6656},
    {"C ABI: croc_solve_best, 0-step, 3 durations, f32", abi_best_f32, 0, 8192},
    {"C ABI: croc_solve_best, 0-step, 3 durations, f64", abi_best_f64, 0, 12288},
    {"solve, walking step (transition, 3 phases), f32", step_f32, 0, 7168},
    {"solve, walking step (transition, 3 phases), f64", step_f64, 0, 11264},
    {"solve, 0-step capture at 0.1 m/s, f32", slow_f32, 0, 7168},
    {"solve, 0-step capture at 0.1 m/s, f64", slow_f64, 0, 11264},
    {"solve, 0-step capture at 3 m/s, f32", fast_f32, 1, 7168},
    {"solve, 0-step capture at 3 m/s, f64", fast_f64, 1, 11264},
};

int main(int argc, char **argv) {
    int budgets = argc > 1 && strcmp(argv[1], "--budgets") == 0;
    make_feet();
    unsigned long base = peak_stack(nothing);
    int failures = 0;
    printf("%-62s %8s %8s %8s\n", "entry point", "answer", "stack B", "budget B");
    for (unsigned i = 0; i < sizeof entries / sizeof entries[0]; i++) {
        const entry *e = &entries[i];
        result = -1000;
        value = NAN;
        unsigned long used = peak_stack(e->call) - base;
        int ok = e->expected == -99 ? isfinite(value) : result == e->expected;
        int within = used <= e->budget;
        if (!ok || (budgets && !within)) failures++;
        printf("%-62s %8d %8lu %8lu%s%s\n", e->name, e->expected == -99 ? 0 : result, used,
               e->budget, ok ? "" : "  WRONG ANSWER", within ? "" : "  OVER BUDGET");
    }
    printf("%s\n", failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
