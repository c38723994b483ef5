/* hk_mps2.ld - QEMU's MPS2 boards (mps2-an385 Cortex-M3, mps2-an386 Cortex-M4F): SSRAM1 at 0x0
 * serves as 4 MB of flash (code, constants, the initial values of .data), SSRAM2/3 at
 * 0x20000000 as 4 MB of RAM: .data, .bss, then the heap up to the stack reserve at the top.
 * The stack size is HK_STACK_SIZE (link with -Wl,--defsym=HK_STACK_SIZE=... to change it);
 * the deepest test, an hk_integrator on the stack in the double build, uses 50 KB. */
MEMORY {
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
HK_STACK_SIZE = DEFINED(HK_STACK_SIZE) ? HK_STACK_SIZE : 256K;
HK_HEAP_MIN = 256K;

SECTIONS {
  .text : {
    KEEP(*(.isr_vector))
    *(.text*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata*)
    KEEP(*(.eh_frame*))
  } > FLASH
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH
  . = ALIGN(4);
  __data_load__ = .;

  .data : AT(__data_load__) {
    . = ALIGN(4);
    __data_start__ = .;
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    PROVIDE_HIDDEN(__fini_array_end = .);
    *(.data*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM

  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* newlib's malloc grows from end (_sbrk in hk_bm_startup.c) up to __HeapLimit */
  __end__ = .;
  PROVIDE(end = .);
  __StackTop = ORIGIN(RAM) + LENGTH(RAM);
  __StackLimit = __StackTop - HK_STACK_SIZE;
  __HeapLimit = __StackLimit;
  PROVIDE(__stack = __StackTop);
  ASSERT(__HeapLimit - __end__ >= HK_HEAP_MIN, "hk_mps2.ld: RAM too small for .data, .bss, heap and stack")
}
