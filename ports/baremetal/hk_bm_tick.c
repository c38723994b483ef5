/* hk_bm_tick.c - a system stepped from the SysTick interrupt: one hk_sys_step per period.
 * The handler is the shape of any timer interrupt driving a plant: step, count, check for an
 * overrun (the next tick already pending when the step ends), stop on a failed step. */
#include <stddef.h>
#include <stdint.h>

#include "hk_baremetal.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)

#define CSR_ENABLE (1u << 0)
#define CSR_TICKINT (1u << 1)
#define CSR_CLKSOURCE (1u << 2) /* the processor clock */
#define ICSR_PENDSTSET (1u << 26)
#define ICSR_PENDSTCLR (1u << 25)

static hk_system *volatile tick_sys;
static volatile uint32_t tick_steps, tick_limit, tick_overruns;
static volatile hk_status tick_status;

void SysTick_Handler(void);

hk_status hk_bm_tick_start(hk_system *s, uint32_t reload, uint32_t max_steps) {
  if (s == NULL || reload == 0 || reload > 0xFFFFFFu) return HK_EINVAL;
  hk_bm_tick_stop();
  tick_sys = s;
  tick_steps = 0;
  tick_overruns = 0;
  tick_limit = max_steps;
  tick_status = HK_OK;
  SYST_RVR = reload;
  SYST_CVR = 0; /* any write clears the counter: the first tick comes a full period later */
  SYST_CSR = CSR_CLKSOURCE | CSR_TICKINT | CSR_ENABLE;
  return HK_OK;
}

void hk_bm_tick_stop(void) {
  SYST_CSR = 0;
  SCB_ICSR = ICSR_PENDSTCLR;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
}

int hk_bm_tick_running(void) { return (SYST_CSR & CSR_ENABLE) != 0; }
uint32_t hk_bm_tick_steps(void) { return tick_steps; }
uint32_t hk_bm_tick_overruns(void) { return tick_overruns; }
hk_status hk_bm_tick_status(void) { return tick_status; }

void SysTick_Handler(void) {
  hk_system *s = tick_sys;
  if (s == NULL) {
    hk_bm_tick_stop();
    return;
  }
  hk_status st = hk_sys_step(s);
  uint32_t n = tick_steps + 1;
  tick_steps = n;
  if (st != HK_OK) {
    tick_status = st;
    hk_bm_tick_stop();
  } else if (tick_limit != 0 && n >= tick_limit) {
    hk_bm_tick_stop();
  } else if (SCB_ICSR & ICSR_PENDSTSET) {
    tick_overruns++;
  }
}
