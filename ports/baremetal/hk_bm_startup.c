/* hk_bm_startup.c - reset to main on Cortex-M: vector table, .data and .bss, FPU, newlib's
 * semihosting I/O and constructors; faults report and exit; the heap for newlib's malloc.
 *
 * newlib's own crt0 (_start) is not used: it asks the debugger for the stack and heap
 * (SYS_HEAPINFO) and moves the stack there, whereas here both come from hk_mps2.ld. */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "hk_baremetal.h"

/* linker script symbols (hk_mps2.ld) */
extern uint32_t __data_load__, __data_start__, __data_end__, __bss_start__, __bss_end__;
extern uint32_t __StackTop;
extern char end, __HeapLimit;

extern int main(void);
extern void initialise_monitor_handles(void); /* newlib rdimon: stdin, stdout, stderr */
extern void __libc_init_array(void);
extern void __libc_fini_array(void);

void Reset_Handler(void) __attribute__((noreturn));
void hk_bm_fault_entry(void);
void hk_bm_fault_report(const uint32_t *frame) __attribute__((noreturn));

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)
#define SCB_MMFAR (*(volatile uint32_t *)0xE000ED34u)
#define SCB_BFAR (*(volatile uint32_t *)0xE000ED38u)

/* ---- reset ---- */

/* before any floating-point instruction: a separate function so none is scheduled earlier */
__attribute__((noinline)) static void fpu_enable(void) {
#if defined(__ARM_FP)
  SCB_CPACR |= 0xFu << 20; /* CP10, CP11: full access */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
}

__attribute__((noinline)) static void memory_init(void) {
  const volatile uint32_t *src = &__data_load__;
  for (volatile uint32_t *dst = &__data_start__; dst < &__data_end__;) *dst++ = *src++;
  for (volatile uint32_t *dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
}

void Reset_Handler(void) {
  fpu_enable();
  memory_init();
  initialise_monitor_handles();
  atexit(__libc_fini_array);
  __libc_init_array();
  exit(main()); /* flushes stdio, then _exit: semihosting SYS_EXIT_EXTENDED with the status */
}

/* ---- faults and unexpected interrupts ---- */

static void put_hex(const char *label, uint32_t v) {
  char buf[20];
  int n = 0;
  while (*label) buf[n++] = *label++;
  buf[n++] = '0', buf[n++] = 'x';
  for (int sh = 28; sh >= 0; sh -= 4) buf[n++] = "0123456789abcdef"[(v >> sh) & 0xFu];
  buf[n] = 0;
  hk_bm_puts(buf);
}

/* frame: the exception stack frame (r0-r3, r12, lr, pc, xpsr) */
void hk_bm_fault_report(const uint32_t *frame) {
  uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  uint32_t exc = ipsr & 0x1FFu;
  static const char *const names[] = {"", "Reset", "NMI", "HardFault", "MemManage", "BusFault",
                                      "UsageFault", "", "", "", "", "SVC", "DebugMon", "", "PendSV",
                                      "SysTick"};
  hk_bm_puts("\nhk_bm: ");
  hk_bm_puts(exc < 16 ? names[exc] : "IRQ");
  put_hex(" exception ", exc);
  put_hex(" pc ", frame[6]);
  put_hex(" lr ", frame[5]);
#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__)
  /* ARMv7-M fault status (ARMv6-M has none of these registers) */
  put_hex(" cfsr ", SCB_CFSR);
  put_hex(" hfsr ", SCB_HFSR);
  put_hex(" mmfar ", SCB_MMFAR);
  put_hex(" bfar ", SCB_BFAR);
#endif
  hk_bm_puts("\n");
  hk_bm_exit(HK_BM_FAULT_STATUS((int)exc));
}

/* picks the stack the exception frame is on (EXC_RETURN bit 2) and reports; Thumb-1 only */
__attribute__((naked)) void hk_bm_fault_entry(void) {
  __asm__ volatile("movs r0, #4\n\t"
                   "mov r1, lr\n\t"
                   "tst r0, r1\n\t"
                   "bne 1f\n\t"
                   "mrs r0, msp\n\t"
                   "bl hk_bm_fault_report\n"
                   "1:\n\t"
                   "mrs r0, psp\n\t"
                   "bl hk_bm_fault_report\n\t");
}

#define HANDLER(name) void name(void) __attribute__((weak, alias("hk_bm_fault_entry")))
HANDLER(NMI_Handler);
HANDLER(HardFault_Handler);
HANDLER(MemManage_Handler);
HANDLER(BusFault_Handler);
HANDLER(UsageFault_Handler);
HANDLER(SVC_Handler);
HANDLER(DebugMon_Handler);
HANDLER(PendSV_Handler);
HANDLER(SysTick_Handler); /* hk_bm_tick.c defines the real one when the tick is used */

/* ---- the vector table ---- */

typedef union hk_bm_vector {
  void (*fn)(void);
  const void *sp;
} hk_bm_vector;

/* 16 system exceptions and the MPS2 boards' 32 interrupts (none is enabled here) */
#define HK_BM_NVEC (16 + 32)
__attribute__((section(".isr_vector"), used)) const hk_bm_vector hk_bm_vectors[HK_BM_NVEC] = {
    [0] = {.sp = &__StackTop},
    [1] = {.fn = Reset_Handler},
    [2] = {.fn = NMI_Handler},
    [3] = {.fn = HardFault_Handler},
    [4] = {.fn = MemManage_Handler},
    [5] = {.fn = BusFault_Handler},
    [6] = {.fn = UsageFault_Handler},
    [11] = {.fn = SVC_Handler},
    [12] = {.fn = DebugMon_Handler},
    [14] = {.fn = PendSV_Handler},
    [15] = {.fn = SysTick_Handler},
#define IRQ8(k)                                                                                    \
  [16 + (k)] = {.fn = hk_bm_fault_entry}, [17 + (k)] = {.fn = hk_bm_fault_entry},                  \
  [18 + (k)] = {.fn = hk_bm_fault_entry}, [19 + (k)] = {.fn = hk_bm_fault_entry},                  \
  [20 + (k)] = {.fn = hk_bm_fault_entry}, [21 + (k)] = {.fn = hk_bm_fault_entry},                  \
  [22 + (k)] = {.fn = hk_bm_fault_entry}, [23 + (k)] = {.fn = hk_bm_fault_entry}
    IRQ8(0), IRQ8(8), IRQ8(16), IRQ8(24),
#undef IRQ8
};

/* ---- the heap: from the end of .bss up to the stack reserve ---- */

/* replaces rdimon's weak _sbrk, which lets the heap grow up to the stack pointer itself */
void *_sbrk(ptrdiff_t incr);
void *_sbrk(ptrdiff_t incr) {
  static char *brk = &end;
  if (incr > &__HeapLimit - brk || incr < &end - brk) {
    errno = ENOMEM;
    return (void *)-1;
  }
  char *old = brk;
  brk += incr;
  return old;
}
