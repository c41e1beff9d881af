// croc.h from C++: the header's extern "C" block gives every function C
// linkage, so this links against libcroc.a as a C program does. A 0-step
// capture on one flat foot, in f32, with the solver in static memory sized
// by the build (croc_config.h); exits non-zero unless it is capturable.
//
//     c++ -std=c++17 -I croc-ffi/include -I target/staticlib/release
//         croc-ffi/c/minimal.cpp target/staticlib/release/libcroc.a -lm
#include <cstdio>

#include "croc.h"

alignas(CROC_SOLVER_ALIGN) static unsigned char memory[CROC_SOLVER_BYTES_F32];

int main() {
    CrocSolverF32 *solver = croc_solver_init_f32(memory, sizeof memory);
    if (solver == nullptr) return 1;
    CrocContactF32 foot{};
    foot.kind = CROC_CONTACT_RECTANGLE;
    foot.normal[2] = 1.0f;
    foot.length = 0.2172f;
    foot.width = 0.138f;
    foot.mu = 0.5f;
    CrocPhaseF32 phase{};
    phase.support = CROC_SUPPORT_CONTACTS;
    phase.contacts = &foot;
    phase.contact_count = 1;
    CrocProblemF32 p{};
    p.mass = 50.0f;
    p.gravity[2] = -9.81f;
    p.kind = CROC_KIND_ZERO_STEP;
    p.variant = static_cast<uint32_t>(croc_variant_by_name("c0_dc0_dc1_ddc1"));
    p.phases = &phase;
    p.phase_count = 1;
    p.start.c[2] = 0.8f;
    p.start.dc[0] = 0.1f;
    const float duration[1] = {1.0f};
    CrocSolutionF32 s{};
    CrocErrorInfo error{};
    CrocError code = croc_solve_f32(solver, &p, duration, &s, &error);
    if (code != CROC_ERROR_OK) {
        std::fprintf(stderr, "%s: %s\n", croc_error_name(static_cast<uint32_t>(code)), error.what);
        return 1;
    }
    std::printf("C++: croc %s, %s\n", CROC_VERSION, croc_status_name(s.status));
    return s.status == CROC_STATUS_FEASIBLE ? 0 : 1;
}
