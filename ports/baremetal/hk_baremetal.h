/* hk_baremetal.h - the bare-metal Cortex-M port: start-up, semihosting exit and a periodic tick.
 *
 * The port brings a Cortex-M (ARMv6-M and ARMv7-M) program from reset to main: vector table,
 * .data copy, .bss clear, FPU enable for hard-float builds, newlib's semihosting I/O, and a
 * heap between the end of .bss and the stack reserve of the linker script (hk_mps2.ld: QEMU's
 * MPS2 boards, 4 MB "flash" at 0x0 and 4 MB SRAM at 0x20000000). main's return value, exit(n)
 * and every fault leave through semihosting, so the emulator's exit status is the program's.
 * The tick runs a system from the SysTick interrupt, one hk_sys_step per period, the way a
 * timer interrupt drives a plant on a microcontroller.
 *
 * It never allocates, never touches the system outside the tick handler while the tick runs,
 * and never calls the C library from an interrupt.
 */
#ifndef HK_BAREMETAL_H
#define HK_BAREMETAL_H

#include <stdint.h>

#include "hk_status.h"
#include "hk_system.h"

/* ---- exit and diagnostics (semihosting) ----------------------------------------------- */

/** Exit status of a fault: 128 plus the exception number (HardFault 131, BusFault 133, ...). */
#define HK_BM_FAULT_STATUS(exc) (128 + (exc))

/** Stop the program; the debugger or emulator exits with status (SYS_EXIT_EXTENDED). */
void hk_bm_exit(int status) __attribute__((noreturn));

/** Write a NUL-terminated string to the debug console (SYS_WRITE0); safe in a handler. */
void hk_bm_puts(const char *s);

/* ---- the periodic tick (SysTick) ------------------------------------------------------ */

/** Processor clock that SysTick counts on QEMU's MPS2 boards [Hz]. */
#define HK_BM_CPU_HZ 25000000u

/** SysTick reload value for a tick period of h seconds on a clock_hz processor clock. */
#define HK_BM_RELOAD(h, clock_hz) ((uint32_t)((double)(clock_hz) * (h) + 0.5) - 1u)

/** Step s once every reload + 1 processor clocks from the SysTick interrupt, max_steps times
 *  (0: until hk_bm_tick_stop or a step fails). s must be finalized; reload is 1..0xFFFFFF. */
hk_status hk_bm_tick_start(hk_system *s, uint32_t reload, uint32_t max_steps);

/** Stop the tick (SysTick off, a pending tick cleared); the system keeps its state. */
void hk_bm_tick_stop(void);

/** True while the tick runs. */
int hk_bm_tick_running(void);

/** Steps the tick has taken since hk_bm_tick_start. */
uint32_t hk_bm_tick_steps(void);

/** Ticks whose step was still running when the next tick came (the step overran its period). */
uint32_t hk_bm_tick_overruns(void);

/** HK_OK, or the status of the step that failed and stopped the tick. */
hk_status hk_bm_tick_status(void);

/** Sleep until the next interrupt (WFI). */
static inline void hk_bm_wait(void) { __asm__ volatile("wfi" ::: "memory"); }

#endif
