/* Arm semihosting (`bkpt 0xab` on M-profile): the host's standard output
 * (SYS_OPEN of ":tt", SYS_WRITE) for text, SYS_EXIT_EXTENDED for an exit
 * status; and the line formatter of board.h. */
#include <stdbool.h>
#include <stdint.h>

#include "board.h"

enum {
    SYS_OPEN = 0x01,
    SYS_WRITE0 = 0x04,
    SYS_WRITE = 0x05,
    SYS_EXIT = 0x18,
    SYS_EXIT_EXTENDED = 0x20,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026,
    ADP_STOPPED_RUN_TIME_ERROR = 0x20023,
};

static uintptr_t semihost(uintptr_t operation, const void *argument) {
    register uintptr_t r0 __asm__("r0") = operation;
    register const void *r1 __asm__("r1") = argument;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void board_exit(int status) {
    /* The status itself (semihosting 2.0, which QEMU implements)... */
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    semihost(SYS_EXIT_EXTENDED, block);
    /* ... or, where that is not offered, success or failure. On 32-bit
     * Arm SYS_EXIT takes the reason itself, not a block. */
    semihost(SYS_EXIT,
             (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                   : ADP_STOPPED_RUN_TIME_ERROR));
    for (;;) __asm__ volatile("wfi");
}

/* ---- lines -------------------------------------------------------------- */

static char line[256];
static size_t used;

static void put(char c) {
    /* The last byte stays free for the NUL; a longer line is cut. */
    if (used + 1 < sizeof line) line[used++] = c;
}

void out_str(const char *s) {
    while (*s) put(*s++);
}

void out_u32(uint32_t value) {
    char digits[10];
    size_t n = 0;
    do {
        digits[n++] = (char)('0' + value % 10);
        value /= 10;
    } while (value != 0);
    while (n > 0) put(digits[--n]);
}

static void out_hex32(uint32_t value) {
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(value >> shift) & 0xf]);
}

void out_f32(float value) {
    union {
        float f;
        uint32_t u;
    } bits = {.f = value};
    if (value != value) {
        out_str("nan");
    } else {
        if (bits.u >> 31) put('-');
        float magnitude = value < 0.0f ? -value : value;
        if (magnitude > 3.4028235e38f) {
            out_str("inf");
        } else if (magnitude >= 4.0e3f) {
            out_str("large"); /* the bits follow */
        } else {
            /* Micro-units, rounded: below 4e9, so a uint32_t holds them. */
            uint32_t micro = (uint32_t)(magnitude * 1.0e6f + 0.5f);
            out_u32(micro / 1000000u);
            put('.');
            uint32_t fraction = micro % 1000000u;
            for (uint32_t scale = 100000u; scale > 0; scale /= 10)
                put((char)('0' + fraction / scale % 10));
        }
    }
    out_str(" (");
    out_hex32(bits.u);
    put(')');
}

void out_vec3(const float v[3]) {
    put('[');
    for (int i = 0; i < 3; i++) {
        if (i > 0) out_str(", ");
        out_f32(v[i]);
    }
    put(']');
}

/* The host's standard output: ":tt" opened for writing ("w", mode 4; "a"
 * would be its standard error), once. SYS_WRITE0 writes to QEMU's console,
 * which is its standard error unless a chardev is given. */
static uintptr_t stdout_handle(void) {
    static bool opened;
    static uintptr_t handle;
    if (!opened) {
        static const char name[] = ":tt";
        const uintptr_t block[3] = {(uintptr_t)name, 4, sizeof name - 1};
        handle = semihost(SYS_OPEN, block);
        opened = true;
    }
    return handle;
}

void out_end(void) {
    if (used > sizeof line - 2) used = sizeof line - 2;
    line[used++] = '\n';
    line[used] = '\0';
    uintptr_t handle = stdout_handle();
    const uintptr_t block[3] = {handle, (uintptr_t)line, used};
    /* SYS_WRITE returns the bytes not written: 0 when all were. */
    if (handle == (uintptr_t)-1 || semihost(SYS_WRITE, block) != 0) semihost(SYS_WRITE0, line);
    used = 0;
}
