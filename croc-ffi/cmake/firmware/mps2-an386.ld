/* QEMU's mps2-an386 (Cortex-M4F): 4 MiB of SSRAM1 at 0 holds the image, as
   flash would (the vector table first: VTOR is 0 at reset), and 4 MiB of
   SSRAM2/3 at 0x20000000 is the RAM: .data, .bss (the solver's memory),
   then the stack, growing down from the top of its section. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(croc_reset)

/* The stack: the library's deepest call takes about 5 KiB (the firmware
   prints its peak). */
STACK_BYTES = 16K;

SECTIONS
{
  .vectors ORIGIN(FLASH) :
  {
    KEEP(*(.vectors))
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
  } > FLASH

  .rodata : ALIGN(4)
  {
    *(.rodata .rodata.*)
  } > FLASH

  /* Unwinding tables (none expected: panic = "abort", C without
     exceptions), kept apart so that nothing lands in .data by mistake. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  /* Copied from flash by the reset handler. */
  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  /* Zeroed by the reset handler. */
  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit = .;
    . += STACK_BYTES;
    __stack_top = .;
  } > RAM

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}

ASSERT(__stack_top <= ORIGIN(RAM) + LENGTH(RAM), "the RAM holds no stack after .data and .bss")
