/* The firmware harness's C side: calls every entry point of the no_std
 * kernel library (src/lib.rs) in f32 and f64, checks the answers, and
 * measures the peak stack of each call by running it on a stack of its own
 * painted with a pattern (the deepest byte overwritten is the peak).
 *
 * Usage: croc-c [--budgets]   (exit 0 when every answer is the expected
 * one and, with --budgets, every peak is within its stated budget). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <ucontext.h>

typedef struct { float center[3], normal[3], length, width, mu; } foot_f32;
typedef struct { double center[3], normal[3], length, width, mu; } foot_f64;

float croc_variants_f32(const float c0[3], const float c1[3], float duration, const float y[3]);
double croc_variants_f64(const double c0[3], const double c1[3], double duration, const double y[3]);
int croc_cone_f32(const foot_f32 *feet, unsigned long count);
int croc_cone_f64(const foot_f64 *feet, unsigned long count);
int croc_cone_steps_f32(const foot_f32 *feet, unsigned long count);
int croc_cone_steps_f64(const foot_f64 *feet, unsigned long count);
int croc_qp_f32(const float target[3]);
int croc_qp_f64(const double target[3]);
int croc_step_f32(const foot_f32 *feet, const unsigned long *per_phase, const float *durations,
                  unsigned long phases, unsigned kind, const float start[3][3], const float goal[3][3]);
int croc_step_f64(const foot_f64 *feet, const unsigned long *per_phase, const double *durations,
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

static void make_feet(void) {
    /* Double support, left foot ahead: the walking step of the README. */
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
}

static void variants_f32(void) {
    const float c0[3] = {0, 0, 0.8f}, c1[3] = {0.2f, 0, 0.8f}, y[3] = {0.1f, 0, 0.8f};
    value = croc_variants_f32(c0, c1, 1.2f, y);
}
static void variants_f64(void) {
    const double c0[3] = {0, 0, 0.8}, c1[3] = {0.2, 0, 0.8}, y[3] = {0.1, 0, 0.8};
    value = croc_variants_f64(c0, c1, 1.2, y);
}
static void cone_one_f32(void) { result = croc_cone_f32(feet32 + 2, 1); }
static void cone_one_f64(void) { result = croc_cone_f64(feet64 + 2, 1); }
static void cone_two_f32(void) { result = croc_cone_f32(feet32 + 3, 2); }
static void cone_two_f64(void) { result = croc_cone_f64(feet64 + 3, 2); }
static void steps_one_f32(void) { result = croc_cone_steps_f32(feet32 + 2, 1); }
static void steps_one_f64(void) { result = croc_cone_steps_f64(feet64 + 2, 1); }
static void steps_two_f32(void) { result = croc_cone_steps_f32(feet32 + 3, 2); }
static void steps_two_f64(void) { result = croc_cone_steps_f64(feet64 + 3, 2); }
static void qp_f32(void) { const float t[3] = {2, 0.5f, -3}; result = croc_qp_f32(t); }
static void qp_f64(void) { const double t[3] = {2, 0.5, -3}; result = croc_qp_f64(t); }

/* A transition over the three stances, CoM from above the first double
 * support to above the last; a 0-step capture at slow and fast speed. */
static const unsigned long per_phase[3] = {2, 1, 2};
static void step_f32(void) {
    const float d[3] = {0.6f, 0.6f, 0.6f};
    const float s[3][3] = {{0, 0, 0.8f}, {0}, {0}}, g[3][3] = {{0.15f, 0, 0.8f}, {0}, {0}};
    result = croc_step_f32(feet32, per_phase, d, 3, 0, s, g);
}
static void step_f64(void) {
    const double d[3] = {0.6, 0.6, 0.6};
    const double s[3][3] = {{0, 0, 0.8}, {0}, {0}}, g[3][3] = {{0.15, 0, 0.8}, {0}, {0}};
    result = croc_step_f64(feet64, per_phase, d, 3, 0, s, g);
}
static void capture(int fast, int f64) {
    const unsigned long one[1] = {2};
    const double v = fast ? 3.0 : 0.1;
    if (f64) {
        const double d[1] = {1.0}, s[3][3] = {{0, 0, 0.8}, {v, 0, 0}, {0}}, g[3][3] = {{0}};
        result = croc_step_f64(feet64, one, d, 1, 1, s, g);
    } else {
        const float d[1] = {1.0f}, s[3][3] = {{0, 0, 0.8f}, {(float)v, 0, 0}, {0}}, g[3][3] = {{0}};
        result = croc_step_f32(feet32, one, d, 1, 1, s, g);
    }
}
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

/* Status codes: 0 feasible, 1 infeasible (croc_kernel::Status is repr(C)). */
static const entry entries[] = {
    {"variants (every variant), f32", variants_f32, -99, 16384},
    {"variants (every variant), f64", variants_f64, -99, 16384},
    {"cone, one foot (closed form), f32", cone_one_f32, 16, 4096},
    {"cone, one foot (closed form), f64", cone_one_f64, 16, 8192},
    {"cone, two feet (double description), f32", cone_two_f32, 38, 4096},
    {"cone, two feet (double description), f64", cone_two_f64, 38, 8192},
    {"cone by steps (points, generators, facets), one foot, f32", steps_one_f32, 16, 8192},
    {"cone by steps (points, generators, facets), one foot, f64", steps_one_f64, 16, 16384},
    {"cone by steps (points, generators, facets), two feet, f32", steps_two_f32, 38, 8192},
    {"cone by steps (points, generators, facets), two feet, f64", steps_two_f64, 38, 16384},
    {"qp, box, f32", qp_f32, 0, 2048},
    {"qp, box, f64", qp_f64, 0, 2048},
    {"solve, walking step (transition, 3 phases), f32", step_f32, 0, 4096},
    {"solve, walking step (transition, 3 phases), f64", step_f64, 0, 8192},
    {"solve, 0-step capture at 0.1 m/s, f32", slow_f32, 0, 4096},
    {"solve, 0-step capture at 0.1 m/s, f64", slow_f64, 0, 8192},
    {"solve, 0-step capture at 3 m/s, f32", fast_f32, 1, 4096},
    {"solve, 0-step capture at 3 m/s, f64", fast_f64, 1, 8192},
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
