/* What the firmware needs of its board: text out and an exit status, both
 * through Arm semihosting (QEMU's -semihosting), and a line formatter
 * without a C library (no printf: -nostdlib). */
#ifndef CROC_FIRMWARE_BOARD_H
#define CROC_FIRMWARE_BOARD_H

#include <stddef.h>
#include <stdint.h>

/* Ends the program with `status` (0: success) as the emulator's exit
 * status. */
__attribute__((noreturn)) void board_exit(int status);

/* The stack's size, and the most of it used so far (from start-up's
 * painting). */
size_t board_stack_bytes(void);
size_t board_stack_peak(void);

/* Appends to the current line; `out_end` writes it with a newline. */
void out_str(const char *s);
void out_u32(uint32_t value);
/* Six decimals, then the bits in hex: `0.021875 (3cb33333)`. */
void out_f32(float value);
/* Three of them: `[x, y, z]`. */
void out_vec3(const float v[3]);
void out_end(void);

#endif
