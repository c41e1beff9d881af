/* Start-up for the Cortex-M4F of QEMU's mps2-an386: the vector table the
 * core reads at reset (initial stack pointer, then the handlers), and the
 * reset handler: FPU on, faults enabled, .data copied, .bss zeroed, the
 * stack painted, main, exit with its status. */
#include <stdint.h>

#include "board.h"

int main(void);

/* From the linker script (mps2-an386.ld). */
extern uint32_t __data_start[], __data_end[], __data_load[];
extern uint32_t __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];

/* Written below the stack pointer at start-up: the deepest word no longer
 * holding it is how deep the stack went. */
#define PAINT 0x5afe57acu

/* Coprocessor Access Control Register: CP10 and CP11 are the FPU. */
#define CPACR (*(volatile uint32_t *)0xE000ED88u)
/* System Handler Control and State Register: the configurable faults. */
#define SHCSR (*(volatile uint32_t *)0xE000ED24u)

__attribute__((noreturn)) void croc_reset(void);

/* A fault: nothing in this program should raise one. */
static __attribute__((noreturn)) void fault(const char *what) {
    out_str("fault: ");
    out_str(what);
    out_end();
    board_exit(3);
}

static void nmi(void) { fault("nmi"); }
static void hard_fault(void) { fault("hard fault"); }
static void mem_manage(void) { fault("memory management"); }
static void bus_fault(void) { fault("bus fault"); }
static void usage_fault(void) { fault("usage fault (an FP instruction with the FPU off?)"); }
static void unexpected(void) { fault("unexpected exception"); }

/* An entry: the initial stack pointer or a handler. */
typedef union {
    uint32_t *stack;
    void (*handler)(void);
} vector;

__attribute__((section(".vectors"), used)) const vector croc_vectors[16] = {
    {.stack = __stack_top},
    {.handler = croc_reset},
    {.handler = nmi},
    {.handler = hard_fault},
    {.handler = mem_manage},
    {.handler = bus_fault},
    {.handler = usage_fault},
    {0},
    {0},
    {0},
    {0},
    {.handler = unexpected}, /* SVCall */
    {.handler = unexpected}, /* DebugMonitor */
    {0},
    {.handler = unexpected}, /* PendSV */
    {.handler = unexpected}, /* SysTick */
};

/* No floating-point instruction may run before the FPU is on, and the
 * copies are word loops written out (volatile), not calls to memcpy or
 * memset, which the library may or may not provide. */
void croc_reset(void) {
    CPACR |= 0xFu << 20; /* CP10, CP11: full access */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    /* Usage, bus and memory-management faults raised as themselves (not
     * escalated to a hard fault), so that the message names them. */
    SHCSR |= (1u << 18) | (1u << 17) | (1u << 16);

    volatile uint32_t *to = __data_start;
    const uint32_t *from = __data_load;
    while (to < __data_end) *to++ = *from++;
    for (volatile uint32_t *p = __bss_start; p < __bss_end; p++) *p = 0;

    /* Paint the stack, up to 64 bytes below where it is now. */
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (volatile uint32_t *p = __stack_limit; p < sp - 16; p++) *p = PAINT;

    board_exit(main());
}

size_t board_stack_bytes(void) { return (size_t)(__stack_top - __stack_limit) * sizeof(uint32_t); }

size_t board_stack_peak(void) {
    const volatile uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == PAINT) p++;
    return (size_t)(__stack_top - p) * sizeof(uint32_t);
}
